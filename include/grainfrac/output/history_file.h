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
    /**
     * Starts a new history.csv (@p rows_kept = 0), or continues that of a
     * run restarted from a checkpoint taken after @p rows_kept rows: later
     * rows (written after the checkpoint, before the run stopped) are
     * dropped, so that none is duplicated. An error if the file has fewer
     * rows. Collective.
     */
    HistoryFile(const std::string &file_name,
                MPI_Comm           communicator,
                std::size_t        rows_kept = 0);

    void
    write_row(const HistoryColumns &columns);

    /** Rows written so far, those kept on restart included. */
    std::size_t
    n_rows() const
    {
      return rows;
    }

  private:
    /** Digits after the point of every value, in scientific notation. */
    static constexpr int significant_decimals = 12;

    bool          is_writer;
    std::ofstream file;
    std::string   line; // the row being formatted, kept for its capacity
    std::vector<std::string> header;
    std::size_t              rows = 0;
  };
} // namespace GrainFrac

#endif
