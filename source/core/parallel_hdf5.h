// Helpers for the parallel HDF5 C calls of the checkpoints and of the
// HDF5/XDMF output (internal: not installed).
#ifndef grainfrac_source_core_parallel_hdf5_h
#define grainfrac_source_core_parallel_hdf5_h

#include <grainfrac/core/error.h>

#include <hdf5.h>

#include <string>
#include <utility>

namespace GrainFrac
{
  namespace HDF5Calls
  {
    /** HDF5 prints its own error stack unless told not to. */
    inline void
    silence_error_stack()
    {
      H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }

    /** Throws an InputError naming @p file if @p status is negative. */
    inline long long
    checked(const long long    status,
            const std::string &what,
            const std::string &file)
    {
      require(status >= 0,
              "`" + file + "': cannot " + what +
                " (is the disk full, or is it not a file GrainFrac "
                "wrote?).");
      return status;
    }

    /** File access over MPI-IO, for every rank of @p communicator. */
    inline hid_t
    parallel_access(MPI_Comm communicator)
    {
      const hid_t access = H5Pcreate(H5P_FILE_ACCESS);
      H5Pset_fapl_mpio(access, communicator, MPI_INFO_NULL);
      return access;
    }

    /**
     * Creates the data set @p path of @p total rows of @p width values of
     * @p type and writes rows [offset, offset + count) of it from @p data,
     * collectively: every rank calls it, with count 0 if it has no rows.
     */
    void
    write_rows(hid_t              file,
               const std::string &path,
               hid_t              type,
               const void        *data,
               hsize_t            offset,
               hsize_t            count,
               hsize_t            total,
               hsize_t            width,
               const std::string &file_name);

    /** This rank's first row and the total, for @p count rows per rank. */
    std::pair<unsigned long long, unsigned long long>
    offset_and_total(unsigned long long count, MPI_Comm communicator);

    /** The data set name for part @p part of the item @p name. */
    inline std::string
    dataset_name(const std::string &name, const char *part)
    {
      return "/" + name + "/" + part;
    }
  } // namespace HDF5Calls
} // namespace GrainFrac

#endif
