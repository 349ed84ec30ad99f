#include <deal.II/base/mpi.h>

#include <alesph/base/exceptions.h>
#include <alesph/solver/solver.h>
#include <alesph/time/cfl.h>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>

// The instability guard (README, exit code 3): a run that goes unstable
// stops with a message saying when, where and what, after writing the last
// good state.

namespace alesph
{
  using namespace dealii;

  namespace
  {
    /** For the message of an ALE plastic run's stop: how many remaps (74)
     * the positive-definiteness safeguard shortened so far, a resumed run's
     * included (@p count on this rank, kept in the checkpoint; collective),
     * or nothing. */
    std::string
    shortened_remaps(const bool          ale_plastic,
                     const unsigned long count,
                     MPI_Comm            comm)
    {
      if (!ale_plastic)
        return "";
      const unsigned long total = Utilities::MPI::sum(count, comm);
      return total == 0 ? std::string() :
                          " Plastic remaps (74) shortened so far to "
                          "keep C_p^-1 positive definite: " +
                            std::to_string(total) + ".";
    }

    std::string
    format_point(const double *x)
    {
      std::ostringstream s;
      s << std::setprecision(6) << "[" << x[0] << ", " << x[1] << ", " << x[2]
        << "]";
      return s.str();
    }

    /** The text @p local of the rank that holds the extreme value
     * @p value (@p is_extreme tells whether this rank's is it), on every
     * rank. */
    std::string
    from_owner(const std::string &local,
               const bool         is_extreme,
               MPI_Comm           comm,
               unsigned int      &owner)
    {
      const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
      owner = Utilities::MPI::min(is_extreme ? rank : (1u << 30), comm);
      return Utilities::MPI::broadcast(comm, local, owner);
    }
  } // namespace

  void
  Solver::check_time_step(const double dt)
  {
    // time must advance (issue 24): a step that is not a positive finite
    // number, that t + dt rounds back to t, or that would take more than
    // 1e12 steps to the end time stops the run before it is taken
    const double floor = 1e-12 * prm.end_time;
    if (!(std::isfinite(dt) && dt > 0. && t + dt > t && dt >= floor))
      {
        // the particle whose referential wave speed c_a of (70) is the
        // largest (or not a number)
        const unsigned int n    = pair_graph.n_owned;
        double             cmax = -1;
        unsigned int       amax = 0;
        for (unsigned int a = 0; a < n; ++a)
          {
            const double c = referential_wave_speed(fields, a, wave_speed);
            const double cc =
              std::isnan(c) ? std::numeric_limits<double>::infinity() : c;
            if (cc > cmax)
              {
                cmax = cc;
                amax = a;
              }
          }
        const double       gmax = Utilities::MPI::max(cmax, comm);
        std::ostringstream where;
        if (cmax == gmax && n > 0)
          where << "particle " << pair_graph.lattice_id[amax]
                << " (referential " << format_point(&pair_graph.chi[3 * amax])
                << ") has the largest wave speed c_a = "
                << referential_wave_speed(fields, amax, wave_speed)
                << " m/s (c_p = " << wave_speed
                << " m/s plus its particle speed |F W|, over sigma_min)";
        unsigned int      owner;
        const std::string where_text =
          from_owner(where.str(), cmax == gmax && n > 0, comm, owner);
        std::ostringstream msg;
        msg << "Instability at t = " << t << " s, step " << step_number
            << " (cause: time step collapse): the time step (70) is " << dt
            << " s, "
            << (!std::isfinite(dt) ? "not a finite number" :
                !(dt > 0.)         ? "not positive" :
                !(t + dt > t)      ? "too small for t + dt to differ from t" :
                                     "below 1e-12 of D - Time/End time (more "
                                     "than 1e12 steps to the end)")
            << ", so time would not advance: " << where_text << ".";
        // before the first step (check_time_parameters()) the output
        // directory does not exist yet and nothing is written
        const bool written =
          prm.write_vtu && std::filesystem::exists(prm.output_directory);
        if (written)
          write_output();
        throw InstabilityError(msg.str() +
                                 (written ?
                                    " The last good state was written to " +
                                      prm.output_directory + "." :
                                    std::string(" Nothing was written.")),
                               InstabilityError::Cause::time_step_collapse);
      }
    if (dt_first == 0.)
      {
        dt_first = dt;
        return;
      }
    if (dt >= prm.dt_collapse_fraction * dt_first)
      return;
    // the step (70) collapsed: some particle's F has nearly lost rank
    const unsigned int n    = pair_graph.n_owned;
    double             smin = std::numeric_limits<double>::max();
    unsigned int       amin = 0;
    for (unsigned int a = 0; a < n; ++a)
      {
        const double sa = smallest_singular_value(&fields.F[9 * a]);
        if (sa < smin)
          {
            smin = sa;
            amin = a;
          }
      }
    const double       gmin = Utilities::MPI::min(smin, comm);
    std::ostringstream where;
    if (smin == gmin && n > 0)
      where << "particle " << pair_graph.lattice_id[amin] << " (referential "
            << format_point(&pair_graph.chi[3 * amin])
            << ") has sigma_min(F) = " << smin;
    unsigned int      owner;
    const std::string where_text =
      from_owner(where.str(), smin == gmin && n > 0, comm, owner);
    std::ostringstream msg;
    msg << "Instability at t = " << t << " s, step " << step_number
        << " (cause: time step collapse): the time step (70) fell to " << dt
        << " s, below "
        << "H - Stability/Time step collapse fraction = "
        << prm.dt_collapse_fraction << " of the first one (" << dt_first
        << " s): " << where_text
        << ", so its finite-strain wave speed c_p / sigma_min(F) "
           "diverges."
        << shortened_remaps(form.plastic && form.ale,
                            convection.n_limited(),
                            comm);
    if (prm.write_vtu && std::filesystem::exists(prm.output_directory))
      write_output();
    throw InstabilityError(msg.str() + " The last good state was written to " +
                             prm.output_directory + ".",
                           InstabilityError::Cause::time_step_collapse);
  }

  void
  Solver::check_clumping(const PairGraph *level)
  {
    // the smallest squared ratio over the half list (owned-owned pairs once,
    // owned-ghost pairs in the owned row; the ghosts' positions are those
    // of the time step's ghost update); of a multirate level: over its
    // restricted graph's force lists, which hold each of its pairs once
    const unsigned int n      = pair_graph.n_owned;
    const unsigned int offset = fields.layout().position;
    double             r2min  = std::numeric_limits<double>::infinity();
    unsigned int       amin = 0, bmin = 0;
    const auto         pair = [&](const unsigned int a, const unsigned int b) {
      const double *xa  = fields.node(a) + offset;
      const double *ca  = &pair_graph.chi[3 * a];
      const double *xb  = fields.node(b) + offset;
      const double *cb  = &pair_graph.chi[3 * b];
      double        dx2 = 0., dc2 = 0.;
      for (unsigned int i = 0; i < 3; ++i)
        {
          dx2 += (xb[i] - xa[i]) * (xb[i] - xa[i]);
          dc2 += (cb[i] - ca[i]) * (cb[i] - ca[i]);
        }
      if (dx2 < r2min * dc2)
        {
          r2min = dx2 / dc2;
          amin  = a;
          bmin  = b;
        }
    };
    if (level)
      for (const unsigned int a : level->rows)
        {
          for (unsigned int q = level->sym_row_start[a];
               q < level->sym_row_start[a + 1];
               ++q)
            pair(a, level->sym_col[q]);
          for (unsigned int q = level->asym_row_start[a];
               q < level->asym_row_start[a + 1];
               ++q)
            pair(a, level->asym_col[q]);
        }
    else
      for (unsigned int a = 0; a < n; ++a)
        for (unsigned int k = pair_graph.row_start[a];
             k < pair_graph.row_start[a + 1];
             ++k)
          pair(a, pair_graph.col[k]);
    if (level)
      {
        // (a fine level's check: it stops the run only)
        if (!(Utilities::MPI::min(std::sqrt(r2min), comm) <
              prm.clumping_fraction))
          return;
      }
    else if (prm.updates_reference())
      {
        // (the updated reference form's reference update, doc/forms.md:
        // the ratio above is to the last update's chi; this one to the
        // scene's lattice, comparable with the total Lagrangian one)
        const auto &X0 = the_scene.lattice.position;
        double      q2 = std::numeric_limits<double>::infinity();
        for (unsigned int a = 0; a < n; ++a)
          {
            const double   *xa = fields.node(a) + offset;
            const Point<3> &Xa = X0[pair_graph.lattice_id[a]];
            for (unsigned int k = pair_graph.row_start[a];
                 k < pair_graph.row_start[a + 1];
                 ++k)
              {
                const unsigned int b  = pair_graph.col[k];
                const double      *xb = fields.node(b) + offset;
                const double       dX2 =
                  Xa.distance_square(X0[pair_graph.lattice_id[b]]);
                double dx2 = 0.;
                for (unsigned int i = 0; i < 3; ++i)
                  dx2 += (xb[i] - xa[i]) * (xb[i] - xa[i]);
                q2 = std::min(q2, dx2 / dX2);
              }
          }
        current_lattice_ratio = Utilities::MPI::min(std::sqrt(q2), comm);
      }
    const double ratio  = std::sqrt(r2min);
    const double gratio = Utilities::MPI::min(ratio, comm);
    if (!level)
      {
        smallest_ratio = std::min(smallest_ratio, gratio);
        current_ratio  = gratio;
      }
    if (!(gratio < prm.clumping_fraction))
      return;
    const bool         mine = ratio == gratio && n > 0;
    std::ostringstream where;
    if (mine)
      {
        double xa[3], xb[3];
        for (unsigned int i = 0; i < 3; ++i)
          {
            xa[i] = fields.node(amin)[offset + i];
            xb[i] = fields.node(bmin)[offset + i];
          }
        double dc = 0.;
        for (unsigned int i = 0; i < 3; ++i)
          dc += std::pow(pair_graph.chi[3 * bmin + i] -
                           pair_graph.chi[3 * amin + i],
                         2);
        where << "particle " << pair_graph.lattice_id[amin] << " (referential "
              << format_point(&pair_graph.chi[3 * amin]) << ", current "
              << format_point(xa) << ") and its neighbour particle "
              << pair_graph.lattice_id[bmin] << " (referential "
              << format_point(&pair_graph.chi[3 * bmin]) << ", current "
              << format_point(xb) << ") are " << ratio * std::sqrt(dc)
              << " m apart, " << ratio << " of their referential distance "
              << std::sqrt(dc) << " m";
      }
    unsigned int       owner;
    const std::string  where_text = from_owner(where.str(), mine, comm, owner);
    std::ostringstream msg;
    msg << "Instability at t = " << t << " s, step " << step_number
        << " (cause: clumping): particle clumping"
        << (level ? " (at the end of a step of the finest multirate level)" :
                    "")
        << ": " << where_text
        << ", below H - Stability/Clumping fraction = " << prm.clumping_fraction
        << "."
        << shortened_remaps(form.plastic && form.ale,
                            convection.n_limited(),
                            comm);
    const bool written =
      prm.write_vtu && std::filesystem::exists(prm.output_directory);
    if (written)
      write_output();
    throw InstabilityError(
      msg.str() + " This state (t = " + std::to_string(t) + " s) " +
        (written ? "was written to " + prm.output_directory + "." :
                   "was not written (G - Output/Write VTU = false)."),
      InstabilityError::Cause::clumping);
  }

  void
  Solver::check_state()
  {
    const unsigned int n      = pair_graph.n_owned;
    const FieldLayout &layout = fields.layout();
    using Cause               = InstabilityError::Cause;
    std::string local;
    Cause       local_cause = Cause::unspecified;
    for (unsigned int a = 0; a < n && local.empty(); ++a)
      {
        const double *node   = fields.node(a);
        bool          finite = std::isfinite(fields.J[a]);
        for (unsigned int i = 0; i < layout.node_size; ++i)
          finite = finite && std::isfinite(node[i]);
        std::string what;
        Cause       cause = Cause::unspecified;
        if (!finite)
          {
            what  = "a value that is not a number (NaN or inf) in v, P or x";
            cause = Cause::not_a_number;
          }
        else if (!(fields.J[a] > 0.))
          {
            what = "J = det F = " + std::to_string(fields.J[a]) +
                   " <= 0 (inverted particle)";
            cause = Cause::inverted;
          }
        else if (form.ale && !(fields.J_psi[a] > 0.))
          {
            what = "J_Psi = " + std::to_string(fields.J_psi[a]) +
                   " <= 0 (the ALE motion inverted the material map)";
            cause = Cause::inverted_material;
          }
        if (!what.empty())
          {
            local_cause = cause;
            std::ostringstream m;
            m << "Instability at t = " << t << " s, step " << step_number
              << " (cause: " << InstabilityError::cause_name(cause)
              << "): particle " << pair_graph.lattice_id[a] << " (referential "
              << format_point(&pair_graph.chi[3 * a]) << ", current "
              << format_point(position(a)) << ") has " << what << ".";
            local = m.str();
          }
      }
    const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
    const unsigned int first =
      Utilities::MPI::min(local.empty() ? (1u << 30) : rank, comm);
    std::string message;
    Cause       cause = Cause::unspecified;
    if (first != (1u << 30))
      {
        message = Utilities::MPI::broadcast(comm, local, first);
        cause   = static_cast<Cause>(Utilities::MPI::broadcast(
          comm, static_cast<int>(local_cause), first));
      }
    else if (budget.accounting() != EnergyBudget::Accounting::unchecked)
      {
        // the balance E + D_num + D_plastic - W_ext - W_projection - E(0)
        // = 0 up to the discretisation error, and the dissipations are
        // >= 0: energy made from nothing shows as a positive balance even
        // while the body dissipates. The tolerance is relative to the
        // larger of E(0) and the work put in so far, plus the energy the
        // step exchanged (the time integration error of one step, some
        // percent of it in the first step of a face set in motion from
        // rest). Only the energy sums
        // (no probes, no error norms); the monitor row of this step reuses
        // them (time_loop.cc)
        {
          TimerOutput::Scope scope(computing_timer, "energy check");
          monitor_sums(check_sums);
        }
        check_sums_valid     = true;
        check_sums_step      = step_number;
        const double total   = check_sums[0] + check_sums[1];
        const double work    = budget.external_work();
        const double E0      = budget.initial_energy;
        const double scale   = std::max(E0, budget.max_external_work());
        const double balance = budget.balance(total);
        if (scale > 0. && !(balance <= prm.energy_tolerance * scale +
                                         budget.last_step_exchange()))
          {
            // where: the fastest particle
            double       vmax = -1;
            unsigned int amax = 0;
            for (unsigned int a = 0; a < n; ++a)
              {
                const double *v  = velocity(a);
                const double  vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
                if (vv > vmax)
                  {
                    vmax = vv;
                    amax = a;
                  }
              }
            const double       gmax = Utilities::MPI::max(vmax, comm);
            const bool         mine = vmax == gmax && n > 0;
            std::ostringstream where;
            if (mine)
              where << "; the fastest particle is "
                    << pair_graph.lattice_id[amax] << " (referential "
                    << format_point(&pair_graph.chi[3 * amax]) << ", current "
                    << format_point(position(amax))
                    << ") with |v| = " << std::sqrt(vmax) << " m/s";
            unsigned int      owner;
            const std::string where_text =
              from_owner(where.str(), mine, comm, owner);
            std::ostringstream msg;
            msg << "Instability at t = " << t << " s, step " << step_number
                << " (cause: energy growth): the energy balance (total "
                << "energy " << total << " J plus the dissipations";
            if (budget.accounting() == EnergyBudget::Accounting::work_tracked)
              msg << " minus the external work " << work << " J";
            if (prm.projection)
              msg << " minus the work of the angular momentum projection "
                  << budget.projection_work() << " J";
            msg << ") exceeds the initial energy " << E0 << " J by " << balance
                << " J, more "
                << "than the tolerance H - Stability/Energy growth tolerance = "
                << prm.energy_tolerance << " (relative to " << scale << " J)"
                << where_text << ".";
            message = msg.str();
            cause   = Cause::energy_growth;
          }
      }
    if (message.empty())
      return;

    // (every rank gets here, the cause was agreed on collectively)
    message +=
      shortened_remaps(form.plastic && form.ale, convection.n_limited(), comm);
    // restore the last good state (the start of this step) and write it
    restore_base_state();
    if (prm.write_vtu && std::filesystem::exists(prm.output_directory))
      write_output();
    throw InstabilityError(message +
                             " The last good state (t = " + std::to_string(t) +
                             " s) was written to " + prm.output_directory + ".",
                           cause);
  }
} // namespace alesph
