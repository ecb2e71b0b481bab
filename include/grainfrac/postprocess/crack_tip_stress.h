#ifndef grainfrac_postprocess_crack_tip_stress_h
#define grainfrac_postprocess_crack_tip_stress_h

#include <grainfrac/postprocess/postprocessor.h>

#include <array>
#include <vector>

namespace GrainFrac
{
  namespace Postprocessors
  {
    /**
     * The stress ahead of a crack tip measured on the interfaces (METHOD 5.2):
     * the interfaces on the crack plane y = y_0 beyond the tip x_0 are
     * grouped in segments [x_0 + k L, x_0 + (k + 1) L) of the segment length
     * L, and the stress of segment k is F_k / A_k, the normal force of its
     * interfaces over their area; columns crack_tip_stress_<k> (Pa, k = 1,
     * 2, ...) at r_k = (k - 1/2) L from the tip.
     */
    class CrackTipStress : public Postprocessor
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      void
      parse_parameters(dealii::ParameterHandler &prm) override;

      /** Finds the faces on the plane ahead of the tip. */
      void
      initialize(const SimulatorAccess &simulator) override;

      void
      evaluate(const SimulatorAccess &simulator,
               HistoryColumns        &columns) override;

      /** The forces on the plane come from the step's own face pass. */
      bool
      needs_interface_normal_forces() const override;

      SummaryKind
      summary_kind(const std::string &column) const override;

    private:
      double       plane_y        = 0;
      double       tip_x          = 0;
      double       segment_length = 0;
      unsigned int n_segments     = 10;
      // The faces on the plane ahead of the tip: (batch, lane, segment).
      std::vector<std::array<unsigned int, 3>> faces_ahead;
      std::vector<bool> batches_ahead; // the batches of faces_ahead
    };
  } // namespace Postprocessors
} // namespace GrainFrac

#endif
