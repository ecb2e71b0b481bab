#include <deal.II/base/mpi.h>

#include <grainfrac/core/error.h>
#include <grainfrac/core/exact_sum.h>
#include <grainfrac/postprocess/crack_tip_stress.h>
#include <grainfrac/simulator/simulator_access.h>

#include <cmath>

namespace GrainFrac
{
  namespace Postprocessors
  {
    void
    CrackTipStress::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.declare_entry("Crack plane",
                        "0",
                        dealii::Patterns::Double(),
                        "y_0 of the crack plane y = y_0 (m).");
      prm.declare_entry("Crack tip",
                        "0",
                        dealii::Patterns::Double(),
                        "x_0 of the crack tip; the ligament is x > x_0 (m).");
      prm.declare_entry("Segment length",
                        "0",
                        dealii::Patterns::Double(0),
                        "Length L of the plane segments ahead of the tip "
                        "(m); one cell is the natural choice. Required.");
      prm.declare_entry("Number of segments",
                        "10",
                        dealii::Patterns::Integer(1, 1000),
                        "How many segments ahead of the tip are measured.");
    }

    void
    CrackTipStress::parse_parameters(dealii::ParameterHandler &prm)
    {
      plane_y        = prm.get_double("Crack plane");
      tip_x          = prm.get_double("Crack tip");
      segment_length = prm.get_double("Segment length");
      n_segments     = prm.get_integer("Number of segments");
      require(segment_length > 0,
              "Postprocess/" + name +
                "/Segment length must be positive "
                "(m).");
    }

    void
    CrackTipStress::initialize(const SimulatorAccess &simulator)
    {
      // It keeps per-face data of the interface set as it is at the start.
      require_interfaces_from_the_start(simulator, name);
      constexpr unsigned int W          = simd_width;
      const auto            &interfaces = simulator.interfaces();
      faces_ahead.clear();
      batches_ahead.assign(interfaces.n_batches(), false);
      for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
        for (unsigned int l = 0; l < W; ++l)
          {
            if (interfaces.count_weight(b)[l] == 0 ||
                std::abs(interfaces.face_normal(b, l)[1]) < 0.99)
              continue;
            const auto centre = interfaces.face_centre(b, l);
            if (std::abs(centre[1] - plane_y) > 1e-6 * segment_length ||
                centre[0] <= tip_x)
              continue;
            const unsigned int k =
              static_cast<unsigned int>((centre[0] - tip_x) / segment_length);
            if (k < n_segments)
              {
                faces_ahead.push_back({{b, l, k}});
                batches_ahead[b] = true;
              }
          }
    }

    void
    CrackTipStress::evaluate(const SimulatorAccess &simulator,
                             HistoryColumns        &columns)
    {
      constexpr unsigned int W = simd_width, P = InterfaceSet::points_per_face;
      const auto            &interfaces = simulator.interfaces();
      const auto forces = simulator.interface_normal_forces(batches_ahead);
      // Collective: a rank without interfaces has no forces either.
      const bool unsupported =
        dealii::Utilities::MPI::max(forces.empty() && interfaces.n_batches() > 0
                                      ? 1
                                      : 0,
                                    simulator.communicator()) > 0;
      require(!unsupported,
              "Postprocess/" + name +
                ": the interface law does not "
                "report tractions.");
      // Force and area per segment, then both summed over the ranks.
      std::vector<ExactSum> local(2 * n_segments);
      for (const auto &[b, l, k] : faces_ahead)
        {
          local[2 * k] += forces[std::size_t(b) * W + l];
          for (unsigned int q = 0; q < P; ++q)
            local[2 * k + 1] += interfaces.jxw(b, q)[l];
        }
      const auto global = sums_over_ranks(local, simulator.communicator());
      for (unsigned int k = 0; k < n_segments; ++k)
        columns.emplace_back("crack_tip_stress_" + std::to_string(k + 1),
                             global[2 * k + 1] > 0
                               ? global[2 * k] / global[2 * k + 1]
                               : 0.);
    }

    bool
    CrackTipStress::needs_interface_normal_forces() const
    {
      return true;
    }

    SummaryKind
    CrackTipStress::summary_kind(const std::string &) const
    {
      return SummaryKind::maximum;
    }
  } // namespace Postprocessors
} // namespace GrainFrac

GRAINFRAC_REGISTER_POSTPROCESSOR(
  GrainFrac::Postprocessors::CrackTipStress,
  "crack tip stress",
  "The normal stress on the interfaces of the crack plane ahead of the tip, "
  "F / A per segment: columns crack_tip_stress_<k> (Pa) at r = (k - 1/2) "
  "times the segment length from the tip.")
