#ifndef grainfrac_output_history_file_h
#define grainfrac_output_history_file_h

#include <mpi.h>

#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace GrainFrac
{
  /** A named value of one row of history.csv. */
  using HistoryColumns = std::vector<std::pair<std::string, double>>;

  /**
   * history.csv: one row per history time, `time`, `step`, then the columns
   * the postprocessors add, in the order of the first row. Rank 0 writes;
   * the values are already reduced over all ranks. Rows are flushed so that
   * a run that stops early keeps its history.
   */
  class HistoryFile
  {
  public:
    HistoryFile(const std::string &file_name, MPI_Comm communicator);

    void
    write_row(const HistoryColumns &columns);

  private:
    bool                     is_writer;
    std::ofstream            file;
    std::vector<std::string> header;
  };
} // namespace GrainFrac

#endif
