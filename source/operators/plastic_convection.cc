#include <alesph/base/tensor_ops.h>
#include <alesph/operators/gradient.h>
#include <alesph/operators/plastic_convection.h>

#include <algorithm>
#include <cmath>

namespace alesph
{

  void
  PlasticConvection::gradients(const PairGraph &graph, State &fields) const
  {
    // (72): the corrected gradients of C_p^{-1} and eps_p at t^n
    const unsigned int n = graph.n_owned;
    double            *g = fields.plastic_ghosted.begin();
    for (unsigned int a = 0; a < n; ++a)
      remap.values(&fields.F[9 * a], fields.plastic[a], &g[10 * a]);
    fields.plastic_ghosted.update_ghost_values();
    pair_loops::gradient_gather<1, 10, 10>(
      graph, g, 10, {{0u}}, {{{fields.plastic_gradient.data(), 30}}});
  }

  bool
  PlasticConvection::increment(const unsigned int a,
                               const double       dt,
                               const PairGraph   &graph,
                               const State       &fields,
                               double            *d) const
  {
    // d = dt [grad C]^n g, g = H_Psi^T W / J_Psi = F_Psi^{-1} W at the
    // current state (the material velocity seen from the fixed particle)
    const double *W = fields.node(a) + fields.layout().material_velocity;
    double        H[9];
    tensor::cofactor(fields.material_deformation(a), H);
    double       g[3] = {0, 0, 0};
    const double s    = dt / fields.J_psi[a];
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        g[i] += s * H[3 * j + i] * W[j];
    if (g[0] == 0. && g[1] == 0. && g[2] == 0.)
      return false;
    const double *G = &fields.plastic_gradient[30 * a];
    for (unsigned int c = 0; c < 10; ++c)
      d[c] = G[3 * c] * g[0] + G[3 * c + 1] * g[1] + G[3 * c + 2] * g[2];
    if (increment_kind == PlasticRemap::Increment::centred)
      return true;
    // (upwind; ours, not in the paper) the pair dissipation sum_b |C_ab .
    // g| / (2 Omega_a) (C_b - C_a - grad C_a . (chi_b - chi_a)) (this g has
    // the dt in it), which makes the centred difference an upstream one,
    // exact for linear C; the values and gradient of t^n
    const double       *v    = fields.plastic_ghosted.begin();
    const double       *chi  = graph.chi.data();
    const unsigned int *row  = graph.full_row_start.data();
    const unsigned int *col  = graph.full_col.data();
    const double       *c    = graph.full_c.data();
    const double        half = 0.5 / graph.volume[a];
    for (unsigned int k = row[a]; k < row[a + 1]; ++k)
      {
        const unsigned int b  = col[k];
        const double      *ck = c + 3 * std::size_t(k);
        const double       w =
          half * std::abs(ck[0] * g[0] + ck[1] * g[1] + ck[2] * g[2]);
        if (w == 0.)
          continue;
        double dx[3];
        for (unsigned int i = 0; i < 3; ++i)
          dx[i] = chi[3 * b + i] - chi[3 * a + i];
        for (unsigned int m = 0; m < 10; ++m)
          {
            const double linear =
              G[3 * m] * dx[0] + G[3 * m + 1] * dx[1] + G[3 * m + 2] * dx[2];
            d[m] += w * ((v[10 * b + m] - v[10 * a + m]) - linear);
          }
      }
    return true;
  }

  double
  PlasticConvection::prepare_stages(const double              dt,
                                    const PairGraph          &graph,
                                    const BoundaryConditions &boundary,
                                    const HenckyPlasticity   &model,
                                    const State              &fields)
  {
    // the increments of the step at t^n; the stored energy they would
    // change at F^n is the remap energy
    const unsigned int n = graph.n_owned;
    stage_increment.assign(10 * n, 0.);
    stage_active.assign(n, 0);
    base.resize(n); // (set_stage_base() fills it)
    double remap_energy = 0.;
    for (unsigned int a = 0; a < n; ++a)
      {
        double *d = &stage_increment[10 * a];
        if (boundary.is_dummy(a) || !increment(a, dt, graph, fields, d))
          continue;
        stage_active[a]           = 1;
        HenckyPlasticity::State p = fields.plastic[a];
        double                  e[10];
        std::copy(d, d + 10, e);
        if (!remap.correct(&fields.F[9 * a], e, p))
          ++limited;
        const double w_a = graph.volume[a] * fields.J_psi[a];
        remap_energy +=
          w_a * (model.energy(&fields.F[9 * a], p) -
                 model.energy(&fields.F[9 * a], fields.plastic[a]));
      }
    return remap_energy;
  }

  void
  PlasticConvection::set_stage_base(const double fraction, const State &fields)
  {
    // the state of t^n remapped over the stage's time (the increment is
    // linear in it); the safeguards of the choice apply
    const unsigned int n = base.size();
    for (unsigned int a = 0; a < n; ++a)
      {
        base[a]         = fields.plastic[a];
        const double *d = &stage_increment[10 * a];
        if (!stage_active[a])
          continue;
        double e[10];
        for (unsigned int c = 0; c < 10; ++c)
          e[c] = fraction * d[c];
        remap.correct(&fields.F[9 * a], e, base[a]);
      }
  }

  void
  PlasticConvection::start_step(const PairGraph          &graph,
                                const BoundaryConditions &boundary,
                                const HenckyPlasticity   &model,
                                State                    &fields)
  {
    const unsigned int n = graph.n_owned;
    work.assign(n, 0.);
    flux.assign(n, 0.);
    correction      = 0.;
    volumetric_work = 0.;
    // (re-made each step: the graph may have been rebuilt since)
    graph.reinit_vector(psi, 1);
    for (unsigned int a = 0; a < n; ++a)
      psi.local_element(a) =
        boundary.is_dummy(a) ?
          0. :
          model.deviatoric_energy(&fields.F[9 * a], fields.plastic[a]);
    psi.update_ghost_values();
    if (volumetric)
      {
        // the volumetric energy of t^n, which the same flux carries
        graph.reinit_vector(psi_vol, 1);
        flux_vol.assign(n, 0.);
        work_vol.assign(n, 0.);
        volumetric_correction = 0.;
        volumetric_residual   = 0.;
        volumetric_unreached  = 0.;
        for (unsigned int a = 0; a < n; ++a)
          {
            const double lnJ = std::log(tensor::det(&fields.F[9 * a]));
            psi_vol.local_element(a) =
              boundary.is_dummy(a) ? 0. : 0.5 * model.kappa * lnJ * lnJ;
          }
        psi_vol.update_ghost_values();
      }
    const double *e_vol = volumetric ? psi_vol.begin() : nullptr;
    // T_a = sum_b 1/2 (psi_a g_a . C_ab - psi_b g_b . C_ba) over the half
    // list, as the J_Psi flux of (47d) (pair_loops::transport_fluxes)
    const double       *nodes  = fields.nodes.begin();
    const unsigned int  stride = fields.layout().node_size;
    const unsigned int  go     = fields.layout().transport;
    const double       *e      = psi.begin();
    const unsigned int *col    = graph.col.data();
    const double       *cab    = graph.c_ab.data();
    const double       *cba    = graph.c_ba.data();
    for (unsigned int a = 0; a < n; ++a)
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
            flux[a] += f;
            if (b < n)
              flux[b] -= f;
            if (e_vol)
              {
                const double fv =
                  0.5 *
                  (e_vol[a] * (ga[0] * c1[0] + ga[1] * c1[1] + ga[2] * c1[2]) -
                   e_vol[b] * (gb[0] * c2[0] + gb[1] * c2[1] + gb[2] * c2[2]));
                flux_vol[a] += fv;
                if (b < n)
                  flux_vol[b] -= fv;
              }
          }
      }
  }

  void
  PlasticConvection::add_stage_work(const double                     weight_dt,
                                    const PairGraph                 &graph,
                                    const BoundaryConditions        &boundary,
                                    const HenckyPlasticity          &model,
                                    const double                     density,
                                    const State                     &fields,
                                    const ThermoPlasticity          *thermo,
                                    const std::vector<unsigned int> *nodes)
  {
    // (multirate: the level's @p nodes only; with heat @p graph is the
    // level's restricted graph, which holds all the pairs of its nodes)
    Assert(!nodes || !thermo || graph.row_subset, dealii::ExcNotImplemented());
    const FieldLayout &l  = fields.layout();
    const unsigned int n  = graph.n_owned;
    const double      *gr = fields.gradients.begin();
    if (thermo)
      {
        // the convective entropy flux of (47e) alone, T^eta_a = sum_b 1/2
        // (eta_a g_a . C_ab - eta_b g_b . C_ba) with eta = eta_X of the
        // stage's (ghosted) nodes, as pair_loops::transport_fluxes sums it
        if (graph.row_subset)
          {
            entropy_flux.resize(n);
            for (const unsigned int a : graph.touched)
              entropy_flux[a] = 0.;
          }
        else
          entropy_flux.assign(n, 0.);
        const unsigned int  n_rows = graph.row_subset ? graph.rows.size() : n;
        const double       *nodes  = fields.nodes.begin();
        const unsigned int  stride = l.node_size;
        const unsigned int *col    = graph.col.data();
        const double       *cab    = graph.c_ab.data();
        const double       *cba    = graph.c_ba.data();
        for (unsigned int r = 0; r < n_rows; ++r)
          {
            const unsigned int a  = graph.row_subset ? graph.rows[r] : r;
            const double      *na = nodes + stride * a;
            const double      *ga = na + l.transport;
            for (unsigned int k = graph.row_start[a];
                 k < graph.row_start[a + 1];
                 ++k)
              {
                const unsigned int b  = col[k];
                const double      *nb = nodes + stride * b;
                const double      *gb = nb + l.transport;
                const double      *c1 = cab + 3 * std::size_t(k);
                const double      *c2 = cba + 3 * std::size_t(k);
                const double       f =
                  0.5 * (na[l.entropy] *
                           (ga[0] * c1[0] + ga[1] * c1[1] + ga[2] * c1[2]) -
                         nb[l.entropy] *
                           (gb[0] * c2[0] + gb[1] * c2[1] + gb[2] * c2[2]));
                entropy_flux[a] += f;
                if (b < n)
                  entropy_flux[b] -= f;
              }
          }
      }
    const unsigned int n_visit = nodes ? nodes->size() : n;
    for (unsigned int k = 0; k < n_visit; ++k)
      {
        const unsigned int a = nodes ? (*nodes)[k] : k;
        if (boundary.is_dummy(a))
          continue;
        const double *node = fields.node(a);
        const double *Pchi = node + l.flux;
        const double *v    = node + l.velocity;
        const double *g    = node + l.transport;
        const double *gvh  = &fields.ale_gradients[18 * a];
        const double *gW   = &fields.ale_gradients[18 * a + 9];
        const double *gv   = gr + l.gradient_size * a + l.velocity_gradient;
        const double *F    = &fields.F[9 * a];
        // psi' dJ_Psi/dt Omega (rate_J_psi holds Omega dJ_Psi/dt) + Omega
        // dev(tau) J_Psi : A F_Phi^{-1}, with Q = P H_Psi = P_chi - p_X (x)
        // g, tau = P F^T = Q F_Phi^T / J_Psi and Q : A = J_Psi tau : A
        // F_Phi^{-1}: the whole power less its pressure part. The stage's
        // stress gives psi' too: dev tau = 2 mu dev(ln V_e) after the
        // return, so psi' = dev tau : dev tau / (4 mu)
        double Q[9], A[9], Fphi_inv[9];
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            {
              const double FgW = F[3 * i] * gW[j] + F[3 * i + 1] * gW[3 + j] +
                                 F[3 * i + 2] * gW[6 + j];
              Q[3 * i + j] = Pchi[3 * i + j] - density * v[i] * g[j];
              A[3 * i + j] = gvh[3 * i + j] - gv[3 * i + j] - FgW;
            }
        const double *Fphi = &fields.F_phi[9 * a];
        tensor::invert(Fphi, Fphi_inv);
        double inner = 0., tr_AFinv = 0., tauJ[9];
        for (unsigned int i = 0; i < 9; ++i)
          inner += Q[i] * A[i];
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int k = 0; k < 3; ++k)
            {
              tr_AFinv += A[3 * i + k] * Fphi_inv[3 * k + i];
              tauJ[3 * i + k] = Q[3 * i] * Fphi[3 * k] +
                                Q[3 * i + 1] * Fphi[3 * k + 1] +
                                Q[3 * i + 2] * Fphi[3 * k + 2];
            }
        const double tr_tauJ = tauJ[0] + tauJ[4] + tauJ[8]; // J_Psi tr tau
        double       dev2    = 0.;
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int k = 0; k < 3; ++k)
            {
              const double t = tauJ[3 * i + k] - (i == k ? tr_tauJ / 3. : 0.);
              dev2 += t * t;
            }
        const double J_psi   = fields.J_psi[a];
        const double psi_dev = dev2 / (J_psi * J_psi * 4. * model.mu);
        const double power =
          psi_dev * fields.rate_J_psi[a] +
          graph.volume[a] * (inner - tr_tauJ * tr_AFinv / 3.);
        work[a] += weight_dt * power;
        // the volumetric part, which no remap touches: psi_vol dJ_Psi/dt
        // Omega + Omega J_Psi (tr tau / 3) tr(A F_Phi^{-1}), psi_vol =
        // kappa / 2 (ln J)^2 (J_e = J: det C_p^{-1} = 1)
        const double J = tensor::det(F);
        double       power_vol =
          graph.volume[a] * tr_tauJ * tr_AFinv / 3.; // (the pressure part)
        if (thermo)
          {
            // with heat the convected entropy changes the energy too:
            // Omega J_Psi d eta_X|conv = T^eta_a - eta_X Omega dJ_Psi/dt,
            // so the volumetric and thermal part is (e_v - theta eta_X)
            // Omega dJ_Psi/dt + the pressure part + theta T^eta_a, e_v the
            // Mie-Gruneisen energy at the stage's eta_X (the free energy
            // e_v - theta eta_X multiplies the volume change)
            const double eta_X = node[l.entropy];
            const double theta = node[l.temperature];
            power_vol += (thermo->volumetric_energy(J, eta_X) - theta * eta_X) *
                           fields.rate_J_psi[a] +
                         theta * entropy_flux[a];
          }
        else
          {
            const double lnJ = std::log(J);
            power_vol += 0.5 * model.kappa * lnJ * lnJ * fields.rate_J_psi[a];
          }
        volumetric_work += weight_dt * power_vol;
        if (volumetric)
          work_vol[a] += weight_dt * power_vol;
      }
  }

  double
  PlasticConvection::convect(const double              dt,
                             const PairGraph          &graph,
                             const BoundaryConditions &boundary,
                             const HenckyPlasticity   &model,
                             State                    &fields)
  {
    // the corrector (74): C^{n+1} = C^int + dt [grad C]^n g^{n+1},
    // g = H_Psi^T W / J_Psi = F_Psi^{-1} W at t^n+1 (the material velocity
    // seen from the fixed particle), with C the values of the chosen
    // PlasticRemap (C_p^{-1}, b_e or ln C_p^{-1}) and its safeguards
    // (eps_p >= 0, det C_p^{-1} = 1, positive definite); none acts on a
    // uniform plastic state, which the remap leaves unchanged. The remap
    // changes only the deviatoric (Hencky) part of the energy.
    const unsigned int n            = graph.n_owned;
    double             remap_energy = 0.;
    correction                      = 0.;
    residual                        = 0.;
    work_scale                      = 0.;
    for (unsigned int a = 0; a < n; ++a)
      {
        if (boundary.is_dummy(a))
          continue;
        double     d[10];
        const bool moved = increment(a, dt, graph, fields, d);
        if (!moved && !consistent)
          continue;
        auto         &p     = fields.plastic[a];
        const double *F     = &fields.F[9 * a];
        const double  w_a   = graph.volume[a] * fields.J_psi[a];
        double        d_int = 0.;
        const double  e_int =
          consistent ? model.energy(F, p, d_int) : model.energy(F, p);
        if (moved && !remap.correct(F, d, p))
          ++limited;
        if (!consistent)
          {
            // (accumulated as before: - e_int, then + the new energy)
            remap_energy -= w_a * e_int;
            remap_energy += w_a * model.energy(F, p);
            continue;
          }
        // the deviatoric stored energy the convection left at a, the
        // stages' work at the fixed plastic state plus this remap's change,
        // made the flux dt T_a by the deviator's scale (its energy goes as
        // the square); a target below zero removes the deviator
        double       dev    = 0.;
        const double e_new  = model.energy(F, p, dev);
        const double target = d_int + (dt * flux[a] - work[a]) / w_a;
        double       e_end  = e_new;
        if (dev > 0. && target != dev)
          {
            const double scale = std::sqrt(std::max(target, 0.) / dev);
            // (evaluated again, not taken as scale^2: the residual below
            // is then a check of the scaling, tests/taylor_bar)
            if (model.scale_elastic_deviator(F, scale, p))
              e_end = model.energy(F, p);
          }
        correction += w_a * (e_end - e_new);
        // the deviatoric energy the convection made at a: its stages'
        // work and the remap's change, dt T_a where the target is reached
        residual += work[a] + w_a * (e_end - (e_new - dev) - d_int);
        work_scale += std::abs(work[a]);
        remap_energy += w_a * (e_end - e_int);
        if (volumetric)
          correct_volumetric(a, dt * flux_vol[a], w_a, model, fields);
      }
    return remap_energy;
  }

  void
  PlasticConvection::correct_volumetric(const unsigned int      a,
                                        const double            impulse,
                                        const double            w_a,
                                        const HenckyPlasticity &model,
                                        State                  &fields)
  {
    // F_Phi (and F = F_Phi F_Psi^{-1}) by s, J by s^3; b_e by s^2, its
    // deviator kept; ln J on its side of J = 1 (the convection's own change
    // per step is far below the bound; without it coining's tool edge ran
    // away)
    double      *Fm     = &fields.F[9 * a];
    const double lnJ    = std::log(tensor::det(Fm));
    const double now    = 0.5 * model.kappa * lnJ * lnJ;
    const double raw    = now + (impulse - work_vol[a]) / w_a;
    const double target = std::max(raw, 0.);
    const double lnJ_goal =
      (lnJ < 0. ? -1. : 1.) * std::sqrt(2. * target / model.kappa);
    const double lnJ_new =
      lnJ +
      std::clamp(lnJ_goal - lnJ, -max_volumetric_step, max_volumetric_step);
    const double s = std::exp((lnJ_new - lnJ) / 3.);
    for (unsigned int i = 0; i < 9; ++i)
      {
        Fm[i] *= s;
        fields.F_phi[9 * a + i] *= s;
      }
    const double lnJ_end = std::log(tensor::det(Fm));
    const double done    = 0.5 * model.kappa * lnJ_end * lnJ_end - now;
    volumetric_correction += w_a * done;
    if (raw >= 0. && lnJ_new == lnJ_goal)
      volumetric_residual += work_vol[a] + w_a * done - impulse;
    else // (J = 1 or the bound: the energy not moved)
      volumetric_unreached += std::abs(work_vol[a] + w_a * done - impulse);
  }
} // namespace alesph
