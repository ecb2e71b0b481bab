#ifndef grainfrac_postprocess_crack_statistics_h
#define grainfrac_postprocess_crack_statistics_h

#include <deal.II/base/point.h>

#include <grainfrac/postprocess/postprocessor.h>

#include <vector>

namespace GrainFrac
{
  namespace Postprocessors
  {
    /**
     * The counts the interface law reports (for the cohesive law: damaged
     * interfaces, tensile, shear and initial cracks), summed over all ranks,
     * as history columns.
     */
    class CrackStatistics : public Postprocessor
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      /** Keeps every face's centre, which every row of a crack weighs. */
      void
      initialize(const SimulatorAccess &simulator) override;

      /** The face centres of the faces as they are now. */
      void
      interfaces_changed(const SimulatorAccess &simulator) override;

      void
      evaluate(const SimulatorAccess &simulator,
               HistoryColumns        &columns) override;

      SummaryKind
      summary_kind(const std::string &column) const override;

    private:
      // The centre of face (batch, lane) at batch * simd_width + lane: from
      // the mesh's cells once, not at every row (a deal.II face iterator per
      // damaged face cost a fracturing run a tenth of its step).
      std::vector<dealii::Point<3>> face_centres;
    };
  } // namespace Postprocessors
} // namespace GrainFrac

#endif
