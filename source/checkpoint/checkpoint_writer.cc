#include <grainfrac/checkpoint/checkpoint_writer.h>

#include "hdf5_calls.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

namespace GrainFrac
{
  using HDF5Calls::checked;

  namespace
  {
    /** fsync of a file or folder; false if it cannot be opened or synced. */
    bool
    sync_to_disk(const std::string &path)
    {
      const int descriptor = ::open(path.c_str(), O_RDONLY);
      if (descriptor < 0)
        return false;
      const bool synced = ::fsync(descriptor) == 0;
      ::close(descriptor);
      return synced;
    }

    /**
     * Writes rows [offset, offset + count) of a data set of @p total rows of
     * @p width values of @p type, collectively.
     */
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
  } // namespace

  CheckpointWriter::CheckpointWriter(const std::string &file_name,
                                     MPI_Comm           communicator)
      : final_name(file_name)
      , partial_name(file_name + ".partial")
      , communicator(communicator)
  {
    HDF5Calls::silence_error_stack();
    const hid_t access = HDF5Calls::parallel_access(communicator);
    file = H5Fcreate(partial_name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access);
    H5Pclose(access);
    checked(file, "create the file", partial_name);
    int size = 1;
    MPI_Comm_size(communicator, &size);
    write_text("ranks", std::to_string(size));
  }

  CheckpointWriter::~CheckpointWriter()
  {
    if (file >= 0)
      {
        close();
        int rank = 0;
        MPI_Comm_rank(communicator, &rank);
        if (rank == 0)
          std::remove(partial_name.c_str());
      }
  }

  void
  CheckpointWriter::close()
  {
    H5Fclose(file);
    file = -1;
  }

  void
  CheckpointWriter::write_records(const std::string                &name,
                                  const std::vector<std::uint64_t> &keys,
                                  const std::vector<double>        &values,
                                  const unsigned int                width)
  {
    require(values.size() == keys.size() * width,
            "checkpoint: records `" + name + "' have the wrong size.");
    // Sorted by key on each rank: p4est orders the ranks along the same
    // space-filling curve as the keys, so the whole data set is sorted and
    // the cells of any new partition are one contiguous range of it.
    std::vector<std::size_t> order(keys.size());
    for (std::size_t i = 0; i < order.size(); ++i)
      order[i] = i;
    std::sort(order.begin(), order.end(), [&](const auto a, const auto b) {
      return keys[a] < keys[b];
    });
    std::vector<std::uint64_t> sorted_keys(keys.size());
    std::vector<double>        sorted_values(values.size());
    for (std::size_t i = 0; i < order.size(); ++i)
      {
        sorted_keys[i] = keys[order[i]];
        std::copy(values.begin() + order[i] * width,
                  values.begin() + (order[i] + 1) * width,
                  sorted_values.begin() + i * width);
      }
    unsigned long long local = keys.size(), offset = 0, total = 0;
    MPI_Exscan(
      &local, &offset, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, communicator);
    int rank = 0;
    MPI_Comm_rank(communicator, &rank);
    if (rank == 0)
      offset = 0;
    MPI_Allreduce(
      &local, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, communicator);

    const hid_t group = checked(
      H5Gcreate2(file, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      "create " + name,
      partial_name);
    H5Gclose(group);
    write_rows(file,
               HDF5Calls::dataset_name(name, "keys"),
               H5T_NATIVE_UINT64,
               sorted_keys.data(),
               offset,
               local,
               total,
               1,
               partial_name);
    write_rows(file,
               HDF5Calls::dataset_name(name, "values"),
               H5T_NATIVE_DOUBLE,
               sorted_values.data(),
               offset,
               local,
               total,
               width,
               partial_name);
  }

  void
  CheckpointWriter::write_rank_sums(const std::string         &name,
                                    const std::vector<double> &values)
  {
    int rank = 0, size = 1;
    MPI_Comm_rank(communicator, &rank);
    MPI_Comm_size(communicator, &size);
    unsigned long long length = values.size(), longest = 0;
    MPI_Allreduce(
      &length, &longest, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, communicator);
    require(length == longest,
            "checkpoint: rank sums `" + name + "' differ in length.");
    if (longest == 0)
      return; // nothing to keep; the reader returns an empty vector
    const hid_t group = checked(
      H5Gcreate2(file, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      "create " + name,
      partial_name);
    H5Gclose(group);
    write_rows(file,
               HDF5Calls::dataset_name(name, "values"),
               H5T_NATIVE_DOUBLE,
               values.data(),
               rank,
               1,
               size,
               length,
               partial_name);
  }

  void
  CheckpointWriter::write_text(const std::string &name, const std::string &text)
  {
    int rank = 0;
    MPI_Comm_rank(communicator, &rank);
    unsigned long long length = text.size();
    MPI_Bcast(&length, 1, MPI_UNSIGNED_LONG_LONG, 0, communicator);
    const hid_t group = checked(
      H5Gcreate2(file, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      "create " + name,
      partial_name);
    H5Gclose(group);
    write_rows(file,
               HDF5Calls::dataset_name(name, "text"),
               H5T_NATIVE_UCHAR,
               text.data(),
               0,
               rank == 0 ? length : 0,
               length,
               1,
               partial_name);
  }

  void
  CheckpointWriter::commit()
  {
    close();
    MPI_Barrier(communicator);
    int rank = 0;
    MPI_Comm_rank(communicator, &rank);
    int published = 1;
    if (rank == 0)
      {
        published =
          sync_to_disk(partial_name) &&
          std::rename(partial_name.c_str(), final_name.c_str()) == 0 &&
          sync_to_disk(
            std::filesystem::absolute(final_name).parent_path().string());
        if (!published)
          std::remove(partial_name.c_str());
      }
    MPI_Bcast(&published, 1, MPI_INT, 0, communicator);
    require(published == 1,
            "checkpoint `" + final_name +
              "': cannot flush and rename the finished file (is the disk "
              "full?).");
  }
} // namespace GrainFrac
