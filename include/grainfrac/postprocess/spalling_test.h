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
     * and S_w the wave speed given as a parameter. The spall positions come
     * from the crack statistics (crack_centroid_*) and from cracks.pvd.
     */
    class SpallingTest : public Postprocessor
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      void
      parse_parameters(dealii::ParameterHandler &prm) override;

      void
      initialize(const Simulator &simulator) override;

      void
      evaluate(const Simulator &simulator, HistoryColumns &columns) override;

    private:
      unsigned int             free_end_id = 1;
      unsigned int             axis        = 0;
      double                   wave_speed  = 0;
      double                   density     = 0;
      std::vector<std::size_t> free_end_offsets; // x-velocity offsets
      double                   peak_velocity     = 0;
      double                   pullback_velocity = 0;
      double                   outward_sign      = 1;
    };
  } // namespace Postprocessors
} // namespace GrainFrac

#endif
