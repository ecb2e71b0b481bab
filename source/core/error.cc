#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <grainfrac/core/error.h>

#include <sstream>

namespace GrainFrac
{
  std::string
  to_text(const double value)
  {
    std::ostringstream stream;
    stream << value;
    return stream.str();
  }

  std::string
  exception_message(const dealii::ExceptionBase &error)
  {
    std::ostringstream stream;
    error.print_info(stream);
    std::string text = stream.str();
    for (auto &character : text)
      if (character == '\n')
        character = ' ';
    const auto first = text.find_first_not_of(' ');
    const auto last  = text.find_last_not_of(' ');
    return first == std::string::npos ? std::string(error.get_exc_name())
                                      : text.substr(first, last - first + 1);
  }

  void
  run_collectively(MPI_Comm communicator, const std::function<void()> &body)
  {
    std::string message;
    bool        failed = false;
    try
      {
        body();
      }
    catch (const dealii::ExceptionBase &error)
      {
        failed  = true;
        message = exception_message(error);
      }
    catch (const std::exception &error)
      {
        failed  = true;
        message = error.what();
      }

    const int rank   = dealii::Utilities::MPI::this_mpi_process(communicator);
    const int n      = dealii::Utilities::MPI::n_mpi_processes(communicator);
    int       source = failed ? rank : n;
    MPI_Allreduce(MPI_IN_PLACE, &source, 1, MPI_INT, MPI_MIN, communicator);
    if (source == n)
      return;
    int length = message.size();
    MPI_Bcast(&length, 1, MPI_INT, source, communicator);
    message.resize(length);
    MPI_Bcast(message.data(), length, MPI_CHAR, source, communicator);
    throw InputError(message);
  }
} // namespace GrainFrac
