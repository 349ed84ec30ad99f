#include <alesph/base/stop_signal.h>

#include <csignal>
#include <cstring>

#include <unistd.h>

namespace alesph
{
  namespace
  {
    volatile std::sig_atomic_t caught      = 0;
    volatile std::sig_atomic_t run_phase   = 0;
    volatile std::sig_atomic_t print_setup = 0;
    /** Scopes alive (Solver::run() opens one inside run_application's). */
    unsigned int depth = 0;

    /** write(2) of a literal, async-signal-safe. */
    void
    say(const char *text)
    {
      const ssize_t ignored = ::write(2, text, std::strlen(text));
      (void)ignored;
    }

    extern "C" void
    handle_stop(int s)
    {
      caught = s;
      if (run_phase)
        return;
      // set-up: nothing is written yet; leave now (only async-signal-safe
      // calls here: write and _exit)
      if (print_setup)
        {
          say("alesph: stopped by ");
          say(signal_name(s));
          say(" during set-up, before the first step; nothing was "
              "written.\n");
        }
      ::_exit(2);
    }
  } // namespace

  const char *
  signal_name(const int s)
  {
    switch (s)
      {
        case SIGTERM:
          return "SIGTERM";
        case SIGINT:
          return "SIGINT";
        case SIGUSR1:
          return "SIGUSR1";
        default:
          return "a signal";
      }
  }

  StopSignalScope::StopSignalScope(const bool print)
  {
    if (depth++ == 0)
      {
        caught      = 0;
        run_phase   = 0;
        print_setup = print ? 1 : 0;
      }
    old_term = std::signal(SIGTERM, handle_stop);
    old_int  = std::signal(SIGINT, handle_stop);
    old_usr1 = std::signal(SIGUSR1, handle_stop);
  }

  StopSignalScope::~StopSignalScope()
  {
    std::signal(SIGTERM, old_term);
    std::signal(SIGINT, old_int);
    std::signal(SIGUSR1, old_usr1);
    if (--depth == 0)
      run_phase = 0;
  }

  void
  StopSignalScope::enter_run_phase()
  {
    run_phase = 1;
    // a signal that arrived between the two phases is kept: the flag is
    // already set and the first step's check stops the run
  }

  bool
  StopSignalScope::stop_requested()
  {
    return caught != 0;
  }

  int
  StopSignalScope::signal_number()
  {
    return caught;
  }

  void
  StopSignalScope::clear()
  {
    caught = 0;
  }
} // namespace alesph
