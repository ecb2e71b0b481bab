#include <grainfrac/core/error.h>
#include <grainfrac/loading/boundary_conditions.h>
#include <grainfrac/time_integration/explicit_operator.h>

#include <algorithm>
#include <functional>

namespace GrainFrac
{
  namespace
  {
    /**
     * The length of the velocity step that ends step @p step: the first
     * goes from v_0 to v_(1/2), half a step long.
     */
    double
    velocity_step_length(const unsigned int step, const double dt)
    {
      return step == 0 ? 0.5 * dt : dt;
    }
  } // namespace

  namespace
  {
    /**
     * The cell batches updated at a time inside a block of the sweep
     * (UpdatePlacement::in_sweep), each chunk just before its grain forces:
     * the best of the sizes measured (doc/benchmark.md, "The update in the
     * sweep"; whole blocks of 128 were slower).
     */
    constexpr unsigned int update_chunk_batches = 16;

    using BatchRanges = std::vector<std::pair<unsigned int, unsigned int>>;

    /** The union of two sorted lists of ranges, as one sorted list. */
    BatchRanges
    united_ranges(const BatchRanges &a, const BatchRanges &b)
    {
      BatchRanges all(a);
      all.insert(all.end(), b.begin(), b.end());
      std::sort(all.begin(), all.end());
      BatchRanges united;
      for (const auto &range : all)
        if (!united.empty() && range.first <= united.back().second)
          united.back().second = std::max(united.back().second, range.second);
        else
          united.push_back(range);
      return united;
    }
  } // namespace

  ExplicitOperator::ExplicitOperator(const GrainAssembly         &assembly,
                                     const InterfaceSet          &interfaces,
                                     InterfaceLaws::InterfaceLaw &law,
                                     BoundaryConditions          *loads,
                                     const MassMatrix            *mass,
                                     const CentralDifference     &integrator)
      : assembly(assembly)
      , interfaces(interfaces)
      , law(law)
      , loads(loads)
      , mass(mass)
      , time_integrator(integrator)
  {
    if (loads != nullptr && loads->has_friction() && assembly.ties().active())
      friction_scratch = assembly.layout().make_vector();
  }

  void
  ExplicitOperator::internal_forces(
    AlignedDoubles                                        &d,
    AlignedDoubles                                        &f,
    ExactSum *const                                        strain_energy,
    const std::function<void(unsigned int, unsigned int)> &before_cell_forces)
  {
    const auto &layout = assembly.layout();
    const auto &grains = assembly.grains();
    layout.exchange_ghosts_start(d);
    const auto finish_exchange = [&layout, &d]() {
      layout.exchange_ghosts_finish(d);
    };
    if (force_order == ForceOrder::one_sweep)
      law.add_forces_in_sweep(
        interfaces,
        d,
        f,
        [&](const unsigned int first, const unsigned int end) {
          if (!before_cell_forces)
            {
              grains.apply(d, f, strain_energy, first, end);
              return;
            }
          for (unsigned int b = first; b < end; b += update_chunk_batches)
            {
              const unsigned int stop = std::min(end, b + update_chunk_batches);
              before_cell_forces(b, stop);
              grains.apply(d, f, strain_energy, b, stop);
            }
        },
        finish_exchange);
    else
      {
        if (before_cell_forces)
          before_cell_forces(0, layout.n_owned_batches());
        grains.apply(d, f, strain_energy);
        law.add_all_forces(interfaces, d, f, finish_exchange);
      }
    const std::size_t n_owned =
      std::size_t(layout.n_owned_batches()) * DofLayout::dofs_per_batch;
    std::fill(f.begin() + n_owned, f.end(), 0.);
  }

  void
  ExplicitOperator::apply(const double    time,
                          AlignedDoubles &d,
                          AlignedDoubles &f,
                          ExactSum *const strain_energy)
  {
    internal_forces(d, f, strain_energy);
    add_tractions_and_sum_ties(time, f);
  }

  void
  ExplicitOperator::add_tractions_and_sum_ties(const double    time,
                                               AlignedDoubles &f) const
  {
    if (loads != nullptr)
      loads->add_tractions(time, f);
    // A grain's coincident nodes are one node: each copy gets the sum of
    // the copies' forces, the ghost copies' from their owners.
    const auto &ties = assembly.ties();
    if (ties.active())
      ties.sum_over_groups(f, GrainNodeTies::Components::free_only);
  }

  void
  ExplicitOperator::compute_step_forces(const unsigned int step,
                                        const double       time,
                                        const double       dt,
                                        AlignedDoubles    &d,
                                        AlignedDoubles    &v,
                                        AlignedDoubles    &f,
                                        ExactSum *const    strain_energy)
  {
    apply(time, d, f, strain_energy);
    apply_loads(step, time, dt, d, v, f);
  }

  void
  ExplicitOperator::apply_loads(const unsigned int step,
                                const double       time,
                                const double       dt,
                                AlignedDoubles    &d,
                                AlignedDoubles    &v,
                                AlignedDoubles    &f)
  {
    if (loads == nullptr)
      return;
    // The prescribed velocities of the next half step, and the reactions and
    // work of this step.
    const double velocity_step = velocity_step_length(step, dt);
    loads->advance(
      step == 0 ? 0.5 * dt : time + 0.5 * dt, velocity_step, f, d, v);
    if (loads->has_friction())
      {
        Assert(mass != nullptr, dealii::ExcInternalError());
        const auto factors = time_integrator.update_factors(velocity_step);
        loads->apply_friction(factors.keep,
                              factors.kick,
                              mass->inverse_lumped(),
                              assembly.ties(),
                              v,
                              d,
                              f,
                              friction_scratch);
      }
  }

  ExactSum
  ExplicitOperator::advance_and_compute_forces(const unsigned int step,
                                               const double       next_time,
                                               const double       dt,
                                               AlignedDoubles    &d,
                                               AlignedDoubles    &v,
                                               AlignedDoubles    &f,
                                               ExactSum *const    strain_energy)
  {
    if (force_order == ForceOrder::three_passes ||
        update_placement == UpdatePlacement::own_pass)
      {
        const ExactSum dissipated = advance(step, dt, f, v, d);
        compute_step_forces(step + 1, next_time, dt, d, v, f, strain_energy);
        return dissipated;
      }
    Assert(mass != nullptr, dealii::ExcInternalError());
    const double velocity_step = velocity_step_length(step, dt);
    const bool   damped        = time_integrator.damping_coefficient() != 0;
    ExactSum     dissipated;
    // What advance() does, on a range of batches.
    const auto update = [&](const unsigned int first, const unsigned int end) {
      if (first >= end)
        return;
      const auto result =
        mass->update(time_integrator, f, velocity_step, dt, v, d, first, end);
      if (damped)
        {
          dissipated += result.damping_dissipation;
          if (loads != nullptr)
            loads->restore_prescribed(dt, d, v, first, end);
        }
    };
    // The cells that neighbouring ranks read move first, so that their
    // displacement travels while the sweep runs, and so do those that a
    // face reads before their own block (a deferred side); every other
    // chunk of cells moves just before its grain forces, while its rows are
    // in cache. The update of a batch reads only its own f_n, complete
    // since the last step, and a face runs after the grain forces of the
    // cells it adds to: no force of the new step reads a displacement of
    // the old one.
    const auto sent = united_ranges(assembly.layout().sent_batch_ranges(),
                                    interfaces.cell_batches_read_early());
    for (const auto &[first, end] : sent)
      update(first, end);
    const auto update_unsent = [&](const unsigned int first,
                                   const unsigned int end) {
      // The first of the ranges moved first that ends after @p first.
      auto range =
        std::upper_bound(sent.begin(),
                         sent.end(),
                         first,
                         [](const unsigned int                           b,
                            const std::pair<unsigned int, unsigned int> &r) {
                           return b < r.second;
                         });
      for (unsigned int b = first; b < end;)
        if (range != sent.end() && range->first <= b)
          b = range++->second;
        else
          {
            const unsigned int stop =
              range == sent.end() ? end : std::min(end, range->first);
            update(b, stop);
            b = stop;
          }
    };
    internal_forces(d, f, strain_energy, update_unsent);
    add_tractions_and_sum_ties(next_time, f);
    apply_loads(step + 1, next_time, dt, d, v, f);
    return dissipated;
  }

  ExactSum
  ExplicitOperator::advance(const unsigned int    step,
                            const double          dt,
                            const AlignedDoubles &f,
                            AlignedDoubles       &v,
                            AlignedDoubles       &d) const
  {
    Assert(mass != nullptr, dealii::ExcInternalError());
    const double velocity_step = velocity_step_length(step, dt);
    const auto   result =
      mass->update(time_integrator, f, velocity_step, dt, v, d);
    if (time_integrator.damping_coefficient() == 0)
      return {};
    if (loads != nullptr)
      loads->restore_prescribed(dt, d, v);
    return result.damping_dissipation;
  }

  void
  ExplicitOperator::velocity_at_step(const unsigned int    step,
                                     const double          dt,
                                     const AlignedDoubles &v,
                                     const AlignedDoubles &f,
                                     AlignedDoubles       &velocity) const
  {
    Assert(mass != nullptr, dealii::ExcInternalError());
    const auto       &layout = assembly.layout();
    const std::size_t n_owned =
      std::size_t(layout.n_owned_batches()) * DofLayout::dofs_per_batch;
    if (step == 0)
      std::copy(v.begin(), v.begin() + n_owned, velocity.begin());
    else
      {
        // v holds v_{n-1/2}; v_n is the midpoint of v_{n-1/2} and v_{n+1/2},
        // which with the midpoint damping of CentralDifference is
        // (v_{n-1/2} + dt/2 M^{-1} f_n) / (1 + alpha dt/2).
        const double damping =
          1. / (1 + 0.5 * time_integrator.damping_coefficient() * dt);
        mass->velocity_at_step(v, f, 0.5 * dt, damping, velocity);
      }
    if (loads != nullptr)
      loads->prescribed_velocity_at_step(step == 0, velocity);
  }
} // namespace GrainFrac
