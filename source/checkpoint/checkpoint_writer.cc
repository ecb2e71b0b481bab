#include <grainfrac/checkpoint/checkpoint_writer.h>

#include "../core/parallel_hdf5.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

namespace GrainFrac
{
  using HDF5Calls::checked;
  using HDF5Calls::write_rows;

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
  CheckpointWriter::create_group(const std::string &name)
  {
    H5Gclose(checked(
      H5Gcreate2(file, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      "create " + name,
      partial_name));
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
    const unsigned long long local = keys.size();
    const auto [offset, total] =
      HDF5Calls::offset_and_total(local, communicator);

    create_group(name);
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
    create_group(name);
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
    create_group(name);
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
