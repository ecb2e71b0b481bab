#ifndef grainfrac_core_plugin_base_h
#define grainfrac_core_plugin_base_h

#include <deal.II/base/parameter_handler.h>

#include <grainfrac/checkpoint/saved_state.h>

#include <string>

namespace GrainFrac
{
  /**
   * What every plugin of every plugin system (geometry models, boundary
   * loads, interface laws, postprocessors) has, as ASPECT's plugin
   * interfaces do: a name, its entries, and its state across a restart.
   * Each system's interface adds what its plugins compute, and how they are
   * set up, which differs: a geometry builds a mesh, a law gets the
   * interfaces, a postprocessor the simulator.
   *
   * A plugin class also has a static declare_parameters(ParameterHandler &)
   * that declares its entries; the registry calls both in the plugin's
   * subsection.
   */
  class PluginBase
  {
  public:
    virtual ~PluginBase() = default;

    /** Reads the plugin's entries; the caller has entered its subsection. */
    virtual void
    parse_parameters(dealii::ParameterHandler &prm);

    /**
     * Adds what the plugin must keep across a restart (running peaks,
     * flags, events: global values, the same on every rank) to @p state;
     * nothing by default. Write doubles with exact_text() so that a restart
     * is bitwise.
     */
    virtual void
    save_state(SavedState &state) const;

    /**
     * Gets back what save_state() wrote, after the plugin was set up again
     * on restart; nothing by default.
     */
    virtual void
    load_state(const SavedState &state);

    /**
     * The name the plugin was created under: the registered name, or that
     * of a named instance (`top: velocity'), which is also the subsection
     * it reads; use it in messages (`"Postprocess/" + name + "/Points"').
     * Loads name their force columns with it; the postprocessor manager
     * prefixes a named instance's columns itself.
     */
    std::string name;
  };
} // namespace GrainFrac

#endif
