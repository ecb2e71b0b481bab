#ifndef grainfrac_time_integration_mass_matrix_h
#define grainfrac_time_integration_mass_matrix_h

#include <grainfrac/core/dof_layout.h>
#include <grainfrac/core/exact_sum.h>
#include <grainfrac/core/simd.h>
#include <grainfrac/grains/grain_assembly.h>
#include <grainfrac/time_integration/blended_mass.h>
#include <grainfrac/time_integration/central_difference.h>

namespace GrainFrac
{
  class BoundaryConditions;

  /**
   * The mass of the explicit step: the lumped mass of the grains, with the
   * nodes of a grain of many cells tied into one and the prescribed
   * components given an inverse of 0, or its blend with the consistent mass
   * (BlendedMass) for grains of one cell. The time loop (update, whole-step
   * velocity, kinetic energy) sees one object whichever mass the run uses.
   * The stable step's power iteration (stable_time_step.h) keeps its own
   * products with the lumped or the blended() mass: it estimates the step
   * with the prescribed components free, where this mass has an inverse of
   * 0.
   */
  class MassMatrix
  {
  public:
    /**
     * Builds the inverse lumped mass of @p assembly (ties and the
     * prescribed components of @p loads, if given, included; marks the
     * prescribed components of the ties) and, for @p consistent_fraction >
     * 0, the blended mass. Throws InputError naming Time stepping/Consistent
     * mass fraction where the blend cannot be used. Collective.
     */
    void
    reinit(GrainAssembly            &assembly,
           const BoundaryConditions *loads,
           double                    consistent_fraction);

    /**
     * After GrainNodeTies::split() of the assembly's ties: the inverse
     * masses of the copies whose groups were parted or which left the ties,
     * the same bits reinit() would give, without going over every node
     * (extrinsic insertion, at every step that inserts). The lumped mass,
     * not the blend. Not collective.
     */
    void
    retie_parted_groups(const BoundaryConditions *loads);

    /** Whether the mass is the blend (else the lumped mass). */
    bool
    is_blended() const
    {
      return blended_mass.active();
    }

    /** Lumped nodal mass (kg), zero in padding and ghosts. */
    const AlignedDoubles &
    lumped() const
    {
      return assembly->grains().lumped_mass();
    }

    /** The inverse of the tied lumped mass, 0 in prescribed components. */
    const AlignedDoubles &
    inverse_lumped() const
    {
      return inverse_lumped_mass;
    }

    /** The blended mass (inactive for the lumped one). */
    const BlendedMass &
    blended() const
    {
      return blended_mass;
    }

    /**
     * The velocity at the whole step, v_n = (v_{n-1/2} + @p half_step
     * M^{-1} f_n) / (1 + alpha dt/2) with @p damping_factor = 1 / (1 + alpha
     * dt/2), on the owned batches (prescribed components are the loads').
     */
    void
    velocity_at_step(const AlignedDoubles &half_step_velocity,
                     const AlignedDoubles &force,
                     double                half_step,
                     double                damping_factor,
                     AlignedDoubles       &velocity) const;

    /** 1/2 v^T M v over the owned cells of this rank (J), exactly summed. */
    ExactSum
    kinetic_energy(const AlignedDoubles &velocity) const;

    /**
     * The central difference update of @p integrator with this mass, on the
     * owned batches [first_batch, end_batch) (all by default).
     */
    CentralDifference::UpdateResult
    update(const CentralDifference &integrator,
           const AlignedDoubles    &force,
           double                   velocity_step,
           double                   displacement_step,
           AlignedDoubles          &velocity,
           AlignedDoubles          &displacement,
           unsigned int             first_batch = 0,
           unsigned int end_batch = CentralDifference::all_batches) const;

  private:
    // Not const: the ties' prescribed marks follow the masses.
    GrainAssembly *assembly = nullptr;
    AlignedDoubles inverse_lumped_mass;
    // The lumped mass with the ghost copies' from their owners, for
    // retie_parted_groups() (filled on its first call).
    AlignedDoubles exchanged_mass;
    bool           mass_exchanged = false;
    BlendedMass    blended_mass;
    // M^{-1} f or M v of the blended mass, between two uses.
    mutable AlignedDoubles blended_scratch;
  };
} // namespace GrainFrac

#endif
