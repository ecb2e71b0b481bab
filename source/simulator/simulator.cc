#include <deal.II/base/function_parser.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <grainfrac/checkpoint/stop_signal.h>
#include <grainfrac/core/error.h>
#include <grainfrac/core/expression.h>
#include <grainfrac/core/input_files.h>
#include <grainfrac/core/wall_time.h>
#include <grainfrac/output/output_writer.h>
#include <grainfrac/output/run_summary.h>
#include <grainfrac/simulator/simulator.h>
#include <grainfrac/simulator/simulator_access.h>
#include <grainfrac/statics/pre_stress_report.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <unordered_map>

namespace GrainFrac
{
  void
  Simulator::declare_parameters(dealii::ParameterHandler &prm,
                                const NamedInstances     &instances)
  {
    Geometry::Registry::instance().check_unique_names("geometry");
    BoundaryLoads::Registry::instance().check_unique_names("boundary load");
    InterfaceLaws::Registry::instance().check_unique_names("interface law");
    Postprocessors::Registry::instance().check_unique_names("postprocessor");
    OutputFormats::Registry::instance().check_unique_names("output format");

    RunParameters::declare_parameters(prm);

    prm.enter_subsection("Initial conditions");
    prm.declare_entry(
      "Velocity",
      "0; 0; 0",
      dealii::Patterns::Anything(),
      "Initial velocity (m/s): three muparser expressions in x, "
      "y, z (m) separated by `;'.");
    prm.leave_subsection();

    prm.enter_subsection("Geometry");
    prm.declare_entry("Model",
                      "box",
                      dealii::Patterns::Selection(
                        Geometry::Registry::instance().pattern_string()),
                      "The geometry model of the specimen." +
                        Geometry::Registry::instance().documentation());
    prm.declare_entry("Global refinements",
                      "0",
                      dealii::Patterns::Integer(0, 10),
                      "Times every coarse cell is split into 8 (dimensionless; "
                      "with Grains/Grain model = cells each cell is a grain).");
    Geometry::Registry::instance().declare_all_parameters(prm);
    prm.leave_subsection();

    GrainMaterials::declare_parameters(prm);
    GrainMap::Parameters::declare_parameters(prm);

    prm.enter_subsection("Interfaces");
    prm.declare_entry("Law",
                      "linear elastic",
                      dealii::Patterns::Selection(
                        InterfaceLaws::Registry::instance().pattern_string()),
                      "The traction-separation law of the cohesive interfaces "
                      "on every face between two grains." +
                        InterfaceLaws::Registry::instance().documentation());
    prm.declare_entry(
      "Insertion",
      "intrinsic",
      dealii::Patterns::Selection("intrinsic|extrinsic"),
      "How the interfaces come to be (no unit). intrinsic: every face "
      "between two grains carries an interface from the start, with its "
      "initial stiffness (the paper's model). extrinsic: the specimen starts "
      "as one continuous body, the nodes of every face tied as inside a "
      "grain of many cells, with no interface compliance; a face is "
      "inserted (its nodes untied, an interface of the law's extrinsic "
      "branch put on it, starting at the traction it carried) once the "
      "traction from its two cells' mean stress reaches the law's onset. "
      "With Law = linear elastic nothing is inserted. doc/method.md, "
      "\"Extrinsic insertion\".");
    prm.declare_entry(
      "Insertion check interval",
      "1",
      dealii::Patterns::Integer(1),
      "Extrinsic insertion: steps between two checks of the criterion "
      "(steps). Each check costs about a grain pass; a face can then be "
      "inserted up to this many steps late, with a traction that overshot "
      "its strength (doc/method.md, \"Extrinsic insertion\").");
    InterfaceSet::StiffnessParameters::declare_parameters(prm);
    InterfaceProperties::Parameters::declare_parameters(prm);
    InterfaceLaws::Registry::instance().declare_all_parameters(prm);
    prm.leave_subsection();

    BoundaryConditions::declare_parameters(prm, instances.loads);
    StaticSolver::Parameters::declare_parameters(prm);
    Postprocessors::Manager::declare_parameters(prm, instances.postprocessors);
  }

  Simulator::Simulator(dealii::ParameterHandler &prm, MPI_Comm communicator)
      : mpi_communicator(communicator)
      , pcout(std::cout,
              dealii::Utilities::MPI::this_mpi_process(communicator) == 0)
      , grain_assembly(communicator)
  {
    parameters.parse_parameters(prm);
    integrator =
      CentralDifference(parameters.time_stepping.mass_damping_coefficient);
    const auto &output = parameters.output;
    schedules.history =
      PeriodicSchedule(output.history_interval,
                       PeriodicSchedule::AtZeroInterval::every_step);
    schedules.output =
      PeriodicSchedule(output.solution_interval,
                       PeriodicSchedule::AtZeroInterval::first_step_only);
    schedules.progress = WallClockSchedule(output.progress_interval, false);
    schedules.checkpoint_clock =
      WallClockSchedule(parameters.checkpointing.wall_time_interval, true);

    prm.enter_subsection("Initial conditions");
    model.initial_velocity_expression = prm.get("Velocity");
    prm.leave_subsection();

    prm.enter_subsection("Geometry");
    const std::string geometry_model = prm.get("Model");
    model.global_refinements         = prm.get_integer("Global refinements");
    model.geometry =
      Geometry::Registry::instance().create_and_parse(geometry_model,
                                                      "geometry model",
                                                      prm);
    prm.leave_subsection();

    model.materials.parse_parameters(prm);
    model.grain_parameters.parse_parameters(prm);
    require(model.grain_parameters.phase_fractions.empty() ||
              model.materials.n_materials() == 1 ||
              model.grain_parameters.phase_fractions.size() <=
                model.materials.n_materials(),
            "Grains/Phase volume fractions makes " +
              std::to_string(model.grain_parameters.phase_fractions.size()) +
              " phases, but Grains/Young's modulus, Poisson's ratio and "
              "Density give " +
              std::to_string(model.materials.n_materials()) +
              " materials: give one value per phase.");

    prm.enter_subsection("Interfaces");
    const std::string law_name = prm.get("Law");
    model.extrinsic            = prm.get("Insertion") == "extrinsic";
    model.insertion_check_interval =
      prm.get_integer("Insertion check interval");
    model.stiffness_parameters.parse_parameters(prm);
    model.interface_properties.parse_parameters(prm);
    law = InterfaceLaws::Registry::instance().create_and_parse(law_name,
                                                               "interface law",
                                                               prm);
    prm.leave_subsection();
    // A law that breaks gets its faces inserted; the linear law leaves the
    // body intact (a continuum without interface compliance).
    inserting = model.extrinsic && law->has_damage();
    if (inserting)
      {
        law->enable_extrinsic_insertion();
        require(model.interface_properties.initial_crack_boxes.empty() &&
                  model.interface_properties.initial_crack_fraction == 0,
                "Interfaces/Insertion = extrinsic with Interfaces/Initial "
                "cracks or Initial crack fraction: initial cracks would be "
                "faces inserted broken at the start, which this version does "
                "not do. Remove them, or use Insertion = intrinsic.");
        require(!parameters.checkpointing.periodic(),
                "Checkpointing with Interfaces/Insertion = extrinsic: a "
                "checkpoint does not hold the inserted faces yet. Set "
                "Checkpointing/Steps between checkpoints and Wall time "
                "between checkpoints to 0, or use Insertion = intrinsic.");
      }

    model.pre_stress.parse_parameters(prm);
    // The static problem treats every interface as intact and elastic.
    require(!model.pre_stress.enabled ||
              (model.interface_properties.initial_crack_boxes.empty() &&
               model.interface_properties.initial_crack_fraction == 0),
            "Pre-stress/Enabled = true with Interfaces/Initial cracks or "
            "Initial crack fraction: the "
            "static problem holds every interface intact, and cracked faces "
            "(contact and friction only) are not in it yet. Remove the "
            "initial cracks or the pre-stress.");
    loads.parse_parameters(
      prm,
      model.pre_stress.enabled
        ? BoundaryConditions::active_loads(model.pre_stress.active_loads,
                                           "Pre-stress/Active loads")
        : std::vector<PluginInstance>());

    postprocessors.parse_parameters(prm, parameters.output);
  }

  namespace
  {
    /**
     * Memory a grain costs (bytes), mesh, DoF handler, nodal arrays,
     * interfaces and cohesive state together: the peak resident size per
     * cell of a 10^6-grain cohesive run, measured (doc/benchmark.md), with a
     * margin.
     */
    constexpr double bytes_per_grain_estimate = 12e3;

    /** MemAvailable of /proc/meminfo (bytes); 0 if unknown. */
    double
    available_memory()
    {
      std::ifstream meminfo("/proc/meminfo");
      std::string   name;
      double        kilobytes = 0;
      while (meminfo >> name)
        {
          if (name == "MemAvailable:" && meminfo >> kilobytes)
            return 1024. * kilobytes;
          meminfo.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
        }
      return 0;
    }

    /**
     * Refuses a mesh that would not fit into the memory of the machines
     * before it is refined: the estimated share of this node (its ranks'
     * part of the cells) against what the node has available.
     */
    void
    check_memory(const double       coarse_cells,
                 const unsigned int refinements,
                 MPI_Comm           communicator)
    {
      const double cells = coarse_cells * std::pow(8., refinements);
      MPI_Comm     node;
      MPI_Comm_split_type(
        communicator, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
      const double ranks_here = dealii::Utilities::MPI::n_mpi_processes(node);
      MPI_Comm_free(&node);
      const double needed =
        bytes_per_grain_estimate * cells * ranks_here /
        dealii::Utilities::MPI::n_mpi_processes(communicator);
      const double available =
        dealii::Utilities::MPI::min(available_memory(), communicator);
      std::ostringstream message;
      message << std::setprecision(3)
              << "Geometry/Global refinements = " << refinements << " makes "
              << cells << " grains, which need an estimated "
              << needed / (1 << 30) << " GiB on this machine; it has "
              << available / (1 << 30)
              << " GiB available. Lower Global refinements (or the cells "
                 "of the geometry), or run on more machines.";
      require(available <= 0 || needed <= available, message.str());
    }
  } // namespace

  void
  Simulator::setup()
  {
    // Wall time of each phase of the set-up, for the report below.
    timing.setup_phases.clear();
    auto       phase_start = std::chrono::steady_clock::now();
    const auto end_phase   = [&](const char *name) {
      const auto now = std::chrono::steady_clock::now();
      timing.setup_phases.emplace_back(
        name, std::chrono::duration<double>(now - phase_start).count());
      phase_start = now;
    };
    create_mesh();
    end_phase("mesh");

    grain_assembly.build_grain_structure(model.grain_parameters);
    check_grain_structure();
    end_phase("grain structure");

    // Extrinsic insertion starts from one continuous body: every face tied.
    grain_assembly.distribute(model.materials,
                              true,
                              model.extrinsic ? GrainNodeTies::Scope::specimen
                                              : GrainNodeTies::Scope::grains);
    const auto &layout = grain_assembly.layout();
    end_phase("layout and grains");
    const auto count_interfaces = [this](const InterfaceSet &set) {
      unsigned long long counted = 0;
      for (unsigned int b = 0; b < set.n_batches(); ++b)
        for (unsigned int l = 0; l < simd_width; ++l)
          counted += set.count_weight(b)[l] > 0 ? 1 : 0;
      return dealii::Utilities::MPI::sum(counted, mpi_communicator);
    };
    // Extrinsic: the faces that could become interfaces, counted and with
    // the stable step their stiffness would need once inserted; the run's
    // set holds the inserted ones (none at the start).
    double candidate_step_limit = std::numeric_limits<double>::max();
    if (model.extrinsic)
      {
        insertion.reinit(grain_assembly,
                         model.stiffness_parameters,
                         model.interface_properties);
        candidate_count      = count_interfaces(insertion.candidates());
        candidate_step_limit = dealii::Utilities::MPI::min(
          insertion.candidates().local_time_step_limit(), mpi_communicator);
      }
    interface_set.reinit(layout,
                         grain_assembly.grains(),
                         grain_assembly.materials(),
                         grain_assembly.grain_map(),
                         model.stiffness_parameters,
                         model.interface_properties,
                         model.extrinsic
                           ? InterfaceSet::FaceFilter(
                               [](const std::uint64_t) { return false; })
                           : InterfaceSet::FaceFilter());
    law->initialize(interface_set);
    interface_count = count_interfaces(interface_set);
    end_phase("interfaces");

    state.d                = layout.make_vector();
    state.v                = layout.make_vector();
    state.f                = layout.make_vector();
    state.velocity_at_step = layout.make_vector();
    set_initial_velocity();
    loads.setup(layout,
                grain_assembly.grains(),
                grain_assembly.ties(),
                grain_assembly.mesh(),
                state.v);
    mass_operator.reinit(grain_assembly,
                         &loads,
                         parameters.time_stepping.consistent_mass_fraction);
    explicit_operator = std::make_unique<ExplicitOperator>(
      grain_assembly, interface_set, *law, &loads, &mass_operator, integrator);
    if (parameters.time_stepping.step_order == "three passes")
      explicit_operator->set_force_order(
        ExplicitOperator::ForceOrder::three_passes);
    if (parameters.time_stepping.step_order == "update in the sweep")
      explicit_operator->set_update_placement(
        ExplicitOperator::UpdatePlacement::in_sweep);

    double local_speed = 0;
    for (unsigned int m = 0; m < model.materials.n_materials(); ++m)
      local_speed =
        std::max(local_speed, model.materials.material(m).p_wave_speed());
    state.max_wave_speed =
      local_speed *
      std::sqrt(dealii::Utilities::MPI::max(
        grain_assembly.grains().largest_modulus_factor(), mpi_communicator));
    end_phase("fields and loads");

    limits =
      estimate_stable_time_step(layout,
                                grain_assembly.grains(),
                                interface_set,
                                grain_assembly.ties(),
                                mass_operator.blended(),
                                mpi_communicator,
                                parameters.time_stepping.power_iterations);
    if (model.extrinsic)
      limits.candidate_interface = candidate_step_limit;
    if (inserting)
      {
        // Once faces are inserted they can close, and their contact penalty
        // and unloading stiffness are those of intrinsic interfaces: the
        // step must also be stable with every candidate face inserted, the
        // cells joined only inside grains of many cells.
        GrainNodeTies grain_ties;
        grain_ties.reinit(layout, grain_assembly.grain_map());
        limits.inserted_eigenvalue_step =
          estimate_stable_time_step(layout,
                                    grain_assembly.grains(),
                                    insertion.candidates(),
                                    grain_ties,
                                    mass_operator.blended(),
                                    mpi_communicator,
                                    parameters.time_stepping.power_iterations)
            .eigenvalue_step;
      }
    end_phase("stable step");
    choose_time_step();
    report_setup();
  }

  void
  Simulator::create_mesh()
  {
    {
      dealii::Triangulation<3> coarse_mesh;
      model.geometry->create_coarse_mesh(coarse_mesh);
      require(coarse_mesh.n_active_cells() > 0, "Geometry: the mesh is empty.");
      check_memory(coarse_mesh.n_active_cells(),
                   model.global_refinements,
                   mpi_communicator);
      grain_assembly.mesh().copy_triangulation(coarse_mesh);
    }
    model.geometry->attach_manifolds(grain_assembly.mesh());
    grain_assembly.mesh().refine_global(model.global_refinements);
  }

  void
  Simulator::set_initial_velocity()
  {
    const auto               &layout = grain_assembly.layout();
    dealii::FunctionParser<3> initial_velocity(3);
    initialize_expression(initial_velocity,
                          "x,y,z",
                          model.initial_velocity_expression,
                          "Initial conditions/Velocity");
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        for (unsigned int n = 0; n < 8; ++n)
          for (unsigned int c = 0; c < 3; ++c)
            state.v[layout.offset(s, c, n)] =
              initial_velocity.value(layout.cell(s)->vertex(n), c);
    // Not finite on one rank's part only: all ranks stop with the message.
    run_collectively(mpi_communicator, [&]() {
      for (const double value : state.v)
        require(std::isfinite(value),
                "Initial conditions/Velocity is not finite at some node: `" +
                  model.initial_velocity_expression + "'.");
    });
  }

  void
  Simulator::choose_time_step()
  {
    const double stable_step =
      inserting
        ? std::min(limits.eigenvalue_step, limits.inserted_eigenvalue_step)
        : limits.eigenvalue_step;
    if (parameters.time_stepping.fixed_time_step > 0)
      {
        state.dt = parameters.time_stepping.fixed_time_step;
        std::ostringstream message;
        message
          << std::scientific << std::setprecision(4)
          << "Time stepping/Fixed time step = "
          << parameters.time_stepping.fixed_time_step
          << " s exceeds the stable limit " << stable_step
          << " s of grains and interfaces (interface spring estimate "
          << limits
               .interface << " s). Lower it, or leave it 0 for the automatic step.";
        require(parameters.time_stepping.fixed_time_step <= stable_step ||
                  parameters.time_stepping.allow_unstable_step,
                message.str());
      }
    else
      state.dt = parameters.time_stepping.scale_factor * stable_step;
    // Input within the checked ranges gives a finite step; this catches
    // what the ranges cannot (an overflow of a stiffness or a mass).
    require(std::isfinite(state.dt) && state.dt > 0,
            "The stable time step is not a positive number (" +
              to_text(state.dt) +
              " s): the grain and interface stiffnesses and masses overflow. "
              "Check Grains/Young's modulus and Density and the Interfaces "
              "stiffness entries (SI units: Pa, kg/m^3, Pa/m).");
    // Steps are counted in an unsigned int, and a run of more steps than it
    // holds would not end in any useful time either.
    const double steps_to_end = parameters.end_time / state.dt;
    require(steps_to_end < 4e9 ||
              (parameters.time_stepping.maximum_steps > 0 &&
               parameters.time_stepping.maximum_steps < 4000000000u),
            "End time = " + to_text(parameters.end_time) + " s takes " +
              to_text(steps_to_end) + " steps of " + to_text(state.dt) +
              " s, more than the 4e9 a run can count; lower End time or set "
              "Time stepping/Maximum number of steps.");
  }

  void
  Simulator::report_setup()
  {
    const auto  n_cells   = grain_assembly.mesh().n_global_active_cells();
    const auto &grain_map = grain_assembly.grain_map();
    const auto &structure = grain_map.statistics();
    pcout << "GrainFrac: " << structure.n_grains << " grains ("
          << GrainMap::model_name(grain_map.model()) << "), " << n_cells
          << " cells, " << interface_count << " interfaces, "
          << grain_assembly.dof_handler().n_dofs() << " degrees of freedom, "
          << dealii::Utilities::MPI::n_mpi_processes(mpi_communicator)
          << " rank(s)\n";
    if (!grain_map.one_cell_per_grain())
      {
        pcout << std::setprecision(4) << "  grain structure: mean grain size "
              << structure.mean_grain_size << " m (mean equivalent diameter "
              << structure.mean_equivalent_diameter
              << " m), grain volumes vary by "
              << 100 * structure.volume_variation << " %, "
              << double(n_cells) / structure.n_grains << " cells a grain";
        for (unsigned int p = 0; p < structure.phase_volume_fractions.size();
             ++p)
          pcout << (p == 0 ? "; phase volume fractions " : ", ")
                << structure.phase_volume_fractions[p];
        pcout << "\n";
        std::cout.unsetf(std::ios_base::floatfield);
        // Grain boundaries follow cell faces: a grain of few cells is a
        // staircase, not the polyhedron it stands for (doc/user_guide.md).
        constexpr double advised_cells_per_grain = 30;
        const double     cells_per_grain = double(n_cells) / structure.n_grains;
        std::ostringstream warning;
        warning << std::setprecision(3) << "the grains have " << cells_per_grain
                << " cells each on average, fewer than the "
                << advised_cells_per_grain
                << " or more that doc/user_guide.md advises for grains of "
                   "many cells: their boundaries are coarse staircases. Raise "
                   "Geometry/Global refinements or the grain size.";
        if (cells_per_grain < advised_cells_per_grain)
          {
            run_output.warnings.push_back(warning.str());
            pcout << "  warning: " << warning.str() << "\n";
          }
      }
    if (model.extrinsic)
      pcout << "  extrinsic insertion: the specimen starts continuous, "
            << candidate_count
            << " faces tied (the faces that intrinsic insertion would make "
               "interfaces)"
            << (inserting ? ", inserted where the stress reaches the law's "
                            "onset"
                          : "; the linear law inserts none")
            << "\n";
    pcout << std::scientific << std::setprecision(4)
          << "  stable step: bulk limit h_e/c_p = " << limits.bulk;
    if (model.extrinsic)
      pcout << " s, interface limit of the tied faces once inserted = "
            << limits.candidate_interface
            << " s, eigenvalue limit (grains, faces tied) = ";
    else
      pcout
        << " s, interface limit = "
        << limits.interface << " s, eigenvalue limit (grains + interfaces) = ";
    if (inserting)
      pcout << limits.eigenvalue_step
            << " s, eigenvalue limit with every tied face inserted = "
            << limits.inserted_eigenvalue_step;
    else
      pcout << limits.eigenvalue_step;
    pcout << " s (" << limits.iterations
          << " power iterations, last relative change " << limits.last_change
          << ")\n"
          << "  time step used: " << state.dt << " s"
          << (parameters.time_stepping.fixed_time_step > 0
                ? " (fixed)"
                : " (scale factor " +
                    to_text(parameters.time_stepping.scale_factor) + ")")
          << ", " << to_text(std::ceil(parameters.end_time / state.dt))
          << " steps to " << parameters.end_time << " s" << std::endl;
    std::cout.unsetf(std::ios_base::floatfield);
    // The slowest rank's time of each phase.
    double setup_total = 0;
    pcout << "  set-up:";
    for (auto &[name, seconds] : timing.setup_phases)
      {
        seconds = dealii::Utilities::MPI::max(seconds, mpi_communicator);
        setup_total += seconds;
        pcout << " " << name << " " << std::fixed << std::setprecision(2)
              << seconds << " s,";
      }
    pcout << " in all " << setup_total << " s" << std::endl;
    std::cout.unsetf(std::ios_base::floatfield);
  }

  void
  Simulator::solve_pre_stress()
  {
    StaticSolver solver(grain_assembly, interface_set, loads, *law);
    pre_stress_result.report = solver.solve(model.pre_stress, state.d);
    pre_stress_result.solved = true;
    loads.start_from(state.d);

    // The range of the cell stresses, a first look at the pre-stress.
    const auto &layout   = grain_assembly.layout();
    const auto  stresses = grain_assembly.grains().cell_stresses(state.d);
    for (unsigned int i = 0; i < 6; ++i)
      {
        const auto index =
          dealii::SymmetricTensor<2, 3>::unrolled_to_component_indices(i);
        double low  = std::numeric_limits<double>::infinity();
        double high = -low;
        for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
          if (!layout.is_padding(s))
            {
              low  = std::min(low, stresses[s][index]);
              high = std::max(high, stresses[s][index]);
            }
        pre_stress_result.minimum[index] =
          dealii::Utilities::MPI::min(low, mpi_communicator);
        pre_stress_result.maximum[index] =
          dealii::Utilities::MPI::max(high, mpi_communicator);
      }

    const auto &r = pre_stress_result.report;
    pcout << std::scientific << std::setprecision(3)
          << "  pre-stress: " << r.n_unknowns << " unknowns"
          << (r.free_rigid_motions > 0
                ? " (" + std::to_string(r.free_rigid_motions) +
                    " rigid motions the held loads leave free, held at nodes "
                    "in the static solve only)"
                : std::string())
          << ", " << r.solves << " solve(s), CG + AMG " << r.iterations
          << " iterations to relative residual " << r.solver_residual
          << "; explicit step out of balance by " << r.equilibrium_residual
          << " of the grain forces\n"
          << "  pre-stress: matrix " << r.matrix_nonzeros << " nonzeros, "
          << r.matrix_bytes / 1048576. << " MiB; assembly "
          << r.assembly_seconds << " s, AMG set-up " << r.preconditioner_seconds
          << " s, CG " << r.solve_seconds << " s\n"
          << "  pre-stress: interfaces intact; the first would damage at "
          << (std::isfinite(r.damage_load_factor)
                ? to_text(r.damage_load_factor) + " times the held loads"
                : std::string("more than 1000 times the held loads"))
          << std::endl;
    std::cout.unsetf(std::ios_base::floatfield);
  }

  void
  Simulator::check_grain_structure() const
  {
    const auto &triangulation    = grain_assembly.mesh();
    const auto &grain_assignment = grain_assembly.grain_map();
    // Every rank checks the largest material id of all, so that a missing
    // material stops all ranks here together.
    unsigned int largest_id = 0;
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        largest_id = std::max<unsigned int>(largest_id, cell->material_id());
    largest_id = dealii::Utilities::MPI::max(largest_id, mpi_communicator);
    require(model.materials.n_materials() == 1 ||
              largest_id < model.materials.n_materials(),
            "The cells have material ids up to " + std::to_string(largest_id) +
              " (the phases, or the mesh's tags), but Grains/Young's "
              "modulus, Poisson's ratio and Density give " +
              std::to_string(model.materials.n_materials()) +
              " materials: give one value, or one per material id from 0 "
              "to " +
              std::to_string(largest_id) + ".");

    require(!model.grain_parameters.intragranular_cracks ||
              model.grain_parameters.model != GrainMap::Model::cells,
            "Grains/Intragranular cracks = true needs grains of many cells "
            "(Grain model = voronoi or mesh); with Grain model = cells every "
            "face is already an interface.");
    require(model.interface_properties.type_inside_material.empty() ||
              grain_assignment.has_intragranular_interfaces(),
            "Interfaces/Intragranular interface types is given, but the "
            "grains have no interfaces inside them: set Grains/Intragranular "
            "cracks = true (with Grain model = voronoi or mesh), or leave the "
            "entry empty.");

    // Interfaces lie only between grains: a crack box that cuts through a
    // grain of many cells would lose its faces inside the grain.
    if (!grain_assignment.ties_nodes() ||
        model.interface_properties.initial_crack_boxes.empty())
      return;
    unsigned long long inside_grains = 0;
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned int face : cell->face_indices())
          if (!cell->at_boundary(face) &&
              grain_assignment.shares_nodes(cell, cell->neighbor(face)) &&
              model.interface_properties.in_initial_crack(
                cell->face(face)->center()))
            ++inside_grains;
    inside_grains =
      dealii::Utilities::MPI::sum(inside_grains, mpi_communicator);
    require(inside_grains == 0,
            "Interfaces/Initial cracks: the boxes hold " +
              std::to_string(inside_grains / 2) +
              " faces inside grains, where Grains/Grain model = " +
              GrainMap::model_name(grain_assignment.model()) +
              " has no interfaces to crack. Place the boxes on grain "
              "boundaries, or use Grain model = cells.");
  }

  double
  Simulator::stored_elastic_energy() const
  {
    // At the start nothing is dissipated yet, so every energy the law
    // reports (its elastic and its contact energy) is stored.
    std::vector<ExactSum> local = {local_strain_energy()};
    for (const auto &entry : local_interface_energies())
      local.push_back(entry.second);
    double total = 0;
    for (const double energy : sums_over_ranks(local, mpi_communicator))
      total += energy;
    return total;
  }

  void
  Simulator::check_stability(const double kinetic_energy,
                             const double max_speed) const
  {
    // The damping dissipation and each load's work, in one reduction; the
    // magnitudes of the works, which can cancel in their sum.
    std::vector<ExactSum> local = {state.local_damping};
    for (const auto &work : loads.local_work_by_load())
      local.push_back(work);
    const auto totals = sums_over_ranks(local, mpi_communicator);
    double     put_in = state.reference_energy + totals[0];
    for (std::size_t i = 1; i < totals.size(); ++i)
      put_in += std::abs(totals[i]);
    const double bound = 10. * put_in + 1e-30;
    const bool   not_finite =
      !std::isfinite(kinetic_energy) || !std::isfinite(max_speed);
    const bool too_fast = max_speed > state.max_wave_speed;
    const bool too_much = kinetic_energy > bound;
    // Checked every few steps: the streams are built only for the message.
    if (!not_finite && !too_fast && !too_much)
      return;
    std::ostringstream message;
    message << std::scientific << std::setprecision(3);
    if (not_finite)
      message << "the velocity is no longer finite (NaN or inf)";
    else if (too_fast)
      message << "a node moves at " << max_speed
              << " m/s, faster than the P-wave speed " << state.max_wave_speed
              << " m/s";
    else
      message << "the kinetic energy " << kinetic_energy
              << " J exceeds ten times the energy put in (" << bound / 10.
              << " J)";
    std::ostringstream full;
    full
      << std::scientific << std::setprecision(3)
      << "The run became unstable at step " << state.step
      << " (t = " << state.time << " s): " << message.str()
      << ". The time step " << state.dt
      << " s is above what the grains and interfaces "
      << "allow (estimated stable limit " << limits.eigenvalue_step
      << " s). Lower Time stepping/Fixed time step or Time step scale factor. "
      << "Output of this step was not written.";
    throw InputError(full.str());
  }

  std::pair<double, double>
  Simulator::kinetic_energy_and_speed(const AlignedDoubles &velocity) const
  {
    using V                    = VectorizedDouble;
    const auto         &layout = grain_assembly.layout();
    const double *const values = velocity.data();
    const ExactSum      energy = mass_operator.kinetic_energy(velocity);
    double              local_speed_squared = 0;
    for (unsigned int b = 0; b < layout.n_owned_batches(); ++b)
      for (unsigned int node = 0; node < 8; ++node)
        {
          const double *first = values +
                                std::size_t(b) * DofLayout::dofs_per_batch +
                                node * simd_width;
          V speed_squared = {};
          for (unsigned int c = 0; c < 3; ++c)
            {
              const V component = load(first + c * DofLayout::component_stride);
              speed_squared += component * component;
            }
          for (unsigned int l = 0; l < simd_width; ++l)
            local_speed_squared =
              std::max(local_speed_squared, speed_squared[l]);
        }
    return std::make_pair(sum_over_ranks(energy, mpi_communicator),
                          std::sqrt(dealii::Utilities::MPI::max(
                            local_speed_squared, mpi_communicator)));
  }

  void
  Simulator::run(const std::string &used_parameters, const Start start)
  {
    const auto wall_start = std::chrono::steady_clock::now();
    // Every check of the input happens here, on all ranks together, before
    // anything is written: a failure on one rank ends all of them with its
    // message.
    run_collectively(mpi_communicator, [&]() {
      setup();
      if (model.pre_stress.enabled && start == Start::fresh)
        solve_pre_stress();
      postprocessors.initialize(SimulatorAccess(*this));
    });
    parameters_text = used_parameters;
    // The input files as they are at the start, for the checkpoints.
    if (dealii::Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      input_fingerprints();
    ContinuedOutput continued;
    if (start == Start::from_checkpoint)
      run_collectively(mpi_communicator, [&]() {
        continued = restore_checkpoint(used_parameters);
      });
    open_output(used_parameters, continued);
    install_stop_signal_handlers();

    timing.loop_start = std::chrono::steady_clock::now();
    schedules.progress.start();
    schedules.checkpoint_clock.start();
    const unsigned int first_step = state.step;
    if (start == Start::fresh)
      {
        state.time = 0;
        state.step = 0;
        compute_step_forces();
      }
    // A checkpoint is taken between the forces of a step and its history
    // row and output, so that a resumed run writes the rows and output of
    // that step itself, as the uninterrupted run does.
    for (;;)
      {
        if (state.step != schedules.last_checkpoint_step || state.step == 0)
          {
            const ScopedWallTime timed(timing.checkpoint_time);
            checkpoint_if_due();
          }
        postprocess_step();
        write_output();
        {
          const ScopedWallTime timed(timing.progress_time);
          report_progress();
        }
        if (is_last_step())
          break;
        const auto   step_start       = std::chrono::steady_clock::now();
        const double insertion_before = timing.insertion_time;
        advance_one_step();
        // The insertion inside the step is its own phase.
        timing.step_time += std::chrono::duration<double>(
                              std::chrono::steady_clock::now() - step_start)
                              .count() -
                            (timing.insertion_time - insertion_before);
      }
    finish_run(wall_start, first_step);
  }

  void
  Simulator::finish_run(const std::chrono::steady_clock::time_point wall_start,
                        const unsigned int                          first_step)
  {
    const auto unreached = postprocessors.finish(SimulatorAccess(*this));
    pcout << std::endl;
    for (const auto &sentence : unreached)
      {
        pcout << "  warning: " << sentence << std::endl;
        run_output.warnings.push_back(sentence);
      }
    const auto   wall_end = std::chrono::steady_clock::now();
    const double wall_time =
      std::chrono::duration<double>(wall_end - wall_start).count();
    const double loop_time =
      std::chrono::duration<double>(wall_end - timing.loop_start).count();
    const unsigned int steps_run = std::max(1u, state.step - first_step);
    // The step of the slowest rank is the step of the run.
    const double step_seconds =
      dealii::Utilities::MPI::max(timing.step_time, mpi_communicator) /
      steps_run;
    write_summary(wall_time,
                  loop_time / steps_run,
                  step_seconds,
                  loop_phases(loop_time, steps_run));
    pcout << "  " << state.step - first_step << " steps in " << std::fixed
          << std::setprecision(2) << loop_time << " s (" << std::setprecision(1)
          << 1e9 * loop_time /
               (double(steps_run) *
                grain_assembly.mesh().n_global_active_cells())
          << " ns per cell-step including output, "
          << 1e9 * step_seconds / grain_assembly.mesh().n_global_active_cells()
          << " in the step); results in " << parameters.output_directory << "/"
          << std::endl;
  }


  void
  Simulator::open_output(const std::string     &used_parameters,
                         const ContinuedOutput &continued)
  {
    const std::string &directory = parameters.output_directory;
    run_collectively(mpi_communicator, [&]() {
      if (dealii::Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
        {
          std::error_code error;
          std::filesystem::create_directories(directory, error);
          std::ofstream file(directory + "/parameters.prm");
          file << used_parameters;
          require(!error && static_cast<bool>(file),
                  "Output directory: cannot write to `" + directory +
                    "/parameters.prm'.");
        }
      run_output.history =
        std::make_unique<HistoryFile>(directory + "/history.csv",
                                      mpi_communicator,
                                      continued.history_rows);
      if (continued.history_rows == 0)
        interface_set.properties().write_strength_histogram(interface_set,
                                                            directory,
                                                            mpi_communicator);
      // The static solve's report, once, from the run that solved it: a
      // resumed run keeps it, and its summary.json stays that of the
      // uninterrupted run.
      if (pre_stress_result.solved &&
          dealii::Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
        {
          std::ofstream file(directory + "/pre_stress.json");
          file << pre_stress_report_json(pre_stress_result.report,
                                         pre_stress_result.minimum,
                                         pre_stress_result.maximum,
                                         loads.load_names());
          require(static_cast<bool>(file),
                  "Output directory: cannot write to `" + directory +
                    "/pre_stress.json'.");
        }
    });
  }

  bool
  Simulator::is_last_step() const
  {
    return state.time >= parameters.end_time * (1 - 1e-12) ||
           (parameters.time_stepping.maximum_steps > 0 &&
            state.step >= parameters.time_stepping.maximum_steps);
  }

  Simulator::StepRecords
  Simulator::request_step_records()
  {
    // A step that a history row (or the stability check's first energy)
    // follows takes the grains' strain energy, the interfaces' energies and
    // the normal forces some postprocessors read from its own force passes.
    StepRecords records;
    records.energies =
      state.step == 0 || is_last_step() || schedules.history.due(state.time);
    records.normal_forces =
      records.energies && postprocessors.needs_interface_normal_forces();
    if (records.energies)
      {
        state.step_strain_energy = ExactSum();
        law->record_energies_of_next_step();
      }
    if (records.normal_forces)
      law->record_normal_forces_of_next_step();
    return records;
  }

  void
  Simulator::keep_step_records(const StepRecords records)
  {
    state.strain_energy_step =
      records.energies ? state.step : state.invalid_step;
    state.normal_force_step =
      records.normal_forces && law->normal_forces_recorded()
        ? state.step
        : state.invalid_step;
  }

  void
  Simulator::compute_step_forces()
  {
    const StepRecords records = request_step_records();
    explicit_operator->compute_step_forces(state.step,
                                           state.time,
                                           state.dt,
                                           state.d,
                                           state.v,
                                           state.f,
                                           records.energies
                                             ? &state.step_strain_energy
                                             : nullptr);
    keep_step_records(records);
  }

  AlignedDoubles
  Simulator::interface_normal_forces(
    const std::vector<bool> &selected_batches) const
  {
    if (state.normal_force_step == state.step)
      return law->recorded_normal_forces();
    return law->normal_forces(interface_set, state.d, selected_batches);
  }

  std::map<std::string, ExactSum>
  Simulator::local_interface_energies() const
  {
    if (state.strain_energy_step == state.step)
      {
        auto recorded = law->recorded_energies();
        if (!recorded.empty())
          return recorded;
      }
    return law->energies(interface_set, state.d);
  }

  ExactSum
  Simulator::local_strain_energy() const
  {
    if (state.strain_energy_step == state.step)
      return state.step_strain_energy;
    return grain_assembly.grains().strain_energy(state.d);
  }

  void
  Simulator::advance_one_step()
  {
    const unsigned int previous_step = state.step;
    state.time += state.dt;
    ++state.step;
    if (inserting)
      {
        // The faces are inserted at d_n+1, before its forces, so that the
        // forces and the masses of the update that follows see the same
        // ties. (The update is its own pass here whatever Step order says;
        // the bits are the same.)
        const ExactSum dissipated = explicit_operator->advance(
          previous_step, state.dt, state.f, state.v, state.d);
        if (integrator.damping_coefficient() > 0)
          state.local_damping += dissipated;
        if (state.step % model.insertion_check_interval == 0)
          {
            const ScopedWallTime timed(timing.insertion_time);
            insert_interfaces();
          }
        compute_step_forces();
        return;
      }
    const StepRecords records = request_step_records();
    const ExactSum dissipated = explicit_operator->advance_and_compute_forces(
      previous_step,
      state.time,
      state.dt,
      state.d,
      state.v,
      state.f,
      records.energies ? &state.step_strain_energy : nullptr);
    if (integrator.damping_coefficient() > 0)
      state.local_damping += dissipated;
    keep_step_records(records);
  }

  void
  Simulator::insert_interfaces()
  {
    const auto found = insertion.find_new_faces(state.d, state.time, *law);
    if (found.empty())
      return;
    // The law's history of the faces inserted before, by key: the set is
    // rebuilt, its batches and lanes change.
    const unsigned int n_values = law->n_saved_values_per_face();
    std::unordered_map<std::uint64_t, std::vector<double>> kept;
    for (unsigned int b = 0; b < interface_set.n_batches(); ++b)
      for (unsigned int l = 0; l < simd_width; ++l)
        {
          const auto &face = interface_set.face(b, l);
          if (face.area == 0)
            continue;
          auto &values = kept[face.key];
          values.resize(n_values);
          law->save_face_state(b, l, values.data());
        }
    const auto totals = law->rank_totals();

    insertion.insert(found);
    grain_assembly.ties().split(insertion.inserted_keys());
    mass_operator.retie_parted_groups(&loads);
    interface_set.reinit_subset(insertion.candidates(),
                                grain_assembly.grains(),
                                grain_assembly.materials(),
                                grain_assembly.grain_map(),
                                model.stiffness_parameters,
                                model.interface_properties,
                                [this](const std::uint64_t key) {
                                  return insertion.is_inserted(key);
                                });
    law->initialize(interface_set);
    law->set_rank_totals(totals);
    for (unsigned int b = 0; b < interface_set.n_batches(); ++b)
      for (unsigned int l = 0; l < simd_width; ++l)
        {
          const auto &face = interface_set.face(b, l);
          if (face.area == 0)
            continue;
          const auto before = kept.find(face.key);
          if (before != kept.end())
            law->load_face_state(b, l, before->second.data());
          else
            law->insert_face(b, l, insertion.insertion_of(face.key).traction);
        }
    interface_count = insertion.inserted_keys().size();
    postprocessors.interfaces_changed(SimulatorAccess(*this));
  }

  bool
  Simulator::output_due() const
  {
    return postprocessors.writes_output() &&
           (is_last_step() || schedules.output.due(state.time));
  }

  void
  Simulator::postprocess_step()
  {
    // The velocity at the whole step serves the stability check, the
    // history row and the output.
    const bool do_output  = output_due();
    const bool do_history = is_last_step() || schedules.history.due(state.time);
    const bool do_check =
      state.step % parameters.time_stepping.stability_check_interval == 0;

    if (do_output || do_history || do_check)
      {
        const ScopedWallTime timed(timing.check_time);
        explicit_operator->velocity_at_step(
          state.step, state.dt, state.v, state.f, state.velocity_at_step);
        const auto [kinetic, speed] =
          kinetic_energy_and_speed(state.velocity_at_step);
        state.kinetic_energy = kinetic;
        if (state.step == 0)
          state.reference_energy = kinetic + stored_elastic_energy();
        check_stability(kinetic, speed);
      }
    if (do_history)
      {
        HistoryColumns           columns = {{"time", state.time},
                                            {"step", double(state.step)}};
        std::vector<SummaryKind> kinds   = {SummaryKind::final,
                                            SummaryKind::final};
        postprocessors.evaluate(SimulatorAccess(*this), columns, kinds);
        const ScopedWallTime timed(timing.history_time);
        // The message is built only when it is needed: a row is written
        // every few steps.
        for (const auto &[name, value] : columns)
          if (!std::isfinite(value))
            require(false,
                    "The run became unstable at step " +
                      std::to_string(state.step) + ": history column `" + name +
                      "' is not finite.");
        run_output.history->write_row(columns);
        run_output.summary_values.add_row(columns, kinds);
        schedules.history.done(state.time);
      }
  }

  void
  Simulator::write_output()
  {
    if (output_due())
      {
        postprocessors.write_output(SimulatorAccess(*this));
        schedules.output.done(state.time);
      }
  }

  void
  Simulator::report_progress()
  {
    if (schedules.progress.due() || is_last_step())
      {
        const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                        timing.loop_start)
            .count();
        const double left =
          state.time > 0
            ? elapsed * (parameters.end_time - state.time) / state.time
            : 0;
        pcout << "\r  t = " << std::scientific << std::setprecision(3)
              << state.time << " s of " << parameters.end_time << " s, step "
              << state.step << ", " << std::fixed << std::setprecision(0)
              << std::min(100., 100. * state.time / parameters.end_time)
              << "%, " << std::setprecision(1) << std::max(0., left)
              << " s left   " << std::flush;
        std::cout.unsetf(std::ios_base::floatfield);
        // The rows so far reach history.csv with the progress line at the
        // latest (HistoryFile).
        run_output.history->flush();
        schedules.progress.done();
      }
  }

  std::vector<std::pair<std::string, double>>
  Simulator::loop_phases(const double       loop_time,
                         const unsigned int steps_run) const
  {
    std::vector<std::pair<std::string, double>> phases = {
      {"step", timing.step_time},
      {"insertion", timing.insertion_time},
      {"velocity and stability check", timing.check_time},
      {"history rows", timing.history_time}};
    for (const auto &[name, seconds] : postprocessors.wall_times())
      phases.emplace_back("postprocessor " + name, seconds);
    phases.emplace_back("checkpoints", timing.checkpoint_time);
    phases.emplace_back("progress", timing.progress_time);
    // The rest: the forces of the first step and the loop's own
    // bookkeeping.
    double timed = 0;
    for (const auto &phase : phases)
      timed += phase.second;
    phases.emplace_back("rest", std::max(0., loop_time - timed));
    // The slowest rank's time of each phase, per cell and step as the
    // loop's figure is.
    const double cell_steps =
      double(steps_run) * grain_assembly.mesh().n_global_active_cells();
    for (auto &phase : phases)
      phase.second =
        1e9 * dealii::Utilities::MPI::max(phase.second, mpi_communicator) /
        cell_steps;
    return phases;
  }

  void
  Simulator::write_summary(
    const double                                       wall_time,
    const double                                       seconds_per_step,
    const double                                       step_seconds,
    const std::vector<std::pair<std::string, double>> &phases) const
  {
    if (dealii::Utilities::MPI::this_mpi_process(mpi_communicator) != 0)
      return;
    const auto cells = grain_assembly.mesh().n_global_active_cells();
    RunSummary run;
    run.cells           = cells;
    run.interfaces      = interface_count;
    run.insertion       = model.extrinsic ? "extrinsic" : "intrinsic";
    run.tied_faces      = candidate_count;
    run.grain_structure = grain_assembly.grain_map().statistics();
    run.ranks     = dealii::Utilities::MPI::n_mpi_processes(mpi_communicator);
    run.steps     = state.step;
    run.time_step = state.dt;
    run.end_time  = state.time;
    run.limits    = limits;
    run.wall_time = wall_time;
    run.ns_per_cell_step      = 1e9 * seconds_per_step / double(cells);
    run.step_ns_per_cell_step = 1e9 * step_seconds / double(cells);
    run.loop_phases           = phases;
    for (const auto &phase : timing.setup_phases)
      run.setup_time += phase.second;
    run.summary  = run_output.summary_values.values();
    run.warnings = run_output.warnings;
    std::ofstream json(parameters.output_directory + "/summary.json");
    json << run_summary_json(run);
  }
} // namespace GrainFrac
