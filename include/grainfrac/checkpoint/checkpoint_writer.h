#ifndef grainfrac_checkpoint_checkpoint_writer_h
#define grainfrac_checkpoint_checkpoint_writer_h

#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

namespace GrainFrac
{
  /**
   * Writes one checkpoint: a single HDF5 file written by all ranks together
   * (parallel HDF5 over MPI-IO), whatever their number.
   *
   * Three kinds of data go in, each under a name:
   * - records: rows of a fixed width, each under a partition-independent key
   *   (a cell key, a face key). Every rank writes the rows it owns; a restart
   *   on any number of ranks finds its rows by key (checkpoint_reader.h).
   * - rank sums: a short vector per rank whose sum over the ranks is what the
   *   run reports (work of a load, dissipated energy). A restart on the same
   *   number of ranks gets each rank's own values back, so that the sums are
   *   formed in the same order and stay bitwise; on another number, rank 0
   *   gets the totals.
   * - texts: the same on every rank (rank 0's is written): parameters, the
   *   plugins' saved states, output records.
   *
   * The file is written under a temporary name and renamed when complete,
   * after fsync: a run killed while writing leaves the previous checkpoint
   * as the newest complete one. All member functions are collective.
   */
  class CheckpointWriter
  {
  public:
    CheckpointWriter(const std::string &file_name, MPI_Comm communicator);

    /** Closes the file; without commit() the temporary file is removed. */
    ~CheckpointWriter();

    CheckpointWriter(const CheckpointWriter &) = delete;
    CheckpointWriter &
    operator=(const CheckpointWriter &) = delete;

    /** @p values holds keys.size() rows of @p width doubles. */
    void
    write_records(const std::string                &name,
                  const std::vector<std::uint64_t> &keys,
                  const std::vector<double>        &values,
                  unsigned int                      width);

    /** The same length on every rank. */
    void
    write_rank_sums(const std::string &name, const std::vector<double> &values);

    void
    write_text(const std::string &name, const std::string &text);

    /** Closes the file, flushes it to disk and gives it its final name. */
    void
    commit();

  private:
    void
    close();

    /** The group that holds the data sets of item @p name. */
    void
    create_group(const std::string &name);

    std::string final_name;
    std::string partial_name;
    MPI_Comm    communicator;
    long long   file = -1; // hid_t, kept out of this header
  };
} // namespace GrainFrac

#endif
