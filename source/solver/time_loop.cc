#include <deal.II/base/mpi.h>

#include <alesph/io/atomic_file.h>
#include <alesph/solver/solver.h>

#include <chrono>
#include <filesystem>
#include <iomanip>

// The time loop of a run: monitors every `Monitor interval` steps, output
// every `Output interval` of simulated time, progress on the log.

namespace alesph
{
  using namespace dealii;

  void
  Solver::run()
  {
    const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
    // before any work: an output directory that cannot be created or
    // written to is bad input (InputError naming the parameter)
    ensure_writable_directory(prm.output_directory,
                              "G - Output/Directory",
                              comm);

    MonitorWriter monitors;
    if (rank == 0)
      {
        std::vector<std::string> names;
        for (const auto &pr : the_scene.probes)
          names.push_back(pr.name);
        monitors.open(prm.output_directory + "/monitors.csv",
                      names,
                      static_cast<bool>(the_scene.exact),
                      static_cast<bool>(the_scene.error_region));
      }
    monitors.write(compute_monitors());
    if (prm.write_vtu)
      write_output();

    const auto   wall_start  = std::chrono::steady_clock::now();
    auto         last_report = wall_start;
    double       next_output = prm.output_interval;
    double       next_report = 0.1 * prm.end_time;
    bool         wrote_last  = true;
    const double eps         = 1e-12 * prm.end_time;
    while (t < prm.end_time - eps &&
           (prm.max_steps == 0 || step_number < prm.max_steps))
      {
        step();
        wrote_last = false;
        if (step_number % prm.monitor_interval == 0)
          {
            monitors.write(compute_monitors());
            wrote_last = true;
          }
        if (prm.write_vtu && t >= next_output - eps)
          {
            write_output();
            while (next_output <= t + eps)
              next_output += prm.output_interval;
          }
        const auto   now = std::chrono::steady_clock::now();
        const double wall =
          std::chrono::duration<double>(now - wall_start).count();
        if (std::chrono::duration<double>(now - last_report).count() >=
              prm.progress_interval ||
            t >= next_report - eps)
          {
            last_report = now;
            while (next_report <= t + eps)
              next_report += 0.1 * prm.end_time;
            const double eta = wall * (prm.end_time - t) / std::max(t, 1e-300);
            pout << "  t = " << std::setw(11) << std::scientific
                 << std::setprecision(4) << t << " s  step " << std::setw(7)
                 << step_number << "  dt = " << dt_last << " s  wall "
                 << std::fixed << std::setprecision(1) << wall << " s  left ~"
                 << eta << " s" << std::endl;
            pout << std::defaultfloat << std::setprecision(6);
          }
      }
    if (!wrote_last)
      monitors.write(compute_monitors());
    if (prm.write_vtu && last_output_time < t)
      write_output();
    const double wall = std::chrono::duration<double>(
                          std::chrono::steady_clock::now() - wall_start)
                          .count();
    pout << "alesph: reached t = " << t << " s in " << step_number << " steps, "
         << wall << " s wall; output in " << prm.output_directory << std::endl;
    computing_timer.print_summary();
  }
} // namespace alesph
