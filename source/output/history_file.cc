#include <deal.II/base/mpi.h>

#include <grainfrac/core/error.h>
#include <grainfrac/output/history_file.h>

#include <charconv>
#include <cstdio>
#include <iomanip>
#include <iterator>
#include <sstream>

namespace GrainFrac
{
  HistoryFile::HistoryFile(const std::string &file_name,
                           MPI_Comm           communicator,
                           const std::size_t  rows_kept)
      : is_writer(dealii::Utilities::MPI::this_mpi_process(communicator) == 0)
      , rows(rows_kept)
  {
    int complete = 1;
    if (is_writer && rows_kept > 0)
      {
        std::ifstream            old(file_name);
        std::vector<std::string> lines;
        std::string              line;
        while (lines.size() < rows_kept + 1 && std::getline(old, line))
          lines.push_back(line);
        complete = lines.size() == rows_kept + 1;
        if (complete)
          {
            std::stringstream first(lines[0]);
            std::string       name;
            while (std::getline(first, name, ','))
              header.push_back(name);
            const std::string kept = file_name + ".kept";
            {
              std::ofstream copy(kept);
              for (const auto &kept_line : lines)
                copy << kept_line << '\n';
              complete = static_cast<bool>(copy);
            }
            complete =
              complete && std::rename(kept.c_str(), file_name.c_str()) == 0;
          }
      }
    complete = dealii::Utilities::MPI::min(complete, communicator);
    require(complete == 1,
            "Cannot resume `" + file_name + "': it has fewer than the " +
              std::to_string(rows_kept) +
              " rows the checkpoint was taken after.");
    if (is_writer)
      {
        file.open(file_name, rows_kept > 0 ? std::ios::app : std::ios::trunc);
        require(static_cast<bool>(file), "Cannot write `" + file_name + "'.");
        file << std::setprecision(significant_decimals) << std::scientific;
      }
  }

  void
  HistoryFile::write_row(const HistoryColumns &columns)
  {
    ++rows;
    if (!is_writer)
      return;
    if (header.empty())
      {
        for (std::size_t i = 0; i < columns.size(); ++i)
          {
            header.push_back(columns[i].first);
            file << (i == 0 ? "" : ",") << columns[i].first;
          }
        file << '\n';
      }
    require(columns.size() == header.size(),
            "history.csv: a postprocessor changed its number of columns.");
    // The row is formatted with std::to_chars, as "%.12e" (the stream's
    // setting above) but several times faster than the stream's locale-aware
    // conversion: a small case writes a row every step or two.
    line.clear();
    for (std::size_t i = 0; i < columns.size(); ++i)
      {
        if (i > 0)
          line.push_back(',');
        char       buffer[64];
        const auto result =
          columns[i].first == "step"
            ? std::to_chars(std::begin(buffer),
                            std::end(buffer),
                            static_cast<long long>(columns[i].second))
            : std::to_chars(std::begin(buffer),
                            std::end(buffer),
                            columns[i].second,
                            std::chars_format::scientific,
                            significant_decimals);
        line.append(buffer, result.ptr);
      }
    line.push_back('\n');
    file.write(line.data(), line.size());
    if (std::chrono::steady_clock::now() - last_flush >= flush_interval)
      flush();
    require(static_cast<bool>(file),
            "Cannot write `history.csv' (is the disk full?).");
  }

  void
  HistoryFile::flush()
  {
    if (!is_writer)
      return;
    file.flush();
    last_flush = std::chrono::steady_clock::now();
    require(static_cast<bool>(file),
            "Cannot write `history.csv' (is the disk full?).");
  }
} // namespace GrainFrac
