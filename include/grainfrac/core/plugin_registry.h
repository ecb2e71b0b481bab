#ifndef grainfrac_core_plugin_registry_h
#define grainfrac_core_plugin_registry_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <grainfrac/core/error.h>
#include <grainfrac/core/plugin_base.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace GrainFrac
{
  /**
   * An entry of a list of plugins (`Boundary conditions/Active loads',
   * `Postprocess/List of postprocessors'): the plugin, under its own name
   * (`velocity') or as an instance with a name of its own (`top:
   * velocity'), which reads the subsection of that name, so that a file can
   * hold two plugins of one kind.
   */
  struct PluginInstance
  {
    std::string name;   // the subsection it reads; names its history columns
    std::string plugin; // the registered plugin it is
  };

  /**
   * A table of the implementations of one plugin system (geometries, boundary
   * loads, interface laws, postprocessors), filled by static registration
   * objects in each plugin's .cc file, as ASPECT does. Every registered plugin
   * declares its parameters in its own subsection (named after the plugin), so
   * that `--print-parameters` documents all of them; its description becomes
   * the documentation of the selection parameter.
   */
  template <typename InterfaceType>
  class PluginRegistry
  {
    static_assert(std::is_base_of_v<PluginBase, InterfaceType>,
                  "every plugin interface derives from PluginBase");

  public:
    using Factory  = std::function<std::unique_ptr<InterfaceType>()>;
    using Declarer = std::function<void(dealii::ParameterHandler &)>;

    struct Entry
    {
      std::string description;
      Declarer    declare_parameters;
      Factory     create;
    };

    static PluginRegistry &
    instance()
    {
      static PluginRegistry registry;
      return registry;
    }

    void
    add(const std::string &name,
        const std::string &description,
        const Declarer    &declare_parameters,
        const Factory     &create)
    {
      if (entries.count(name) > 0)
        duplicates.push_back(name);
      entries[name] = Entry{description, declare_parameters, create};
    }

    /**
     * Fails if two plugins registered the same name (a user library that
     * reuses a built-in name), which would otherwise replace one silently.
     */
    void
    check_unique_names(const std::string &what) const
    {
      require(duplicates.empty(),
              "two " + what + " plugins are registered as `" +
                (duplicates.empty() ? std::string() : duplicates.front()) +
                "'; rename the one in your plugin library.");
    }

    /** Names separated by '|', for a Patterns::Selection or MultipleSelection.
     */
    std::string
    pattern_string() const
    {
      std::string names;
      for (const auto &entry : entries)
        names += (names.empty() ? "" : "|") + entry.first;
      return names;
    }

    /** A paragraph per plugin, for the help text of the selection entry. */
    std::string
    documentation() const
    {
      std::string text;
      for (const auto &entry : entries)
        text += "\n`" + entry.first + "': " + entry.second.description;
      return text;
    }

    /**
     * The entries of the list @p text of the entry @p entry, `PLUGIN' or
     * `NAME: PLUGIN' separated by commas; checks that each is a registered
     * plugin (a @p what, for the message) and that the names are unique and
     * not another plugin's.
     */
    std::vector<PluginInstance>
    instances(const std::string &text,
              const std::string &entry,
              const std::string &what) const
    {
      std::vector<PluginInstance> result;
      for (const auto &item : dealii::Utilities::split_string_list(text))
        {
          const auto     colon = item.find(':');
          PluginInstance instance;
          instance.name   = dealii::Utilities::trim(item.substr(0, colon));
          instance.plugin = colon == std::string::npos
                              ? instance.name
                              : dealii::Utilities::trim(item.substr(colon + 1));
          require(entries.count(instance.plugin) > 0,
                  entry + ": `" + instance.plugin + "' is not a " + what +
                    " (known: " + pattern_string() + ").");
          require(!instance.name.empty() &&
                    instance.name.find_first_of("/=#:") == std::string::npos,
                  entry + ": `" + item +
                    "' needs a name without `/', `=', `#' or `:'.");
          require(instance.name == instance.plugin ||
                    entries.count(instance.name) == 0,
                  entry + ": the instance name `" + instance.name +
                    "' is the name of another plugin.");
          for (const auto &earlier : result)
            require(earlier.name != instance.name,
                    entry + ": `" + instance.name +
                      "' is named twice; give each its own name (`first: " +
                      instance.plugin + ", second: " + instance.plugin + "').");
          result.push_back(instance);
        }
      return result;
    }

    /**
     * Declares the entries of each named instance of @p instances in the
     * subsection of its name (the plugins' own subsections are declared by
     * declare_all_parameters()).
     */
    void
    declare_instance_parameters(
      dealii::ParameterHandler          &prm,
      const std::vector<PluginInstance> &instances) const
    {
      for (const auto &instance : instances)
        if (entries.count(instance.name) == 0 &&
            entries.count(instance.plugin) > 0 &&
            entries.at(instance.plugin).declare_parameters)
          {
            prm.enter_subsection(instance.name);
            entries.at(instance.plugin).declare_parameters(prm);
            prm.leave_subsection();
          }
    }

    /** The plugin of @p instance, created, named and parsed. */
    std::unique_ptr<InterfaceType>
    create_and_parse(const PluginInstance     &instance,
                     const std::string        &what,
                     dealii::ParameterHandler &prm) const
    {
      return create_and_parse(instance.plugin, what, prm, instance.name);
    }

    /** Lets each plugin declare its entries in a subsection of its own name. */
    void
    declare_all_parameters(dealii::ParameterHandler &prm) const
    {
      for (const auto &entry : entries)
        if (entry.second.declare_parameters)
          {
            prm.enter_subsection(entry.first);
            entry.second.declare_parameters(prm);
            prm.leave_subsection();
          }
    }

    std::unique_ptr<InterfaceType>
    create(const std::string &name, const std::string &what) const
    {
      const auto entry = entries.find(name);
      require(entry != entries.end(),
              "Unknown " + what + " `" + name +
                "'. Known: " + pattern_string());
      return entry->second.create();
    }

    /**
     * The one create-enter-parse step of every plugin system: creates the
     * plugin @p name, gives it its name (PluginBase::name, used in its
     * messages and history columns), and lets it read its entries
     * from the subsection of that name of the current one in @p prm.
     */
    std::unique_ptr<InterfaceType>
    create_and_parse(const std::string        &name,
                     const std::string        &what,
                     dealii::ParameterHandler &prm) const
    {
      return create_and_parse(name, what, prm, name);
    }

    /**
     * The same for an instance of the plugin @p name with a name of its
     * own, @p instance, whose subsection it reads.
     */
    std::unique_ptr<InterfaceType>
    create_and_parse(const std::string        &name,
                     const std::string        &what,
                     dealii::ParameterHandler &prm,
                     const std::string        &instance) const
    {
      auto plugin  = create(name, what);
      plugin->name = instance;
      prm.enter_subsection(instance);
      plugin->parse_parameters(prm);
      prm.leave_subsection();
      return plugin;
    }

    const std::map<std::string, Entry> &
    all() const
    {
      return entries;
    }

  private:
    std::map<std::string, Entry> entries;
    std::vector<std::string>     duplicates;
  };

  /**
   * Registers a plugin class at library load time. Used through the
   * GRAINFRAC_REGISTER_* macros at the end of each plugin's .cc file.
   */
  template <typename InterfaceType, typename PluginType>
  struct PluginRegistration
  {
    PluginRegistration(const std::string &name, const std::string &description)
    {
      PluginRegistry<InterfaceType>::instance().add(
        name,
        description,
        [](dealii::ParameterHandler &prm) {
          PluginType::declare_parameters(prm);
        },
        []() { return std::make_unique<PluginType>(); });
    }
  };
} // namespace GrainFrac

#define GRAINFRAC_PLUGIN_CONCAT_(a, b) a##b
#define GRAINFRAC_PLUGIN_CONCAT(a, b) GRAINFRAC_PLUGIN_CONCAT_(a, b)

/** Registers @p classname as an implementation of @p interface under @p name.
 */
#define GRAINFRAC_REGISTER_PLUGIN(interface, classname, name, description)     \
  namespace                                                                    \
  {                                                                            \
    const ::GrainFrac::PluginRegistration<interface, classname>                \
      GRAINFRAC_PLUGIN_CONCAT(grainfrac_registration_, __LINE__)(name,         \
                                                                 description); \
  }

#endif
