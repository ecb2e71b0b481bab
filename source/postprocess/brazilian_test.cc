#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>

#include <grainfrac/core/axis.h>
#include <grainfrac/core/error.h>
#include <grainfrac/core/exact_sum.h>
#include <grainfrac/postprocess/brazilian_test.h>
#include <grainfrac/simulator/simulator_access.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace GrainFrac
{
  namespace Postprocessors
  {
    void
    BrazilianTest::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.declare_entry("Load",
                        "velocity",
                        dealii::Patterns::Anything(),
                        "The active load that drives one loading arc; its "
                        "force along the loaded axis is P (N).");
      prm.declare_entry("Loaded axis",
                        "y",
                        dealii::Patterns::Selection("x|y"),
                        "The direction of the loaded diameter; the disc's "
                        "axis is z.");
      prm.declare_entry("Split drop",
                        "0.3",
                        dealii::Patterns::Double(0, 1),
                        "Fraction by which the indirect tensile stress must "
                        "fall below its peak, once tensile cracks exist, for "
                        "the disc to count as split; sigma_t is the peak "
                        "before that (dimensionless). A heterogeneous disc "
                        "under a dynamic load may dip by a few per cent only "
                        "before the crushed halves carry load again.");
      prm.declare_entry(
        "Split crack span",
        "0",
        dealii::Patterns::Double(0, 1),
        "The share of the loaded diameter, about the disc's centre, that "
        "broken interfaces must span for the disc to count as split even "
        "if its stress does not drop (dimensionless; 0: only Split drop "
        "decides). The span is cut into ten stretches along the diameter; "
        "each must have broken interfaces, within D/10 of the diameter, "
        "whose area projected on the diameter's plane is at least half its "
        "length times the thickness. The broken area is summed, not traced "
        "as a path: damage spread through the band counts as well. A "
        "stretch must be at least as long as the interfaces near the "
        "diameter (the square root of their largest area is the measure), "
        "else a straight crack could miss one. A disc with weak and strong "
        "interfaces can split with a dip of its load smaller than any drop "
        "that the ringing of a dynamic test does not also make.");
    }

    void
    BrazilianTest::parse_parameters(dealii::ParameterHandler &prm)
    {
      load_name        = prm.get("Load");
      loaded_axis      = axis_index(prm.get("Loaded axis"));
      split_drop       = prm.get_double("Split drop");
      split_crack_span = prm.get_double("Split crack span");
    }

    void
    BrazilianTest::initialize(const SimulatorAccess &simulator)
    {
      // It keeps per-face data of the interface set as it is at the start.
      require_interfaces_from_the_start(simulator, name);
      load_index = active_load_index(simulator,
                                     load_name,
                                     "Postprocess/" + name + "/Load");
      // Diameter and thickness: the extent of the mesh across the loaded
      // diameter and along the disc's axis.
      const auto extent  = mesh_extent(simulator);
      diameter           = extent[loaded_axis];
      thickness          = extent[2];
      perpendicular_axis = loaded_axis == 0 ? 1 : 0;
      if (split_crack_span > 0)
        find_split_stretches(simulator);
    }

    void
    BrazilianTest::find_split_stretches(const SimulatorAccess &simulator)
    {
      // The disc's centre: the middle of the mesh's bounding box.
      const auto [lower, upper] = mesh_bounds(simulator);
      const double centre_along =
        0.5 * (lower[loaded_axis] + upper[loaded_axis]);
      const double centre_across =
        0.5 * (lower[perpendicular_axis] + upper[perpendicular_axis]);
      const double span    = split_crack_span * diameter;
      const double stretch = span / n_split_stretches;
      stretch_area         = stretch * thickness;

      const auto &interfaces        = simulator.interfaces();
      double      largest_face_area = 0;
      face_stretch.assign(std::size_t(interfaces.n_batches()) * simd_width, -1);
      for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
        for (unsigned int l = 0; l < simd_width; ++l)
          {
            if (interfaces.count_weight(b)[l] == 0)
              continue;
            const auto   centre = interfaces.face_centre(b, l);
            const double along =
              centre[loaded_axis] - centre_along + 0.5 * span;
            if (std::abs(centre[perpendicular_axis] - centre_across) >
                  0.1 * diameter ||
                along < 0 || along >= span)
              continue;
            face_stretch[std::size_t(b) * simd_width + l] =
              std::min(int(along / stretch), int(n_split_stretches) - 1);
            largest_face_area =
              std::max(largest_face_area, interfaces.face(b, l).carried_area);
          }
      largest_face_area = dealii::Utilities::MPI::max(largest_face_area,
                                                      simulator.communicator());
      require(std::sqrt(largest_face_area) <= stretch,
              "Postprocess/" + name +
                "/Split crack span = " + to_text(split_crack_span) +
                ": its ten stretches are " + to_text(stretch) +
                " m long, shorter than the interfaces near the loaded "
                "diameter (up to about " +
                to_text(std::sqrt(largest_face_area)) +
                " m), so a straight crack could miss one. Raise the span or "
                "refine the disc.");
    }

    unsigned int
    BrazilianTest::crossed_stretches(const SimulatorAccess &simulator) const
    {
      // Projected on the plane of the loaded diameter.
      const auto   broken  = broken_area_by_group(simulator,
                                               face_stretch,
                                               n_split_stretches,
                                               perpendicular_axis);
      unsigned int crossed = 0;
      for (const double area : broken)
        crossed += area >= 0.5 * stretch_area ? 1 : 0;
      return crossed;
    }

    void
    BrazilianTest::evaluate(const SimulatorAccess &simulator,
                            HistoryColumns        &columns)
    {
      const double force = simulator.boundary_conditions().resultant_forces(
        simulator.communicator())[load_index][loaded_axis];
      const double stress =
        2 * std::abs(force) / (dealii::numbers::PI * diameter * thickness);
      // A split is a drop of the stress once tensile cracks exist: the
      // disc splits in tension, while shear cracks under the arcs and
      // ringing early in the loading do not end the test.
      const double cracks = crack_counts(simulator).tensile;
      // The first evaluation is at t = 0: the stress of a static pre-load
      // (Pre-stress); without one, the reaction of the first half step of a
      // driven arc (near zero).
      if (!has_initial_stress)
        {
          initial_stress     = stress;
          has_initial_stress = true;
        }
      if (!split)
        {
          if (stress > strength)
            {
              strength      = stress;
              strength_time = simulator.time();
            }
          split = cracks > 0 && stress < (1 - split_drop) * strength;
        }
      // Broken interfaces across the whole split span split the disc too.
      const unsigned int crossed =
        split_crack_span > 0 ? crossed_stretches(simulator) : 0;
      if (!split && crossed == n_split_stretches)
        split = true;
      last_stress = stress;
      columns.emplace_back("brazilian_load", std::abs(force));
      columns.emplace_back("brazilian_tensile_stress", stress);
      columns.emplace_back("brazilian_strength", strength);
      columns.emplace_back("brazilian_split", split ? 1. : 0.);
      // With the strength, its time gives the loading rate of a dynamic
      // test, sigma_t over the time to reach it.
      columns.emplace_back("brazilian_strength_time", strength_time);
      columns.emplace_back("brazilian_initial_stress", initial_stress);
      if (split_crack_span > 0)
        columns.emplace_back("brazilian_split_span",
                             double(crossed) / n_split_stretches);
    }

    void
    BrazilianTest::save_state(SavedState &state) const
    {
      state["strength"]           = exact_text(strength);
      state["strength_time"]      = exact_text(strength_time);
      state["split"]              = split ? "1" : "0";
      state["initial_stress"]     = exact_text(initial_stress);
      state["has_initial_stress"] = has_initial_stress ? "1" : "0";
    }

    void
    BrazilianTest::load_state(const SavedState &state)
    {
      strength = exact_value(saved_entry(state, "strength"), "strength");
      strength_time =
        exact_value(saved_entry(state, "strength_time"), "strength_time");
      split = saved_entry(state, "split") == "1";
      initial_stress =
        exact_value(saved_entry(state, "initial_stress"), "initial_stress");
      // A checkpoint may precede the first evaluation (at step 0).
      has_initial_stress = saved_entry(state, "has_initial_stress") == "1";
    }

    std::vector<std::string>
    BrazilianTest::unreached_results(const SimulatorAccess &simulator) const
    {
      if (split)
        return {};
      const double       end = simulator.time();
      std::ostringstream sentence;
      sentence << std::setprecision(3)
               << "the disc did not split by the end of the run (t = " << end
               << " s): brazilian_strength = " << strength / 1e6
               << " MPa (at t = " << strength_time
               << " s) is the largest stress so far, not the tensile strength"
               << (last_stress >= strength ? ", and the stress was still rising"
                                           : "")
               << ". Run longer, to t = " << 2 * end
               << " s or more (End time, Time stepping/Maximum number of "
                  "steps), until brazilian_split is 1.";
      return {sentence.str()};
    }

    SummaryKind
    BrazilianTest::summary_kind(const std::string &column) const
    {
      // The strength, its time and the split flag are running values.
      return column == "brazilian_load" || column == "brazilian_tensile_stress"
               ? SummaryKind::maximum
               : SummaryKind::final;
    }
  } // namespace Postprocessors
} // namespace GrainFrac

GRAINFRAC_REGISTER_POSTPROCESSOR(
  GrainFrac::Postprocessors::BrazilianTest,
  "brazilian test",
  "The indirect tensile stress of a Brazilian disc, 2 P / (pi D t) (Pa), the "
  "arc force P (N), the tensile strength sigma_t (Pa: the peak of the stress "
  "before the disc splits, see Split drop) and whether it has split (0 or "
  "1): columns brazilian_tensile_stress, brazilian_load, brazilian_strength, "
  "brazilian_split; the time of that peak, brazilian_strength_time (s); the "
  "stress at t = 0, brazilian_initial_stress (Pa: that of a static pre-load, "
  "see Pre-stress; without one, near zero). D and t come from the mesh. With "
  "a Split crack span, brazilian_split_span: the share of its ten stretches "
  "that broken interfaces cross.")
