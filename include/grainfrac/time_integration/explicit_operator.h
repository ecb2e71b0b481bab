#ifndef grainfrac_time_integration_explicit_operator_h
#define grainfrac_time_integration_explicit_operator_h

#include <grainfrac/core/dof_layout.h>
#include <grainfrac/core/exact_sum.h>
#include <grainfrac/grains/grain_assembly.h>
#include <grainfrac/interfaces/interface_law.h>
#include <grainfrac/interfaces/interface_set.h>
#include <grainfrac/time_integration/central_difference.h>
#include <grainfrac/time_integration/mass_matrix.h>

#include <functional>

namespace GrainFrac
{
  class BoundaryConditions;

  /**
   * The explicit step of GrainFrac, written once: the nodal force
   *
   *   f(d, t) = f_grains(d) + f_interfaces(d) + f_tractions(t),
   *
   * summed over the tied copies of a node, and the central difference
   * update with the mass of the run. The time loop (and so every run
   * test), the static solver's equilibrium check and the benchmark all
   * call it, so that a faster kernel replaces the step everywhere at once.
   *
   * The grain and interface forces come in one sweep over the cells
   * (InterfaceSet, "the sweep"): a block of cells gets its grain forces and
   * then the faces whose nodes are ready, while the rows are in cache. Every
   * node adds its face forces in the order its cell fixes (InterfaceSet, the
   * order of the nodal sums), so the sum is the same on any partition and
   * the same as in three passes over the whole arrays. The faces that read
   * ghost values come last: the sweep runs while the displacement of the
   * partition-boundary cells travels to the neighbouring ranks.
   *
   * The operator refers to its parts; they must outlive it.
   */
  class ExplicitOperator
  {
  public:
    /**
     * The operator of @p assembly with @p interfaces and @p law; @p loads
     * may be null (no tractions, no prescribed nodes, no friction), as may
     * @p mass (forces only, no update).
     */
    ExplicitOperator(const GrainAssembly         &assembly,
                     const InterfaceSet          &interfaces,
                     InterfaceLaws::InterfaceLaw &law,
                     BoundaryConditions          *loads,
                     const MassMatrix            *mass,
                     const CentralDifference &integrator = CentralDifference());

    /**
     * f = f_grains(d) + f_interfaces(d) on the owned batches, 0 in the
     * ghost slots; brings the ghost slots of @p displacement up to date and
     * advances the law's history to it. With @p strain_energy, the grains'
     * strain energy on this rank is added there, from the same pass
     * (ElasticGrainOperator::apply()). @p before_cell_forces(first, end),
     * if given, runs on each range of owned cell batches just before their
     * grain forces (the update of UpdatePlacement::in_sweep); the ghost
     * exchange starts before it.
     */
    void
    internal_forces(AlignedDoubles &displacement,
                    AlignedDoubles &force,
                    ExactSum       *strain_energy = nullptr,
                    const std::function<void(unsigned int, unsigned int)>
                      &before_cell_forces = {});

    /** How internal_forces() goes over the cells and faces. */
    enum class ForceOrder
    {
      /** The step's: one sweep, block by block (the default). */
      one_sweep,
      /**
       * As the first versions: three passes over the whole arrays (all
       * grains, then all faces pass by pass). The same bits, slower: the
       * reference of the tests and the benchmark.
       */
      three_passes
    };

    void
    set_force_order(const ForceOrder order)
    {
      force_order = order;
    }

    /** Where advance_and_compute_forces() runs the update of one_sweep. */
    enum class UpdatePlacement
    {
      /**
       * As a pass of its own before the sweep of the forces (the default:
       * measured as fast or faster, doc/benchmark.md, "The update in the
       * sweep").
       */
      own_pass,
      /**
       * Inside the sweep, each chunk of cells just before its grain forces:
       * the same bits.
       */
      in_sweep
    };

    void
    set_update_placement(const UpdatePlacement placement)
    {
      update_placement = placement;
    }

    /**
     * The complete nodal force at @p time: internal_forces(), the tractions
     * of the loads, and each tied node's copies given the sum of their
     * forces (the free components; prescribed ones keep their own, from
     * which their reactions follow).
     */
    void
    apply(double          time,
          AlignedDoubles &displacement,
          AlignedDoubles &force,
          ExactSum       *strain_energy = nullptr);

    /**
     * The forces of step @p step at @p time, apply(), then the loads'
     * prescribed velocities of the coming half step, their reactions and
     * work, and the platens' friction. @p velocity holds v_{n-1/2} (v_0 at
     * step 0). @p strain_energy as in internal_forces(): a step that a
     * history row follows gets its strain energy without another pass.
     */
    void
    compute_step_forces(unsigned int    step,
                        double          time,
                        double          time_step,
                        AlignedDoubles &displacement,
                        AlignedDoubles &velocity,
                        AlignedDoubles &force,
                        ExactSum       *strain_energy = nullptr);

    /**
     * One step of the time loop: advance() from step @p step to the next,
     * then compute_step_forces() of step @p step + 1 at @p next_time. With
     * UpdatePlacement::in_sweep in one sweep: each chunk of cells moves just
     * before its grain forces (the cells that other ranks read, and those a
     * face reads before their own block, first), so that the update reads f
     * and writes d while the sweep has them in cache; the same bits as the
     * two calls. Returns the energy the mass damping dissipated on this rank
     * (J).
     */
    ExactSum
    advance_and_compute_forces(unsigned int    step,
                               double          next_time,
                               double          time_step,
                               AlignedDoubles &displacement,
                               AlignedDoubles &velocity,
                               AlignedDoubles &force,
                               ExactSum       *strain_energy = nullptr);

    /**
     * The central difference update from step @p step to the next: the
     * first velocity step is half as long. Returns the energy the mass
     * damping dissipated on this rank (J).
     */
    ExactSum
    advance(unsigned int          step,
            double                time_step,
            const AlignedDoubles &force,
            AlignedDoubles       &velocity,
            AlignedDoubles       &displacement) const;

    /**
     * The velocity at the whole step from v_{n-1/2} and f_n (v_0 itself
     * at step 0), prescribed components included.
     */
    void
    velocity_at_step(unsigned int          step,
                     double                time_step,
                     const AlignedDoubles &half_step_velocity,
                     const AlignedDoubles &force,
                     AlignedDoubles       &velocity) const;

    const CentralDifference &
    integrator() const
    {
      return time_integrator;
    }

  private:
    /** apply() after internal_forces(): the tractions, then the ties. */
    void
    add_tractions_and_sum_ties(double time, AlignedDoubles &force) const;

    /** compute_step_forces() after apply(): prescribed nodes, friction. */
    void
    apply_loads(unsigned int    step,
                double          time,
                double          time_step,
                AlignedDoubles &displacement,
                AlignedDoubles &velocity,
                AlignedDoubles &force);

    const GrainAssembly         &assembly;
    const InterfaceSet          &interfaces;
    InterfaceLaws::InterfaceLaw &law;
    BoundaryConditions          *loads;
    const MassMatrix            *mass;
    CentralDifference            time_integrator;
    ForceOrder                   force_order      = ForceOrder::one_sweep;
    UpdatePlacement              update_placement = UpdatePlacement::own_pass;
    // The tied platen nodes' pressures (BoundaryConditions::apply_friction).
    AlignedDoubles friction_scratch;
  };
} // namespace GrainFrac

#endif
