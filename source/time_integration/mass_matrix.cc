#include <grainfrac/core/error.h>
#include <grainfrac/loading/boundary_conditions.h>
#include <grainfrac/time_integration/mass_matrix.h>

#include <sstream>

namespace GrainFrac
{
  void
  MassMatrix::reinit(GrainAssembly            &grain_assembly,
                     const BoundaryConditions *loads,
                     const double              consistent_fraction)
  {
    assembly = &grain_assembly;
    exchanged_mass.clear();
    mass_exchanged      = false;
    const auto &layout  = grain_assembly.layout();
    const auto &ties    = grain_assembly.ties();
    const auto &mass    = grain_assembly.grains().lumped_mass();
    inverse_lumped_mass = layout.make_vector();
    for (std::size_t i = 0; i < mass.size(); ++i)
      inverse_lumped_mass[i] = mass[i] > 0 ? 1. / mass[i] : 0.;
    ties.tie_inverse_mass(mass, inverse_lumped_mass);
    if (loads != nullptr)
      loads->constrain_inverse_mass(inverse_lumped_mass);
    grain_assembly.mark_prescribed_ties(inverse_lumped_mass);

    if (consistent_fraction > 0 && ties.active())
      {
        std::ostringstream message;
        message << "Time stepping/Consistent mass fraction = "
                << consistent_fraction
                << " needs grains whose cells share no nodes: the blended "
                   "mass is one block per cell, and the cells of these grains "
                   "share their nodes. Set it to 0, or let the grains break "
                   "(Grains/Intragranular cracks = true).";
        throw InputError(message.str());
      }
    require(consistent_fraction == 0 || loads == nullptr ||
              !loads->has_friction(),
            "Time stepping/Consistent mass fraction: the friction of a "
            "platen (Boundary conditions, Friction coefficient) needs the "
            "lumped mass; set the fraction to 0 or the friction to 0.");
    blended_mass.reinit(layout,
                        grain_assembly.grains(),
                        inverse_lumped_mass,
                        consistent_fraction);
    if (blended_mass.active())
      blended_scratch = layout.make_vector();
  }

  void
  MassMatrix::retie_parted_groups(const BoundaryConditions *loads)
  {
    Assert(!blended_mass.active(), dealii::ExcInternalError());
    const auto &ties   = assembly->ties();
    const auto &mass   = assembly->grains().lumped_mass();
    const auto &layout = assembly->layout();
    if (!mass_exchanged)
      {
        mass_exchanged = true;
        exchanged_mass = mass;
        layout.exchange_ghosts_start(exchanged_mass);
        layout.exchange_ghosts_finish(exchanged_mass);
      }
    constexpr std::size_t stride = DofLayout::component_stride;
    // A parted group: one over its members' mass, summed in their order as
    // GrainNodeTies::sum_over_groups() sums it.
    for (const unsigned int g : ties.last_parted_groups())
      {
        const auto [first, end] = ties.members(g);
        double total[3]         = {0., 0., 0.};
        for (const std::uint32_t *m = first; m != end; ++m)
          for (unsigned int c = 0; c < 3; ++c)
            total[c] += exchanged_mass[*m + c * stride];
        for (const std::uint32_t *m = first; m != end; ++m)
          for (unsigned int c = 0; c < 3; ++c)
            inverse_lumped_mass[*m + c * stride] =
              total[c] > 0 ? 1. / total[c] : 0.;
      }
    // A copy alone again: its own mass (none in a ghost slot).
    for (const std::uint32_t m : ties.last_released_copies())
      for (unsigned int c = 0; c < 3; ++c)
        {
          const std::size_t i    = m + c * stride;
          inverse_lumped_mass[i] = mass[i] > 0 ? 1. / mass[i] : 0.;
        }
    if (loads != nullptr)
      loads->constrain_inverse_mass(inverse_lumped_mass);
    assembly->mark_prescribed_ties(inverse_lumped_mass);
  }

  void
  MassMatrix::velocity_at_step(const AlignedDoubles &v,
                               const AlignedDoubles &f,
                               const double          half_step,
                               const double          damping,
                               AlignedDoubles       &velocity) const
  {
    const std::size_t n = std::size_t(assembly->layout().n_owned_batches()) *
                          DofLayout::dofs_per_batch;
    // In whole batches: GCC leaves these loops scalar at -O2 (it would have
    // to check that the vectors do not overlap), and a history row of a
    // small run paid for it. The same operations, in the same order.
    const double *const v_values = v.data();
    double *const       result   = velocity.data();
    if (blended_mass.active())
      {
        blended_mass.apply_inverse(f, blended_scratch);
        const double *const acceleration = blended_scratch.data();
        for (std::size_t i = 0; i < n; i += simd_width)
          store(result + i,
                damping *
                  (load(v_values + i) + half_step * load(acceleration + i)));
        return;
      }
    const double *const inverse_mass = inverse_lumped_mass.data();
    const double *const force        = f.data();
    for (std::size_t i = 0; i < n; i += simd_width)
      store(result + i,
            damping * (load(v_values + i) +
                       half_step * load(inverse_mass + i) * load(force + i)));
  }

  ExactSum
  MassMatrix::kinetic_energy(const AlignedDoubles &velocity) const
  {
    using V                    = VectorizedDouble;
    const double *const values = velocity.data();
    // With the lumped mass, M v is the lumped masses times v.
    const double *momentum = nullptr;
    if (blended_mass.active())
      {
        blended_mass.apply(velocity, blended_scratch);
        momentum = blended_scratch.data();
      }
    const double *const mass = lumped().data();
    return assembly->layout().sum_over_owned_cells([&](const std::size_t i) {
      const V velocity_i = load(values + i);
      return momentum ? 0.5 * load(momentum + i) * velocity_i
                      : 0.5 * load(mass + i) * velocity_i * velocity_i;
    });
  }

  CentralDifference::UpdateResult
  MassMatrix::update(const CentralDifference &integrator,
                     const AlignedDoubles    &force,
                     const double             velocity_step,
                     const double             displacement_step,
                     AlignedDoubles          &velocity,
                     AlignedDoubles          &displacement,
                     const unsigned int       first_batch,
                     const unsigned int       end_batch) const
  {
    const auto &layout = assembly->layout();
    return blended_mass.active() ? integrator.update(layout,
                                                     force,
                                                     blended_mass,
                                                     velocity_step,
                                                     displacement_step,
                                                     velocity,
                                                     displacement,
                                                     first_batch,
                                                     end_batch)
                                 : integrator.update(layout,
                                                     force,
                                                     inverse_lumped_mass,
                                                     lumped(),
                                                     velocity_step,
                                                     displacement_step,
                                                     velocity,
                                                     displacement,
                                                     first_batch,
                                                     end_batch);
  }
} // namespace GrainFrac
