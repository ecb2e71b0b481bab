#include <deal.II/base/mpi.h>

#include <grainfrac/core/exact_sum.h>
#include <grainfrac/postprocess/energy_balance.h>
#include <grainfrac/simulator/simulator_access.h>

#include <algorithm>
#include <cmath>

namespace GrainFrac
{
  namespace Postprocessors
  {
    void
    EnergyBalance::declare_parameters(dealii::ParameterHandler &)
    {
    }

    void
    EnergyBalance::evaluate(const SimulatorAccess &simulator,
                            HistoryColumns        &columns)
    {
      // Every sum is exact over the cells and faces (ExactSum): the balance
      // is the same on any number of ranks.
      const auto            comm  = simulator.communicator();
      std::vector<ExactSum> local = {
        simulator.local_grain_strain_energy(),
        simulator.boundary_conditions().local_external_work()};
      const auto law_energies = simulator.local_interface_energies();
      for (const auto &entry : law_energies)
        local.push_back(entry.second);
      const auto global = sums_over_ranks(local, comm);

      // The simulator has the kinetic energy of this step already.
      const double kinetic_energy = simulator.kinetic_energy();
      const double strain_energy  = global[0];
      const double external_work  = global[1];
      const double damping        = simulator.damping_dissipation();
      double       interface_sum  = 0;
      for (std::size_t i = 2; i < global.size(); ++i)
        interface_sum += global[i];

      const double accounted =
        kinetic_energy + strain_energy + interface_sum + damping;
      if (!has_initial_energy)
        {
          initial_energy     = accounted - external_work;
          has_initial_energy = true;
        }
      const double scale =
        std::max({std::abs(external_work) + std::abs(initial_energy),
                  kinetic_energy + strain_energy + interface_sum,
                  1e-300});

      columns.emplace_back("kinetic_energy", kinetic_energy);
      columns.emplace_back("grain_strain_energy", strain_energy);
      std::size_t i = 2;
      for (const auto &entry : law_energies)
        columns.emplace_back(entry.first, global[i++]);
      columns.emplace_back("damping_dissipation", damping);
      columns.emplace_back("external_work", external_work);
      columns.emplace_back("energy_balance_error",
                           (accounted - external_work - initial_energy) /
                             scale);
    }

    void
    EnergyBalance::save_state(SavedState &state) const
    {
      state["initial_energy"]     = exact_text(initial_energy);
      state["has_initial_energy"] = has_initial_energy ? "1" : "0";
    }

    void
    EnergyBalance::load_state(const SavedState &state)
    {
      initial_energy =
        exact_value(saved_entry(state, "initial_energy"), "initial_energy");
      has_initial_energy = saved_entry(state, "has_initial_energy") == "1";
    }

    SummaryKind
    EnergyBalance::summary_kind(const std::string &column) const
    {
      // Dissipated energies and the work only grow: their final values.
      // Stored energies rise and fall: their maxima. The balance error is
      // signed.
      if (column == "energy_balance_error")
        return SummaryKind::largest_magnitude;
      if (column.find("dissipation") != std::string::npos ||
          column == "external_work")
        return SummaryKind::final;
      return SummaryKind::maximum;
    }
  } // namespace Postprocessors
} // namespace GrainFrac

GRAINFRAC_REGISTER_POSTPROCESSOR(
  GrainFrac::Postprocessors::EnergyBalance,
  "energy",
  "Kinetic, grain strain and interface energies, damping dissipation, "
  "external work and the relative energy balance error (J).")
