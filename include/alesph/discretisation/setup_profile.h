#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

namespace alesph
{
  /**
   * Where the set-up of a discretisation spends its time and memory: one
   * entry per phase (wall time on this rank, resident and peak resident
   * memory of the process at its end). The graph builders fill it
   * (PairGraph::setup_profile), benchmarks/large_runs.cc reports it
   * (doc/large_runs.md).
   */
  struct SetupProfile
  {
    struct Phase
    {
      std::string name;
      double      seconds = 0;
      /** CPU time of the process in the phase (user + system, so the
       * kernel's page zeroing counts) [s]: on a machine shared with other
       * work, the wall time less the waiting. */
      double cpu_seconds = 0;
      /** VmRSS at the end of the phase [bytes]. */
      std::size_t resident = 0;
      /** VmHWM (peak resident) at the end of the phase [bytes]. */
      std::size_t peak_resident = 0;
    };
    std::vector<Phase> phases;

    /** Start timing (the first phase starts now). */
    void
    start();
    /** Close the current phase under @p name and start the next. */
    void
    phase(const std::string &name);

    /** CPU time of this process (user + system) since it started [s]. */
    static double
    process_cpu_seconds();

  private:
    std::chrono::steady_clock::time_point last;
    double                                last_cpu = 0;
  };

  namespace memory
  {
    /** Resident set size of this process (VmRSS) [bytes]; 0 where
     * /proc is not available. */
    std::size_t
    resident_bytes();
    /** Peak resident set size of this process (VmHWM) [bytes]. */
    std::size_t
    peak_resident_bytes();
  } // namespace memory
} // namespace alesph
