#include <deal.II/base/mpi.h>

#include <grainfrac/core/simulator.h>
#include <grainfrac/postprocess/crack_statistics.h>

namespace GrainFrac
{
  namespace Postprocessors
  {
    void
    CrackStatistics::declare_parameters(dealii::ParameterHandler &)
    {
    }

    void
    CrackStatistics::evaluate(const Simulator &simulator,
                              HistoryColumns  &columns)
    {
      const auto &interfaces = simulator.interfaces();
      const auto  counts     = simulator.interface_law().statistics(interfaces);
      std::vector<double> local;
      for (const auto &entry : counts)
        local.push_back(entry.second);

      // Where the damage is: the centroid of the faces weighted by area times
      // damage, and the area of the broken faces.
      const auto damage = simulator.interface_law().face_damage(interfaces);
      double     weight = 0, moment[3] = {0, 0, 0}, broken_area = 0;
      if (!damage.empty())
        for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
          for (unsigned int l = 0; l < simd_width; ++l)
            {
              const double D = damage[std::size_t(b) * simd_width + l];
              if (interfaces.count_weight(b)[l] == 0 || D <= 0)
                continue;
              const auto &face = interfaces.face(b, l);
              weight += face.area * D;
              for (unsigned int d = 0; d < 3; ++d)
                moment[d] += face.area * D * face.centre[d];
              if (D >= 1)
                broken_area += face.area;
            }
      for (const double value :
           {broken_area, weight, moment[0], moment[1], moment[2]})
        local.push_back(value);

      std::vector<double> global(local.size());
      dealii::Utilities::MPI::sum(local, simulator.communicator(), global);
      std::size_t i = 0;
      for (const auto &entry : counts)
        columns.emplace_back(entry.first, global[i++]);
      columns.emplace_back("crack_area", global[i]);
      const double total_weight = global[i + 1];
      const char  *axes[3]      = {"x", "y", "z"};
      for (unsigned int d = 0; d < 3; ++d)
        columns.emplace_back(std::string("damage_centroid_") + axes[d],
                             total_weight > 0 ? global[i + 2 + d] / total_weight
                                              : 0.);
    }
  } // namespace Postprocessors
} // namespace GrainFrac

GRAINFRAC_REGISTER_POSTPROCESSOR(
  GrainFrac::Postprocessors::CrackStatistics,
  "crack statistics",
  "Counts reported by the interface law: with the cohesive law the numbers of "
  "damaged interfaces and of tensile, shear and initial cracks; the area of "
  "the broken interfaces (m^2) and the centroid of the damage, weighted by "
  "area times damage (m; 0 while nothing is damaged).")
