#ifndef grainfrac_output_solution_output_h
#define grainfrac_output_solution_output_h

#include <grainfrac/output/output_format.h>
#include <grainfrac/output/xdmf_series.h>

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

    /** The records written so far, for a checkpoint. */
    const std::vector<std::pair<double, std::string>> &
    written_records() const
    {
      return format == OutputFormat::vtu ? records : xdmf.written_records();
    }

    /** Continues the series of a run restarted from a checkpoint. */
    void
    continue_records(
      const std::vector<std::pair<double, std::string>> &earlier_records)
    {
      if (format == OutputFormat::vtu)
        records = earlier_records;
      else
        xdmf.continue_records(earlier_records);
    }

  private:
    std::string                                 directory;
    MPI_Comm                                    communicator;
    OutputFormat                                format;
    std::vector<std::pair<double, std::string>> records; // .pvd, for vtu
    XdmfSeries                                  xdmf;    // for hdf5
  };
} // namespace GrainFrac

#endif
