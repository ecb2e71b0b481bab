#ifndef grainfrac_simulator_simulator_h
#define grainfrac_simulator_simulator_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/parameter_handler.h>

#include <grainfrac/checkpoint/checkpoint_archive.h>
#include <grainfrac/core/dof_layout.h>
#include <grainfrac/core/exact_sum.h>
#include <grainfrac/geometry/geometry_model.h>
#include <grainfrac/grains/elastic_grain_operator.h>
#include <grainfrac/grains/grain_assembly.h>
#include <grainfrac/grains/grain_map.h>
#include <grainfrac/grains/grain_materials.h>
#include <grainfrac/grains/grain_node_ties.h>
#include <grainfrac/interfaces/extrinsic_insertion.h>
#include <grainfrac/interfaces/interface_law.h>
#include <grainfrac/interfaces/interface_set.h>
#include <grainfrac/loading/boundary_conditions.h>
#include <grainfrac/output/history_file.h>
#include <grainfrac/output/summary_values.h>
#include <grainfrac/postprocess/manager.h>
#include <grainfrac/simulator/periodic_schedule.h>
#include <grainfrac/simulator/run_parameters.h>
#include <grainfrac/simulator/wall_clock_schedule.h>
#include <grainfrac/statics/static_solver.h>
#include <grainfrac/time_integration/central_difference.h>
#include <grainfrac/time_integration/explicit_operator.h>
#include <grainfrac/time_integration/mass_matrix.h>
#include <grainfrac/time_integration/stable_time_step.h>

#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace GrainFrac
{
  /**
   * One GrainFrac run: builds the grain assembly from the parameters, finds
   * a stable time step, and integrates the equations of motion
   *
   *   M a = f_grains(d) + f_interfaces(d) + f_loads(t)
   *
   * with the central difference scheme, writing ParaView output, a history
   * table and a summary.
   *
   * The grains are a GrainAssembly, the step an ExplicitOperator with the
   * run's MassMatrix; the Simulator keeps the run: its input, its state and
   * its schedules. Postprocessors see the state at whole steps t_n through
   * a SimulatorAccess (simulator_access.h).
   */
  class Simulator
  {
  public:
    /** The named plugin instances of a parameter file, read ahead. */
    struct NamedInstances
    {
      std::vector<PluginInstance> loads;          // Active loads
      std::vector<PluginInstance> postprocessors; // List of postprocessors
    };

    /**
     * Declares every parameter, those of all registered plugins included,
     * and the subsections of the named instances of the file to be read.
     */
    static void
    declare_parameters(dealii::ParameterHandler &prm,
                       const NamedInstances     &instances = {});

    /** Reads and checks the parameters; throws InputError naming an entry. */
    Simulator(dealii::ParameterHandler &prm, MPI_Comm communicator);

    /** How run() starts. */
    enum class Start
    {
      fresh,          // from the initial conditions, output written anew
      from_checkpoint // from the newest complete checkpoint in the output
                      // directory (grainfrac --resume)
    };

    /**
     * Sets up the run, writes parameters.prm (given as text), and runs.
     * With Start::from_checkpoint the run continues the one that wrote the
     * newest checkpoint; @p used_parameters must then equal that run's
     * parameters but for the End time, the Maximum number of steps and the
     * Checkpointing and Progress entries.
     */
    void
    run(const std::string &used_parameters, Start start = Start::fresh);

  private:
    /** The postprocessors' view of the run. */
    friend class SimulatorAccess;

    /**
     * Builds the run from its parameters: mesh, grains, interfaces, fields,
     * loads, mass, the explicit operator and the time step.
     */
    void
    setup();
    /** The coarse mesh of the geometry, checked for memory, and refined. */
    void
    create_mesh();
    /** v_(-1/2) from Initial conditions/Velocity, checked to be finite. */
    void
    set_initial_velocity();
    /** The time step: fixed or scaled stable, checked. */
    void
    choose_time_step();
    /** The set-up's summary lines: sizes, grain structure, steps, times. */
    void
    report_setup();
    /** The folder of the checkpoints, below the output directory. */
    std::string
    checkpoint_directory() const;
    /** What a restarted run continues of the output it had written. */
    struct ContinuedOutput
    {
      std::size_t history_rows = 0; // 0: a fresh run
    };
    /** Creates the output folder and files; continues them on restart. */
    void
    open_output(const std::string     &used_parameters,
                const ContinuedOutput &continued);
    /**
     * Checks the grain structure against the other input: a material for
     * every material id, initial cracks only on grain boundaries.
     */
    void
    check_grain_structure() const;
    /**
     * The static equilibrium under the held loads (Pre-stress), written
     * into d; the run starts from it.
     */
    void
    solve_pre_stress();
    /** The forces and loads of the current step (the first). */
    void
    compute_step_forces();
    /** What the force passes of the current step are asked to record. */
    struct StepRecords
    {
      bool energies      = false;
      bool normal_forces = false;
    };
    /** Asks the law for the records the step's history row will read. */
    StepRecords
    request_step_records();
    /** Marks the records of @p records as those of the current step. */
    void
    keep_step_records(StepRecords records);
    /** Stability check and history row of the step (as scheduled). */
    void
    postprocess_step();
    /** Whether the step writes output (Output/Solution interval). */
    bool
    output_due() const;
    /** The postprocessors' output of the step (as scheduled). */
    void
    write_output();
    /** The progress line (as scheduled, and at the last step). */
    void
    report_progress();
    /** summary.json and the closing line of the run. */
    void
    finish_run(std::chrono::steady_clock::time_point wall_start,
               unsigned int                          first_step);
    /**
     * The central difference update to the next step and that step's
     * forces and loads, in one sweep (ExplicitOperator::
     * advance_and_compute_forces()).
     */
    void
    advance_one_step();

    /**
     * Extrinsic insertion at d_n, between the update and the forces of a
     * step: inserts the faces whose traction reached the law's onset,
     * unties their nodes, and rebuilds the interface set with them.
     * Collective.
     */
    void
    insert_interfaces();
    bool
    is_last_step() const;

    /** This rank's grain strain energy at d (SimulatorAccess). */
    ExactSum
    local_strain_energy() const;

    /** This rank's interface energies at d (SimulatorAccess). */
    std::map<std::string, ExactSum>
    local_interface_energies() const;

    /** This rank's interfaces' normal forces at d (SimulatorAccess). */
    AlignedDoubles
    interface_normal_forces(const std::vector<bool> &selected_batches) const;
    /**
     * Writes a checkpoint if one is due (step count, wall time, or a stop
     * signal on any rank); after a signal, stops the run. Collective; the
     * ranks compare their signals and clocks only at stability-check steps,
     * which reduce over the ranks anyway.
     */
    void
    checkpoint_if_due();
    /**
     * The state of the run at the current step, for a checkpoint: saved
     * into @p archive or restored from it by the same code. Returns what of
     * the output a restored run continues.
     */
    ContinuedOutput
    serialize(CheckpointArchive &archive);
    /** Writes the state of the current step; returns the file name. */
    std::string
    write_checkpoint();
    /**
     * Restores the state of the newest complete checkpoint after setup();
     * returns what of the output it continues.
     */
    ContinuedOutput
    restore_checkpoint(const std::string &used_parameters);
    /** Kinetic energy (J) and largest nodal speed (m/s) of @p velocity. */
    std::pair<double, double>
    kinetic_energy_and_speed(const AlignedDoubles &velocity) const;
    /**
     * The elastic energy the grains and interfaces (contact included) hold
     * at the start (J): the static strain energy of a pre-stressed start,
     * which a crack can turn into kinetic energy without any work of the
     * loads. Collective.
     */
    double
    stored_elastic_energy() const;
    void
    check_stability(double kinetic_energy, double max_speed) const;
    /**
     * Where the loop's time went (collective): each phase (the step, the
     * checks, the history rows, every postprocessor, the checkpoints, the
     * progress line, the rest) in ns per cell-step, the slowest rank's.
     */
    std::vector<std::pair<std::string, double>>
    loop_phases(double loop_time, unsigned int steps_run) const;
    void
    write_summary(
      double                                             wall_time,
      double                                             seconds_per_step,
      double                                             step_seconds,
      const std::vector<std::pair<std::string, double>> &phases) const;

    /** The model the parameters describe, beyond the run parameters. */
    struct Model
    {
      std::unique_ptr<Geometry::GeometryModel> geometry;
      unsigned int                             global_refinements = 0;
      GrainMaterials                           materials;
      GrainMap::Parameters                     grain_parameters;
      InterfaceSet::StiffnessParameters        stiffness_parameters;
      InterfaceProperties::Parameters          interface_properties;
      StaticSolver::Parameters                 pre_stress;
      std::string                              initial_velocity_expression;
      /** Interfaces/Insertion = extrinsic: the specimen starts continuous. */
      bool extrinsic = false;
      /** Steps between two checks of the insertion criterion. */
      unsigned int insertion_check_interval = 1;
    };

    /**
     * What the run has reached at the current step: the state a checkpoint
     * holds, and the references its stability check compares with.
     */
    struct StepState
    {
      AlignedDoubles d, v, f;          // d_n (m), v_(n-1/2) (m/s), f_n (N)
      AlignedDoubles velocity_at_step; // v_n (m/s)
      double         dt   = 0;         // s
      double         time = 0;         // t_n (s)
      unsigned int   step = 0;         // n
      ExactSum       local_damping; // J dissipated by mass damping, this rank
      double         kinetic_energy   = 0; // at t_n, all ranks (J)
      double         reference_energy = 0; // J; see check_stability()
      double         max_wave_speed   = 0; // m/s; see check_stability()
      // The strain energy of this rank's grains at d, from the force pass
      // of step strain_energy_step (compute_step_forces()).
      ExactSum     step_strain_energy;
      unsigned int strain_energy_step = invalid_step;
      // The step whose force pass recorded the interfaces' normal forces
      // (InterfaceLaw::recorded_normal_forces()).
      unsigned int                  normal_force_step = invalid_step;
      static constexpr unsigned int invalid_step =
        static_cast<unsigned int>(-1);
    };

    /** The periodic actions, each scheduled by its own object. */
    struct Schedules
    {
      PeriodicSchedule  history;
      PeriodicSchedule  output;
      WallClockSchedule progress;
      WallClockSchedule checkpoint_clock;
      unsigned int      last_checkpoint_step = 0;
    };

    /** Where the wall time went. */
    struct WallTimes
    {
      std::chrono::steady_clock::time_point loop_start;
      /** Wall time (s) this rank spent in the steps (update and forces). */
      double step_time = 0;
      /**
       * Wall time (s) this rank spent in the rest of the loop: the velocity
       * at the step with its stability check, the history rows (beside the
       * postprocessors' own time, which the manager keeps), the checkpoints
       * and the progress line.
       */
      double check_time = 0;
      /**
       * Wall time (s) of extrinsic insertion (the criterion, the ties, the
       * rebuilt interfaces), taken out of step_time.
       */
      double insertion_time  = 0;
      double history_time    = 0;
      double checkpoint_time = 0;
      double progress_time   = 0;
      /** Wall time (s) of each phase of setup(), the slowest rank's. */
      std::vector<std::pair<std::string, double>> setup_phases;
    };

    /** What the static solve of this run found, if it ran one. */
    struct PreStressResult
    {
      bool                 solved = false;
      StaticSolver::Report report;
      /** Smallest and largest cell stress of the static solution (Pa). */
      dealii::SymmetricTensor<2, 3> minimum, maximum;
    };

    /** What the run writes beside the postprocessors' output. */
    struct RunOutput
    {
      std::unique_ptr<HistoryFile> history;
      SummaryValues                summary_values;
      /**
       * What the run warns of, printed and in summary.json's "warnings": a
       * grain structure coarser than the user guide advises, results the
       * postprocessors had not reached at the end.
       */
      std::vector<std::string> warnings;
    };

    MPI_Comm                   mpi_communicator;
    dealii::ConditionalOStream pcout;
    RunParameters              parameters;
    std::string parameters_text; // the used parameters, as in parameters.prm
    Model       model;

    GrainAssembly      grain_assembly;
    InterfaceSet       interface_set;
    unsigned long long interface_count = 0;
    // Extrinsic insertion: the faces that start tied and could be inserted.
    unsigned long long candidate_count = 0;
    // Extrinsic insertion with a law that breaks: faces are inserted.
    bool                                         inserting = false;
    ExtrinsicInsertion                           insertion;
    std::unique_ptr<InterfaceLaws::InterfaceLaw> law;
    BoundaryConditions                           loads;
    MassMatrix                                   mass_operator;
    std::unique_ptr<ExplicitOperator>            explicit_operator;
    CentralDifference                            integrator;
    TimeStepLimits                               limits;
    Postprocessors::Manager                      postprocessors;

    StepState       state;
    Schedules       schedules;
    WallTimes       timing;
    PreStressResult pre_stress_result;
    RunOutput       run_output;
  };
} // namespace GrainFrac

#endif
