// Small helpers for the HDF5 C calls of the checkpoint writer and reader
// (not installed: only the two checkpoint sources include it).
#ifndef grainfrac_source_checkpoint_hdf5_calls_h
#define grainfrac_source_checkpoint_hdf5_calls_h

#include <grainfrac/core/error.h>

#include <hdf5.h>

#include <string>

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
              "checkpoint `" + file + "': cannot " + what +
                " (is the disk full, or the file not a GrainFrac "
                "checkpoint?).");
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

    /** The data set name for part @p part of the item @p name. */
    inline std::string
    dataset_name(const std::string &name, const char *part)
    {
      return "/" + name + "/" + part;
    }
  } // namespace HDF5Calls
} // namespace GrainFrac

#endif
