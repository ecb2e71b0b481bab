#ifndef grainfrac_checkpoint_stop_signal_h
#define grainfrac_checkpoint_stop_signal_h

#include <string>

namespace GrainFrac
{
  /**
   * SIGTERM and SIGINT (a batch system's "time is up", Ctrl-C) ask the run
   * to stop after writing a checkpoint, at the next stability-check step,
   * instead of killing it. The handlers only record the signal.
   */
  void
  install_stop_signal_handlers();

  /** The stop signal received since the handlers were installed, or 0. */
  int
  received_stop_signal();

  /** The exit code of a run stopped by a signal after its checkpoint. */
  constexpr int stopped_by_signal_exit_code = 75; // EX_TEMPFAIL: run again

  /**
   * Thrown when a run stops on a signal after writing its checkpoint; the
   * command line reports it and exits with stopped_by_signal_exit_code.
   */
  struct StoppedBySignal
  {
    int          signal_number;
    unsigned int step;
    double       time;
    std::string  checkpoint_file;
  };
} // namespace GrainFrac

#endif
