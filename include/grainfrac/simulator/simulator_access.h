#ifndef grainfrac_simulator_simulator_access_h
#define grainfrac_simulator_simulator_access_h

#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>

#include <grainfrac/core/dof_layout.h>
#include <grainfrac/grains/elastic_grain_operator.h>
#include <grainfrac/grains/grain_assembly.h>
#include <grainfrac/grains/grain_map.h>
#include <grainfrac/grains/grain_materials.h>
#include <grainfrac/grains/grain_node_ties.h>
#include <grainfrac/interfaces/interface_law.h>
#include <grainfrac/interfaces/interface_set.h>
#include <grainfrac/loading/boundary_conditions.h>
#include <grainfrac/time_integration/stable_time_step.h>

#include <mpi.h>

#include <cstdint>
#include <map>
#include <string>

namespace GrainFrac
{
  class Simulator;

  /**
   * What a postprocessor sees of a run (as ASPECT's SimulatorAccess): the
   * state at the current whole step t_n and the parts of the model, read
   * only. It is the one header a postprocessor needs of the driver; the
   * Simulator's schedules, checkpoints and output files stay its own.
   *
   * The Simulator makes one for each call to the postprocessors; it is
   * valid during that call: keep what you need of it, not the object.
   */
  class SimulatorAccess
  {
  public:
    explicit SimulatorAccess(const Simulator &simulator)
        : simulator(simulator)
    {
    }

    /** The time t_n of the current whole step (s). */
    double
    time() const;

    /** The number n of the current step (0 at the start). */
    unsigned int
    step() const;

    /** The time step dt (s). */
    double
    time_step() const;

    /** Mesh, DoFs, grain map, materials, layout, grain operator, ties. */
    const GrainAssembly &
    assembly() const;

    const DofLayout &
    dof_layout() const;

    const dealii::DoFHandler<3> &
    dof_handler() const;

    const dealii::parallel::distributed::Triangulation<3> &
    mesh() const;

    const ElasticGrainOperator &
    grains() const;

    const GrainMap &
    grain_map() const;

    /** The tied nodes of the grains of many cells. */
    const GrainNodeTies &
    node_ties() const;

    /** Interfaces of the whole specimen (faces between grains). */
    unsigned long long
    n_global_interfaces() const;

    /**
     * Whether interfaces are inserted during the run (Interfaces/Insertion
     * = extrinsic with a law that breaks): interfaces() then gains faces,
     * and Postprocessor::interfaces_changed() follows each insertion.
     */
    bool
    inserts_interfaces() const;

    /**
     * The time (s) of the step at which the face of key @p face_key was
     * inserted; only where inserts_interfaces(), for a face of interfaces().
     */
    double
    insertion_time(std::uint64_t face_key) const;

    const GrainMaterials &
    materials() const;

    const InterfaceSet &
    interfaces() const;

    const InterfaceLaws::InterfaceLaw &
    interface_law() const;

    const BoundaryConditions &
    boundary_conditions() const;

    /** Displacement d_n (m), ghost slots up to date. */
    const AlignedDoubles &
    displacement() const;

    /** Velocity v_n at the whole step (m/s). */
    const AlignedDoubles &
    velocity() const;

    /** Kinetic energy at the whole step, all ranks (J). */
    double
    kinetic_energy() const;

    /**
     * Strain energy of this rank's grains at displacement() (J), summed
     * exactly over the cells: from the step's own force pass when the step
     * knew a history row would follow, else computed here. Either way the
     * same bits.
     */
    ExactSum
    local_grain_strain_energy() const;

    /**
     * The interface law's energies() at displacement() on this rank, from
     * the step's own face pass when it recorded them (as the strain
     * energy), else computed here: the same bits either way.
     */
    std::map<std::string, ExactSum>
    local_interface_energies() const;

    /**
     * The normal force of each interface face of this rank at
     * displacement(), the integral of t.n over the face (N, tension
     * positive), entry batch * simd_width + lane (InterfaceLaw::
     * recorded_normal_forces()): from the step's own face pass when it
     * recorded them, which it does for the postprocessors that say they need
     * them (Postprocessor::needs_interface_normal_forces()), else from the
     * law's point_tractions() for @p selected_batches (all if empty). Empty
     * if the law reports no tractions.
     */
    AlignedDoubles
    interface_normal_forces(const std::vector<bool> &selected_batches) const;

    /** Lumped nodal mass (kg). */
    const AlignedDoubles &
    mass() const;

    /** Energy dissipated by mass damping so far (J, all ranks). Collective. */
    double
    damping_dissipation() const;

    /** The stable-step estimates of the set-up (s). */
    const TimeStepLimits &
    time_step_limits() const;

    /** The communicator of the run's ranks. */
    MPI_Comm
    communicator() const;

    /** The Output directory entry: where the run writes its files. */
    const std::string &
    output_directory() const;

    /** The name of the output format plugin (Output/Format). */
    const std::string &
    output_format() const;

  private:
    const Simulator &simulator;
  };
} // namespace GrainFrac

#endif
