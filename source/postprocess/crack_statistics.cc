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
      const auto counts =
        simulator.interface_law().statistics(simulator.interfaces());
      std::vector<double> local, global(counts.size());
      for (const auto &entry : counts)
        local.push_back(entry.second);
      dealii::Utilities::MPI::sum(local, simulator.communicator(), global);
      std::size_t i = 0;
      for (const auto &entry : counts)
        columns.emplace_back(entry.first, global[i++]);
    }
  } // namespace Postprocessors
} // namespace GrainFrac

GRAINFRAC_REGISTER_POSTPROCESSOR(
  GrainFrac::Postprocessors::CrackStatistics,
  "crack statistics",
  "Counts reported by the interface law: with the cohesive law the numbers of "
  "damaged interfaces and of tensile, shear and initial cracks.")
