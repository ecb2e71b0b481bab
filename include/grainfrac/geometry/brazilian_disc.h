#ifndef grainfrac_geometry_brazilian_disc_h
#define grainfrac_geometry_brazilian_disc_h

#include <grainfrac/geometry/geometry_model.h>

namespace GrainFrac
{
  namespace Geometry
  {
    /**
     * The Brazilian disc: a cylinder of diameter D and thickness t with its
     * axis along z and its centre at the origin, loaded across the diameter
     * along y. Boundary ids: 0 the free rim, 1 the upper loading arc (y > 0),
     * 2 the lower loading arc, 3 the face z = 0, 4 the face z = t. The arcs
     * span the given angle, centred on the y axis.
     */
    class BrazilianDisc : public GeometryModel
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      void
      parse_parameters(dealii::ParameterHandler &prm) override;

      void
      create_coarse_mesh(dealii::Triangulation<3> &coarse_mesh) const override;

      void
      attach_manifolds(dealii::Triangulation<3> &mesh) const override;

    private:
      double       diameter;
      double       thickness;
      double       loading_arc_angle;
      unsigned int disc_refinements;
      unsigned int cells_through_thickness;
    };
  } // namespace Geometry
} // namespace GrainFrac

#endif
