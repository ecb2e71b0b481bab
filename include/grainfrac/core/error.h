#ifndef grainfrac_core_error_h
#define grainfrac_core_error_h

#include <stdexcept>
#include <string>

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
} // namespace GrainFrac

#endif
