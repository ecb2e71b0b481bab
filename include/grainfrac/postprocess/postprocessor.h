#ifndef grainfrac_postprocess_postprocessor_h
#define grainfrac_postprocess_postprocessor_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <grainfrac/core/plugin_base.h>
#include <grainfrac/core/plugin_registry.h>
#include <grainfrac/output/history_file.h>
#include <grainfrac/output/summary_values.h>

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace GrainFrac
{
  class SimulatorAccess;

  namespace Postprocessors
  {
    /**
     * Looks at the run at its history and output times. evaluate() computes
     * figures at each history time and appends them as named columns of
     * history.csv; summary.json reports one value of each column, as
     * summary_kind() declares. Values must be reduced over all MPI ranks
     * (every rank returns the same numbers). write_output() writes files at
     * the output times (Output/Solution interval): the grain fields and the
     * crack surfaces are postprocessors of this kind.
     */
    class Postprocessor : public PluginBase
    {
    public:
      /** Called once the simulator is set up, before the first step. */
      virtual void
      initialize(const SimulatorAccess &simulator);

      /**
       * Called when extrinsic insertion has added faces to the interface
       * set (SimulatorAccess::interfaces(): its batches and lanes are then
       * new), for a postprocessor that keeps something per face; nothing by
       * default. Collective.
       */
      virtual void
      interfaces_changed(const SimulatorAccess &simulator);

      /** Appends this postprocessor's columns; none by default. */
      virtual void
      evaluate(const SimulatorAccess &simulator, HistoryColumns &columns);

      /**
       * Writes this postprocessor's files for the current step, at the
       * output times and the last step (collective); nothing by default.
       */
      virtual void
      write_output(const SimulatorAccess &simulator);

      /**
       * Called once after the last step (collective), for what must be
       * complete when the run ends; nothing by default.
       */
      virtual void
      finish(const SimulatorAccess &simulator);

      /**
       * Whether write_output() writes anything (false by default): the run
       * computes the state an output needs only at the output times of a
       * run that writes some.
       */
      virtual bool
      writes_output() const;

      /**
       * Whether evaluate() reads SimulatorAccess::
       * interface_normal_forces() (false by default): the steps that a
       * history row follows then record them in their own face pass.
       */
      virtual bool
      needs_interface_normal_forces() const;

      /**
       * How summary.json condenses the column @p column that this
       * postprocessor adds: its maximum, its largest magnitude or its final
       * value. `final' unless a postprocessor says otherwise.
       */
      virtual SummaryKind
      summary_kind(const std::string &column) const;

      /**
       * What this postprocessor's figures had not reached when the run
       * ended, one sentence each, with how much longer to run: a strength
       * whose peak is the last row, a split that never came. The run prints
       * them and lists them in summary.json's "warnings", so that a figure
       * is not read as a result it is not. Called after finish(), on every
       * rank alike. None by default.
       */
      virtual std::vector<std::string>
      unreached_results(const SimulatorAccess &simulator) const;
    };

    using Registry = PluginRegistry<Postprocessor>;

    /**
     * Refuses, naming Postprocess/@p name, a run that inserts interfaces
     * (SimulatorAccess::inserts_interfaces()): for a postprocessor that keeps
     * per-face data of the interface set as it starts.
     */
    void
    require_interfaces_from_the_start(const SimulatorAccess &simulator,
                                      const std::string     &name);

    /** The smallest and the largest coordinates of the whole mesh (m), its
     * bounding box; collective. */
    std::pair<dealii::Point<3>, dealii::Point<3>>
    mesh_bounds(const SimulatorAccess &simulator);

    /**
     * The broken area (m^2) of each of @p n_groups groups of interface
     * faces: the weights of the integration points with damage 1 that are
     * not initial cracks, summed exactly over all ranks. @p face_group
     * holds each face's group (index batch * simd_width + lane), or -1 for
     * a face in none. With @p projection_axis below 3, each point's area is
     * projected on the plane normal to that axis. A law without damage
     * breaks nothing. Collective.
     */
    std::vector<double>
    broken_area_by_group(const SimulatorAccess  &simulator,
                         const std::vector<int> &face_group,
                         unsigned int            n_groups,
                         unsigned int            projection_axis = 3);

    /** The extent of the whole mesh along x, y and z (m); collective. */
    std::array<double, 3>
    mesh_extent(const SimulatorAccess &simulator);

    /**
     * The area (m^2) of the boundary faces that active load @p load acts
     * on, projected on the plane normal to @p axis: the cross-section a
     * platen load presses, for any specimen shape; summed exactly over the
     * ranks; collective.
     */
    double
    loaded_area(const SimulatorAccess &simulator,
                const unsigned int     load,
                const unsigned int     axis);

    /** Numbers of broken interfaces by failure mode, over all ranks. */
    struct CrackCounts
    {
      double tensile;
      double shear;
    };

    /**
     * The tensile and shear cracks of the interface law's statistics (0 for
     * a law without damage), summed over the ranks; collective.
     */
    CrackCounts
    crack_counts(const SimulatorAccess &simulator);

    /**
     * The position of the active load @p name in the simulator's loads; an
     * error names the parameter @p entry if there is none.
     */
    unsigned int
    active_load_index(const SimulatorAccess &simulator,
                      const std::string     &name,
                      const std::string     &entry);
  } // namespace Postprocessors
} // namespace GrainFrac

#define GRAINFRAC_REGISTER_POSTPROCESSOR(classname, name, description)  \
  GRAINFRAC_REGISTER_PLUGIN(::GrainFrac::Postprocessors::Postprocessor, \
                            classname,                                  \
                            name,                                       \
                            description)

#endif
