#ifndef grainfrac_output_history_file_h
#define grainfrac_output_history_file_h

#include <mpi.h>

#include <chrono>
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
   * the values are already reduced over all ranks. The rows reach the file
   * with the first row written flush_interval or more after the last
   * flush (a flush per row, a system call, costs a small case as much as
   * its step), with every progress line, before every checkpoint (flush())
   * and when the file closes, which an error and a stop signal do too: a
   * run that stops early keeps its history, and one can follow a run's
   * rows as they come.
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

    /** Writes the rows so far to the file (a checkpoint's rows). */
    void
    flush();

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
    /** The longest a written row waits before it reaches the file. */
    static constexpr std::chrono::milliseconds flush_interval{10};
    // The first row is flushed at once.
    std::chrono::steady_clock::time_point last_flush;
  };
} // namespace GrainFrac

#endif
