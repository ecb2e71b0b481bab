#include "parallel_hdf5.h"

namespace GrainFrac
{
  namespace HDF5Calls
  {
    void
    write_rows(const hid_t        file,
               const std::string &path,
               const hid_t        type,
               const void        *data,
               const hsize_t      offset,
               const hsize_t      count,
               const hsize_t      total,
               const hsize_t      width,
               const std::string &file_name)
    {
      const int     rank    = width > 1 ? 2 : 1;
      const hsize_t dims[2] = {total, width};
      const hid_t   space   = H5Screate_simple(rank, dims, nullptr);
      const hid_t   dataset = checked(H5Dcreate2(file,
                                               path.c_str(),
                                               type,
                                               space,
                                               H5P_DEFAULT,
                                               H5P_DEFAULT,
                                               H5P_DEFAULT),
                                    "create " + path,
                                    file_name);
      if (total > 0)
        {
          const hsize_t start[2]  = {offset, 0};
          const hsize_t extent[2] = {count, width};
          const hsize_t one[1]    = {1};
          hid_t         memory;
          if (count > 0)
            {
              H5Sselect_hyperslab(
                space, H5S_SELECT_SET, start, nullptr, extent, nullptr);
              memory = H5Screate_simple(rank, extent, nullptr);
            }
          else
            {
              H5Sselect_none(space);
              memory = H5Screate_simple(1, one, nullptr);
              H5Sselect_none(memory);
            }
          const hid_t transfer = H5Pcreate(H5P_DATASET_XFER);
          H5Pset_dxpl_mpio(transfer, H5FD_MPIO_COLLECTIVE);
          static const double dummy  = 0;
          const herr_t        status = H5Dwrite(
            dataset, type, memory, space, transfer, count > 0 ? data : &dummy);
          H5Pclose(transfer);
          H5Sclose(memory);
          checked(status, "write " + path, file_name);
        }
      H5Dclose(dataset);
      H5Sclose(space);
    }

    std::pair<unsigned long long, unsigned long long>
    offset_and_total(const unsigned long long count, MPI_Comm communicator)
    {
      unsigned long long offset = 0, total = 0;
      MPI_Exscan(
        &count, &offset, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, communicator);
      int rank = 0;
      MPI_Comm_rank(communicator, &rank);
      if (rank == 0)
        offset = 0; // MPI_Exscan leaves rank 0's result undefined
      MPI_Allreduce(
        &count, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, communicator);
      return {offset, total};
    }
  } // namespace HDF5Calls
} // namespace GrainFrac
