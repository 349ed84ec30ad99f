#include <deal.II/base/mpi.h>

#include <alesph/operators/gradient.h>
#include <alesph/operators/heat_flux.h>
#include <alesph/operators/internal_forces.h>
#include <alesph/operators/material_forces.h>
#include <alesph/operators/transport.h>
#include <alesph/solver/solver.h>
#include <alesph/time/ssp_rk3.h>

#include <algorithm>
#include <cmath>
#include <limits>

// Multirate time stepping (ours, not in the paper: D - Time/Time stepping
// = multirate; doc/multirate.md). Total Lagrangian or ALE with the solved
// material motion (41), isothermal or with heat.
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
//  - ALE adds the evolved Psi, F_Psi, J_Psi and p_W, extrapolated and
//    updated as p, Phi and F_Phi are (with v_hat, grad v_hat for Phi, F_Phi
//    and W, grad W for Psi, F_Psi); the material pair forces (50) and the
//    J_Psi flux of (47d) are pair sums, refluxed as the internal forces
//    are, so p_W's pair exchange and J_Psi stay conservative; the remap
//    (71)-(74) runs once per level step, with the gradients (72) at its
//    start and the level's step.
//  - heat adds the entropy eta_chi of (47e), extrapolated and updated as
//    J_Psi is; its rate (conduction (16), -1/theta_a of the pair's heat
//    flux at a and +1/theta_b at b, and, ALE, the convective flux) is a
//    pair sum, integrated at the pair's level and refluxed: the coarser
//    node's entropy gets what the finer steps gave it. The plastic heat
//    of Algorithm 1 step 11 is added at the end of each level step, for
//    the level's nodes, with Johnson-Cook's temperature of its start.

namespace alesph
{
  using namespace dealii;

  namespace
  {
    using N  = NodeLayout<false, false>;
    using NA = NodeLayout<true, false>;
    using M  = MaterialLayout;
    static_assert(N::position == NA::position && N::velocity == NA::velocity,
                  "the multirate updates read Phi and v at one offset");
    static_assert(NodeLayout<false, true>::position == N::position &&
                    NodeLayout<true, true>::transport == NA::transport &&
                    NodeLayout<true, true>::v_hat == NA::v_hat &&
                    NodeLayout<true, true>::material_velocity ==
                      NA::material_velocity &&
                    GradientLayout<true>::velocity_gradient ==
                      GradientLayout<false>::velocity_gradient,
                  "heat appends its node and gradient values");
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
    const double c_material = cfl.material_motion_speed();
    for (unsigned int a = 0; a < n; ++a)
      {
        double c = referential_wave_speed(fields, a, wave_speed);
        // the material motion's waves (47f), as CflCondition::time_step()
        // bounds them (set always with multirate: Solver::setup())
        if (c_material > 0. && form.solved_motion)
          c =
            std::max(c,
                     c_material /
                       (std::sqrt(std::max(fields.J_psi[a], 1e-300)) *
                        std::max(smallest_singular_value(&fields.F_psi[9 * a]),
                                 1e-300)));
        mr.scalar.local_element(a) = c;
      }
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
      if (Utilities::MPI::n_mpi_processes(comm) > 1)
        {
          // the levels' ghost exchanges, made again when the lists changed
          // on some rank (a rank's sends follow the others' levels)
          const bool changed = Utilities::MPI::max(
            mr.exchange_generation != multirate.generation ? 1u : 0u, comm);
          if (changed && multirate.n_levels > 1)
            {
              mr.level_exchange.resize(multirate.n_levels);
              std::vector<unsigned int> ghosts;
              const unsigned int        n = pair_graph.n_owned;
              for (unsigned int l = 1; l < multirate.n_levels; ++l)
                {
                  ghosts.clear();
                  const PairGraph &r = multirate.all[l];
                  for (const auto *cols : {&r.sym_col, &r.asym_col, &r.col})
                    for (const unsigned int b : *cols)
                      if (b >= n)
                        ghosts.push_back(b);
                  mr.level_exchange[l].reinit(*pair_graph.partitioner, ghosts);
                }
            }
          if (changed)
            mr.exchange_generation = multirate.generation;
          {
            // the balance of the ranks (counts): per level, the most
            // particles on one rank and the sum over the ranks
            std::vector<double> most(multirate.n_levels, 0.);
            for (unsigned int a = 0; a < pair_graph.n_owned; ++a)
              most[multirate.n_levels == 1 ? 0 : multirate.level[a]] += 1.;
            std::vector<double> all(most);
            Utilities::MPI::max(most, comm, most);
            Utilities::MPI::sum(all, comm, all);
            for (unsigned int l = 0; l < multirate.n_levels; ++l)
              {
                mr.critical_path += 3. * std::ldexp(most[l], int(l));
                mr.all_ranks_path += 3. * std::ldexp(all[l], int(l));
              }
          }
        }
    }
    if (multirate.n_levels == 1)
      {
        mr.particle_stages += 3 * (unsigned long)pair_graph.n_owned;
        return step(); // (70) and (69) as they are
      }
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
    const unsigned int GS = fields.layout().gradient_size;
    mr.gradient_scratch.resize(GS * n);
    mr.snapshot_nodes.resize(multirate.n_levels);
    mr.snapshot_gradients.resize(multirate.n_levels);
    mr.level_start.assign(multirate.n_levels, t);
    if (form.thermal)
      {
        for (auto *v : {&mr.eta0,
                        &mr.reta0,
                        &mr.rate_eta_up,
                        &mr.heat,
                        &mr.level_step_rate,
                        &mr.rate_J_up})
          v->resize(n);
        for (auto *v : {&mr.fine_eta, &mr.coarse_eta})
          v->assign(n, 0.);
        mr.theta_gradient_scratch.resize(3 * n);
      }
    mr.dissipation = mr.work = mr.plastic = 0.;
    mr.material = mr.remap = mr.remap_plastic = mr.return_loss = 0.;
    if (form.ale)
      {
        for (auto *v : {&mr.psi0, &mr.pW0, &mr.W0, &mr.fW0, &mr.force_W_up})
          v->resize(3 * n);
        for (auto *v : {&mr.F_psi0, &mr.GW0})
          v->resize(9 * n);
        for (auto *v : {&mr.J0, &mr.rJ0, &mr.rate_J_up, &mr.level_step_rate})
          v->resize(n);
        for (auto *v : {&mr.fine_W, &mr.coarse_W})
          v->assign(3 * n, 0.);
        for (auto *v : {&mr.fine_J, &mr.coarse_J})
          v->assign(n, 0.);
        mr.ale_gradient_scratch.resize(18 * n);
        mr.snapshot_material.resize(multirate.n_levels);
        if (form.solved_motion && mr.generation != multirate.generation)
          {
            // the material loop's pair constants of the restricted lists
            mr.material_all.resize(multirate.n_levels);
            mr.material_up.resize(multirate.n_levels);
            for (unsigned int l = 0; l < multirate.n_levels; ++l)
              {
                mr.material_all[l].reinit(multirate.all[l]);
                mr.material_up[l].reinit(multirate.up[l]);
              }
            mr.generation = multirate.generation;
          }
      }

    const bool consistent =
      form.ale && form.plastic && convection.energy_consistent();
    if (consistent)
      convection.multirate_start(pair_graph);
    {
      // grad v of every node at t: the levels' first stages read their
      // neighbours' (a run resumed from a checkpoint continues bit for bit)
      TimerOutput::Scope scope(computing_timer, "pair loops (multirate)");
      // (ALE: grad v_hat and grad W are read at the node itself only, and
      // each level's first stage makes its nodes' own)
      const auto gather = [&](auto ale_tag, auto thermal_tag) {
        constexpr bool ALE     = decltype(ale_tag)::value;
        constexpr bool THERMAL = decltype(thermal_tag)::value;
        using NL               = NodeLayout<ALE, THERMAL>;
        using GL               = GradientLayout<THERMAL>;
        constexpr unsigned int                     nt = THERMAL ? 1 : 0;
        std::array<unsigned int, nt>               t_off;
        std::array<pair_loops::GradientTarget, nt> t_out;
        if constexpr (THERMAL)
          {
            // (and grad theta, the heat flux (16) of every node: the
            // levels' first stages read their neighbours' too)
            t_off = {{NL::temperature}};
            t_out = {{{fields.temperature_gradient.data(), 3}}};
          }
        pair_loops::gradient_gather<1, 3, NL::size, nt>(
          pair_graph,
          fields.nodes.begin(),
          NL::size,
          {{NL::velocity}},
          {{{fields.gradients.begin(), GL::size}}},
          t_off,
          t_out);
        if constexpr (THERMAL)
          pair_loops::heat_flux(pair_graph.n_owned,
                                model.conductivity(),
                                fields.F_phi.data(),
                                fields.temperature_gradient.data(),
                                fields.gradients.begin() + GL::heat_flux,
                                GL::size);
      };
      using yes = std::true_type;
      using no  = std::false_type;
      if (form.ale)
        form.thermal ? gather(yes(), yes()) : gather(yes(), no());
      else
        form.thermal ? gather(no(), yes()) : gather(no(), no());
      fields.gradients.update_ghost_values();
    }
    const double t_start = t;
    multirate_advance(0, t_start, H);
    t = t_start + H;
    ++step_number;
    dt_last = H;
    {
      double sums[5] = {
        mr.plastic, mr.material, mr.remap, mr.remap_plastic, mr.return_loss};
      Utilities::MPI::sum(ArrayView<const double>(sums, 5),
                          comm,
                          ArrayView<double>(sums, 5));
      budget.add_plastic_dissipation(sums[0]);
      if (form.solved_motion)
        budget.add_material_dissipation(sums[1]);
      if (form.ale && form.plastic)
        {
          // the remaps (74) of the levels' steps and the returns after them
          budget.add_remap_energy(sums[2]);
          budget.add_remap_dissipation(sums[3]);
          budget.add_return_loss(sums[4]);
        }
      if (consistent)
        {
          // (the consistent remap energy: the corrections of the levels'
          // remaps, the volumetric work of their stages' convection)
          double c[2] = {convection.multirate_correction(),
                         convection.last_volumetric_work()};
          Utilities::MPI::sum(ArrayView<const double>(c, 2),
                              comm,
                              ArrayView<double>(c, 2));
          budget.add_remap_correction(c[0]);
          budget.add_volumetric_convection(c[1]);
          if (convection.volumetric_consistent())
            budget.add_volumetric_correction(
              Utilities::MPI::sum(convection.last_volumetric_correction(),
                                  comm));
        }
    }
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
    const double       delta   = time - mr.level_start[l];
    double            *s       = fields.nodes.begin();
    const unsigned int stride  = fields.layout().node_size;
    const bool         ale     = form.ale;
    const bool         thermal = form.thermal;
    const bool         F_psi   = form.evolves_F_psi();
    const bool         J_psi   = form.evolves_J_psi();
    for (const unsigned int a : list)
      {
        const double w = delta / pair_graph.volume[a];
        for (unsigned int i = 0; i < 3; ++i)
          {
            fields.momentum[3 * a + i] =
              mr.p0[3 * a + i] + w * mr.f0[3 * a + i];
            // (v_hat with ALE, (53a))
            s[stride * a + N::position + i] =
              mr.x0[3 * a + i] + delta * mr.v0[3 * a + i];
          }
        for (unsigned int i = 0; i < 9; ++i)
          fields.F_phi[9 * a + i] = mr.F0[9 * a + i] + delta * mr.G0[9 * a + i];
        if (thermal) // (47e)
          fields.entropy[a] = mr.eta0[a] + w * mr.reta0[a];
        if (!ale)
          continue;
        for (unsigned int i = 0; i < 3; ++i)
          fields.material_position[3 * a + i] =
            mr.psi0[3 * a + i] + delta * mr.W0[3 * a + i];
        if (F_psi) // (47c)
          for (unsigned int i = 0; i < 9; ++i)
            fields.F_psi[9 * a + i] =
              mr.F_psi0[9 * a + i] + delta * mr.GW0[9 * a + i];
        if (J_psi) // (47d)
          fields.J_psi[a] = mr.J0[a] + w * mr.rJ0[a];
        if (form.solved_motion) // (47f)
          for (unsigned int i = 0; i < 3; ++i)
            fields.material_momentum[3 * a + i] =
              mr.pW0[3 * a + i] + w * mr.fW0[3 * a + i];
      }
    t                = time;
    plastic_stage_dt = delta;
    dispatch_derived(&list);
  }

  void
  Solver::multirate_swap_snapshot(const unsigned int l)
  {
    // the rows the pair loops read at a neighbour: the node and gradient
    // rows, and the material rows of the solved motion (50)
    double              *s  = fields.nodes.begin();
    double              *g  = fields.gradients.begin();
    const unsigned int   NS = fields.layout().node_size;
    const unsigned int   MS = form.solved_motion ? M::size : 0;
    double              *m  = MS ? fields.material.begin() : nullptr;
    const unsigned int   GS = fields.layout().gradient_size;
    const auto          &f  = multirate.finer[l];
    std::vector<double> &sn = mr.snapshot_nodes[l],
                        &sg = mr.snapshot_gradients[l];
    std::vector<double> &sm = MS ? mr.snapshot_material[l] : sg;
    if (sn.size() != NS * f.size())
      {
        sn.resize(NS * f.size());
        sg.resize(GS * f.size());
        if (MS)
          sm.resize(MS * f.size());
        for (unsigned int k = 0; k < f.size(); ++k)
          {
            std::copy_n(s + NS * f[k], NS, &sn[NS * k]);
            std::copy_n(g + GS * f[k], GS, &sg[GS * k]);
            if (MS)
              std::copy_n(m + MS * f[k], MS, &sm[MS * k]);
          }
        return;
      }
    for (unsigned int k = 0; k < f.size(); ++k)
      {
        std::swap_ranges(s + NS * f[k], s + NS * (f[k] + 1), &sn[NS * k]);
        std::swap_ranges(g + GS * f[k], g + GS * (f[k] + 1), &sg[GS * k]);
        if (MS)
          std::swap_ranges(m + MS * f[k], m + MS * (f[k] + 1), &sm[MS * k]);
      }
  }

  RowExchange *
  Solver::level_exchange(const unsigned int l)
  {
    return l == 0 || Utilities::MPI::n_mpi_processes(comm) == 1 ?
             nullptr :
             &mr.level_exchange[l];
  }

  void
  Solver::multirate_exchange(
    const unsigned int                                  l,
    dealii::LinearAlgebra::distributed::Vector<double> &v,
    const unsigned int                                  width)
  {
    if (RowExchange *e = level_exchange(l))
      e->exchange(v.begin(), width);
    else
      v.update_ghost_values();
  }

  void
  Solver::multirate_evaluate(const unsigned int l,
                             const unsigned int stage,
                             const double       h)
  {
    form.thermal ? multirate_evaluate_with<true>(l, stage, h) :
                   multirate_evaluate_with<false>(l, stage, h);
  }

  template <bool THERMAL>
  void
  Solver::multirate_evaluate_with(const unsigned int l,
                                  const unsigned int stage,
                                  const double       h)
  {
    using NT  = NodeLayout<false, THERMAL>;
    using NAT = NodeLayout<true, THERMAL>;
    using G   = GradientLayout<THERMAL>;
    Assert((form.ale ? NAT::size : NT::size) == fields.layout().node_size &&
             G::size == fields.layout().gradient_size,
           ExcInternalError());
    const std::vector<unsigned int> &level_nodes = multirate.nodes[l];
    const double                    *s           = fields.nodes.begin();
    double                          *g           = fields.gradients.begin();
    // one timer section for the stage's pair loops and ghost exchanges:
    // a finer level's stage is short, and a section costs two getrusage()
    TimerOutput::Scope scope(computing_timer, "pair loops (multirate)");
    multirate_exchange(l, fields.nodes, fields.layout().node_size);
    // grad theta of (47e) rides along in the gradient pass (heat), into a
    // scratch: the restricted graph writes the coarser neighbours too
    constexpr unsigned int                     nt = THERMAL ? 1 : 0;
    std::array<unsigned int, nt>               t_off;
    std::array<pair_loops::GradientTarget, nt> t_out;
    if constexpr (THERMAL)
      {
        t_off = {{NT::temperature}};
        t_out = {{{mr.theta_gradient_scratch.data(), 3}}};
        if (form.ale)
          t_off = {{NAT::temperature}};
      }
    // the heat flux (16) of the level's nodes from their grad theta, as
    // evaluate_rhs() makes it (the others': that of their last stage)
    const auto heat_flux = [&]() {
      if constexpr (THERMAL)
        for (const unsigned int a : level_nodes)
          pair_loops::heat_flux(1,
                                model.conductivity(),
                                &fields.F_phi[9 * std::size_t(a)],
                                &mr.theta_gradient_scratch[3 * std::size_t(a)],
                                g + G::size * std::size_t(a) + G::heat_flux,
                                G::size);
    };
    // grad v (ALE: with grad v_hat and grad W, (47b)-(47c)) of the level's
    // nodes over their pairs (the other nodes' gradients: frozen at the
    // start of their step, coarser; the current, finer)
    double d_all = 0., d_up = 0.;
    if (form.ale)
      {
        using NA   = NAT;
        double *ag = mr.ale_gradient_scratch.data();
        pair_loops::gradient_gather<3, 3, NA::size, nt>(
          multirate.all[l],
          s,
          NA::size,
          {{NA::velocity, NA::v_hat, NA::material_velocity}},
          {{{mr.gradient_scratch.data(), G::size}, {ag, 18}, {ag + 9, 18}}},
          t_off,
          t_out);
        for (const unsigned int a : level_nodes)
          {
            std::copy_n(&mr.gradient_scratch[G::size * a],
                        G::size,
                        g + G::size * a);
            std::copy_n(ag + 18 * std::size_t(a),
                        18,
                        &fields.ale_gradients[18 * std::size_t(a)]);
          }
        heat_flux();
        multirate_exchange(l, fields.gradients, G::size);
        // (66) with the pair averages of rho_chi and of the speeds (18)
        d_all =
          pair_loops::internal_forces<NA::size, G::size, NA::upwind_metric>(
            multirate.all[l],
            s,
            NA::size,
            g,
            G::size,
            stabilisation,
            fields.force.data());
        d_up =
          pair_loops::internal_forces<NA::size, G::size, NA::upwind_metric>(
            multirate.up[l],
            s,
            NA::size,
            g,
            G::size,
            stabilisation,
            mr.force_up.data());
      }
    else
      {
        using N = NT;
        pair_loops::gradient_gather<1, 3, N::size, nt>(
          multirate.all[l],
          s,
          N::size,
          {{N::velocity}},
          {{{mr.gradient_scratch.data(), G::size}}},
          t_off,
          t_out);
        for (const unsigned int a : level_nodes)
          std::copy_n(&mr.gradient_scratch[G::size * a],
                      G::size,
                      g + G::size * a);
        heat_flux();
        multirate_exchange(l, fields.gradients, G::size);
        d_all =
          pair_loops::internal_forces<N::size, G::size, 0>(multirate.all[l],
                                                           s,
                                                           N::size,
                                                           g,
                                                           G::size,
                                                           stabilisation,
                                                           fields.force.data());
        d_up =
          pair_loops::internal_forces<N::size, G::size, 0>(multirate.up[l],
                                                           s,
                                                           N::size,
                                                           g,
                                                           G::size,
                                                           stabilisation,
                                                           mr.force_up.data());
      }
    // the scene's sources of the level's nodes at their stage's time
    // (47a): a node's own, integrated by its own level's steps
    double       source_power = add_force_sources(l);
    const double weight       = h * SspRk3::weight[stage];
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
    if (form.solved_motion)
      {
        using NA = NAT;
        // (47f): the material forces (50), (54b) and (isothermal) the J_Psi
        // flux of (47d) in one pass over the level's half list, then over
        // the pairs with finer nodes; both are pair sums, refluxed as T is
        // (with heat the J_Psi flux is the transport loop's, below)
        multirate_exchange(l, fields.material, M::size);
        const double dm_all =
          pair_loops::material_forces(multirate.all[l],
                                      mr.material_all[l],
                                      fields.material.begin(),
                                      s,
                                      NA::size,
                                      NA::material_velocity,
                                      material_motion,
                                      fields.material_force.data(),
                                      NA::transport,
                                      THERMAL ? nullptr :
                                                fields.rate_J_psi.data());
        const double dm_up =
          pair_loops::material_forces(multirate.up[l],
                                      mr.material_up[l],
                                      fields.material.begin(),
                                      s,
                                      NA::size,
                                      NA::material_velocity,
                                      material_motion,
                                      mr.force_W_up.data(),
                                      NA::transport,
                                      THERMAL ? nullptr : mr.rate_J_up.data());
        mr.material += weight * (dm_all - dm_up);
      }
    if constexpr (THERMAL)
      {
        // (47d)-(47e): the J_Psi flux (ALE), the convective entropy flux
        // (ALE) and conduction over the level's pairs, then over those with
        // finer nodes, as evaluate_rhs()'s transport loop
        const auto transport =
          [&](const PairGraph &graph, double *dJ, double *deta) {
            if (form.ale)
              pair_loops::transport_fluxes<true, true>(graph,
                                                       s,
                                                       NAT::size,
                                                       NAT::transport,
                                                       NAT::entropy,
                                                       NAT::temperature,
                                                       g,
                                                       G::size,
                                                       dJ,
                                                       deta);
            else
              pair_loops::transport_fluxes<false, true>(graph,
                                                        s,
                                                        NT::size,
                                                        0,
                                                        NT::entropy,
                                                        NT::temperature,
                                                        g,
                                                        G::size,
                                                        dJ,
                                                        deta);
          };
        transport(multirate.all[l],
                  fields.rate_J_psi.data(),
                  fields.rate_entropy.data());
        transport(multirate.up[l], mr.rate_J_up.data(), mr.rate_eta_up.data());
        // (47e): the entropy source and heat flux loads of the level's nodes
        source_power = add_entropy_sources(source_power, l);
        // refluxed as the forces: the level's estimate of its pairs with
        // finer nodes, and what its pairs give the coarser nodes
        for (const unsigned int a : level_nodes)
          mr.coarse_eta[a] += weight * mr.rate_eta_up[a];
        for (unsigned int lc = 0; lc < l; ++lc)
          for (const unsigned int c : multirate.lower[l][lc])
            mr.fine_eta[c] += weight * fields.rate_entropy[c];
      }
    if (form.solved_motion)
      {
        for (const unsigned int a : level_nodes)
          {
            for (unsigned int i = 0; i < 3; ++i)
              mr.coarse_W[3 * a + i] += weight * mr.force_W_up[3 * a + i];
            mr.coarse_J[a] += weight * mr.rate_J_up[a];
          }
        for (unsigned int lc = 0; lc < l; ++lc)
          for (const unsigned int c : multirate.lower[l][lc])
            {
              for (unsigned int i = 0; i < 3; ++i)
                mr.fine_W[3 * c + i] +=
                  weight * fields.material_force[3 * c + i];
              mr.fine_J[c] += weight * fields.rate_J_psi[c];
            }
      }
    if (budget.accounting() == EnergyBudget::Accounting::work_tracked)
      mr.work +=
        weight *
        budget.external_power(fields,
                              boundary,
                              pair_graph,
                              model.density(),
                              t,
                              prm.end_time,
                              source_power,
                              form.ale ? fields.rate_J_psi.data() : nullptr,
                              multirate.level.data(),
                              l);
  }

  void
  Solver::multirate_advance(const unsigned int l,
                            const double       t0,
                            const double       h)
  {
    const std::vector<unsigned int> &level_nodes  = multirate.nodes[l];
    const bool                       has_finer    = l + 1 < multirate.n_levels;
    const bool                       ale          = form.ale;
    const bool                       evolve_F_psi = form.evolves_F_psi();
    const bool                       evolve_J_psi = form.evolves_J_psi();
    const bool                       solved       = form.solved_motion;
    const bool                       thermal      = form.thermal;
    const bool         thermo_plastic = form.thermal && form.plastic;
    const unsigned int NS             = fields.layout().node_size;
    const unsigned int GS             = fields.layout().gradient_size;
    double            *s              = fields.nodes.begin();
    const double      *g              = fields.gradients.begin();
    const double      *ag             = fields.ale_gradients.data();
    const auto         coarser_to     = [&](const double time) {
      for (unsigned int lc = 0; lc < l; ++lc)
        if (!multirate.lower[l][lc].empty())
          {
            mr.extrapolated += multirate.lower[l][lc].size();
            multirate_extrapolate(multirate.lower[l][lc], lc, time);
          }
    };
    mr.particle_stages += 3 * (unsigned long)level_nodes.size();
    // stage 1 at t0
    mr.level_start[l] = t0;
    for (const unsigned int a : level_nodes)
      {
        for (unsigned int i = 0; i < 3; ++i)
          {
            mr.p0[3 * a + i] = fields.momentum[3 * a + i];
            mr.x0[3 * a + i] = s[NS * a + N::position + i];
          }
        std::copy_n(&fields.F_phi[9 * a], 9, &mr.F0[9 * a]);
        if (thermal)
          mr.eta0[a] = fields.entropy[a];
        if (thermo_plastic) // Johnson-Cook's temperature, t0 (Solver::step())
          yield_temperature[a] = temperature(a);
        if (!ale)
          continue;
        std::copy_n(&fields.material_position[3 * a], 3, &mr.psi0[3 * a]);
        if (evolve_F_psi)
          std::copy_n(&fields.F_psi[9 * a], 9, &mr.F_psi0[9 * a]);
        mr.J0[a] = fields.J_psi[a];
        if (solved)
          std::copy_n(&fields.material_momentum[3 * a], 3, &mr.pW0[3 * a]);
      }
    coarser_to(t0);
    t = t0;
    if (ale && form.plastic)
      {
        // (72) of the level's nodes at the start of its step
        TimerOutput::Scope scope(computing_timer, "plastic remap");
        convection.level_gradients(multirate.all[l],
                                   level_nodes,
                                   fields,
                                   mr.plastic_gradient_scratch,
                                   level_exchange(l));
      }
    // the consistent remap energy: each stage's work of the convection at
    // the fixed plastic state, for the level's nodes (Solver::step())
    const auto stage_work = [&](const unsigned int stage) {
      if (ale && form.plastic && convection.energy_consistent())
        {
          TimerOutput::Scope scope(computing_timer, "plastic remap");
          // (with heat over the level's pairs, whose convective entropy
          // flux of (47e) it sums for the level's nodes)
          const ThermoPlasticity *thermo =
            std::holds_alternative<ThermoPlasticity>(model.model_variant()) ?
              &model.get<ThermoPlasticity>() :
              nullptr;
          convection.add_stage_work(h * SspRk3::weight[stage],
                                    thermo ? multirate.all[l] : pair_graph,
                                    boundary,
                                    hencky_part(),
                                    model.density(),
                                    fields,
                                    thermo,
                                    &level_nodes);
        }
    };
    multirate_evaluate(l, 0, h);
    if (ale && form.plastic && convection.energy_consistent())
      {
        // the consistent remap energy: psi' and its pair flux at t0 (after
        // the first stage's exchange of the node rows: the flux reads the
        // neighbours' g = H_Psi^T W, ghosts included)
        TimerOutput::Scope scope(computing_timer, "plastic remap");
        convection.level_start_step(h,
                                    multirate.all[l],
                                    multirate.up[l],
                                    level_nodes,
                                    multirate.lower[l],
                                    boundary,
                                    hencky_part(),
                                    fields,
                                    level_exchange(l));
      }
    stage_work(0);
    for (const unsigned int a : level_nodes)
      {
        // the rates R(U0): Phi and F_Phi move with v_hat and grad v_hat
        // (ALE) or v and grad v (total Lagrangian), (53a), (47b)
        const unsigned int rate = ale ? NA::v_hat : N::velocity;
        for (unsigned int i = 0; i < 3; ++i)
          {
            mr.f0[3 * a + i] = fields.force[3 * a + i];
            mr.v0[3 * a + i] = s[NS * a + rate + i];
          }
        std::copy_n(ale ? ag + 18 * std::size_t(a) : g + GS * a,
                    9,
                    &mr.G0[9 * a]);
        if (thermal)
          mr.reta0[a] = fields.rate_entropy[a];
        if (!ale)
          continue;
        std::copy_n(s + NS * a + NA::material_velocity, 3, &mr.W0[3 * a]);
        std::copy_n(ag + 18 * std::size_t(a) + 9, 9, &mr.GW0[9 * a]);
        mr.rJ0[a] = fields.rate_J_psi[a];
        if (solved)
          std::copy_n(&fields.material_force[3 * a], 3, &mr.fW0[3 * a]);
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
    // (69) for the level's nodes: U = a U0 + b (U + h R(U)), as rk_update()
    const auto update = [&](const unsigned int stage) {
      const double       ac = SspRk3::a[stage], bc = SspRk3::b[stage];
      const unsigned int rate = ale ? NA::v_hat : N::velocity;
      for (const unsigned int a : level_nodes)
        {
          const double w = h / pair_graph.volume[a];
          for (unsigned int i = 0; i < 3; ++i)
            {
              double &p = fields.momentum[3 * a + i];
              p =
                ac * mr.p0[3 * a + i] + bc * (p + w * fields.force[3 * a + i]);
              double &x = s[NS * a + N::position + i];
              x = ac * mr.x0[3 * a + i] + bc * (x + h * s[NS * a + rate + i]);
            }
          const double *gphi = ale ? ag + 18 * std::size_t(a) : g + GS * a;
          for (unsigned int i = 0; i < 9; ++i)
            {
              double &F = fields.F_phi[9 * a + i];
              F         = ac * mr.F0[9 * a + i] + bc * (F + h * gphi[i]);
            }
          if (thermal) // (47e)
            fields.entropy[a] =
              ac * mr.eta0[a] +
              bc * (fields.entropy[a] + w * fields.rate_entropy[a]);
          if (!ale)
            continue;
          for (unsigned int i = 0; i < 3; ++i)
            {
              double &psi = fields.material_position[3 * a + i];
              psi         = ac * mr.psi0[3 * a + i] +
                    bc * (psi + h * s[NS * a + NA::material_velocity + i]);
            }
          if (evolve_F_psi) // (47c)
            for (unsigned int i = 0; i < 9; ++i)
              {
                double &F = fields.F_psi[9 * a + i];
                F         = ac * mr.F_psi0[9 * a + i] +
                    bc * (F + h * ag[18 * std::size_t(a) + 9 + i]);
              }
          if (evolve_J_psi) // (47d)
            fields.J_psi[a] =
              ac * mr.J0[a] + bc * (fields.J_psi[a] + w * fields.rate_J_psi[a]);
          if (solved) // (47f)
            for (unsigned int i = 0; i < 3; ++i)
              {
                double &pW = fields.material_momentum[3 * a + i];
                pW         = ac * mr.pW0[3 * a + i] +
                     bc * (pW + w * fields.material_force[3 * a + i]);
              }
        }
    };
    multirate_evaluate(l, 1, h);
    stage_work(1);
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
    stage_work(2);
    {
      TimerOutput::Scope scope(computing_timer, "update");
      update(2);
      // refluxing: the pairs with finer nodes carry the impulse the finer
      // steps gave them, in place of this step's estimate (ALE: of the
      // material forces (50) and the J_Psi flux (47d) too)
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
          if (thermal) // (47e): the entropy rate of the pairs with finer nodes
            {
              fields.entropy[a] +=
                inv_vol * (mr.fine_eta[a] - mr.coarse_eta[a]);
              mr.fine_eta[a] = mr.coarse_eta[a] = 0.;
            }
          if (!ale)
            continue;
          if (solved)
            for (unsigned int i = 0; i < 3; ++i)
              {
                fields.material_momentum[3 * a + i] +=
                  inv_vol * (mr.fine_W[3 * a + i] - mr.coarse_W[3 * a + i]);
                mr.fine_W[3 * a + i] = mr.coarse_W[3 * a + i] = 0.;
              }
          const double dJ = mr.fine_J[a] - mr.coarse_J[a];
          if (evolve_J_psi)
            fields.J_psi[a] += inv_vol * dJ;
          mr.rate_J_up[a] = dJ; // (scratch: for the work below)
          mr.fine_J[a] = mr.coarse_J[a] = 0.;
        }
      if (has_finer)
        multirate_swap_snapshot(l);
      t                = t0 + h;
      plastic_stage_dt = h;
      dispatch_derived(&level_nodes);
      // a driven node's support takes the refluxed impulse (ALE: and
      // moves the refluxed mass, rho Omega dJ_Psi, at its velocity): its
      // work, as external_power() counts the stages'
      if (budget.accounting() == EnergyBudget::Accounting::work_tracked)
        for (const unsigned int a : boundary.driven_nodes())
          if (multirate.level[a] == l)
            {
              const double *v = s + NS * a + N::velocity;
              const double  dm =
                ale && evolve_J_psi ? model.density() * mr.rate_J_up[a] : 0.;
              for (unsigned int i = 0; i < 3; ++i)
                mr.work += v[i] * (dm * v[i] - mr.force_up[3 * a + i]);
            }
      // the finest level's pairs are those that clump: checked at the end
      // of each of its steps (the macro step checks every pair at its
      // start), so that such a pair stops the run as clumping, not later
      // as a NaN (doc/comparison.md, "Multirate")
      if (!has_finer && l > 0)
        check_clumping(&multirate.all[l]);
      // the step's return mapping is the plastic state at t0 + h
      if (form.plastic)
        {
          const auto commit = [&](double &also) {
            for (const unsigned int a : level_nodes)
              {
                fields.plastic[a] = fields.plastic_trial[a];
                if (!boundary.is_dummy(a))
                  {
                    const double d = pair_graph.volume[a] *
                                     (ale ? fields.J_psi[a] : 1.) *
                                     fields.plastic_step_dissipation[a];
                    mr.plastic += d;
                    also += d;
                  }
              }
          };
          double none = 0.;
          if (ale || thermo_plastic)
            for (const unsigned int a : level_nodes)
              mr.level_step_rate[a] =
                (fields.plastic_trial[a].eps_p - fields.plastic[a].eps_p) / h;
          commit(none);
          if (thermo_plastic)
            for (const unsigned int a : level_nodes)
              mr.heat[a] = fields.plastic_step_dissipation[a];
          if (ale)
            {
              // the remap (74) over the level's step, then the return at
              // dt = 0 it may make necessary (Solver::step())
              {
                TimerOutput::Scope remap_scope(computing_timer,
                                               "plastic remap");
                mr.remap += convection.convect_nodes(
                  h, level_nodes, pair_graph, boundary, hencky_part(), fields);
              }
              plastic_stage_dt = 0.;
              // (the material stress (45) reads F, which only the
              // volumetric correction changes)
              material_record_current = !convection.volumetric_consistent();
              step_rate.swap(mr.level_step_rate);
              dispatch_derived(&level_nodes);
              step_rate.swap(mr.level_step_rate);
              material_record_current = false;
              // (the return at dt = 0 starts from the remapped state:
              // what it removes beyond its dissipation, booked apart)
              mr.return_loss += return_loss(&level_nodes);
              commit(mr.remap_plastic);
              if (thermo_plastic)
                for (const unsigned int a : level_nodes)
                  mr.heat[a] += fields.plastic_step_dissipation[a];
            }
          if (thermo_plastic)
            {
              // Algorithm 1 step 11 for the level's nodes, as Solver::step()
              // (plastic_heating::add_step_heat): the level step's plastic
              // dissipation is the entropy source J_Psi D_phys / theta of
              // (47e), the increment that puts exactly that energy into the
              // thermal part; then theta and P again, a return at dt = 0
              // that is elastic up to round-off (the yield temperature of
              // the level step's start)
              const ThermoPlasticity &m = model.get<ThermoPlasticity>();
              for (const unsigned int a : level_nodes)
                if (!boundary.is_dummy(a) && mr.heat[a] > 0.)
                  fields.entropy[a] +=
                    (ale ? fields.J_psi[a] : 1.) *
                    m.entropy_increment(mr.heat[a], temperature(a));
              plastic_stage_dt        = 0.;
              material_record_current = true;
              step_rate.swap(mr.level_step_rate);
              dispatch_derived(&level_nodes);
              step_rate.swap(mr.level_step_rate);
              material_record_current = false;
              commit(none);
            }
        }
    }
  }
} // namespace alesph
