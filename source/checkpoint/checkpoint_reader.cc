#include <grainfrac/checkpoint/checkpoint_reader.h>

#include "../core/parallel_hdf5.h"

#include <algorithm>
#include <cstdlib>
#include <utility>

namespace GrainFrac
{
  using HDF5Calls::checked;

  namespace
  {
    /** Rows and width of a data set (width 1 for a one-dimensional one). */
    std::pair<hsize_t, hsize_t>
    extent(const hid_t dataset)
    {
      const hid_t space   = H5Dget_space(dataset);
      hsize_t     dims[2] = {0, 1};
      const int   rank    = H5Sget_simple_extent_ndims(space);
      H5Sget_simple_extent_dims(space, dims, nullptr);
      H5Sclose(space);
      return {dims[0], rank == 2 ? dims[1] : 1};
    }

    /** A whole data set, read by this rank alone. */
    template <typename Number>
    std::vector<Number>
    read_all(const hid_t        file,
             const std::string &path,
             const hid_t        type,
             const std::string &file_name)
    {
      const hid_t dataset = checked(H5Dopen2(file, path.c_str(), H5P_DEFAULT),
                                    "find " + path,
                                    file_name);
      const auto [rows, width] = extent(dataset);
      std::vector<Number> data(rows * width);
      if (!data.empty())
        checked(
          H5Dread(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
          "read " + path,
          file_name);
      H5Dclose(dataset);
      return data;
    }
  } // namespace

  CheckpointReader::CheckpointReader(const std::string &file_name,
                                     MPI_Comm           communicator)
      : file_name(file_name)
      , communicator(communicator)
  {
    HDF5Calls::silence_error_stack();
    const hid_t access = HDF5Calls::parallel_access(communicator);
    file               = H5Fopen(file_name.c_str(), H5F_ACC_RDONLY, access);
    H5Pclose(access);
    checked(file, "open the file", file_name);
    const std::string ranks = read_text("ranks");
    n_writer_ranks = static_cast<unsigned int>(std::atoi(ranks.c_str()));
    require(n_writer_ranks > 0,
            "checkpoint `" + file_name +
              "' does not say how many ranks wrote it.");
  }

  CheckpointReader::~CheckpointReader()
  {
    if (file >= 0)
      H5Fclose(file);
  }

  bool
  CheckpointReader::has(const std::string &name) const
  {
    return H5Lexists(file, name.c_str(), H5P_DEFAULT) > 0;
  }

  std::vector<double>
  CheckpointReader::read_records(const std::string                &name,
                                 const std::vector<std::uint64_t> &keys,
                                 const unsigned int                width) const
  {
    const auto stored_keys =
      read_all<std::uint64_t>(file,
                              HDF5Calls::dataset_name(name, "keys"),
                              H5T_NATIVE_UINT64,
                              file_name);
    // (key, row) sorted by key, to find the row of each wanted key.
    std::vector<std::pair<std::uint64_t, hsize_t>> row_of_key(
      stored_keys.size());
    for (std::size_t row = 0; row < stored_keys.size(); ++row)
      row_of_key[row] = {stored_keys[row], row};
    std::sort(row_of_key.begin(), row_of_key.end());

    // (row, position in keys), sorted by row: rows the partition of the
    // reading rank owns come in few contiguous runs (cells and faces were
    // written in the order of the space-filling curve), read as one
    // selection.
    std::vector<std::pair<hsize_t, std::size_t>> wanted(keys.size());
    for (std::size_t i = 0; i < keys.size(); ++i)
      {
        const auto found =
          std::lower_bound(row_of_key.begin(),
                           row_of_key.end(),
                           std::make_pair(keys[i], hsize_t(0)));
        require(found != row_of_key.end() && found->first == keys[i],
                "checkpoint `" + file_name + "' has no " + name +
                  " record of key " + std::to_string(keys[i]) +
                  ": it was written for another mesh.");
        wanted[i] = {found->second, i};
      }
    std::sort(wanted.begin(), wanted.end());

    const std::string path = HDF5Calls::dataset_name(name, "values");
    const hid_t dataset    = checked(H5Dopen2(file, path.c_str(), H5P_DEFAULT),
                                  "find " + path,
                                  file_name);
    const auto [rows, stored_width] = extent(dataset);
    require(stored_width == width,
            "checkpoint `" + file_name + "': " + name + " records hold " +
              std::to_string(stored_width) + " values each, not " +
              std::to_string(width) + ".");
    std::vector<double> sorted(wanted.size() * width);
    if (!wanted.empty())
      {
        const hid_t space = H5Dget_space(dataset);
        H5Sselect_none(space);
        for (std::size_t begin = 0; begin < wanted.size();)
          {
            std::size_t end = begin + 1;
            while (end < wanted.size() &&
                   wanted[end].first == wanted[end - 1].first + 1)
              ++end;
            const hsize_t start[2] = {wanted[begin].first, 0};
            const hsize_t count[2] = {end - begin, width};
            H5Sselect_hyperslab(
              space, H5S_SELECT_OR, start, nullptr, count, nullptr);
            begin = end;
          }
        const hsize_t memory_extent[2] = {wanted.size(), width};
        const hid_t   memory = H5Screate_simple(2, memory_extent, nullptr);
        const herr_t  status = H5Dread(dataset,
                                      H5T_NATIVE_DOUBLE,
                                      memory,
                                      space,
                                      H5P_DEFAULT,
                                      sorted.data());
        H5Sclose(memory);
        H5Sclose(space);
        checked(status, "read " + path, file_name);
      }
    H5Dclose(dataset);

    std::vector<double> values(keys.size() * width);
    for (std::size_t j = 0; j < wanted.size(); ++j)
      std::copy(sorted.begin() + j * width,
                sorted.begin() + (j + 1) * width,
                values.begin() + wanted[j].second * width);
    return values;
  }

  std::vector<double>
  CheckpointReader::read_rank_sums(const std::string &name) const
  {
    if (!has(name))
      return {};
    const std::string path = HDF5Calls::dataset_name(name, "values");
    const auto        values =
      read_all<double>(file, path, H5T_NATIVE_DOUBLE, file_name);
    const std::size_t length = values.size() / n_writer_ranks;
    int               rank = 0, size = 1;
    MPI_Comm_rank(communicator, &rank);
    MPI_Comm_size(communicator, &size);
    if (static_cast<unsigned int>(size) == n_writer_ranks)
      return std::vector<double>(values.begin() + rank * length,
                                 values.begin() + (rank + 1) * length);
    std::vector<double> totals(length, 0.);
    if (rank == 0)
      for (unsigned int r = 0; r < n_writer_ranks; ++r)
        for (std::size_t i = 0; i < length; ++i)
          totals[i] += values[r * length + i];
    return totals;
  }

  std::string
  CheckpointReader::read_text(const std::string &name) const
  {
    const auto bytes = read_all<unsigned char>(
      file, HDF5Calls::dataset_name(name, "text"), H5T_NATIVE_UCHAR, file_name);
    return std::string(bytes.begin(), bytes.end());
  }
} // namespace GrainFrac
