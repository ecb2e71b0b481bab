#include <deal.II/base/utilities.h>

#include <grainfrac/core/error.h>
#include <grainfrac/interfaces/damage_law.h>

#include <algorithm>

namespace GrainFrac
{
  namespace InterfaceLaws
  {
    DamageLaw::DamageLaw(const unsigned int              n_variables,
                         const std::vector<std::string> &dissipation_names)
        : n_variables(n_variables)
        , dissipation_names(dissipation_names)
        , totals(dissipation_names.size())
    {
      Assert(n_variables >= first_law_variable, dealii::ExcInternalError());
    }

    void
    DamageLaw::initialize(const InterfaceSet &interfaces)
    {
      interface_set = &interfaces;
      state_values.assign(std::size_t(interfaces.n_batches()) *
                            InterfaceSet::points_per_face * n_variables *
                            simd_width,
                          0.);
      const auto &properties = interfaces.properties();
      require(properties.parameters().n_types_named() <= types_defined,
              "Interfaces/Interface types names type " +
                std::to_string(properties.parameters().n_types_named() - 1) +
                ", but the lists of Interfaces/" + name + " define " +
                std::to_string(types_defined) + " type(s).");
      for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
        for (unsigned int l = 0; l < simd_width; ++l)
          if (properties.initially_cracked(b, l))
            for (unsigned int q = 0; q < InterfaceSet::points_per_face; ++q)
              {
                state_values[state_index(b, q, damage_variable) + l] = 1.;
                state_values[state_index(b, q, failure_mode_variable) + l] =
                  double(FailureMode::initial);
              }
      for (auto &total : totals)
        total = ExactSum();
    }

    bool
    DamageLaw::has_damage() const
    {
      return true;
    }

    InterfaceLaw::DamageStatistics
    DamageLaw::damage_statistics(const InterfaceSet &interfaces) const
    {
      // A face counts once, by its most advanced point: broken before
      // damaged, and a broken face by the mode of its first failed point.
      double damaged = 0, counts[4] = {0, 0, 0, 0};
      for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
        for (unsigned int l = 0; l < simd_width; ++l)
          {
            if (interfaces.count_weight(b)[l] == 0)
              continue;
            double largest = 0, mode = double(FailureMode::intact);
            for (unsigned int q = 0; q < InterfaceSet::points_per_face; ++q)
              {
                const double D = state(b, q, damage_variable, l);
                largest        = std::max(largest, D);
                if (mode == double(FailureMode::intact) && D >= 1)
                  mode = state(b, q, failure_mode_variable, l);
              }
            // A broken point whose law left no valid failure mode (intact,
            // NaN, or out of range) counts as a tensile crack: the count
            // must not index outside the table.
            const bool valid_mode = mode == double(FailureMode::tensile) ||
                                    mode == double(FailureMode::shear) ||
                                    mode == double(FailureMode::initial);
            if (largest >= 1)
              counts[valid_mode ? static_cast<unsigned int>(mode)
                                : unsigned(FailureMode::tensile)] += 1;
            else if (largest > 0)
              damaged += 1;
          }
      DamageStatistics statistics;
      statistics.partly_damaged = damaged;
      statistics.tensile_cracks = counts[unsigned(FailureMode::tensile)];
      statistics.shear_cracks   = counts[unsigned(FailureMode::shear)];
      statistics.initial_cracks = counts[unsigned(FailureMode::initial)];
      return statistics;
    }

    std::vector<double>
    DamageLaw::face_damage(const InterfaceSet &interfaces) const
    {
      std::vector<double> result(std::size_t(interfaces.n_batches()) *
                                   simd_width,
                                 0.);
      for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
        for (unsigned int l = 0; l < simd_width; ++l)
          for (unsigned int q = 0; q < InterfaceSet::points_per_face; ++q)
            result[std::size_t(b) * simd_width + l] =
              std::max(result[std::size_t(b) * simd_width + l],
                       state(b, q, damage_variable, l));
      return result;
    }

    InterfaceLaw::PointState
    DamageLaw::point_state(const unsigned int batch,
                           const unsigned int q,
                           const unsigned int lane) const
    {
      return {state(batch, q, damage_variable, lane),
              state(batch, q, failure_mode_variable, lane)};
    }

    std::map<std::string, ExactSum>
    DamageLaw::energies(const InterfaceSet   &interfaces,
                        const AlignedDoubles &u) const
    {
      auto energies = stored_energies(interfaces, u);
      for (std::size_t i = 0; i < totals.size(); ++i)
        energies[dissipation_names[i]] = totals[i];
      return energies;
    }

    std::map<std::string, ExactSum>
    DamageLaw::recorded_energies() const
    {
      auto energies = InterfaceLaw::recorded_energies();
      if (!energies.empty())
        for (std::size_t i = 0; i < totals.size(); ++i)
          energies[dissipation_names[i]] = totals[i];
      return energies;
    }

    unsigned int
    DamageLaw::n_saved_values_per_face() const
    {
      return InterfaceSet::points_per_face * n_variables;
    }

    void
    DamageLaw::save_face_state(const unsigned int batch,
                               const unsigned int lane,
                               double            *values) const
    {
      for (unsigned int q = 0; q < InterfaceSet::points_per_face; ++q)
        for (unsigned int v = 0; v < n_variables; ++v)
          values[q * n_variables + v] = state(batch, q, v, lane);
    }

    void
    DamageLaw::load_face_state(const unsigned int batch,
                               const unsigned int lane,
                               const double      *values)
    {
      for (unsigned int q = 0; q < InterfaceSet::points_per_face; ++q)
        for (unsigned int v = 0; v < n_variables; ++v)
          state_values[state_index(batch, q, v) + lane] =
            values[q * n_variables + v];
    }

    std::vector<double>
    DamageLaw::rank_totals() const
    {
      std::vector<double> states;
      for (const auto &total : totals)
        {
          const auto digits = total.state();
          states.insert(states.end(), digits.begin(), digits.end());
        }
      return states;
    }

    void
    DamageLaw::set_rank_totals(const std::vector<double> &states)
    {
      constexpr unsigned int n = ExactSum::n_state_values;
      require(states.size() == totals.size() * n,
              "checkpoint: the totals of Interfaces/" + name +
                " were written by another version of the law.");
      for (std::size_t i = 0; i < totals.size(); ++i)
        totals[i].set_state(std::vector<double>(states.begin() + i * n,
                                                states.begin() + (i + 1) * n));
    }

    void
    DamageLaw::declare_per_type_entry(dealii::ParameterHandler     &prm,
                                      const std::string            &entry,
                                      const std::string            &value,
                                      const dealii::Patterns::List &pattern,
                                      const std::string            &text)
    {
      prm.declare_entry(entry,
                        value,
                        pattern,
                        text +
                          " One value, or a comma-separated list with one per "
                          "interface type.");
    }

    std::vector<std::vector<double>>
    DamageLaw::parse_per_type_entries(dealii::ParameterHandler       &prm,
                                      const std::vector<std::string> &names)
    {
      const std::string                where = "Interfaces/" + name + "/";
      std::vector<std::vector<double>> lists;
      std::size_t                      count = 1;
      for (const auto &entry : names)
        {
          lists.push_back(dealii::Utilities::string_to_double(
            dealii::Utilities::split_string_list(prm.get(entry))));
          count = std::max(count, lists.back().size());
        }
      require(count <= 256,
              where + "at most 256 interface types are supported.");
      for (std::size_t i = 0; i < names.size(); ++i)
        require(lists[i].size() == 1 || lists[i].size() == count,
                where + names[i] + " has " + std::to_string(lists[i].size()) +
                  " values; give one, or one per interface type (" +
                  std::to_string(count) + ").");
      types_defined = count;
      std::vector<std::vector<double>> values(
        count, std::vector<double>(names.size()));
      for (std::size_t t = 0; t < count; ++t)
        for (std::size_t i = 0; i < names.size(); ++i)
          values[t][i] = lists[i].size() == 1 ? lists[i][0] : lists[i][t];
      return values;
    }
  } // namespace InterfaceLaws
} // namespace GrainFrac
