#ifndef grainfrac_core_wall_time_h
#define grainfrac_core_wall_time_h

#include <chrono>

namespace GrainFrac
{
  /**
   * Adds the wall time (s) between its construction and its destruction to
   * a sum: how the time loop's phases (the step, the history rows, each
   * postprocessor, the output) are timed for summary.json, without a timer
   * object per phase.
   */
  class ScopedWallTime
  {
  public:
    explicit ScopedWallTime(double &sum)
        : sum(sum)
        , start(std::chrono::steady_clock::now())
    {
    }

    ~ScopedWallTime()
    {
      sum +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
    }

    ScopedWallTime(const ScopedWallTime &) = delete;
    ScopedWallTime &
    operator=(const ScopedWallTime &) = delete;

  private:
    double                                     &sum;
    const std::chrono::steady_clock::time_point start;
  };
} // namespace GrainFrac

#endif
