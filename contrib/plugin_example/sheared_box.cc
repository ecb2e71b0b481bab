// An example geometry model, loaded from a user library with
//
//   set Additional shared libraries = libgrainfrac-example-plugins.so
//   subsection Geometry
//     set Model = sheared box
//     subsection sheared box
//       set Lengths     = 0.05, 0.01, 0.01
//       set Shear angle = 20
//     end
//   end
//
// A box sheared in the x-y plane: x' = x + tan(angle) y, a parallelepiped of
// the box's volume. A geometry model only builds the coarse mesh and its
// boundary and material ids; GrainFrac distributes and refines it.

#include <deal.II/base/numbers.h>
#include <deal.II/base/utilities.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <grainfrac/core/error.h>
#include <grainfrac/geometry/geometry_model.h>

#include <cmath>
#include <vector>

namespace
{
  class ShearedBox : public GrainFrac::Geometry::GeometryModel
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.declare_entry("Lengths",
                        "0.05, 0.01, 0.01",
                        dealii::Patterns::List(dealii::Patterns::Double(),
                                               3,
                                               3),
                        "Edge lengths of the box before the shear (m).");
      prm.declare_entry("Cells per direction",
                        "10, 2, 2",
                        dealii::Patterns::List(dealii::Patterns::Integer(1),
                                               3,
                                               3),
                        "Coarse cells (grains) along x, y and z.");
      prm.declare_entry("Shear angle",
                        "20",
                        dealii::Patterns::Double(-60, 60),
                        "Angle by which the faces normal to x lean over "
                        "(degrees).");
    }

    void
    parse_parameters(dealii::ParameterHandler &prm) override
    {
      const auto lengths = dealii::Utilities::string_to_double(
        dealii::Utilities::split_string_list(prm.get("Lengths")));
      const auto cells = dealii::Utilities::string_to_int(
        dealii::Utilities::split_string_list(prm.get("Cells per direction")));
      double coarse_cells = 1;
      for (unsigned int d = 0; d < 3; ++d)
        {
          GrainFrac::require(lengths[d] > 0,
                             "Geometry/sheared box/Lengths: every length must "
                             "be positive (m).");
          extent[d]              = lengths[d];
          cells_per_direction[d] = cells[d];
          coarse_cells *= cells[d];
        }
      GrainFrac::Geometry::require_coarse_mesh_fits(
        coarse_cells, "Geometry/sheared box/Cells per direction");
      shear =
        std::tan(prm.get_double("Shear angle") * dealii::numbers::PI / 180);
    }

    void
    create_coarse_mesh(dealii::Triangulation<3> &coarse_mesh) const override
    {
      // colorize = true: boundary ids 0 ... 5 at x-min, x-max, y-min, ...
      dealii::GridGenerator::subdivided_hyper_rectangle(
        coarse_mesh, cells_per_direction, dealii::Point<3>(), extent, true);
      for (const auto &cell : coarse_mesh.active_cell_iterators())
        cell->set_material_id(0);
      const double s = shear;
      dealii::GridTools::transform(
        [s](const dealii::Point<3> &p) {
          return dealii::Point<3>(p[0] + s * p[1], p[1], p[2]);
        },
        coarse_mesh);
    }

  private:
    std::vector<unsigned int> cells_per_direction =
      std::vector<unsigned int>(3);
    dealii::Point<3> extent;
    double           shear = 0;
  };
} // namespace

GRAINFRAC_REGISTER_GEOMETRY_MODEL(
  ShearedBox,
  "sheared box",
  "A box sheared in the x-y plane, x' = x + tan(angle) y (example plugin). "
  "Boundary ids as the box: 0 and 1 at x-min and x-max, 2 and 3 at y-min and "
  "y-max, 4 and 5 at z-min and z-max.")
