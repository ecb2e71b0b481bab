#include <deal.II/base/mpi.h>

#include <grainfrac/core/error.h>
#include <grainfrac/output/history_file.h>

#include <iomanip>

namespace GrainFrac
{
  HistoryFile::HistoryFile(const std::string &file_name, MPI_Comm communicator)
      : is_writer(dealii::Utilities::MPI::this_mpi_process(communicator) == 0)
  {
    if (is_writer)
      {
        file.open(file_name);
        require(static_cast<bool>(file), "Cannot write `" + file_name + "'.");
        file << std::setprecision(12) << std::scientific;
      }
  }

  void
  HistoryFile::write_row(const HistoryColumns &columns)
  {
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
    for (std::size_t i = 0; i < columns.size(); ++i)
      {
        if (i > 0)
          file << ',';
        if (columns[i].first == "step")
          file << static_cast<long long>(columns[i].second);
        else
          file << columns[i].second;
      }
    file << '\n';
    file.flush();
  }
} // namespace GrainFrac
