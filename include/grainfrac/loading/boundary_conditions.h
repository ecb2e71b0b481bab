#ifndef grainfrac_loading_boundary_conditions_h
#define grainfrac_loading_boundary_conditions_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

#include <deal.II/grid/tria.h>

#include <grainfrac/checkpoint/checkpoint_archive.h>
#include <grainfrac/core/dof_layout.h>
#include <grainfrac/core/exact_sum.h>
#include <grainfrac/grains/elastic_grain_operator.h>
#include <grainfrac/grains/grain_node_ties.h>
#include <grainfrac/loading/boundary_load.h>

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace GrainFrac
{
  /**
   * The active boundary loads and what it takes to apply and measure them in
   * the explicit update.
   *
   * Kinematic loads set the inverse mass of their components to zero, so the
   * update leaves the prescribed velocity untouched, and write the velocity
   * at each half step. Their reaction is what the node needs beyond the
   * computed force, R = m (v_{n+1/2} - v_{n-1/2}) / dt - f_n. Traction loads
   * add their nodal forces by 2x2 Gauss points on each face. For both, the
   * work W = sum (d_n - d_{n-1}) (F_{n-1} + F_n) / 2 is accumulated per
   * loaded component, which closes the energy balance of the central
   * difference scheme.
   *
   * A component that several loads constrain belongs to the first of them in
   * "Active loads".
   *
   * A kinematic load with a friction coefficient (a platen) prescribes the
   * normal component and acts on the two tangential ones with Coulomb
   * friction: apply_friction() adds the friction force to the nodal force
   * before the update, which either keeps the node at rest or lets it slide
   * against the limit. The friction is a force of the load: its work and
   * its resultant are the load's, so the energy balance counts what it
   * dissipates as (negative) external work.
   *
   * The loads of Pre-stress/Active loads (held loads) come first: the
   * static problem applies them (StaticSolver), and the explicit run holds
   * them at that value, tractions at their full value (no pulse, the
   * expression at t = 0), kinematic loads at zero velocity; the loads of
   * Boundary conditions/Active loads act from t = 0 on.
   *
   * A load of "Active loads" is a registered load, named after it and read
   * from the subsection of its name (`velocity'), or a named instance of
   * one (`top: velocity'), read from the subsection of the instance's name,
   * so that a file can hold two loads of one kind.
   */
  class BoundaryConditions
  {
  public:
    /**
     * The entries of an "Active loads" text; checks their names, naming
     * @p entry in messages.
     */
    static std::vector<PluginInstance>
    active_loads(const std::string &text,
                 const std::string &entry = "Boundary conditions/Active loads");

    /**
     * Declares "Active loads", a subsection per registered load, and one
     * per named instance of @p instances (those of the file to be read).
     */
    static void
    declare_parameters(dealii::ParameterHandler          &prm,
                       const std::vector<PluginInstance> &instances = {});

    /**
     * Reads the loads of "Active loads" and, before them, the held loads
     * @p held (Pre-stress/Active loads), from the subsections of
     * Boundary conditions; a load may not be in both lists.
     */
    void
    parse_parameters(dealii::ParameterHandler          &prm,
                     const std::vector<PluginInstance> &held = {});

    /**
     * Finds the loaded nodes; checks that the boundary ids exist. A tied
     * node (@p ties) is prescribed on all its copies if it is on one, so
     * that its copies keep moving as one.
     */
    void
    setup(const DofLayout                &layout,
          const ElasticGrainOperator     &grains,
          const GrainNodeTies            &ties,
          const dealii::Triangulation<3> &mesh,
          const AlignedDoubles           &initial_velocity);

    // --- the static problem of Pre-stress ----------------------------------

    /**
     * The owned components the held kinematic loads prescribe, as layout
     * offsets, and the static displacement of each (m).
     */
    std::vector<std::pair<std::size_t, double>>
    held_displacements() const;

    /** Adds the nodal forces of the held tractions to @p force (N). */
    void
    add_held_tractions(AlignedDoubles &force) const;

    /**
     * The force each held kinematic load exerts at equilibrium, the sum of
     * -@p force over its components (@p force the nodal force without the
     * reactions), summed exactly over the ranks; zero for the other loads.
     * Collective.
     */
    std::vector<dealii::Tensor<1, 3>>
    held_reactions(const AlignedDoubles &force, MPI_Comm communicator) const;

    /**
     * Starts the accounts of work from @p displacement (the static
     * solution), so that the work the loads did to reach it is not counted
     * as work of the first step.
     */
    void
    start_from(const AlignedDoubles &displacement);

    /** Zeroes the inverse mass of every prescribed component. */
    void
    constrain_inverse_mass(AlignedDoubles &inverse_mass) const;

    /** Adds the traction forces at @p time to @p force. */
    void
    add_tractions(double time, AlignedDoubles &force);

    /**
     * Writes the prescribed velocities at @p half_step_time into @p velocity,
     * then records reactions and work from @p force (the complete nodal
     * force at the current step), @p displacement (at the current step) and
     * the velocity step @p velocity_time_step.
     */
    void
    advance(double                half_step_time,
            double                velocity_time_step,
            const AlignedDoubles &force,
            const AlignedDoubles &displacement,
            AlignedDoubles       &velocity);

    /** Whether an active load has friction on its free components. */
    bool
    has_friction() const;

    /**
     * Adds to @p force the Coulomb friction of the platens on the free
     * components of their nodes, after advance() has found this step's
     * reactions, and records its work. A node sticks if the force that
     * keeps it at rest in the coming update v+ = @p keep v- + @p kick M^-1 f
     * (CentralDifference::update_factors()), with @p inverse_mass, is
     * within the coefficient times the
     * normal pressure force; otherwise it slides against that limit. A
     * tied node's pressure is its group's (summed in @p scratch, a layout
     * vector); its copies then get the same friction, as they get the same
     * force. Collective when @p ties are active.
     */
    void
    apply_friction(double                keep,
                   double                kick,
                   const AlignedDoubles &inverse_mass,
                   const GrainNodeTies  &ties,
                   const AlignedDoubles &velocity,
                   const AlignedDoubles &displacement,
                   AlignedDoubles       &force,
                   AlignedDoubles       &scratch);

    /**
     * Restores the prescribed components after an update that scaled them
     * (mass-proportional damping): v back to its prescribed value, d moved
     * by the difference times @p time_step.
     */
    void
    restore_prescribed(double          time_step,
                       AlignedDoubles &displacement,
                       AlignedDoubles &velocity) const;

    /**
     * restore_prescribed() on the components of the owned batches
     * [first_batch, end_batch) only: the explicit step with the update in
     * the sweep restores each range of cells just after its update.
     */
    void
    restore_prescribed(double          time_step,
                       AlignedDoubles &displacement,
                       AlignedDoubles &velocity,
                       unsigned int    first_batch,
                       unsigned int    end_batch) const;

    /**
     * Writes into @p velocity the prescribed components at the whole step:
     * v_0 at the first step, else the mean of the two half-step values.
     */
    void
    prescribed_velocity_at_step(bool            first_step,
                                AlignedDoubles &velocity) const;

    /**
     * Work done by all loads so far on this rank's nodes (J), summed exactly
     * over every node's step increments; sum_over_ranks() gives the total,
     * the same on any partition.
     */
    ExactSum
    local_external_work() const;

    /**
     * The work of each load on this rank's nodes (J), in the order of
     * load_names(): the loads' works can cancel in their sum (a held
     * tension on an end that a pulse pushes in), their magnitudes do not.
     */
    std::vector<ExactSum>
    local_work_by_load() const;

    /** Names of the active loads, in order. */
    std::vector<std::string>
    load_names() const;

    /** The boundary ids that active load @p load acts on. */
    const std::set<dealii::types::boundary_id> &
    boundary_ids(const unsigned int load) const
    {
      return loads[load].plugin->boundary_ids();
    }

    /**
     * Resultant force of each load over all its nodes (N), summed exactly
     * (ExactSum): the same on any partition. Collective.
     */
    std::vector<dealii::Tensor<1, 3>>
    resultant_forces(MPI_Comm communicator) const;

    /**
     * The mass-weighted mean of @p displacement (m) over each load's nodes,
     * per component it prescribes or resists by friction (zero for the
     * others), summed exactly. Collective.
     */
    std::vector<dealii::Tensor<1, 3>>
    mean_displacements(const AlignedDoubles &displacement,
                       MPI_Comm              communicator) const;

    /**
     * The loads' history, saved into a checkpoint or restored from it (after
     * setup() on restart): per loaded node the last step's velocity,
     * displacement and forces (the fields of LoadedDof that
     * serialize_dof() names), the work per rank, and each plugin's saved
     * state.
     */
    void
    serialize(CheckpointArchive &archive, const DofLayout &layout);

  private:
    struct LoadedDof
    {
      std::size_t      offset;
      unsigned int     component;
      dealii::Point<3> position;
      double           mass;
      double           spatial_value     = 0; // velocity for kinematic loads
      double           previous_velocity = 0;
      double           velocity_before   = 0; // v_{n-1/2}, or v_0
      double           previous_displacement = 0;
      double           previous_force        = 0;
      double           force                 = 0;
      // A free component that the load's friction acts on; its force is
      // the friction on this copy of the node.
      bool frictional = false;
    };

    /** A node of a load with friction: its prescribed normal component and
     * the free ones friction acts on, as indices into the load's dofs. */
    struct FrictionNode
    {
      unsigned int                normal;
      std::array<unsigned int, 2> tangential;
      unsigned int                n_tangential;
      double                      outward_sign; // of the normal component
    };

    struct TractionPoint
    {
      std::array<unsigned int, 4> node; // index of the node's x dof in dofs
      std::array<double, 4>       weight;
      dealii::Point<3>            position;
      dealii::Tensor<1, 3>        outward_normal;
      dealii::Tensor<1, 3>        spatial_traction;
    };

    struct ActiveLoad
    {
      std::unique_ptr<BoundaryLoads::BoundaryLoad> plugin;
      bool                                         held = false;
      std::vector<LoadedDof>                       dofs;
      std::vector<TractionPoint>                   points;
      std::vector<FrictionNode>                    friction_nodes;
      ExactSum                                     work; // J, this rank
    };

    using NodeKey = std::pair<unsigned int, unsigned int>; // slot, node
    /** Per node of a kinematic load, the components it prescribes. */
    using ConstrainedNodes = std::map<NodeKey, std::array<bool, 3>>;
    /** Per node of a load with friction, the sign of the outward normal. */
    using OutwardSigns = std::map<NodeKey, double>;

    /** Refuses a load on a boundary id that no face of the mesh has. */
    void
    check_boundary_ids(const dealii::Triangulation<3> &mesh) const;

    /**
     * The faces of @p load: a kinematic load marks the components of their
     * nodes (ghost cells included, for the tied copies), a traction load
     * gets their nodes as dofs and their integration points.
     */
    static void
    collect_load_faces(ActiveLoad                 &load,
                       const DofLayout            &layout,
                       const ElasticGrainOperator &grains,
                       ConstrainedNodes           &constrained,
                       OutwardSigns               &outward_sign);

    /** Every copy of a tied node is prescribed as the others are. */
    static void
    spread_over_ties(const GrainNodeTies &ties,
                     ConstrainedNodes    &constrained,
                     OutwardSigns        &outward_sign);

    /**
     * The owned prescribed components of a kinematic load as its dofs,
     * unless an earlier load has @p taken them.
     */
    static void
    add_prescribed_dofs(ActiveLoad                 &load,
                        const ConstrainedNodes     &constrained,
                        const DofLayout            &layout,
                        const ElasticGrainOperator &grains,
                        const AlignedDoubles       &initial_velocity,
                        std::vector<bool>          &taken);

    /**
     * The free components that friction acts on, at the nodes a load with
     * friction prescribes in exactly one component, once every load has
     * taken its prescribed ones.
     */
    void
    add_friction_dofs(const std::vector<ConstrainedNodes> &constrained_by_load,
                      const std::vector<OutwardSigns>     &outward_sign_by_load,
                      const std::vector<bool>             &taken,
                      const DofLayout                     &layout,
                      const ElasticGrainOperator          &grains,
                      const AlignedDoubles                &initial_velocity);

    /** Doubles per loaded dof in a checkpoint: what serialize_dof() moves. */
    static constexpr unsigned int saved_values_per_dof = 5;

    /**
     * Moves the history of @p dof between its checkpoint record @p saved
     * (saved_values_per_dof doubles) and the run. A load with more per-node
     * state adds its field to LoadedDof and here, and raises the count.
     */
    static void
    serialize_dof(const CheckpointArchive &archive,
                  double                  *saved,
                  LoadedDof               &dof);

    /**
     * The cell keys of the cells that @p load touches, in the order of its
     * records in a checkpoint, and the record of each cell's slot.
     */
    static std::vector<std::uint64_t>
    loaded_cells(const ActiveLoad                    &load,
                 const DofLayout                     &layout,
                 std::map<unsigned int, std::size_t> &record_of_slot);

    std::vector<ActiveLoad> loads;
    // The components restore_prescribed() restores, (offset, load, dof)
    // sorted by offset, in the order of the loads for one offset.
    struct RestoredDof
    {
      std::size_t  offset;
      unsigned int load;
      unsigned int dof;
    };
    std::vector<RestoredDof> restored_dofs;

    /** restore_prescribed() of the components [begin, end). */
    void
    restore(double                                   time_step,
            AlignedDoubles                          &displacement,
            AlignedDoubles                          &velocity,
            std::vector<RestoredDof>::const_iterator begin,
            std::vector<RestoredDof>::const_iterator end) const;
  };
} // namespace GrainFrac

#endif
