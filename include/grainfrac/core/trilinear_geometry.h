#ifndef grainfrac_core_trilinear_geometry_h
#define grainfrac_core_trilinear_geometry_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <grainfrac/core/gauss_points.h>

#include <array>

namespace GrainFrac
{
  /**
   * The trilinear (Q1) geometry of a hexahedron and the bilinear geometry of
   * its faces, from the vertex coordinates in deal.II's lexicographic vertex
   * order. GrainFrac's kernels use this geometry, the one MappingQ1 describes.
   */
  namespace TrilinearGeometry
  {
    using Vertices     = std::array<dealii::Point<3>, 8>;
    using FaceVertices = std::array<dealii::Point<3>, 4>;

    /** Jacobian J[d][k] = d x_d / d xhat_k at the reference point @p xi. */
    inline dealii::Tensor<2, 3>
    jacobian(const Vertices &x, const dealii::Point<3> &xi)
    {
      dealii::Tensor<2, 3> J;
      for (unsigned int v = 0; v < 8; ++v)
        {
          const unsigned int bit[3] = {v & 1u, (v >> 1) & 1u, (v >> 2) & 1u};
          double             value[3], slope[3];
          for (unsigned int k = 0; k < 3; ++k)
            {
              value[k] = bit[k] ? xi[k] : 1 - xi[k];
              slope[k] = bit[k] ? 1. : -1.;
            }
          const double dphi[3] = {slope[0] * value[1] * value[2],
                                  value[0] * slope[1] * value[2],
                                  value[0] * value[1] * slope[2]};
          for (unsigned int d = 0; d < 3; ++d)
            for (unsigned int k = 0; k < 3; ++k)
              J[d][k] += x[v][d] * dphi[k];
        }
      return J;
    }

    /**
     * The bilinear shape function of face vertex @p v (lexicographic: bit 0
     * is s, bit 1 is t) at face coordinates (s, t).
     */
    inline double
    face_shape_value(const unsigned int v, const double s, const double t)
    {
      return ((v & 1) ? s : 1 - s) * ((v >> 1) ? t : 1 - t);
    }

    /** Point of the bilinear face at face coordinates (s, t). */
    inline dealii::Point<3>
    face_point(const FaceVertices &x, const double s, const double t)
    {
      return dealii::Point<3>((1 - s) * (1 - t) * x[0] + s * (1 - t) * x[1] +
                              (1 - s) * t * x[2] + s * t * x[3]);
    }

    /**
     * Area vector (normal times area density) dx/ds x dx/dt of the bilinear
     * face at (s, t); its norm is the surface Jacobian.
     */
    inline dealii::Tensor<1, 3>
    face_area_vector(const FaceVertices &x, const double s, const double t)
    {
      const dealii::Tensor<1, 3> ds =
        (1 - t) * (x[1] - x[0]) + t * (x[3] - x[2]);
      const dealii::Tensor<1, 3> dt =
        (1 - s) * (x[2] - x[0]) + s * (x[3] - x[1]);
      return dealii::cross_product_3d(ds, dt);
    }

    /** Area of the bilinear face, by 2x2 Gauss points (exact for it). */
    inline double
    face_area(const FaceVertices &x)
    {
      const auto &g    = GaussPoints::both;
      double      area = 0;
      for (const double s : g)
        for (const double t : g)
          area += 0.25 * face_area_vector(x, s, t).norm();
      return area;
    }
  } // namespace TrilinearGeometry
} // namespace GrainFrac

#endif
