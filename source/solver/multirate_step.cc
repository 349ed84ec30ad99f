#include <deal.II/base/mpi.h>

#include <alesph/operators/gradient.h>
#include <alesph/operators/internal_forces.h>
#include <alesph/solver/solver.h>
#include <alesph/time/ssp_rk3.h>

#include <algorithm>
#include <cmath>
#include <limits>

// Multirate time stepping (ours, not in the paper: D - Time/Time stepping
// = multirate; doc/multirate.md). Total Lagrangian, isothermal.
//
// A macro step H advances level l's nodes by 2^l SSP-RK3 steps (69) of
// H / 2^l, finest first inside each coarser step:
//  - a level-l step evaluates its first stage at t0, then the finer levels
//    take their two half steps, then its second and third stages, with the
//    finer nodes at t0 + h and (a snapshot) at t0 + h / 2: the times at
//    which (69)'s stages 1 and 2 approximate the state;
//  - the coarser nodes next to a level's nodes are extrapolated linearly
//    from the start of their own step with the rates of their first stage,
//    u0 + (tau - t0) R(u0) (frozen grad v), so the finer stages see them at
//    the finer stage's time;
//  - a pair belongs to the finer of its two nodes' levels: the finer node
//    integrates its force with its steps, and the coarser one receives the
//    negative of that impulse, in place of its own stages' estimate of it
//    (refluxing, Berger and Colella 1989): linear momentum stays exact to
//    round-off. The numerical dissipation of a pair is integrated at its
//    level, the external work of a driven node at the node's.

namespace alesph
{
  using namespace dealii;

  namespace
  {
    using N = NodeLayout<false, false>;
    using G = GradientLayout<false>;
  } // namespace

  void
  Solver::multirate_stable_steps()
  {
    const unsigned int n = pair_graph.n_owned;
    if (mr.h.size() != n)
      {
        mr.h = nearest_neighbour_distances(pair_graph);
        pair_graph.reinit_vector(mr.scalar, 1);
      }
    // c_a of (70) at every node, then the largest over each node's pairs:
    // a pair's force acts on both of its nodes
    for (unsigned int a = 0; a < n; ++a)
      mr.scalar.local_element(a) =
        referential_wave_speed(fields, a, wave_speed);
    mr.scalar.update_ghost_values();
    mr.c_eff.resize(n);
    for (unsigned int a = 0; a < n; ++a)
      mr.c_eff[a] = mr.scalar.local_element(a);
    const auto visit = [&](const unsigned int a, const unsigned int b) {
      const double ca = mr.scalar.local_element(a),
                   cb = mr.scalar.local_element(b);
      mr.c_eff[a]     = std::max(mr.c_eff[a], cb);
      if (b < n)
        mr.c_eff[b] = std::max(mr.c_eff[b], ca);
    };
    for_each_half_pair(pair_graph, visit);
    mr.dt.resize(n);
    for (unsigned int a = 0; a < n; ++a)
      mr.dt[a] = prm.cfl * mr.h[a] / mr.c_eff[a];
  }

  double
  Solver::multirate_step()
  {
    {
      TimerOutput::Scope scope(computing_timer, "time step (CFL)");
      multirate_stable_steps();
      multirate.assign(
        pair_graph, mr.dt, prm.multirate_levels, prm.end_time - t, mr.scalar);
    }
    if (multirate.n_levels == 1)
      return step(); // (70) and (69) as they are
    const double       H = multirate.macro_step;
    const unsigned int L = multirate.n_levels - 1;
    fields.nodes.update_ghost_values();
    check_time_step(std::ldexp(H, -int(L)));
    check_clumping();
    fields.save_base(); // the state the instability guard restores
    budget.save();

    const unsigned int n = pair_graph.n_owned;
    for (auto *v : {&mr.p0, &mr.x0, &mr.f0, &mr.v0, &mr.fine, &mr.coarse})
      v->assign(3 * n, 0.);
    mr.F0.resize(9 * n);
    mr.G0.resize(9 * n);
    mr.force_up.resize(3 * n);
    mr.gradient_scratch.resize(G::size * n);
    mr.snapshot_nodes.resize(multirate.n_levels);
    mr.snapshot_gradients.resize(multirate.n_levels);
    mr.level_start.assign(multirate.n_levels, t);
    mr.dissipation = mr.work = mr.plastic = 0.;

    {
      // grad v of every node at t: the levels' first stages read their
      // neighbours' (a run resumed from a checkpoint continues bit for bit)
      TimerOutput::Scope scope(computing_timer, "pair loops (multirate)");
      pair_loops::gradient_gather<1, 3, N::size>(pair_graph,
                                                 fields.nodes.begin(),
                                                 N::size,
                                                 {{N::velocity}},
                                                 {{{fields.gradients.begin(),
                                                    G::size}}});
      fields.gradients.update_ghost_values();
    }
    const double t_start = t;
    multirate_advance(0, t_start, H);
    t = t_start + H;
    ++step_number;
    dt_last = H;
    budget.add_plastic_dissipation(Utilities::MPI::sum(mr.plastic, comm));
    budget.finish_macro_step(H, mr.dissipation, mr.work, comm);

    check_state();
    probes.track(fields.nodes.begin() + fields.layout().position,
                 fields.layout().node_size,
                 false);
    return H;
  }

  void
  Solver::multirate_extrapolate(const std::vector<unsigned int> &list,
                                const unsigned int               l,
                                const double                     time)
  {
    const double delta = time - mr.level_start[l];
    double      *s     = fields.nodes.begin();
    for (const unsigned int a : list)
      {
        const double w = delta / pair_graph.volume[a];
        for (unsigned int i = 0; i < 3; ++i)
          {
            fields.momentum[3 * a + i] =
              mr.p0[3 * a + i] + w * mr.f0[3 * a + i];
            s[N::size * a + N::position + i] =
              mr.x0[3 * a + i] + delta * mr.v0[3 * a + i];
          }
        for (unsigned int i = 0; i < 9; ++i)
          fields.F_phi[9 * a + i] = mr.F0[9 * a + i] + delta * mr.G0[9 * a + i];
      }
    t                = time;
    plastic_stage_dt = delta;
    dispatch_derived(&list);
  }

  void
  Solver::multirate_swap_snapshot(const unsigned int l)
  {
    double              *s  = fields.nodes.begin();
    double              *g  = fields.gradients.begin();
    const auto          &f  = multirate.finer[l];
    std::vector<double> &sn = mr.snapshot_nodes[l],
                        &sg = mr.snapshot_gradients[l];
    if (sn.size() != N::size * f.size())
      {
        sn.resize(N::size * f.size());
        sg.resize(G::size * f.size());
        for (unsigned int k = 0; k < f.size(); ++k)
          {
            std::copy_n(s + N::size * f[k], N::size, &sn[N::size * k]);
            std::copy_n(g + G::size * f[k], G::size, &sg[G::size * k]);
          }
        return;
      }
    for (unsigned int k = 0; k < f.size(); ++k)
      {
        std::swap_ranges(s + N::size * f[k],
                         s + N::size * (f[k] + 1),
                         &sn[N::size * k]);
        std::swap_ranges(g + G::size * f[k],
                         g + G::size * (f[k] + 1),
                         &sg[G::size * k]);
      }
  }

  void
  Solver::multirate_evaluate(const unsigned int l,
                             const unsigned int stage,
                             const double       h)
  {
    const std::vector<unsigned int> &level_nodes = multirate.nodes[l];
    const double                    *s           = fields.nodes.begin();
    double                          *g           = fields.gradients.begin();
    // one timer section for the stage's pair loops and ghost exchanges:
    // a finer level's stage is short, and a section costs two getrusage()
    TimerOutput::Scope scope(computing_timer, "pair loops (multirate)");
    fields.nodes.update_ghost_values();
    // grad v of the level's nodes over their pairs (the other nodes'
    // gradients: frozen at the start of their step, coarser; the current,
    // finer)
    pair_loops::gradient_gather<1, 3, N::size>(multirate.all[l],
                                               s,
                                               N::size,
                                               {{N::velocity}},
                                               {{{mr.gradient_scratch.data(),
                                                  G::size}}});
    for (const unsigned int a : level_nodes)
      std::copy_n(&mr.gradient_scratch[G::size * a], G::size, g + G::size * a);
    fields.gradients.update_ghost_values();
    const double d_all =
      pair_loops::internal_forces<N::size, G::size, 0>(multirate.all[l],
                                                       s,
                                                       N::size,
                                                       g,
                                                       G::size,
                                                       stabilisation,
                                                       fields.force.data());
    const double d_up =
      pair_loops::internal_forces<N::size, G::size, 0>(multirate.up[l],
                                                       s,
                                                       N::size,
                                                       g,
                                                       G::size,
                                                       stabilisation,
                                                       mr.force_up.data());
    const double weight = h * SspRk3::weight[stage];
    mr.dissipation += weight * (d_all - d_up);
    // the pairs with finer nodes: this stage's estimate of their impulse
    for (const unsigned int a : level_nodes)
      for (unsigned int i = 0; i < 3; ++i)
        mr.coarse[3 * a + i] += weight * mr.force_up[3 * a + i];
    // the pairs with coarser nodes: their impulse on those nodes
    for (unsigned int lc = 0; lc < l; ++lc)
      for (const unsigned int c : multirate.lower[l][lc])
        for (unsigned int i = 0; i < 3; ++i)
          mr.fine[3 * c + i] += weight * fields.force[3 * c + i];
    if (budget.accounting() == EnergyBudget::Accounting::work_tracked)
      mr.work += weight * budget.external_power(fields,
                                                boundary,
                                                pair_graph,
                                                model.density(),
                                                t,
                                                prm.end_time,
                                                0.,
                                                nullptr,
                                                multirate.level.data(),
                                                l);
  }

  void
  Solver::multirate_advance(const unsigned int l,
                            const double       t0,
                            const double       h)
  {
    const std::vector<unsigned int> &level_nodes = multirate.nodes[l];
    const bool                       has_finer   = l + 1 < multirate.n_levels;
    double                          *s           = fields.nodes.begin();
    const double                    *g           = fields.gradients.begin();
    const auto                       coarser_to  = [&](const double time) {
      for (unsigned int lc = 0; lc < l; ++lc)
        if (!multirate.lower[l][lc].empty())
          multirate_extrapolate(multirate.lower[l][lc], lc, time);
    };
    // stage 1 at t0
    mr.level_start[l] = t0;
    for (const unsigned int a : level_nodes)
      {
        for (unsigned int i = 0; i < 3; ++i)
          {
            mr.p0[3 * a + i] = fields.momentum[3 * a + i];
            mr.x0[3 * a + i] = s[N::size * a + N::position + i];
          }
        std::copy_n(&fields.F_phi[9 * a], 9, &mr.F0[9 * a]);
      }
    coarser_to(t0);
    t = t0;
    multirate_evaluate(l, 0, h);
    for (const unsigned int a : level_nodes)
      {
        for (unsigned int i = 0; i < 3; ++i)
          {
            mr.f0[3 * a + i] = fields.force[3 * a + i];
            mr.v0[3 * a + i] = s[N::size * a + N::velocity + i];
          }
        std::copy_n(g + G::size * a, 9, &mr.G0[9 * a]);
      }
    if (has_finer)
      {
        multirate_advance(l + 1, t0, 0.5 * h);
        mr.snapshot_nodes[l].clear(); // takes the rows at t0 + h / 2
        multirate_swap_snapshot(l);
        multirate_advance(l + 1, t0 + 0.5 * h, 0.5 * h);
      }
    // stage 2: the nodes at U^(1) = U0 + h R(U0) (the extrapolation to
    // t0 + h), the coarser ones at t0 + h, the finer ones there already
    {
      TimerOutput::Scope scope(computing_timer, "update");
      multirate_extrapolate(level_nodes, l, t0 + h);
      coarser_to(t0 + h);
    }
    const auto update = [&](const unsigned int stage) {
      const double ac = SspRk3::a[stage], bc = SspRk3::b[stage];
      for (const unsigned int a : level_nodes)
        {
          const double w = h / pair_graph.volume[a];
          for (unsigned int i = 0; i < 3; ++i)
            {
              double &p = fields.momentum[3 * a + i];
              p =
                ac * mr.p0[3 * a + i] + bc * (p + w * fields.force[3 * a + i]);
              double &x = s[N::size * a + N::position + i];
              x         = ac * mr.x0[3 * a + i] +
                  bc * (x + h * s[N::size * a + N::velocity + i]);
            }
          for (unsigned int i = 0; i < 9; ++i)
            {
              double &F = fields.F_phi[9 * a + i];
              F = ac * mr.F0[9 * a + i] + bc * (F + h * g[G::size * a + i]);
            }
        }
    };
    multirate_evaluate(l, 1, h);
    {
      TimerOutput::Scope scope(computing_timer, "update");
      update(1);
      t                = t0 + 0.5 * h;
      plastic_stage_dt = 0.5 * h;
      dispatch_derived(&level_nodes);
      // stage 3: the finer nodes at t0 + h / 2, the coarser ones too
      if (has_finer)
        multirate_swap_snapshot(l);
      coarser_to(t0 + 0.5 * h);
      t = t0 + 0.5 * h;
    }
    multirate_evaluate(l, 2, h);
    {
      TimerOutput::Scope scope(computing_timer, "update");
      update(2);
      // refluxing: the pairs with finer nodes carry the impulse the finer
      // steps gave them, in place of this step's estimate
      for (const unsigned int a : level_nodes)
        {
          const double inv_vol = 1. / pair_graph.volume[a];
          for (unsigned int i = 0; i < 3; ++i)
            {
              const double d = mr.fine[3 * a + i] - mr.coarse[3 * a + i];
              fields.momentum[3 * a + i] += inv_vol * d;
              mr.force_up[3 * a + i] = d; // (scratch: for the work below)
              mr.fine[3 * a + i] = mr.coarse[3 * a + i] = 0.;
            }
        }
      if (has_finer)
        multirate_swap_snapshot(l);
      t                = t0 + h;
      plastic_stage_dt = h;
      dispatch_derived(&level_nodes);
      // a driven node's support takes the refluxed impulse: its work
      if (budget.accounting() == EnergyBudget::Accounting::work_tracked)
        for (const unsigned int a : boundary.driven_nodes())
          if (multirate.level[a] == l)
            for (unsigned int i = 0; i < 3; ++i)
              mr.work -=
                s[N::size * a + N::velocity + i] * mr.force_up[3 * a + i];
      // the step's return mapping is the plastic state at t0 + h
      if (form.plastic)
        for (const unsigned int a : level_nodes)
          {
            fields.plastic[a] = fields.plastic_trial[a];
            if (!boundary.is_dummy(a))
              mr.plastic +=
                pair_graph.volume[a] * fields.plastic_step_dissipation[a];
          }
    }
  }
} // namespace alesph
