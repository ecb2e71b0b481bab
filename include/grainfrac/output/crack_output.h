#ifndef grainfrac_output_crack_output_h
#define grainfrac_output_crack_output_h

#include <grainfrac/output/output_series.h>

#include <mpi.h>

#include <string>
#include <utility>
#include <vector>

namespace GrainFrac
{
  class Simulator;

  /**
   * The ParaView time series cracks.pvd (or cracks.xdmf): the damaged and
   * broken interfaces as quadrilateral surfaces, as deal.II patches written
   * by its own writers: per output time one .vtu that all ranks write
   * together (MPI-IO) with its .pvtu record, or one .h5 (XdmfSeries). Each
   * face is written once, by the rank that counts it; a time without any
   * damaged interface has no record.
   * Point fields at the face vertices: from the integration point next to
   * the vertex, damage D, failure mode (0 intact, 1 tensile, 2 shear,
   * 3 initial crack), the signed normal opening [[u]].n and the shear
   * opening |[[u]]_s| (m), the Weibull strength factor eta / eta_0 and the
   * interface type (by the pair of grain materials);
   * from the two nodes at the vertex, the opening vector [[u]] (m) and the
   * mean displacement of the two sides (m), so that `Warp By Vector' moves
   * the cracks with solution.pvd.
   */
  class CrackOutput
  {
  public:
    CrackOutput(const std::string &directory,
                MPI_Comm           communicator,
                OutputFormat       format = OutputFormat::vtu);

    /** Writes a record of the faces whose largest point damage is > 0. */
    void
    write(const Simulator &simulator);

    /** The series of the output, whose records a checkpoint keeps. */
    OutputSeries &
    series()
    {
      return output;
    }

    const OutputSeries &
    series() const
    {
      return output;
    }

  private:
    MPI_Comm     communicator;
    OutputSeries output;
  };
} // namespace GrainFrac

#endif
