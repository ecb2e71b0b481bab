#include <grainfrac/core/error.h>
#include <grainfrac/interfaces/interface_law.h>

#include <algorithm>

namespace GrainFrac
{
  namespace InterfaceLaws
  {
    void
    InterfaceLaw::initialize(const InterfaceSet &)
    {
    }

    const AlignedDoubles InterfaceLaw::no_record;

    void
    InterfaceLaw::begin_all_forces(const InterfaceSet &interfaces)
    {
      // The names are asked for only when a record was requested, not in
      // every step.
      recording_energies     = false;
      energy_record_complete = false;
      if (energy_record_requested)
        {
          const std::size_t n_energies = step_energy_names().size();
          recording_energies           = n_energies > 0;
          recorded_energy_sums.assign(n_energies, ExactSum());
          energy_record_requested = false;
        }
      recording_normal_forces      = false;
      normal_force_record_complete = false;
      if (normal_force_record_requested)
        {
          recording_normal_forces = can_record_normal_forces();
          if (recording_normal_forces)
            recorded_normal_force_values.assign(
              std::size_t(interfaces.n_batches()) * simd_width, 0.);
          normal_force_record_requested = false;
        }
    }

    void
    InterfaceLaw::end_all_forces()
    {
      energy_record_complete       = recording_energies;
      recording_energies           = false;
      normal_force_record_complete = recording_normal_forces;
      recording_normal_forces      = false;
    }

    bool
    InterfaceLaw::can_record_normal_forces() const
    {
      return false;
    }

    void
    InterfaceLaw::restore_recorded_normal_forces(AlignedDoubles forces)
    {
      recorded_normal_force_values = std::move(forces);
      normal_force_record_complete = true;
    }

    AlignedDoubles
    InterfaceLaw::normal_forces(const InterfaceSet      &interfaces,
                                const AlignedDoubles    &u,
                                const std::vector<bool> &selected_batches) const
    {
      constexpr unsigned int W = simd_width, P = InterfaceSet::points_per_face;
      const auto tractions = point_tractions(interfaces, u, selected_batches);
      if (tractions.empty())
        return {};
      AlignedDoubles forces(std::size_t(interfaces.n_batches()) * W, 0.);
      for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
        if (selected_batches.empty() || selected_batches[b])
          for (unsigned int q = 0; q < P; ++q)
            for (unsigned int l = 0; l < W; ++l)
              {
                const double *t =
                  tractions.data() + ((std::size_t(b) * P + q) * W + l) * 3;
                double normal_traction = 0;
                for (unsigned int c = 0; c < 3; ++c)
                  normal_traction += t[c] * interfaces.normal(b, q)[c * W + l];
                forces[std::size_t(b) * W + l] +=
                  normal_traction * interfaces.jxw(b, q)[l];
              }
      return forces;
    }

    void
    InterfaceLaw::add_all_forces(
      const InterfaceSet          &interfaces,
      const AlignedDoubles        &u,
      AlignedDoubles              &force,
      const std::function<void()> &after_inner_batches)
    {
      begin_all_forces(interfaces);
      const unsigned int n_inner = interfaces.n_inner_batches();
      add_forces(interfaces, u, force, 0, n_inner);
      if (after_inner_batches)
        after_inner_batches();
      for (unsigned int direction = 0; direction < 3; ++direction)
        {
          const auto [first, end] = interfaces.pass_batches(direction);
          add_forces(interfaces, u, force, std::max(first, n_inner), end);
          interfaces.add_deferred_forces(direction, force);
        }
      end_all_forces();
    }

    void
    InterfaceLaw::add_forces_in_sweep(
      const InterfaceSet                                    &interfaces,
      const AlignedDoubles                                  &u,
      AlignedDoubles                                        &force,
      const std::function<void(unsigned int, unsigned int)> &cell_forces,
      const std::function<void()>                           &before_ghost_faces)
    {
      AssertThrow(interfaces.n_sweep_blocks() > 0,
                  dealii::ExcMessage("The interfaces were not set up "
                                     "(InterfaceSet::reinit()) before the "
                                     "sweep of the explicit step."));
      begin_all_forces(interfaces);
      const unsigned int ghost_block = interfaces.n_sweep_blocks() - 1;
      for (unsigned int block = 0; block <= ghost_block; ++block)
        {
          if (block == ghost_block)
            {
              if (before_ghost_faces)
                before_ghost_faces();
            }
          else
            {
              const auto [first, end] = interfaces.sweep_cell_batches(block);
              cell_forces(first, end);
            }
          for (unsigned int direction = 0; direction < 3; ++direction)
            {
              const auto [first, end] =
                interfaces.sweep_batches(block, direction);
              if (first < end)
                add_forces(interfaces, u, force, first, end);
              interfaces.add_deferred_forces(direction, block, force);
            }
        }
      end_all_forces();
    }

    std::map<std::string, ExactSum>
    InterfaceLaw::recorded_energies() const
    {
      std::map<std::string, ExactSum> energies;
      if (energy_record_complete)
        {
          const auto names = step_energy_names();
          for (std::size_t k = 0; k < names.size(); ++k)
            energies[names[k]] = recorded_energy_sums[k];
        }
      return energies;
    }

    std::vector<std::string>
    InterfaceLaw::step_energy_names() const
    {
      return {};
    }

    bool
    InterfaceLaw::has_damage() const
    {
      return false;
    }

    InterfaceLaw::DamageStatistics
    InterfaceLaw::damage_statistics(const InterfaceSet &) const
    {
      return {};
    }

    std::vector<double>
    InterfaceLaw::face_damage(const InterfaceSet &) const
    {
      return {};
    }

    std::vector<double>
    InterfaceLaw::point_tractions(const InterfaceSet &,
                                  const AlignedDoubles &,
                                  const std::vector<bool> &) const
    {
      return {};
    }

    std::vector<double>
    InterfaceLaw::damage_at(const InterfaceSet &, const AlignedDoubles &) const
    {
      return {};
    }

    InterfaceLaw::PointState
    InterfaceLaw::point_state(const unsigned int,
                              const unsigned int,
                              const unsigned int) const
    {
      return {0., 0.};
    }

    unsigned int
    InterfaceLaw::n_saved_values_per_face() const
    {
      return 0;
    }

    void
    InterfaceLaw::save_face_state(unsigned int, unsigned int, double *) const
    {
    }

    void
    InterfaceLaw::enable_extrinsic_insertion()
    {
      throw InputError(
        "Interfaces/Insertion = extrinsic: this interface law has no "
        "extrinsic branch; use Law = cohesive mixed mode.");
    }

    double
    InterfaceLaw::insertion_measure(unsigned int,
                                    double,
                                    const double *,
                                    const double *) const
    {
      Assert(false, dealii::ExcInternalError());
      return 0;
    }

    void
    InterfaceLaw::insert_face(unsigned int, unsigned int, const double *)
    {
      Assert(false, dealii::ExcInternalError());
    }

    void
    InterfaceLaw::load_face_state(unsigned int, unsigned int, const double *)
    {
    }

    std::vector<double>
    InterfaceLaw::rank_totals() const
    {
      return {};
    }

    void
    InterfaceLaw::set_rank_totals(const std::vector<double> &)
    {
    }
  } // namespace InterfaceLaws
} // namespace GrainFrac
