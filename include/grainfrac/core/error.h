#ifndef grainfrac_core_error_h
#define grainfrac_core_error_h

#include <mpi.h>

#include <functional>
#include <stdexcept>
#include <string>

namespace dealii
{
  class ExceptionBase;
}

namespace GrainFrac
{
  /**
   * An error the user can fix: bad input, a missing file, an unstable run.
   * The executable prints its message (and nothing else) and exits non-zero.
   */
  class InputError : public std::runtime_error
  {
  public:
    explicit InputError(const std::string &message)
        : std::runtime_error(message)
    {
    }
  };

  /** Throws an InputError with @p message unless @p condition holds. */
  inline void
  require(const bool condition, const std::string &message)
  {
    if (!condition)
      throw InputError(message);
  }

  /** A number for a message: 6 significant digits, as -5e+09 or 0.25. */
  std::string
  to_text(double value);

  /**
   * The "additional information" of a deal.II exception on one line, without
   * the file, line and stack trace that deal.II adds for developers.
   */
  std::string
  exception_message(const dealii::ExceptionBase &error);

  /**
   * Runs @p body on every rank of @p communicator; if it throws on any rank,
   * every rank throws an InputError with the message of the lowest failing
   * rank. A check that fails on one rank only (a material id in its part of
   * the mesh, say) then ends the run with a message instead of leaving the
   * other ranks waiting in the next collective call.
   */
  void
  run_collectively(MPI_Comm communicator, const std::function<void()> &body);
} // namespace GrainFrac

#endif
