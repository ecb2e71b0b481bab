#include <deal.II/base/geometry_info.h>
#include <deal.II/base/mpi.h>

#include <grainfrac/core/error.h>
#include <grainfrac/core/simulator.h>
#include <grainfrac/postprocess/spalling_test.h>

#include <algorithm>
#include <set>

namespace GrainFrac
{
  namespace Postprocessors
  {
    void
    SpallingTest::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.declare_entry("Free end boundary id",
                        "1",
                        dealii::Patterns::Integer(0, 255),
                        "Boundary id of the free end of the bar; its "
                        "velocity counts positive outward.");
      prm.declare_entry("Axis",
                        "x",
                        dealii::Patterns::Selection("x|y|z"),
                        "The bar axis.");
      prm.declare_entry("Wave speed",
                        "0",
                        dealii::Patterns::Double(0),
                        "S_w, the speed of the longitudinal wave in the bar of "
                        "grains and interfaces (m/s), for f_td by pull-back; "
                        "for a slender bar with k_t = k E / h, "
                        "sqrt(E / (rho (1 + 1/k))). Required.");
    }

    void
    SpallingTest::parse_parameters(dealii::ParameterHandler &prm)
    {
      free_end_id       = prm.get_integer("Free end boundary id");
      const auto choice = prm.get("Axis");
      axis              = choice == "x" ? 0 : (choice == "y" ? 1 : 2);
      wave_speed        = prm.get_double("Wave speed");
      require(wave_speed > 0,
              "Postprocess/spalling test/Wave speed must be set to the "
              "speed of the bar wave (m/s).");
    }

    void
    SpallingTest::initialize(const Simulator &simulator)
    {
      density                      = simulator.materials().material(0).density;
      const auto           &layout = simulator.dof_layout();
      std::set<std::size_t> offsets;
      for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
        {
          if (layout.is_padding(s))
            continue;
          const auto &cell = layout.cell(s);
          for (const unsigned int f : cell->face_indices())
            if (cell->at_boundary(f) &&
                cell->face(f)->boundary_id() == free_end_id)
              {
                // Outward along the axis counts positive, whichever end
                // of the bar is free.
                outward_sign =
                  cell->face(f)->center()[axis] > cell->center()[axis] ? 1.
                                                                       : -1.;
                for (unsigned int v = 0; v < 4; ++v)
                  offsets.insert(layout.offset(
                    s,
                    axis,
                    dealii::GeometryInfo<3>::face_to_cell_vertices(f, v)));
              }
        }
      outward_sign =
        dealii::Utilities::MPI::min(outward_sign, simulator.communicator()) < 0
          ? -1.
          : 1.;
      free_end_offsets.assign(offsets.begin(), offsets.end());
      require(dealii::Utilities::MPI::sum(free_end_offsets.size(),
                                          simulator.communicator()) > 0,
              "Postprocess/spalling test/Free end boundary id: no boundary "
              "face has id " +
                std::to_string(free_end_id) + ".");
    }

    void
    SpallingTest::evaluate(const Simulator &simulator, HistoryColumns &columns)
    {
      const auto         &velocity = simulator.velocity();
      const auto         &mass     = simulator.mass();
      std::vector<double> local    = {0, 0}, global(2);
      for (const std::size_t offset : free_end_offsets)
        {
          local[0] += mass[offset] * velocity[offset];
          local[1] += mass[offset];
        }
      dealii::Utilities::MPI::sum(local, simulator.communicator(), global);
      const double free_surface = outward_sign * global[0] / global[1];
      // The pull-back is the lowest velocity after the current peak.
      if (free_surface > peak_velocity)
        peak_velocity = pullback_velocity = free_surface;
      pullback_velocity = std::min(pullback_velocity, free_surface);
      columns.emplace_back("free_surface_velocity", free_surface);
      columns.emplace_back("pullback_velocity_drop",
                           peak_velocity - pullback_velocity);
      columns.emplace_back("pullback_strength",
                           0.5 * density * wave_speed *
                             (peak_velocity - pullback_velocity));
    }
  } // namespace Postprocessors
} // namespace GrainFrac

GRAINFRAC_REGISTER_POSTPROCESSOR(
  GrainFrac::Postprocessors::SpallingTest,
  "spalling test",
  "Spalling bar: free_surface_velocity (m/s, mass-weighted mean along the "
  "axis over the free end), pullback_velocity_drop (m/s, the peak less the "
  "lowest value since) and pullback_strength = 1/2 rho S_w times that drop "
  "(Pa), the dynamic tensile strength by pull-back.")
