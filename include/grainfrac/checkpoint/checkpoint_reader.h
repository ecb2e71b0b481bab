#ifndef grainfrac_checkpoint_checkpoint_reader_h
#define grainfrac_checkpoint_checkpoint_reader_h

#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

namespace GrainFrac
{
  /**
   * Reads a checkpoint written by CheckpointWriter, on any number of ranks.
   * All member functions are collective; failures throw an InputError that
   * names the file.
   */
  class CheckpointReader
  {
  public:
    CheckpointReader(const std::string &file_name, MPI_Comm communicator);
    ~CheckpointReader();

    CheckpointReader(const CheckpointReader &) = delete;
    CheckpointReader &
    operator=(const CheckpointReader &) = delete;

    /** The number of ranks that wrote the file. */
    unsigned int
    writer_ranks() const
    {
      return n_writer_ranks;
    }

    bool
    has(const std::string &name) const;

    /**
     * The rows of @p name for @p keys, in their order (keys.size() rows of
     * @p width); a key without a row is an error (the mesh has changed).
     */
    std::vector<double>
    read_records(const std::string                &name,
                 const std::vector<std::uint64_t> &keys,
                 unsigned int                      width) const;

    /**
     * This rank's values if as many ranks wrote the file as read it; else
     * the totals over the writing ranks on rank 0 and zeros elsewhere.
     */
    std::vector<double>
    read_rank_sums(const std::string &name) const;

    std::string
    read_text(const std::string &name) const;

  private:
    std::string  file_name;
    MPI_Comm     communicator;
    long long    file           = -1; // hid_t
    unsigned int n_writer_ranks = 0;
  };
} // namespace GrainFrac

#endif
