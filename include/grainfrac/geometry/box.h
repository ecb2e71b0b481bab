#ifndef grainfrac_geometry_box_h
#define grainfrac_geometry_box_h

#include <deal.II/base/point.h>

#include <grainfrac/geometry/geometry_model.h>

#include <vector>

namespace GrainFrac
{
  namespace Geometry
  {
    /**
     * A rectangular box (a bar, a prism, a plate) of structured hexahedra.
     * Boundary ids follow deal.II's colorize convention: 0/1 at the x-min/
     * x-max faces, 2/3 for y, 4/5 for z.
     */
    class Box : public GeometryModel
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      void
      parse_parameters(dealii::ParameterHandler &prm) override;

      void
      create_coarse_mesh(dealii::Triangulation<3> &coarse_mesh) const override;

    private:
      dealii::Point<3>          origin;
      dealii::Point<3>          extent;
      std::vector<unsigned int> cells_per_direction;
      double                    vertex_perturbation = 0;
      unsigned int              perturbation_seed   = 1;
    };
  } // namespace Geometry
} // namespace GrainFrac

#endif
