#ifndef grainfrac_output_output_series_h
#define grainfrac_output_output_series_h

#include <deal.II/base/data_out_base.h>

#include <grainfrac/checkpoint/saved_state.h>
#include <grainfrac/output/output_format.h>
#include <grainfrac/output/xdmf_series.h>

#include <mpi.h>

#include <future>

#include <string>
#include <utility>
#include <vector>

namespace GrainFrac
{
  /**
   * A time series of deal.II patches in the format of `Output/Format':
   * `<stem>.pvd' with a .pvtu record (and .vtu files) per time, or
   * `<stem>.xdmf' with one .h5 per time (XdmfSeries). The solution and the
   * crack output each write one; the record list is what a checkpoint keeps
   * (save_state(), load_state()).
   */
  class OutputSeries
  {
  public:
    using Records = std::vector<std::pair<double, std::string>>;

    OutputSeries(const std::string &directory,
                 const std::string &stem,
                 MPI_Comm           communicator,
                 OutputFormat       format);

    /** Waits for a piece still being written (wait_until_written()). */
    ~OutputSeries();

    /**
     * Writes one time: @p names name each data row of the patches, @p vectors
     * the ranges that form vectors. VTU output goes to one piece per rank
     * (@p vtu_files = 0) or to that many files that the ranks write together
     * (MPI-IO). Collective.
     *
     * Where the node has a hardware thread to spare (more than ranks on
     * it), a piece per rank is written by a thread of its own while the run
     * goes on (the records, .pvtu and .pvd are written at once): the writer
     * makes no MPI call, and zlib compression of a piece costs tens of time
     * steps. Everything else is written before write() returns.
     */
    template <int dim>
    void
    write(std::vector<dealii::DataOutBase::Patch<dim, 3>> patches,
          const std::vector<std::string>                 &names,
          const XdmfSeries::VectorRanges                 &vectors,
          double                                          time,
          unsigned int                                    step,
          unsigned int                                    vtu_files);

    /**
     * Returns once the piece of the last write() is on disk; an InputError
     * on every rank names the file if a rank could not write it. Called
     * before the next write, before a checkpoint records the series, and
     * after the last step. Collective.
     */
    void
    wait_until_written() const;

    /**
     * The record list, as a checkpoint keeps it; the pieces it lists are on
     * disk when it returns.
     */
    void
    save_state(SavedState &state) const
    {
      wait_until_written();
      state["records"] = encode_records(written_records());
    }

    /** Continues the series of a run restarted from a checkpoint. */
    void
    load_state(const SavedState &state)
    {
      continue_records(decode_records(saved_entry(state, "records")));
    }

  private:
    /** wait_until_written() on this rank alone. */
    void
    finish_piece() const;

    /** The records written so far, for a checkpoint. */
    const Records &
    written_records() const
    {
      return format == OutputFormat::vtu ? pvd_records : xdmf.written_records();
    }

    /** Continues the series with @p earlier_records. */
    void
    continue_records(const Records &earlier_records)
    {
      if (format == OutputFormat::vtu)
        pvd_records = earlier_records;
      else
        xdmf.continue_records(earlier_records);
    }

    std::string  directory;
    std::string  stem;
    MPI_Comm     communicator;
    OutputFormat format;
    Records      pvd_records; // for vtu
    XdmfSeries   xdmf;        // for hdf5
    /** The piece being written by its thread, and its file name. */
    mutable std::future<bool> piece_written;
    std::string               piece_file;
    bool                      write_in_background = false;
  };
} // namespace GrainFrac

#endif
