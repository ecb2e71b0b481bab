#ifndef grainfrac_simulator_run_parameters_h
#define grainfrac_simulator_run_parameters_h

#include <deal.II/base/parameter_handler.h>


#include <string>

namespace GrainFrac
{
  /**
   * The settings that control a run as a whole, declared with their
   * defaults, units and documentation in one place, declare_parameters()
   * (Lethe's parameter structs), and read by parse_parameters(): the top-level
   * entries and the subsections `Time stepping', `Output' and
   * `Checkpointing'. The physics (geometry, grains, interfaces, loads,
   * postprocessors) is parsed by the objects it belongs to.
   */
  struct RunParameters
  {
    std::string output_directory;
    double      end_time; // s

    /** Subsection `Time stepping'. */
    struct TimeStepping
    {
      double       scale_factor;
      double       fixed_time_step; // s; 0: C dt_stable
      bool         allow_unstable_step;
      double       mass_damping_coefficient; // 1/s
      double       consistent_mass_fraction; // 0: lumped mass
      unsigned int maximum_steps;            // 0: no limit
      unsigned int power_iterations;
      unsigned int stability_check_interval; // steps
      std::string  step_order; // one sweep, update in the sweep, three passes
    } time_stepping;

    /** Subsection `Output'. */
    struct Output
    {
      std::string format;            // an output format plugin
      double      solution_interval; // s; 0: first and last step
      bool        write_solution;
      bool        write_cracks;
      double      history_interval;  // s; 0: every step
      double      progress_interval; // s of wall-clock time
    } output;

    /** Subsection `Checkpointing'. */
    struct Checkpointing
    {
      unsigned int step_interval;      // steps; 0: none by count
      double       wall_time_interval; // s; 0: none by time
      unsigned int to_keep;

      /** Whether periodic checkpoints are on at all. */
      bool
      periodic() const
      {
        return step_interval > 0 || wall_time_interval > 0;
      }
    } checkpointing;

    /** Declares the entries, at the top level of @p prm. */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** Reads and checks them; an InputError names a bad entry. */
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };
} // namespace GrainFrac

#endif
