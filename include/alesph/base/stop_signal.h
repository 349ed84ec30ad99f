#pragma once

namespace alesph
{
  /**
   * SIGTERM, SIGINT and SIGUSR1 for a run (README, "Stopping a run").
   *
   * While a StopSignalScope lives, the three signals are caught. In the
   * set-up phase (the default: reading the scene, building the particles,
   * pairs and partition, reading a checkpoint) nothing has been written yet,
   * so the handler prints one line and ends the process at once with exit
   * code 2: the set-up is not interruptible otherwise (deal.II's and p4est's
   * set-up loops do not poll a flag), and a second is all a user waits. Once
   * the run phase begins (enter_run_phase()), a signal only sets a flag that
   * the time loop reads after each step: it writes a checkpoint and stops
   * with exit code 4.
   *
   * SIGUSR1 is there for MPI runs: Open MPI's mpirun forwards SIGUSR1 (and
   * SIGUSR2) to every rank and returns their exit code, while a SIGTERM sent
   * to mpirun itself makes it forward SIGTERM, kill the ranks after a few
   * seconds and exit 1 whatever they return.
   */
  class StopSignalScope
  {
  public:
    /** Install the handlers; the outermost scope starts in the set-up
     * phase with no signal caught, an inner one (Solver::run() inside
     * run_application()) keeps the phase and the flag. @p print: this
     * process prints the set-up message (rank 0). */
    explicit StopSignalScope(bool print);
    /** Restore the handlers that were there before. */
    ~StopSignalScope();

    StopSignalScope(const StopSignalScope &) = delete;
    StopSignalScope &
    operator=(const StopSignalScope &) = delete;

    /** From now on a signal sets the flag (stop_requested()) instead. */
    static void
    enter_run_phase();

    /** A signal arrived in the run phase (on this process). */
    static bool
    stop_requested();

    /** The number of the signal that arrived, 0 if none. */
    static int
    signal_number();

    /** Forget a signal that arrived (the start of a run). */
    static void
    clear();

  private:
    void (*old_term)(int);
    void (*old_int)(int);
    void (*old_usr1)(int);
  };

  /** The name of signal @p s ("SIGTERM", ...). */
  const char *
  signal_name(int s);
} // namespace alesph
