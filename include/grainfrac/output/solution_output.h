#ifndef grainfrac_output_solution_output_h
#define grainfrac_output_solution_output_h

#include <grainfrac/output/output_series.h>

#include <mpi.h>

#include <string>
#include <utility>
#include <vector>

namespace GrainFrac
{
  class Simulator;

  /**
   * The ParaView time series solution.pvd: one .pvtu record per output time,
   * with a .vtu piece per rank. Point fields (discontinuous across the
   * interfaces, as the FE_DGQ(1) field is): displacement and velocity. Cell
   * fields: the volume-averaged stress (six components) and its von Mises
   * value, material id, grain id and MPI rank.
   */
  class SolutionOutput
  {
  public:
    SolutionOutput(const std::string &directory,
                   MPI_Comm           communicator,
                   OutputFormat       format = OutputFormat::vtu);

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
