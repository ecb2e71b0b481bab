#ifndef grainfrac_postprocess_manager_h
#define grainfrac_postprocess_manager_h

#include <deal.II/base/parameter_handler.h>

#include <grainfrac/checkpoint/saved_state.h>
#include <grainfrac/core/plugin_registry.h>
#include <grainfrac/output/history_file.h>
#include <grainfrac/output/summary_values.h>
#include <grainfrac/postprocess/postprocessor.h>
#include <grainfrac/simulator/run_parameters.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace GrainFrac
{
  class SimulatorAccess;

  namespace Postprocessors
  {
    /**
     * The postprocessors of a run (ASPECT's postprocess manager): those of
     * `Postprocess/List of postprocessors', each a plugin under its own name
     * or a named instance (`upper: gauges, lower: gauges'), and the output
     * postprocessors (grain fields, crack surfaces) that the Output entries
     * switch on. It declares and parses them and runs each step of theirs
     * over all of them, so that the Simulator has one call per step.
     *
     * The history columns of a named instance are prefixed with its name
     * (`upper:sigma_yy'), so that two instances of one postprocessor do not
     * write the same column.
     */
    class Manager
    {
    public:
      /**
       * Declares `Postprocess/List of postprocessors', a subsection per
       * registered postprocessor and one per named instance of @p instances
       * (those of the file to be read).
       */
      static void
      declare_parameters(dealii::ParameterHandler          &prm,
                         const std::vector<PluginInstance> &instances = {});

      /** The entries of a `List of postprocessors' text; checks them. */
      static std::vector<PluginInstance>
      listed(const std::string &text);

      /** Creates and parses the postprocessors; enters `Postprocess'. */
      void
      parse_parameters(dealii::ParameterHandler    &prm,
                       const RunParameters::Output &output);

      /** Called once the simulator is set up, before the first step. */
      void
      initialize(const SimulatorAccess &simulator);

      /** Postprocessor::interfaces_changed() of every member. Collective. */
      void
      interfaces_changed(const SimulatorAccess &simulator);

      /**
       * Appends every postprocessor's columns to @p columns and, for each,
       * how summary.json condenses it to @p kinds.
       */
      void
      evaluate(const SimulatorAccess    &simulator,
               HistoryColumns           &columns,
               std::vector<SummaryKind> &kinds);

      /** Every postprocessor's files of the current step (collective). */
      void
      write_output(const SimulatorAccess &simulator);

      /**
       * Every postprocessor's finish() after the last step (collective);
       * returns what their figures had not reached (unreached_results()),
       * each sentence led by the postprocessor's name.
       */
      std::vector<std::string>
      finish(const SimulatorAccess &simulator);

      /** Whether any postprocessor writes files at the output times. */
      bool
      writes_output() const;

      /** Whether any postprocessor reads the interfaces' normal forces. */
      bool
      needs_interface_normal_forces() const;

      /** Each postprocessor's state, under its name. */
      void
      save_state(SavedState &state) const;

      void
      load_state(const SavedState &state);

      /**
       * Wall time (s) each postprocessor has spent on this rank in
       * evaluate(), write_output() and finish(), under its name: where a
       * run's time beside the step goes (summary.json).
       */
      std::vector<std::pair<std::string, double>>
      wall_times() const;

    private:
      struct Member
      {
        std::unique_ptr<Postprocessor> postprocessor;
        /** Prefix of its columns: `NAME:' for a named instance, else empty. */
        std::string column_prefix;
        /** Its wall time so far (s), wall_times(). */
        double seconds = 0;
      };
      std::vector<Member> members;
      bool                any_writes_output       = false;
      bool                any_needs_normal_forces = false;
    };
  } // namespace Postprocessors
} // namespace GrainFrac

#endif
