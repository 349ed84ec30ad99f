#include <alesph/base/tensor_ops.h>
#include <alesph/operators/gradient.h>
#include <alesph/operators/plastic_convection.h>

#include <algorithm>
#include <cmath>

// The plastic remap (71)-(74) of a multirate level's step (ours, not in the
// paper: D - Time/Time stepping = multirate, doc/multirate.md): the
// gradients (72) at the start of the level's step and the corrector (74) at
// its end, for the level's particles only, with the level's step.

namespace alesph
{
  void
  PlasticConvection::level_gradients(const PairGraph &restricted,
                                     const std::vector<unsigned int> &nodes,
                                     State                           &fields,
                                     std::vector<double>             &scratch,
                                     RowExchange *exchange) const
  {
    // (@p exchange: the ghost rows the restricted graph reads, of a level
    // l >= 1 on several ranks; otherwise every ghost row)
    Assert(restricted.row_subset, dealii::ExcInternalError());
    Assert(increment_kind == PlasticRemap::Increment::centred,
           dealii::ExcNotImplemented());
    double *v = fields.plastic_ghosted.begin();
    for (const unsigned int a : restricted.touched)
      remap.values(&fields.F[9 * a], fields.plastic[a], &v[10 * a]);
    if (exchange)
      exchange->exchange(v, 10);
    else
      fields.plastic_ghosted.update_ghost_values();
    scratch.resize(30 * std::size_t(restricted.n_owned));
    pair_loops::gradient_gather<1, 10, 10>(
      restricted, v, 10, {{0u}}, {{{scratch.data(), 30}}});
    for (const unsigned int a : nodes)
      std::copy_n(&scratch[30 * std::size_t(a)],
                  30,
                  &fields.plastic_gradient[30 * std::size_t(a)]);
  }

  double
  PlasticConvection::convect_nodes(const double                     dt,
                                   const std::vector<unsigned int> &nodes,
                                   const PairGraph                 &graph,
                                   const BoundaryConditions        &boundary,
                                   const HenckyPlasticity          &model,
                                   State                           &fields)
  {
    // convect()'s corrector (74), node by node; with the consistent
    // remap energy, its correction to the level step's flux impulse
    double remap_energy = 0.;
    for (const unsigned int a : nodes)
      {
        if (boundary.is_dummy(a))
          continue;
        double     d[10];
        const bool moved = increment(a, dt, graph, fields, d);
        if (!consistent)
          {
            if (!moved)
              continue;
            auto         &p   = fields.plastic[a];
            const double *F   = &fields.F[9 * a];
            const double  w_a = graph.volume[a] * fields.J_psi[a];
            remap_energy -= w_a * model.energy(F, p);
            if (!remap.correct(F, d, p))
              ++limited;
            remap_energy += w_a * model.energy(F, p);
            continue;
          }
        auto         &p     = fields.plastic[a];
        const double *F     = &fields.F[9 * a];
        const double  w_a   = graph.volume[a] * fields.J_psi[a];
        double        d_int = 0.;
        const double  e_int = model.energy(F, p, d_int);
        if (moved && !remap.correct(F, d, p))
          ++limited;
        // the flux impulse of the step: its own pairs' h T_a, with the
        // pairs with finer nodes' estimate replaced by the impulse of the
        // finer steps (refluxing)
        const double impulse =
          use_flux ? dt * flux[a] - flux_up[a] + flux_fine[a] : 0.;
        flux_up[a] = flux_fine[a] = 0.;
        flux_sum += impulse;
        flux_magnitude += std::abs(impulse);
        // as convect(): the deviatoric energy the convection left at a,
        // the stages' work plus this remap's change, made the impulse by
        // the deviator's scale
        double       dev    = 0.;
        const double e_new  = model.energy(F, p, dev);
        const double target = d_int + (impulse - work[a]) / w_a;
        double       e_end  = e_new;
        if (dev > 0. && target != dev)
          {
            const double scale = std::sqrt(std::max(target, 0.) / dev);
            if (model.scale_elastic_deviator(F, scale, p))
              e_end = model.energy(F, p);
          }
        step_correction += w_a * (e_end - e_new);
        remap_energy += w_a * (e_end - e_int);
        if (volumetric)
          {
            // as convect(): F_Phi (and F) scaled isotropically so that the
            // volumetric energy the convection left at a is the level
            // step's impulse of its flux (refluxed as the deviatoric one)
            const double impulse_vol =
              use_flux ? dt * flux_vol[a] - flux_vol_up[a] + flux_vol_fine[a] :
                         0.;
            flux_vol_up[a] = flux_vol_fine[a] = 0.;
            correct_volumetric(a, impulse_vol, w_a, model, fields);
          }
      }
    return remap_energy;
  }

  void
  PlasticConvection::multirate_start(const PairGraph &graph)
  {
    const unsigned int n = graph.n_owned;
    for (auto *v : {&work, &flux, &flux_up, &flux_fine, &flux_scratch})
      v->assign(n, 0.);
    if (psi.locally_owned_size() != n ||
        psi.get_partitioner() != graph.partitioner)
      graph.reinit_vector(psi, 1);
    if (volumetric)
      {
        for (auto *v : {&work_vol, &flux_vol, &flux_vol_up, &flux_vol_fine})
          v->assign(n, 0.);
        if (psi_vol.locally_owned_size() != n ||
            psi_vol.get_partitioner() != graph.partitioner)
          graph.reinit_vector(psi_vol, 1);
      }
    correction = step_correction = flux_sum = flux_magnitude = 0.;
    volumetric_work = volumetric_correction = volumetric_residual = 0.;
    volumetric_unreached                                          = 0.;
  }

  void
  PlasticConvection::pair_flux(const PairGraph     &graph,
                               const State         &fields,
                               const State::Vector &energy,
                               double              *out) const
  {
    // start_step()'s T_a = sum_b 1/2 (psi_a g_a . C_ab - psi_b g_b . C_ba)
    // over the half list, of the restricted graph's rows
    const unsigned int  n      = graph.n_owned;
    const double       *nodes  = fields.nodes.begin();
    const unsigned int  stride = fields.layout().node_size;
    const unsigned int  go     = fields.layout().transport;
    const double       *e      = energy.begin();
    const unsigned int *col    = graph.col.data();
    const double       *cab    = graph.c_ab.data();
    const double       *cba    = graph.c_ba.data();
    for (const unsigned int a : graph.rows)
      {
        out[a] = 0.;
        for (unsigned int k = graph.row_start[a]; k < graph.row_start[a + 1];
             ++k)
          if (col[k] < n)
            out[col[k]] = 0.;
      }
    for (const unsigned int a : graph.rows)
      {
        const double *ga = nodes + stride * a + go;
        for (unsigned int k = graph.row_start[a]; k < graph.row_start[a + 1];
             ++k)
          {
            const unsigned int b  = col[k];
            const double      *gb = nodes + stride * b + go;
            const double      *c1 = cab + 3 * std::size_t(k);
            const double      *c2 = cba + 3 * std::size_t(k);
            const double       f =
              0.5 * (e[a] * (ga[0] * c1[0] + ga[1] * c1[1] + ga[2] * c1[2]) -
                     e[b] * (gb[0] * c2[0] + gb[1] * c2[1] + gb[2] * c2[2]));
            out[a] += f;
            if (b < n)
              out[b] -= f;
          }
      }
  }

  void
  PlasticConvection::level_start_step(
    const double                                  h,
    const PairGraph                              &all,
    const PairGraph                              &up,
    const std::vector<unsigned int>              &nodes,
    const std::vector<std::vector<unsigned int>> &coarser,
    const BoundaryConditions                     &boundary,
    const HenckyPlasticity                       &model,
    State                                        &fields,
    RowExchange                                  *exchange)
  {
    // psi' of the nodes the level's pairs read (a coarser neighbour's at
    // its extrapolated F, its plastic state of its step's start); with
    // the volumetric correction psi_vol = kappa / 2 (ln J)^2 too
    const unsigned int n    = all.n_owned;
    double            *e    = psi.begin();
    double            *ev   = volumetric ? psi_vol.begin() : nullptr;
    const auto         both = [&](const unsigned int a) {
      e[a] = boundary.is_dummy(a) ?
                       0. :
                       model.deviatoric_energy(&fields.F[9 * a], fields.plastic[a]);
      if (ev)
        {
          const double lnJ = std::log(tensor::det(&fields.F[9 * a]));
          ev[a] = boundary.is_dummy(a) ? 0. : 0.5 * model.kappa * lnJ * lnJ;
        }
    };
    // (each node once: the rows and their owned neighbours)
    flux_mark.resize(n, 0);
    flux_list.clear();
    const auto mark = [&](const unsigned int a) {
      if (!flux_mark[a])
        {
          flux_mark[a] = 1;
          flux_list.push_back(a);
        }
    };
    for (const unsigned int a : all.rows)
      {
        mark(a);
        for (unsigned int k = all.row_start[a]; k < all.row_start[a + 1]; ++k)
          if (const unsigned int b = all.col[k]; b < n)
            mark(b);
      }
    for (const unsigned int a : flux_list)
      {
        both(a);
        flux_mark[a] = 0;
      }
    if (exchange)
      exchange->exchange(e, 1);
    else
      psi.update_ghost_values();
    double *f = flux_scratch.data();
    pair_flux(all, fields, psi, f);
    for (const unsigned int a : nodes)
      {
        flux[a] = f[a];
        work[a] = 0.;
      }
    // the coarser neighbours: the impulse of their pairs with this level
    for (const auto &list : coarser)
      for (const unsigned int c : list)
        flux_fine[c] += h * f[c];
    pair_flux(up, fields, psi, f);
    for (const unsigned int a : nodes)
      flux_up[a] = h * f[a];
    if (!volumetric)
      return;
    if (exchange)
      exchange->exchange(ev, 1);
    else
      psi_vol.update_ghost_values();
    pair_flux(all, fields, psi_vol, f);
    for (const unsigned int a : nodes)
      {
        flux_vol[a] = f[a];
        work_vol[a] = 0.;
      }
    for (const auto &list : coarser)
      for (const unsigned int c : list)
        flux_vol_fine[c] += h * f[c];
    pair_flux(up, fields, psi_vol, f);
    for (const unsigned int a : nodes)
      flux_vol_up[a] = h * f[a];
  }
} // namespace alesph
