#include <deal.II/base/utilities.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <grainfrac/geometry/box.h>

namespace GrainFrac
{
  namespace Geometry
  {
    void
    Box::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.declare_entry("Origin",
                        "0, 0, 0",
                        dealii::Patterns::List(dealii::Patterns::Double(),
                                               3,
                                               3),
                        "Coordinates of the corner with the smallest x, y and "
                        "z (m).");
      prm.declare_entry("Lengths",
                        "0.2, 0.01, 0.01",
                        dealii::Patterns::List(dealii::Patterns::Double(),
                                               3,
                                               3),
                        "Edge lengths along x, y and z (m).");
      prm.declare_entry("Cells per direction",
                        "40, 2, 2",
                        dealii::Patterns::List(dealii::Patterns::Integer(1),
                                               3,
                                               3),
                        "Number of coarse cells along x, y and z before the "
                        "global refinements. Each cell is one grain.");
      prm.declare_entry(
        "Vertex perturbation",
        "0",
        dealii::Patterns::Double(0, 0.3),
        "Moves every interior vertex of the coarse mesh in a random direction "
        "by this fraction of its shortest adjacent edge "
        "(dimensionless), so that the grains are irregular hexahedra and the "
        "interfaces are inclined; the boundary stays flat. 0 keeps the "
        "structured box.");
      prm.declare_entry("Perturbation seed",
                        "1",
                        dealii::Patterns::Integer(0),
                        "Seed of the vertex perturbation (the same mesh on "
                        "every rank and run).");
    }

    void
    Box::parse_parameters(dealii::ParameterHandler &prm)
    {
      const auto origin_values = dealii::Utilities::string_to_double(
        dealii::Utilities::split_string_list(prm.get("Origin")));
      const auto length_values = dealii::Utilities::string_to_double(
        dealii::Utilities::split_string_list(prm.get("Lengths")));
      const auto cell_values = dealii::Utilities::string_to_int(
        dealii::Utilities::split_string_list(prm.get("Cells per direction")));
      for (unsigned int d = 0; d < 3; ++d)
        {
          require(length_values[d] > 0,
                  "Geometry/box/Lengths: every length must be positive (m).");
          origin[d] = origin_values[d];
          extent[d] = origin_values[d] + length_values[d];
        }
      cells_per_direction.assign(cell_values.begin(), cell_values.end());
      double coarse_cells = 1;
      for (const int cells : cell_values)
        coarse_cells *= cells;
      require_coarse_mesh_fits(coarse_cells,
                               "Geometry/box/Cells per direction");
      vertex_perturbation = prm.get_double("Vertex perturbation");
      perturbation_seed   = prm.get_integer("Perturbation seed");
    }

    void
    Box::create_coarse_mesh(dealii::Triangulation<3> &coarse_mesh) const
    {
      dealii::GridGenerator::subdivided_hyper_rectangle(
        coarse_mesh, cells_per_direction, origin, extent, true);
      // colorize also numbers the cells by region; all grains are material 0.
      for (const auto &cell : coarse_mesh.active_cell_iterators())
        cell->set_material_id(0);
      // Every rank builds the same coarse mesh with the same seed, so the
      // perturbed mesh does not depend on the partition.
      if (vertex_perturbation > 0)
        dealii::GridTools::distort_random(vertex_perturbation,
                                          coarse_mesh,
                                          true,
                                          perturbation_seed);
    }
  } // namespace Geometry
} // namespace GrainFrac

GRAINFRAC_REGISTER_GEOMETRY_MODEL(
  GrainFrac::Geometry::Box,
  "box",
  "A rectangular box of hexahedra (bar, prism, plate), structured or with "
  "randomly perturbed interior vertices. Boundary "
  "ids: 0 and 1 at x-min and x-max, 2 and 3 at y-min and y-max, 4 and 5 at "
  "z-min and z-max.")
