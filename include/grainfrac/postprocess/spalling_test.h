#ifndef grainfrac_postprocess_spalling_test_h
#define grainfrac_postprocess_spalling_test_h

#include <grainfrac/postprocess/postprocessor.h>

#include <cstddef>
#include <vector>

namespace GrainFrac
{
  namespace Postprocessors
  {
    /**
     * The figures of a spalling bar (METHOD 5.5): the free-surface velocity,
     * the mass-weighted mean velocity of the nodes on the free end along the
     * bar axis, positive outward, its peak v_max, the lowest value after the
     * peak (the pull-back), and the dynamic tensile strength by pull-back, f_td
     * = 1/2 rho S_w (v_max - v_pullback), with rho the density of material 0
     * and S_w the wave speed given as a parameter.
     *
     * Spall planes: the interfaces normal to the axis form cross-sections at
     * distinct positions along it (a structured bar; on an irregular mesh
     * each face would be a section of its own); a section is a spall plane
     * once the broken (D = 1) share of its area, counted per integration
     * point and without initial cracks, reaches a threshold. The planes are
     * numbered in the order they form and reported by their distance from
     * the free end, so the first is the x_s of the wave-superposition
     * estimate f_td = 2 P_max x_s / (S_w (T - t_rise)).
     */
    class SpallingTest : public Postprocessor
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      void
      parse_parameters(dealii::ParameterHandler &prm) override;

      void
      initialize(const SimulatorAccess &simulator) override;

      void
      evaluate(const SimulatorAccess &simulator,
               HistoryColumns        &columns) override;

      /** The sections' forces come from the step's own face pass. */
      bool
      needs_interface_normal_forces() const override;

      SummaryKind
      summary_kind(const std::string &column) const override;

      void
      save_state(SavedState &state) const override;

      void
      load_state(const SavedState &state) override;

    private:
      /** The cross-sections of axis-normal interfaces and their areas. */
      void
      find_sections(const SimulatorAccess &simulator);

      unsigned int             free_end_id = 1;
      unsigned int             axis        = 0;
      double                   wave_speed  = 0;
      double                   density     = 0;
      std::vector<std::size_t> free_end_offsets; // x-velocity offsets
      double                   peak_velocity     = 0;
      double                   pullback_velocity = 0;
      double                   outward_sign      = 1;

      bool                      law_has_damage    = false;
      double                    spall_threshold   = 0.5;
      unsigned int              n_reported_planes = 3;
      double                    free_end_position = 0;
      std::vector<double>       section_positions; // sorted along the axis
      std::vector<double>       section_areas;     // over all ranks
      std::vector<int>          face_section;      // per batch lane, -1: none
      std::vector<bool>         section_batches; // batches with a section face
      std::vector<unsigned int> spall_planes; // sections, in order of forming
      // The largest mean normal traction each section has carried (Pa).
      std::vector<double> section_peak_traction;
    };
  } // namespace Postprocessors
} // namespace GrainFrac

#endif
