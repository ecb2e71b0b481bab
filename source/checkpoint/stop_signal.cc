#include <grainfrac/checkpoint/stop_signal.h>

#include <csignal>

namespace GrainFrac
{
  namespace
  {
    volatile std::sig_atomic_t stop_signal = 0;

    extern "C" void
    record_stop_signal(const int signal_number)
    {
      stop_signal = signal_number;
    }
  } // namespace

  void
  install_stop_signal_handlers()
  {
    stop_signal = 0;
    std::signal(SIGTERM, record_stop_signal);
    std::signal(SIGINT, record_stop_signal);
  }

  int
  received_stop_signal()
  {
    return stop_signal;
  }
} // namespace GrainFrac
