#include <grainfrac/core/error.h>
#include <grainfrac/output/output_writer.h>
#include <grainfrac/simulator/run_parameters.h>

namespace GrainFrac
{
  void
  RunParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("Output directory",
                      "output",
                      dealii::Patterns::FileName(),
                      "Folder that receives parameters.prm, solution.pvd, "
                      "history.csv and summary.json; created if needed.");
    prm.declare_entry("End time",
                      "1e-4",
                      dealii::Patterns::Double(0),
                      "Simulated time at which the run stops (s).");
    prm.declare_entry("Additional shared libraries",
                      "",
                      dealii::Patterns::List(dealii::Patterns::FileName()),
                      "Shared libraries with user plugins (geometries, loads, "
                      "interface laws, postprocessors), loaded before the "
                      "parameters are read; relative to the folder of the "
                      "parameter file.");

    prm.enter_subsection("Time stepping");
    prm.declare_entry(
      "Time step scale factor",
      "0.5",
      dealii::Patterns::Double(0, 1),
      "C in dt = C * dt_stable (dimensionless, at most 1), "
      "where dt_stable = 2 / sqrt(lambda_max(M^-1 K)) of grains "
      "and interfaces together. The paper uses C = 0.1 with its "
      "bulk-only limit h_e / c_p.");
    prm.declare_entry(
      "Fixed time step",
      "0",
      dealii::Patterns::Double(0),
      "If positive, the time step (s) instead of C * dt_stable.");
    prm.declare_entry("Allow unstable time step",
                      "false",
                      dealii::Patterns::Bool(),
                      "Run even when the Fixed time step exceeds the stable "
                      "estimate; the run then stops at the first sign of "
                      "instability. For tests of the instability detection.");
    prm.declare_entry("Mass damping coefficient",
                      "0",
                      dealii::Patterns::Double(0),
                      "alpha of the mass-proportional damping force -alpha M v "
                      "(1/s), for quasi-static loading. Dynamic problems run "
                      "undamped (0).");
    prm.declare_entry(
      "Consistent mass fraction",
      "0",
      dealii::Patterns::Double(0, 1),
      "beta in the grains' mass M = (1 - beta) M_lumped + beta "
      "M_consistent (dimensionless, 0 to 1). 0, the default, is the "
      "paper's lumped mass; 0.5 cancels most of the lumped lattice's "
      "dispersion of short waves (doc/validation.md: the spalling bar's "
      "plane within a cell of 1-D theory where the lumped mass is two "
      "short) for a stable step 0.84 times the lumped one there. The mass "
      "stays explicit, one 8 x 8 block per cell (1 KB a cell), so it needs "
      "grains whose cells share no nodes (Grains/Grain model = cells, the "
      "default, or grains that break along their cell faces). The reported "
      "bulk and interface limits stay those of the lumped mass; the step "
      "comes from the eigenvalue limit, which uses the blend.");
    prm.declare_entry(
      "Maximum number of steps",
      "0",
      dealii::Patterns::Integer(0),
      "If positive, the run stops after this many steps even "
      "before the End time (steps); for short checks of a case.");
    prm.declare_entry(
      "Step order",
      "one sweep",
      dealii::Patterns::Selection("one sweep|update in the sweep|three passes"),
      "How the explicit step goes over the mesh; all give the same results "
      "bit for bit. `one sweep', the default: the update, then block by "
      "block the grain forces and the faces whose cells are ready, while "
      "the block is in cache. `update in the sweep': each chunk of cells "
      "updated just before its grain forces (as fast within the run-to-run "
      "spread on large meshes, 5 % slower at 64,000 grains: doc/"
      "benchmark.md). `three passes': the first versions' step, the "
      "update, all grains, then all faces; slower, the reference that "
      "checks the others.");
    prm.declare_entry(
      "Power iterations",
      "100",
      dealii::Patterns::Integer(5, 100000),
      "Iterations of the power method that estimates "
      "lambda_max(M^-1 K); always all of them, so that the step "
      "does not depend on the number of ranks.");
    prm.declare_entry(
      "Stability check interval",
      "20",
      dealii::Patterns::Integer(1),
      "Every this many steps the kinetic energy and the largest "
      "speed are checked for signs of instability (steps).");
    prm.leave_subsection();

    prm.enter_subsection("Output");
    prm.declare_entry("Solution interval",
                      "1e-5",
                      dealii::Patterns::Double(0),
                      "Simulated time between ParaView outputs (s); 0 writes "
                      "only the first and the last step.");
    prm.declare_entry(
      "Format",
      "vtu",
      dealii::Patterns::Selection(
        OutputFormats::Registry::instance().pattern_string()),
      "File format of the solution and crack output (an output format "
      "plugin). ParaView opens both of GrainFrac's." +
        OutputFormats::Registry::instance().documentation());
    prm.declare_entry("Write solution",
                      "true",
                      dealii::Patterns::Bool(),
                      "Whether to write solution.pvd at all.");
    prm.declare_entry("Write cracks",
                      "true",
                      dealii::Patterns::Bool(),
                      "Whether to write cracks.pvd, the damaged and broken "
                      "interfaces as surfaces, at the times of solution.pvd "
                      "(laws with damage only; Write solution = false "
                      "writes neither).");
    prm.declare_entry("History interval",
                      "0",
                      dealii::Patterns::Double(0),
                      "Simulated time between rows of history.csv (s); 0 "
                      "writes a row every step.");
    prm.declare_entry("Progress interval",
                      "2",
                      dealii::Patterns::Double(0),
                      "Wall-clock time between progress lines (s).");
    prm.leave_subsection();

    prm.enter_subsection("Checkpointing");
    prm.declare_entry("Steps between checkpoints",
                      "0",
                      dealii::Patterns::Integer(0),
                      "Write a checkpoint every this many steps (steps); 0 "
                      "writes none by step count. Checkpoints go to "
                      "<Output directory>/checkpoints/ and `grainfrac "
                      "--resume FILE' continues from the newest.");
    prm.declare_entry("Wall time between checkpoints",
                      "0",
                      dealii::Patterns::Double(0),
                      "Write a checkpoint when this much wall-clock time has "
                      "passed since the last one (s), checked at the "
                      "stability-check steps; 0 writes none by time. "
                      "With either interval set, the run also writes one at "
                      "its end, which a longer End time can continue.");
    prm.declare_entry("Checkpoints to keep",
                      "2",
                      dealii::Patterns::Integer(1),
                      "How many of the newest checkpoints stay on disk; older "
                      "ones are removed once a newer one is complete.");
    prm.leave_subsection();
  }

  void
  RunParameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    output_directory = prm.get("Output directory");
    end_time         = prm.get_double("End time");
    require(end_time > 0, "End time must be positive (s).");

    prm.enter_subsection("Time stepping");
    time_stepping.scale_factor    = prm.get_double("Time step scale factor");
    time_stepping.fixed_time_step = prm.get_double("Fixed time step");
    time_stepping.allow_unstable_step =
      prm.get_bool("Allow unstable time step");
    time_stepping.mass_damping_coefficient =
      prm.get_double("Mass damping coefficient");
    time_stepping.consistent_mass_fraction =
      prm.get_double("Consistent mass fraction");
    time_stepping.power_iterations = prm.get_integer("Power iterations");
    time_stepping.step_order       = prm.get("Step order");
    time_stepping.maximum_steps    = prm.get_integer("Maximum number of steps");
    time_stepping.stability_check_interval =
      prm.get_integer("Stability check interval");
    prm.leave_subsection();
    require(time_stepping.scale_factor > 0,
            "Time stepping/Time step scale factor must be positive.");

    prm.enter_subsection("Output");
    output.format            = prm.get("Format");
    output.write_solution    = prm.get_bool("Write solution");
    output.write_cracks      = prm.get_bool("Write cracks");
    output.solution_interval = prm.get_double("Solution interval");
    output.history_interval  = prm.get_double("History interval");
    output.progress_interval = prm.get_double("Progress interval");
    prm.leave_subsection();

    prm.enter_subsection("Checkpointing");
    checkpointing.step_interval = prm.get_integer("Steps between checkpoints");
    checkpointing.wall_time_interval =
      prm.get_double("Wall time between checkpoints");
    checkpointing.to_keep = prm.get_integer("Checkpoints to keep");
    prm.leave_subsection();
  }
} // namespace GrainFrac
