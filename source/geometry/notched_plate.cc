#include <deal.II/grid/grid_generator.h>

#include <grainfrac/geometry/notched_plate.h>

#include <cmath>
#include <set>

namespace GrainFrac
{
  namespace Geometry
  {
    void
    NotchedPlate::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.declare_entry(
        "Width",
        "0.1",
        dealii::Patterns::Double(0),
        "Plate width W along x (m); the notch starts at x = 0.");
      prm.declare_entry(
        "Height",
        "0.1",
        dealii::Patterns::Double(0),
        "Plate height H along y (m); the notch lies at y = H/2.");
      prm.declare_entry("Thickness",
                        "0.005",
                        dealii::Patterns::Double(0),
                        "Plate thickness along z (m).");
      prm.declare_entry("Notch depth",
                        "0.02",
                        dealii::Patterns::Double(0),
                        "Notch depth a, measured from the edge x = 0 (m).");
      prm.declare_entry("Notch width",
                        "0.002",
                        dealii::Patterns::Double(0),
                        "Notch width along y (m): cells whose centres lie "
                        "within half of it from y = H/2 are removed.");
      prm.declare_entry("Cells along width",
                        "50",
                        dealii::Patterns::Integer(1),
                        "Number of coarse cells along x.");
      prm.declare_entry("Cells along height",
                        "51",
                        dealii::Patterns::Integer(1),
                        "Number of coarse cells along y; an odd number puts a "
                        "row of cells on the notch plane.");
      prm.declare_entry("Cells through thickness",
                        "1",
                        dealii::Patterns::Integer(1),
                        "Number of coarse cells along z.");
    }

    void
    NotchedPlate::parse_parameters(dealii::ParameterHandler &prm)
    {
      width       = prm.get_double("Width");
      height      = prm.get_double("Height");
      thickness   = prm.get_double("Thickness");
      notch_depth = prm.get_double("Notch depth");
      notch_width = prm.get_double("Notch width");
      cells_x     = prm.get_integer("Cells along width");
      cells_y     = prm.get_integer("Cells along height");
      cells_z     = prm.get_integer("Cells through thickness");
      require_coarse_mesh_fits(double(cells_x) * cells_y * cells_z,
                               "Geometry/notched plate: Cells along width, "
                               "along height and through thickness");
      require(width > 0 && height > 0 && thickness > 0,
              "Geometry/notched plate: Width, Height and Thickness must be "
              "positive (m).");
      require(notch_depth < width,
              "Geometry/notched plate/Notch depth must be smaller than the "
              "Width.");
    }

    void
    NotchedPlate::create_coarse_mesh(
      dealii::Triangulation<3> &coarse_mesh) const
    {
      dealii::Triangulation<3> full_plate;
      dealii::GridGenerator::subdivided_hyper_rectangle(
        full_plate,
        {cells_x, cells_y, cells_z},
        dealii::Point<3>(0, 0, 0),
        dealii::Point<3>(width, height, thickness),
        true);

      std::set<dealii::Triangulation<3>::active_cell_iterator> notch_cells;
      for (const auto &cell : full_plate.active_cell_iterators())
        {
          const auto centre = cell->center();
          if (centre[0] < notch_depth &&
              std::abs(centre[1] - 0.5 * height) < 0.5 * notch_width)
            notch_cells.insert(cell);
        }
      require(!notch_cells.empty(),
              "Geometry/notched plate: no cell centre lies inside the notch; "
              "increase Notch width or Notch depth, or use more cells.");

      dealii::GridGenerator::create_triangulation_with_removed_cells(
        full_plate, notch_cells, coarse_mesh);

      // colorize also numbers the cells by region; all grains are material 0.
      for (const auto &cell : coarse_mesh.active_cell_iterators())
        cell->set_material_id(0);
      // The new faces of the notch are boundary faces with the default id 0;
      // give them their own id so that they are not mistaken for x = 0.
      for (const auto &cell : coarse_mesh.active_cell_iterators())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary())
            {
              const auto   centre    = face->center();
              const double tolerance = 1e-10 * width;
              if (std::abs(centre[0]) < tolerance)
                face->set_boundary_id(0);
              else if (std::abs(centre[0] - width) < tolerance)
                face->set_boundary_id(1);
              else if (std::abs(centre[1]) < tolerance)
                face->set_boundary_id(2);
              else if (std::abs(centre[1] - height) < tolerance)
                face->set_boundary_id(3);
              else if (std::abs(centre[2]) < tolerance)
                face->set_boundary_id(4);
              else if (std::abs(centre[2] - thickness) < tolerance)
                face->set_boundary_id(5);
              else
                face->set_boundary_id(6);
            }
    }
  } // namespace Geometry
} // namespace GrainFrac

GRAINFRAC_REGISTER_GEOMETRY_MODEL(
  GrainFrac::Geometry::NotchedPlate,
  "notched plate",
  "A plate with an edge notch of removed cells at y = H/2 starting at x = 0. "
  "Boundary ids: 0/1 x-min/x-max, 2/3 y-min/y-max, 4/5 z-min/z-max, 6 the "
  "notch surfaces.")
