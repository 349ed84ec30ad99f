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
    for (unsigned int a = 0; a < n; ++a)
      {
        if (boundary.is_dummy(a))
          continue;
        double d[10];
        if (!increment(a, dt, graph, fields, d))
          continue;
        auto        &p   = fields.plastic[a];
        const double w_a = graph.volume[a] * fields.J_psi[a];
        remap_energy -= w_a * model.energy(&fields.F[9 * a], p);
        if (!remap.correct(&fields.F[9 * a], d, p))
          ++limited;
        remap_energy += w_a * model.energy(&fields.F[9 * a], p);
      }
    return remap_energy;
  }
} // namespace alesph
