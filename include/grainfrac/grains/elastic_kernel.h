#ifndef grainfrac_grains_elastic_kernel_h
#define grainfrac_grains_elastic_kernel_h

#include <grainfrac/core/gauss_points.h>
#include <grainfrac/core/simd.h>

#include <cmath>

namespace GrainFrac
{
  /**
   * The arithmetic of the isotropic linear elastic trilinear hexahedron with
   * 2x2x2 Gauss points, on a batch of simd_width cells at once. It is free of
   * deal.II so that it compiles into tight vector code.
   *
   * Sum factorisation: with two nodes and two points per direction, the
   * reference derivative along one direction is a difference of node values
   * interpolated in the other two directions, and its transpose is the same
   * in reverse. The nodes are numbered lexicographically, i = x + 2y + 4z, as
   * deal.II numbers hexahedron vertices; so are the quadrature points.
   *
   * The functions are templates on the Number they compute with:
   * VectorizedDouble in the kernels, a counting type in the benchmark, which
   * counts the arithmetic of this very code for its arithmetic floor.
   */
  namespace ElasticKernel
  {

    /**
     * shape[q][n]: the 1D shape function of node n (n = 0 at x = 0) at Gauss
     * point q, x_q = 1/2 -+ 1/(2 sqrt 3).
     */
    struct GaussTable
    {
      static constexpr double g0          = GaussPoints::low;
      static constexpr double g1          = GaussPoints::high;
      static constexpr double shape[2][2] = {{1 - g0, g0}, {1 - g1, g1}};
    };

    /**
     * Reference gradients d u_c / d xhat_k of the three components at the 8
     * quadrature points: gradient[q][c][k]. @p u holds the cell's 24 values
     * as u[c * 8 + node].
     */
    template <typename V>
    inline void
    reference_gradients(const V u[24], V gradient[8][3][3])
    {
      constexpr auto &b = GaussTable::shape;
      for (unsigned int c = 0; c < 3; ++c)
        {
          const V *uc = u + 8 * c;
          // Differences along each direction, indexed by the other two node
          // coordinates (in increasing direction order).
          V dx[2][2], dy[2][2], dz[2][2];
          for (unsigned int i = 0; i < 2; ++i)
            for (unsigned int j = 0; j < 2; ++j)
              {
                dx[i][j] = uc[1 + 2 * i + 4 * j] - uc[0 + 2 * i + 4 * j];
                dy[i][j] = uc[i + 2 + 4 * j] - uc[i + 0 + 4 * j];
                dz[i][j] = uc[i + 2 * j + 4] - uc[i + 2 * j + 0];
              }
          for (unsigned int qz = 0; qz < 2; ++qz)
            for (unsigned int qy = 0; qy < 2; ++qy)
              for (unsigned int qx = 0; qx < 2; ++qx)
                {
                  const unsigned int q  = qx + 2 * qy + 4 * qz;
                  V                  gx = {}, gy = {}, gz = {};
                  for (unsigned int i = 0; i < 2; ++i)
                    for (unsigned int j = 0; j < 2; ++j)
                      {
                        gx += dx[i][j] * (b[qy][i] * b[qz][j]);
                        gy += dy[i][j] * (b[qx][i] * b[qz][j]);
                        gz += dz[i][j] * (b[qx][i] * b[qy][j]);
                      }
                  gradient[q][c][0] = gx;
                  gradient[q][c][1] = gy;
                  gradient[q][c][2] = gz;
                }
        }
    }

    /**
     * The transpose of reference_gradients(): adds to f[c * 8 + node] the sum
     * over q and k of flux[q][c][k] d phi_node / d xhat_k at q.
     */
    template <typename V>
    inline void
    integrate_reference_gradients(const V flux[8][3][3], V f[24])
    {
      constexpr auto &b = GaussTable::shape;
      for (unsigned int c = 0; c < 3; ++c)
        {
          // Explicit zeros: an aggregate "= {}" of these arrays compiles to a
          // `rep stos` whose start-up cost shows in the profile.
          V sx[2][2], sy[2][2], sz[2][2];
          for (unsigned int i = 0; i < 2; ++i)
            for (unsigned int j = 0; j < 2; ++j)
              sx[i][j] = sy[i][j] = sz[i][j] = V();
          for (unsigned int qz = 0; qz < 2; ++qz)
            for (unsigned int qy = 0; qy < 2; ++qy)
              for (unsigned int qx = 0; qx < 2; ++qx)
                {
                  const unsigned int q = qx + 2 * qy + 4 * qz;
                  for (unsigned int i = 0; i < 2; ++i)
                    for (unsigned int j = 0; j < 2; ++j)
                      {
                        sx[i][j] += flux[q][c][0] * (b[qy][i] * b[qz][j]);
                        sy[i][j] += flux[q][c][1] * (b[qx][i] * b[qz][j]);
                        sz[i][j] += flux[q][c][2] * (b[qx][i] * b[qy][j]);
                      }
                }
          V *fc = f + 8 * c;
          for (unsigned int i = 0; i < 2; ++i)
            for (unsigned int j = 0; j < 2; ++j)
              {
                fc[1 + 2 * i + 4 * j] += sx[i][j];
                fc[0 + 2 * i + 4 * j] -= sx[i][j];
                fc[i + 2 + 4 * j] += sy[i][j];
                fc[i + 0 + 4 * j] -= sy[i][j];
                fc[i + 2 * j + 4] += sz[i][j];
                fc[i + 2 * j + 0] -= sz[i][j];
              }
        }
    }

    /** Physical displacement gradient H = G J^{-1} at one point. */
    template <typename V>
    inline void
    physical_gradient(const V  reference[3][3],
                      const V *inverse_jacobian,
                      V        gradient[3][3])
    {
      for (unsigned int c = 0; c < 3; ++c)
        for (unsigned int d = 0; d < 3; ++d)
          gradient[c][d] = reference[c][0] * inverse_jacobian[0 * 3 + d] +
                           reference[c][1] * inverse_jacobian[1 * 3 + d] +
                           reference[c][2] * inverse_jacobian[2 * 3 + d];
    }

    /** Cauchy stress of small-strain isotropic elasticity from H. */
    template <typename V>
    inline void
    stress(const V gradient[3][3], const V lambda, const V mu, V sigma[3][3])
    {
      const V volumetric =
        lambda * (gradient[0][0] + gradient[1][1] + gradient[2][2]);
      for (unsigned int c = 0; c < 3; ++c)
        for (unsigned int d = 0; d < 3; ++d)
          sigma[c][d] = mu * (gradient[c][d] + gradient[d][c]);
      for (unsigned int c = 0; c < 3; ++c)
        sigma[c][c] += volumetric;
    }

    /**
     * Writes into @p force minus the stiffness times @p u of one batch of
     * cells: the internal elastic force acting on the nodes.
     *
     * @p geometry holds, per quadrature point (or once for affine cells, whose
     * Jacobian is constant), the 9 entries of J^{-1} (row k: d xhat_k / d x)
     * followed by JxW. When @p stress_sum is given, the JxW-weighted stress is
     * accumulated there (6 entries xx yy zz yz xz xy); when @p energy is
     * given, the strain energy 1/2 sigma : epsilon JxW.
     */
    template <bool affine, typename V>
    inline void
    apply_batch(const V  u[24],
                const V *geometry,
                const V  lambda,
                const V  mu,
                V        force[24],
                V       *stress_sum = nullptr,
                V       *energy     = nullptr)
    {
      V reference[8][3][3];
      reference_gradients(u, reference);

      V flux[8][3][3];
      for (unsigned int q = 0; q < 8; ++q)
        {
          const V *inverse_jacobian = affine ? geometry : geometry + 10 * q;
          const V  jxw              = inverse_jacobian[9];
          V        gradient[3][3], sigma[3][3];
          physical_gradient(reference[q], inverse_jacobian, gradient);
          stress(gradient, lambda, mu, sigma);
          if (stress_sum != nullptr)
            {
              stress_sum[0] += jxw * sigma[0][0];
              stress_sum[1] += jxw * sigma[1][1];
              stress_sum[2] += jxw * sigma[2][2];
              stress_sum[3] += jxw * sigma[1][2];
              stress_sum[4] += jxw * sigma[0][2];
              stress_sum[5] += jxw * sigma[0][1];
            }
          if (energy != nullptr)
            {
              V work = {};
              for (unsigned int c = 0; c < 3; ++c)
                for (unsigned int d = 0; d < 3; ++d)
                  work += sigma[c][d] * gradient[c][d];
              *energy += 0.5 * jxw * work;
            }
          // The flux is -JxW sigma J^{-T}: minus, because the result is the
          // force on the nodes, not the residual.
          const V scale = -jxw;
          for (unsigned int c = 0; c < 3; ++c)
            for (unsigned int k = 0; k < 3; ++k)
              flux[q][c][k] =
                scale * (sigma[c][0] * inverse_jacobian[k * 3 + 0] +
                         sigma[c][1] * inverse_jacobian[k * 3 + 1] +
                         sigma[c][2] * inverse_jacobian[k * 3 + 2]);
        }
      for (unsigned int i = 0; i < 24; ++i)
        force[i] = V{};
      integrate_reference_gradients(flux, force);
    }
  } // namespace ElasticKernel
} // namespace GrainFrac

#endif
