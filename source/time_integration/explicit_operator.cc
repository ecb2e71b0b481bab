#include <grainfrac/core/error.h>
#include <grainfrac/loading/boundary_conditions.h>
#include <grainfrac/time_integration/explicit_operator.h>

#include <algorithm>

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
  ExplicitOperator::internal_forces(AlignedDoubles &d,
                                    AlignedDoubles &f,
                                    ExactSum *const strain_energy)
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
          grains.apply(d, f, strain_energy, first, end);
        },
        finish_exchange);
    else
      {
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
