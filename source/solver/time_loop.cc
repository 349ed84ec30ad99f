#include <deal.II/base/mpi.h>

#include <alesph/base/exceptions.h>
#include <alesph/base/stop_signal.h>
#include <alesph/io/atomic_file.h>
#include <alesph/solver/solver.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>

// The time loop of a run: monitors every `Monitor interval` steps, output
// every `Output interval` of simulated time, progress on the log.

namespace alesph
{
  using namespace dealii;

  namespace
  {
    /** The first multiple k @p interval (k = 1, 2, ...) beyond @p t + @p
     * eps: computed from its index, so that it takes one evaluation however
     * small the interval is against t (the intervals are at least 1e-6 of
     * the first step, check_event_intervals()). */
    double
    next_after(const double interval, const double t, const double eps)
    {
      double k    = std::floor((t + eps) / interval) + 1.;
      double next = k * interval;
      if (!(next > t + eps))
        next = (k + 1.) * interval;
      return next;
    }
  } // namespace

  std::string
  Solver::monitor_header() const
  {
    std::vector<std::string> names;
    for (const auto &pr : the_scene.probes)
      names.push_back(pr.name);
    return MonitorWriter::header(names,
                                 static_cast<bool>(the_scene.exact),
                                 static_cast<bool>(the_scene.error_region),
                                 extra_monitor_names(),
                                 budget.accounting() !=
                                   EnergyBudget::Accounting::unchecked);
  }

  void
  Solver::check_time_parameters()
  {
    const double dt0 = cfl.time_step(fields, wave_speed, prm.cfl);
    // an initial state beyond the range of a double (a velocity or density
    // of 1e300) is bad input, not an instability of the method
    {
      const Monitors m = compute_monitors();
      const double   p = std::hypot(m.linear_momentum[0],
                                  m.linear_momentum[1],
                                  m.linear_momentum[2]),
                   l   = std::hypot(m.angular_momentum[0],
                                  m.angular_momentum[1],
                                  m.angular_momentum[2]);
      const std::pair<const char *, double> quantities[] = {
        {"kinetic energy", m.kinetic_energy},
        {"internal energy", m.internal_energy},
        {"linear momentum", p},
        {"angular momentum", l}};
      for (const auto &[name, value] : quantities)
        if (!std::isfinite(value))
          {
            std::ostringstream v;
            v << name << " = " << value;
            throw InputError(
              "the initial state (velocity, density, material and scene "
              "parameters)",
              v.str(),
              "parameters whose initial energy and momenta are finite "
              "numbers (these overflow a double)");
          }
    }
    const double dt_first_before = dt_first; // (the first step records it)
    check_time_step(dt0); // exit code 3 if time cannot advance
    dt_first            = dt_first_before;
    const double floor  = 1e-6 * dt0;
    const auto   number = [](const double x) {
      std::ostringstream s;
      s << x;
      return s.str();
    };
    const std::string why =
      " s is 1e-6 of the first time step (70), " + number(dt0) +
      " s: no step resolves less (the last step is never shorter than 1e-6 "
      "of the one before it)";
    if (prm.end_time - t < floor)
      throw InputError("D - Time/End time",
                       number(prm.end_time),
                       "an end time at least " + number(floor) +
                         " s after the start t = " + number(t) + " s (" +
                         number(floor) + why + ")");
    if (prm.write_vtu && prm.output_interval < floor)
      throw InputError("G - Output/Output interval",
                       number(prm.output_interval),
                       "an interval of at least " + number(floor) + " s (" +
                         number(floor) + why + ")");
    if (prm.checkpoint_interval > 0 && prm.checkpoint_interval < floor)
      throw InputError("J - Checkpoint/Interval",
                       number(prm.checkpoint_interval),
                       "0 (none) or an interval of at least " + number(floor) +
                         " s (" + number(floor) + why + ")");
  }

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
        if (resumed)
          monitors.resume(prm.output_directory + "/monitors.csv", step_number);
        else
          monitors.open(prm.output_directory + "/monitors.csv",
                        monitor_header());
      }
    if (!resumed)
      {
        monitors.write(compute_monitors());
        if (prm.write_vtu)
          write_output();
      }
    // SIGTERM / SIGINT / SIGUSR1: checkpoint after the current step, stop
    // (inside run_application() this keeps its scope's phase and flag)
    StopSignalScope signals(rank == 0);
    StopSignalScope::enter_run_phase();

    const auto   wall_start      = std::chrono::steady_clock::now();
    const double t_start         = t; // (a resumed run starts later)
    const auto   step_start      = step_number;
    auto         last_report     = wall_start;
    const double eps             = 1e-12 * prm.end_time;
    double       next_output     = next_after(prm.output_interval, t, eps);
    double       next_report     = next_after(0.1 * prm.end_time, t, eps);
    bool         wrote_last      = true;
    double       next_checkpoint = prm.checkpoint_interval > 0 ?
                                     next_after(prm.checkpoint_interval, t, eps) :
                                     std::numeric_limits<double>::infinity();
    auto         last_checkpoint = wall_start;
    while (t < prm.end_time - eps &&
           (prm.max_steps == 0 || step_number < prm.max_steps))
      {
        check_sums_valid = false;
        take_step();
        wrote_last = false;
        if (step_number % prm.monitor_interval == 0)
          {
            // the energy check of step() summed this state already
            TimerOutput::Scope scope(computing_timer, "monitors");
            const bool         reuse =
              check_sums_valid && check_sums_step == step_number;
            monitors.write(compute_monitors(reuse ? check_sums : nullptr));
            wrote_last = true;
          }
        if (prm.write_vtu && t >= next_output - eps)
          {
            write_output();
            next_output = next_after(prm.output_interval, t, eps);
          }
        // checkpoints: simulated-time interval, wall-clock interval (rank
        // 0's clock decides for all), and SIGTERM / SIGINT on any rank
        {
          const auto   now_c = std::chrono::steady_clock::now();
          const double since =
            std::chrono::duration<double>(now_c - last_checkpoint).count();
          const bool wall_due = prm.checkpoint_wall_interval > 0 &&
                                Utilities::MPI::broadcast(comm, since, 0) >=
                                  prm.checkpoint_wall_interval;
          const int signal_number =
            Utilities::MPI::max(StopSignalScope::signal_number(), comm);
          const bool stop = signal_number != 0;
          if (t >= next_checkpoint - eps || wall_due || stop)
            {
              const std::string where = write_checkpoint();
              last_checkpoint         = std::chrono::steady_clock::now();
              if (prm.checkpoint_interval > 0)
                next_checkpoint = next_after(prm.checkpoint_interval, t, eps);
              if (stop)
                throw InterruptedError(
                  std::string("stopped by ") + signal_name(signal_number) +
                  " at t = " + std::to_string(t) + " s, step " +
                  std::to_string(step_number) + "; checkpoint written to " +
                  where + ". Continue with: alesph FILE.prm --resume");
            }
        }
        const auto   now = std::chrono::steady_clock::now();
        const double wall =
          std::chrono::duration<double>(now - wall_start).count();
        if (std::chrono::duration<double>(now - last_report).count() >=
              prm.progress_interval ||
            t >= next_report - eps)
          {
            last_report = now;
            next_report = next_after(0.1 * prm.end_time, t, eps);
            // what is left of the run: the end time, or the step limit
            // when that comes first (a run capped by D - Time/Maximum
            // steps with a far end time)
            double eta =
              wall * (prm.end_time - t) / std::max(t - t_start, 1e-300);
            if (prm.max_steps > 0 && step_number > step_start)
              eta =
                std::min(eta,
                         wall * (double(prm.max_steps) - double(step_number)) /
                           double(step_number - step_start));
            pout << "  t = " << std::setw(11) << std::scientific
                 << std::setprecision(4) << t << " s  step " << std::setw(7)
                 << step_number << "  dt = " << dt_last << " s  wall "
                 << std::fixed << std::setprecision(1) << wall << " s  left ~"
                 << eta << " s" << std::endl;
            pout << std::defaultfloat << std::setprecision(6);
          }
        // multirate on several ranks: continue on a partition of the
        // current levels (the application makes it: continue_repartitioned())
        if (repartition_allowed && repartition_due())
          {
            repartition_pending = true;
            break;
          }
        // the updated reference form (20): continue on the current
        // positions as the referential configuration (the application
        // makes it: continue_on_updated_reference(); doc/forms.md)
        if (prm.updates_reference() && t < prm.end_time - eps &&
            (prm.max_steps == 0 || step_number < prm.max_steps) &&
            reference_update_due())
          {
            reference_pending = true;
            break;
          }
      }
    if (repartition_pending || reference_pending)
      {
        wall_before += std::chrono::duration<double>(
                         std::chrono::steady_clock::now() - wall_start)
                         .count();
        return;
      }
    if (!wrote_last)
      monitors.write(compute_monitors(
        check_sums_valid && check_sums_step == step_number ? check_sums :
                                                             nullptr));
    if (prm.write_vtu && last_output_time < t)
      write_output();
    const double wall =
      wall_before + std::chrono::duration<double>(
                      std::chrono::steady_clock::now() - wall_start)
                      .count();
    pout << "alesph: reached t = " << t << " s in " << step_number << " steps, "
         << wall << " s wall; output in " << prm.output_directory << std::endl;
    if (prm.updates_reference())
      pout << "alesph: " << reference_updates
           << " reference updates (the referential configuration chi of "
              "the ratio below is that of the last update before each step)"
           << std::endl;
    pout << "alesph: smallest neighbour distance |x_b - x_a| / |chi_b - "
            "chi_a| = "
         << smallest_ratio
         << " (H - Stability/Clumping fraction = " << prm.clumping_fraction
         << ")" << std::endl;
    if (multirate_on)
      {
        // (issue 22: the work the levels did, against steps * 3 * N of
        // the global step; since this run's start or resume)
        const double counts[2] = {
          Utilities::MPI::sum(double(mr.particle_stages), comm),
          Utilities::MPI::sum(double(mr.extrapolated), comm)};
        pout << "alesph: multirate: " << counts[0]
             << " particle-stage updates, " << counts[1]
             << " extrapolations of coarser neighbours, the level lists "
                "rebuilt "
             << Utilities::MPI::max(multirate.generation, comm) << " times"
             << std::endl;
        if (const unsigned int ranks = Utilities::MPI::n_mpi_processes(comm);
            ranks > 1)
          {
            // the per-rank balance (counts, not times): each level's
            // stages wait for the rank with the most of its particles
            const double most =
              Utilities::MPI::max(double(mr.particle_stages), comm);
            const double least =
              Utilities::MPI::min(double(mr.particle_stages), comm);
            pout << "alesph: multirate: particle-stage updates per rank "
                 << least << " to " << most << "; critical path "
                 << mr.critical_path << " of " << mr.all_ranks_path / ranks
                 << " if each level were shared equally ("
                 << (mr.critical_path > 0. ?
                       mr.all_ranks_path / ranks / mr.critical_path :
                       1.)
                 << "); " << repartitions
                 << (repartitions == 1 ? " repartition" : " repartitions")
                 << std::endl;
          }
      }
    if (const auto limited = Utilities::MPI::sum(convection.n_limited(), comm))
      pout << "alesph: " << limited
           << " plastic remaps (74) shortened so far to "
              "keep C_p^-1 positive definite"
           << std::endl;
    computing_timer.print_summary();
  }
} // namespace alesph
