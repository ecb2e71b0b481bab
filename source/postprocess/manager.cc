#include <grainfrac/core/error.h>
#include <grainfrac/core/wall_time.h>
#include <grainfrac/postprocess/crack_output.h>
#include <grainfrac/postprocess/manager.h>
#include <grainfrac/postprocess/solution_output.h>

namespace GrainFrac::Postprocessors
{
  void
  Manager::declare_parameters(dealii::ParameterHandler          &prm,
                              const std::vector<PluginInstance> &instances)
  {
    const auto &registry = Registry::instance();
    prm.enter_subsection("Postprocess");
    prm.declare_entry(
      "List of postprocessors",
      "energy, boundary forces",
      dealii::Patterns::Anything(),
      "Postprocessors that add columns to history.csv, separated by commas. "
      "Each is a postprocessor below, which reads its entries from the "
      "subsection of its name, or `NAME: POSTPROCESSOR', an instance with a "
      "name of its own that reads the subsection NAME and prefixes its "
      "columns with `NAME:' (`upper: gauges, lower: gauges'). The grain "
      "fields and crack surfaces are written by output postprocessors that "
      "the Output entries switch on. Available:" +
        registry.documentation());
    registry.declare_all_parameters(prm);
    registry.declare_instance_parameters(prm, instances);
    prm.leave_subsection();
  }

  namespace
  {
    // The names of the output postprocessors, which the list cannot use.
    const std::string solution_output_name = "solution output";
    const std::string crack_output_name    = "crack output";
  } // namespace

  std::vector<PluginInstance>
  Manager::listed(const std::string &text)
  {
    const auto instances =
      Registry::instance().instances(text,
                                     "Postprocess/List of postprocessors",
                                     "postprocessor");
    for (const auto &instance : instances)
      require(instance.name != solution_output_name &&
                instance.name != crack_output_name,
              "Postprocess/List of postprocessors: `" + instance.name +
                "' is the name of the output that Output/Write solution and "
                "Write cracks switch on; choose another name.");
    return instances;
  }

  void
  Manager::parse_parameters(dealii::ParameterHandler    &prm,
                            const RunParameters::Output &output)
  {
    members.clear();
    prm.enter_subsection("Postprocess");
    for (const auto &instance : listed(prm.get("List of postprocessors")))
      members.push_back(
        {Registry::instance().create_and_parse(instance, "postprocessor", prm),
         instance.name == instance.plugin ? "" : instance.name + ":"});
    prm.leave_subsection();

    // The grain fields and the crack surfaces are postprocessors that write
    // files at the output times rather than history columns.
    const auto add_output = [&](std::unique_ptr<Postprocessor> postprocessor,
                                const std::string             &name) {
      postprocessor->name = name;
      members.push_back({std::move(postprocessor), ""});
    };
    if (output.write_solution)
      {
        add_output(std::make_unique<SolutionOutput>(), solution_output_name);
        if (output.write_cracks)
          add_output(std::make_unique<CrackOutput>(), crack_output_name);
      }
    // Asked every step (output_due()), so found once here.
    any_writes_output       = false;
    any_needs_normal_forces = false;
    for (const auto &member : members)
      {
        any_writes_output =
          any_writes_output || member.postprocessor->writes_output();
        any_needs_normal_forces =
          any_needs_normal_forces ||
          member.postprocessor->needs_interface_normal_forces();
      }
  }

  void
  Manager::initialize(const SimulatorAccess &simulator)
  {
    for (auto &member : members)
      member.postprocessor->initialize(simulator);
  }

  void
  Manager::interfaces_changed(const SimulatorAccess &simulator)
  {
    for (auto &member : members)
      member.postprocessor->interfaces_changed(simulator);
  }

  void
  Manager::evaluate(const SimulatorAccess    &simulator,
                    HistoryColumns           &columns,
                    std::vector<SummaryKind> &kinds)
  {
    for (auto &member : members)
      {
        const ScopedWallTime timed(member.seconds);
        const std::size_t    first = columns.size();
        member.postprocessor->evaluate(simulator, columns);
        for (std::size_t i = first; i < columns.size(); ++i)
          {
            kinds.push_back(
              member.postprocessor->summary_kind(columns[i].first));
            columns[i].first = member.column_prefix + columns[i].first;
          }
      }
  }

  void
  Manager::write_output(const SimulatorAccess &simulator)
  {
    for (auto &member : members)
      {
        const ScopedWallTime timed(member.seconds);
        member.postprocessor->write_output(simulator);
      }
  }

  std::vector<std::string>
  Manager::finish(const SimulatorAccess &simulator)
  {
    std::vector<std::string> unreached;
    for (auto &member : members)
      {
        const ScopedWallTime timed(member.seconds);
        member.postprocessor->finish(simulator);
        for (const auto &sentence :
             member.postprocessor->unreached_results(simulator))
          unreached.push_back(member.postprocessor->name + ": " + sentence);
      }
    return unreached;
  }

  std::vector<std::pair<std::string, double>>
  Manager::wall_times() const
  {
    std::vector<std::pair<std::string, double>> times;
    for (const auto &member : members)
      times.emplace_back(member.postprocessor->name, member.seconds);
    return times;
  }

  bool
  Manager::writes_output() const
  {
    return any_writes_output;
  }

  bool
  Manager::needs_interface_normal_forces() const
  {
    return any_needs_normal_forces;
  }

  void
  Manager::save_state(SavedState &state) const
  {
    for (const auto &member : members)
      {
        SavedState saved;
        member.postprocessor->save_state(saved);
        state["postprocessor:" + member.postprocessor->name] =
          encode_state(saved);
      }
  }

  void
  Manager::load_state(const SavedState &state)
  {
    for (auto &member : members)
      member.postprocessor->load_state(decode_state(
        saved_entry(state, "postprocessor:" + member.postprocessor->name)));
  }
} // namespace GrainFrac::Postprocessors
