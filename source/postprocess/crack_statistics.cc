#include <deal.II/base/mpi.h>

#include <grainfrac/core/exact_sum.h>
#include <grainfrac/postprocess/crack_statistics.h>
#include <grainfrac/simulator/simulator_access.h>

namespace GrainFrac
{
  namespace Postprocessors
  {
    void
    CrackStatistics::declare_parameters(dealii::ParameterHandler &)
    {
    }

    void
    CrackStatistics::initialize(const SimulatorAccess &simulator)
    {
      interfaces_changed(simulator);
    }

    void
    CrackStatistics::interfaces_changed(const SimulatorAccess &simulator)
    {
      const auto &interfaces = simulator.interfaces();
      face_centres.assign(std::size_t(interfaces.n_batches()) * simd_width,
                          dealii::Point<3>());
      for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
        for (unsigned int l = 0; l < simd_width; ++l)
          if (interfaces.count_weight(b)[l] != 0)
            face_centres[std::size_t(b) * simd_width + l] =
              interfaces.face_centre(b, l);
    }

    void
    CrackStatistics::evaluate(const SimulatorAccess &simulator,
                              HistoryColumns        &columns)
    {
      const auto &interfaces = simulator.interfaces();
      const auto &law        = simulator.interface_law();
      const auto  counts     = law.damage_statistics(interfaces);
      // The count columns only for laws that damage interfaces.
      const std::vector<std::pair<const char *, double>> count_columns =
        law.has_damage()
          ? std::vector<
              std::pair<const char *, double>>{{"damaged_interfaces",
                                                counts.partly_damaged},
                                               {"initial_cracks",
                                                counts.initial_cracks},
                                               {"shear_cracks",
                                                counts.shear_cracks},
                                               {"tensile_cracks",
                                                counts.tensile_cracks}}
          : std::vector<std::pair<const char *, double>>{};
      // Grains that can break through: how much of the crack area runs
      // through them.
      const bool transgranular =
        simulator.grain_map().has_intragranular_interfaces();
      std::vector<ExactSum> local(count_columns.size() + 9);
      for (std::size_t i = 0; i < count_columns.size(); ++i)
        local[i] += count_columns[i].second;

      // Where the damage is: the area of the broken faces and its centroid,
      // and the centroid of the faces weighted by area times damage.
      const auto damage = law.face_damage(interfaces);
      // Exact sums face by face: the same on any partition.
      ExactSum *const broken_area   = local.data() + count_columns.size();
      ExactSum *const broken_moment = broken_area + 1;
      ExactSum *const weight        = broken_area + 4;
      ExactSum *const moment        = broken_area + 5;
      if (!damage.empty())
        for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
          for (unsigned int l = 0; l < simd_width; ++l)
            {
              const double D = damage[std::size_t(b) * simd_width + l];
              if (interfaces.count_weight(b)[l] == 0 || D <= 0)
                continue;
              const double area = interfaces.face(b, l).carried_area;
              const auto  &centre =
                face_centres[std::size_t(b) * simd_width + l];
              *weight += area * D;
              for (unsigned int d = 0; d < 3; ++d)
                moment[d] += area * D * centre[d];
              if (D >= 1)
                {
                  *broken_area += area;
                  if (interfaces.face(b, l).intragranular)
                    broken_area[8] += area;
                  for (unsigned int d = 0; d < 3; ++d)
                    broken_moment[d] += area * centre[d];
                }
            }
      const auto  global = sums_over_ranks(local, simulator.communicator());
      std::size_t i      = 0;
      for (const auto &entry : count_columns)
        columns.emplace_back(entry.first, global[i++]);
      const double area = global[i], total_weight = global[i + 4];
      const char  *axes[3] = {"x", "y", "z"};
      columns.emplace_back("crack_area", area);
      if (transgranular)
        columns.emplace_back("intragranular_crack_area", global[i + 8]);
      for (unsigned int d = 0; d < 3; ++d)
        columns.emplace_back(std::string("crack_centroid_") + axes[d],
                             area > 0 ? global[i + 1 + d] / area : 0.);
      for (unsigned int d = 0; d < 3; ++d)
        columns.emplace_back(std::string("damage_centroid_") + axes[d],
                             total_weight > 0 ? global[i + 5 + d] / total_weight
                                              : 0.);
    }

    SummaryKind
    CrackStatistics::summary_kind(const std::string &column) const
    {
      // Partly damaged faces become cracks: their count peaks. Cracks,
      // their area and centroids are what the run ends with.
      return column == "damaged_interfaces" ? SummaryKind::maximum
                                            : SummaryKind::final;
    }
  } // namespace Postprocessors
} // namespace GrainFrac

GRAINFRAC_REGISTER_POSTPROCESSOR(
  GrainFrac::Postprocessors::CrackStatistics,
  "crack statistics",
  "Counts reported by the interface law: with the cohesive law the numbers of "
  "damaged interfaces and of tensile, shear and initial cracks; the area of "
  "the broken interfaces (m^2; on planar grain boundaries, projected on their "
  "planes) and its centroid (m), with Grains/Intragranular cracks also the "
  "broken area inside grains, intragranular_crack_area (m^2), and the "
  "centroid of the "
  "damage, weighted by area times damage (m); centroids are 0 while there is "
  "nothing to weigh.")
