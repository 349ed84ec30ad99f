// Pair operators of the Total Lagrangian scheme on a deformed, moving state:
// the internal forces (48), (54a) sum to zero (linear momentum), the central
// part conserves energy exactly in the semi-discrete sense,
//   sum_a v_a . T_a + sum_a Omega_a P_a : grad v_a = 0,
// and the upwind part removes exactly the dissipation (64).
// Pair by pair, (v_b - v_a) . D_ab = dv . S_ab [[v]] is >= 0 by construction
// for the first-order jump [[v]] = dv (S_ab is positive definite) and for the
// limited linear jump (phi of doc/architecture.md, "Reconstruction
// options"); both are checked on every pair of several random states, with
// each pair's contribution evaluated by the loop itself (internal_forces on
// a copy of the graph whose lists hold only that pair). The unlimited linear
// jump has no such guarantee: the same states have pairs with a negative
// contribution, and only the global rate is claimed (>= 0 on each state).
// Discrete GCL: under a linear material motion W = A chi + b, F_Psi updated
// by (47c) with SSP-RK3 equals the exact gradient I + A t at every particle,
// and J_Psi updated by (47d) equals det(I + A t) at particles whose
// neighbourhood does not reach the boundary (the pair form of (47d) carries
// the boundary flux H_Psi^T W . N implicitly, zero for the tangential
// motions the ALE formulations use), both to round-off.

#include <alesph/discretisation/sph_graph_builder.h>
#include <alesph/operators/gradient.h>
#include <alesph/operators/internal_forces.h>
#include <alesph/operators/transport.h>
#include <alesph/physics/neo_hookean.h>
#include <alesph/time/ssp_rk3.h>

#include <random>

#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  void
  check_gcl(MPI_Comm comm)
  {
    const unsigned int n[3] = {16, 16, 16};
    const Lattice      lattice =
      Lattice::box(Point<3>(0, 0, 0), Point<3>(1, 1, 1), n);
    const PairGraph g    = build_sph_graph(lattice, SphGraphParameters(), comm);
    const double    A[9] = {0.3, -0.2, 0.1, 0.25, -0.15, 0.05, -0.1, 0.2, 0.35};
    const double    b[3] = {0.1, -0.2, 0.3};
    const unsigned int stride = 24; // W at 18, g = H^T W at 21 (solver layout)
    LinearAlgebra::distributed::Vector<double> nv;
    g.reinit_vector(nv, stride);
    const unsigned int  m = g.n_owned;
    std::vector<double> Fpsi(9 * m, 0.), F0(9 * m), J(m, 1.), J0(m),
      grad(9 * m), dJ(m), dummy(m);
    for (unsigned int a = 0; a < m; ++a)
      {
        for (unsigned int i = 0; i < 3; ++i)
          Fpsi[9 * a + 4 * i] = 1.;
        double W[3];
        tensor::vmult(A, &g.chi[3 * a], W);
        for (unsigned int i = 0; i < 3; ++i)
          nv.local_element(stride * a + 18 + i) = W[i] + b[i];
      }
    const auto set_g = [&]() {
      for (unsigned int a = 0; a < m; ++a)
        {
          double H[9];
          tensor::cofactor(&Fpsi[9 * a], H);
          const double *W = nv.begin() + stride * a + 18;
          for (unsigned int i = 0; i < 3; ++i)
            nv.local_element(stride * a + 21 + i) =
              H[i] * W[0] + H[3 + i] * W[1] + H[6 + i] * W[2];
        }
      nv.update_ghost_values();
    };
    set_g();
    const double       dt      = 0.05;
    const unsigned int n_steps = 20;
    for (unsigned int step = 0; step < n_steps; ++step)
      {
        F0 = Fpsi;
        J0 = J;
        for (unsigned int s = 0; s < SspRk3::n_stages; ++s)
          {
            pair_loops::component_gradient<3>(
              g, nv.begin(), stride, 18, grad.data(), 9);
            pair_loops::transport_fluxes<true, false>(g,
                                                      nv.begin(),
                                                      stride,
                                                      21,
                                                      0,
                                                      0,
                                                      nullptr,
                                                      0,
                                                      dJ.data(),
                                                      dummy.data());
            for (unsigned int a = 0; a < m; ++a)
              {
                SspRk3::update(
                  s, dt, 9, &F0[9 * a], &grad[9 * a], &Fpsi[9 * a]);
                const double r = dJ[a] / g.volume[a];
                SspRk3::update(s, dt, 1, &J0[a], &r, &J[a]);
              }
            set_g();
          }
      }
    const double t = dt * n_steps;
    double       Fex[9];
    for (unsigned int i = 0; i < 9; ++i)
      Fex[i] = (i % 4 == 0 ? 1. : 0.) + A[i] * t;
    const double Jex   = tensor::det(Fex);
    double       err_F = 0, err_J = 0, err_J_boundary = 0;
    const double margin = 2. * 2. * g.h; // two support radii
    for (unsigned int a = 0; a < m; ++a)
      {
        for (unsigned int i = 0; i < 9; ++i)
          err_F = std::max(err_F, std::abs(Fpsi[9 * a + i] - Fex[i]));
        bool deep = true;
        for (unsigned int i = 0; i < 3; ++i)
          deep = deep && g.chi[3 * a + i] > margin - 1e-12 &&
                 g.chi[3 * a + i] < 1. - margin + 1e-12;
        (deep ? err_J : err_J_boundary) =
          std::max(deep ? err_J : err_J_boundary, std::abs(J[a] - Jex));
      }
    err_F          = Utilities::MPI::max(err_F, comm);
    err_J          = Utilities::MPI::max(err_J, comm);
    err_J_boundary = Utilities::MPI::max(err_J_boundary, comm);
    deallog << "GCL, linear motion, " << n_steps
            << " RK3 steps: F_Psi = I + A t to 1e-13 at every particle: "
            << testing::yes_no(err_F < 1e-13)
            << ", J_Psi = det(I + A t) to 1e-13 in the interior: "
            << testing::yes_no(err_J < 1e-13)
            << " (next to the boundary the non-tangential motion's flux is "
               "missing: error > 1e-3: "
            << testing::yes_no(err_J_boundary > 1e-3) << ")" << std::endl;
  }

  /**
   * A random state on @p g: a smooth deformation plus noise (neo-Hookean
   * stress from it) and a smooth plus random velocity, into @p vp (v at 0,
   * P at 3, stride 12), and its velocity gradient into @p grad (ghosted).
   */
  void
  random_state(const PairGraph                            &g,
               const NeoHookean                           &m,
               const unsigned int                          seed,
               LinearAlgebra::distributed::Vector<double> &vp,
               LinearAlgebra::distributed::Vector<double> &grad)
  {
    std::mt19937 gen(seed + 1000 * Utilities::MPI::this_mpi_process(g.comm));
    std::uniform_real_distribution<double> u(-1., 1.);
    g.reinit_vector(vp, 12);
    g.reinit_vector(grad, 9);
    for (unsigned int a = 0; a < g.n_owned; ++a)
      {
        const double *X = &g.chi[3 * a];
        double        F[9];
        for (unsigned int i = 0; i < 9; ++i)
          F[i] = (i % 4 == 0 ? 1. : 0.) + 0.1 * std::sin(X[i % 3] + i) +
                 0.02 * u(gen);
        for (unsigned int i = 0; i < 3; ++i)
          vp.local_element(12 * a + i) = std::cos(2 * X[i]) + 0.3 * u(gen);
        m.stress(F, vp.begin() + 12 * a + 3);
      }
    vp.update_ghost_values();
    pair_loops::velocity_gradient(g, vp.begin(), 12, grad.begin(), 9);
    grad.update_ghost_values();
  }

  /**
   * The contribution (v_b - v_a) . D_ab of every pair of this rank's half
   * list to the dissipation rate (64), each by internal_forces itself on a
   * copy of the graph whose row starts select that single pair (so the
   * test uses the loop's arithmetic, not a copy of it). A pair with a
   * ghost node is returned whole (the loop counts half of it per rank).
   */
  std::vector<double>
  pair_dissipations(const PairGraph     &g,
                    const double        *vp,
                    const double        *grad,
                    const Stabilisation &stab)
  {
    PairGraph           one = g;
    const unsigned int  n   = g.n_owned;
    std::vector<double> force(3 * n), result;
    // row starts that make row a hold entry q and every other row empty
    const auto select = [n](std::vector<unsigned int> &row_start,
                            const unsigned int         a,
                            const unsigned int         q) {
      for (unsigned int i = 0; i <= n; ++i)
        row_start[i] = i <= a ? q : q + 1;
    };
    const auto none = [](std::vector<unsigned int> &row_start) {
      std::fill(row_start.begin(), row_start.end(), 0u);
    };
    for (const bool sym : {true, false})
      for (unsigned int a = 0; a < n; ++a)
        {
          const auto &rows = sym ? g.sym_row_start : g.asym_row_start;
          for (unsigned int q = rows[a]; q < rows[a + 1]; ++q)
            {
              none(sym ? one.asym_row_start : one.sym_row_start);
              select(sym ? one.sym_row_start : one.asym_row_start, a, q);
              const unsigned int b = sym ? g.sym_col[q] : g.col[g.asym_pair[q]];
              const double       d = pair_loops::internal_forces(
                one, vp, 12, grad, 9, stab, force.data());
              result.push_back(b < n ? d : 2. * d);
            }
        }
    return result;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  MPI_Comm                         comm = MPI_COMM_WORLD;
  testing::initlog();

  check_gcl(comm);

  const unsigned int n[3] = {9, 11, 8};
  const Lattice      lattice =
    Lattice::box(Point<3>(0, 0, 0), Point<3>(1, 1.3, 0.9), n);
  const PairGraph  g = build_sph_graph(lattice, SphGraphParameters(), comm);
  const NeoHookean m = NeoHookean::from_young_poisson(1100., 17e6, 0.45);

  // a smooth deformation plus noise, and a random velocity
  LinearAlgebra::distributed::Vector<double> vp;
  g.reinit_vector(vp, 12);
  std::mt19937 gen(7 + Utilities::MPI::this_mpi_process(comm));
  std::uniform_real_distribution<double> u(-1., 1.);
  for (unsigned int a = 0; a < g.n_owned; ++a)
    {
      const double *X = &g.chi[3 * a];
      double        F[9];
      for (unsigned int i = 0; i < 9; ++i)
        F[i] =
          (i % 4 == 0 ? 1. : 0.) + 0.1 * std::sin(X[i % 3] + i) + 0.02 * u(gen);
      for (unsigned int i = 0; i < 3; ++i)
        vp.local_element(12 * a + i) = std::cos(2 * X[i]) + 0.3 * u(gen);
      m.stress(F, vp.begin() + 12 * a + 3);
    }
  vp.update_ghost_values();

  std::vector<double>                        force(3 * g.n_owned);
  LinearAlgebra::distributed::Vector<double> grad;
  g.reinit_vector(grad, 9);
  pair_loops::velocity_gradient(g, vp.begin(), 12, grad.begin(), 9);
  grad.update_ghost_values();

  for (const auto rec : {Stabilisation::Reconstruction::constant,
                         Stabilisation::Reconstruction::linear,
                         Stabilisation::Reconstruction::linear_limited})
    {
      const char *name =
        rec == Stabilisation::Reconstruction::constant ?
          "constant" :
          (rec == Stabilisation::Reconstruction::linear ? "linear" :
                                                          "linear_limited");
      Stabilisation stab;
      stab.reconstruction = rec;
      stab.rho            = m.rho;
      stab.c_p            = m.pressure_wave_speed();
      stab.c_s            = m.shear_wave_speed();
      for (const double factor : {0., 1.})
        {
          stab.factor       = factor;
          const double diss = Utilities::MPI::sum(
            pair_loops::internal_forces(
              g, vp.begin(), 12, grad.begin(), 9, stab, force.data()),
            comm);
          double sum[3] = {0, 0, 0}, abs_sum = 0, power = 0, stress_power = 0;
          for (unsigned int a = 0; a < g.n_owned; ++a)
            {
              const double *v = vp.begin() + 12 * a;
              for (unsigned int i = 0; i < 3; ++i)
                {
                  sum[i] += force[3 * a + i];
                  abs_sum += std::abs(force[3 * a + i]);
                  power += v[i] * force[3 * a + i];
                }
              stress_power +=
                g.volume[a] *
                tensor::ddot(vp.begin() + 12 * a + 3, grad.begin() + 9 * a);
            }
          for (auto &s : sum)
            s = Utilities::MPI::sum(s, comm);
          abs_sum      = Utilities::MPI::sum(abs_sum, comm);
          power        = Utilities::MPI::sum(power, comm);
          stress_power = Utilities::MPI::sum(stress_power, comm);
          const double sum_norm =
            std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]);
          // power balance: sum v.T = -stress power - dissipation
          const double imbalance =
            std::abs(power + stress_power + diss) / std::abs(stress_power);
          deallog
            << "reconstruction " << name << ", stabilisation factor " << factor
            << ": sum of internal forces zero to 1e-13 "
            << "(relative): " << testing::yes_no(sum_norm < 1e-13 * abs_sum)
            << ", power balance to 1e-12: "
            << testing::yes_no(imbalance < 1e-12)
            << ", dissipation (64) zero without upwinding, positive with: "
            << testing::yes_no(factor == 0. ? diss == 0. : diss > 0.)
            << std::endl;
        }
    }

  // pair by pair, on several random states
  {
    Stabilisation stab;
    stab.rho                    = m.rho;
    stab.c_p                    = m.pressure_wave_speed();
    stab.c_s                    = m.shear_wave_speed();
    stab.factor                 = 1.;
    const unsigned int n_states = 3;
    for (const auto rec : {Stabilisation::Reconstruction::constant,
                           Stabilisation::Reconstruction::linear_limited,
                           Stabilisation::Reconstruction::linear})
      {
        stab.reconstruction = rec;
        // smallest pair contribution relative to the largest one, the
        // largest mismatch between the pairs' sum and the loop's rate, the
        // smallest global rate relative to the sum of |pair contributions|
        double min_pair = 1e300, sum_mismatch = 0, min_global = 1e300;
        for (unsigned int state = 0; state < n_states; ++state)
          {
            LinearAlgebra::distributed::Vector<double> vp, grad;
            random_state(g, m, 11 + state, vp, grad);
            std::vector<double> force(3 * g.n_owned);
            const double        rate = Utilities::MPI::sum(
              pair_loops::internal_forces(
                g, vp.begin(), 12, grad.begin(), 9, stab, force.data()),
              comm);
            const std::vector<double> d =
              pair_dissipations(g, vp.begin(), grad.begin(), stab);
            double lo = 1e300, hi = 0, sum = 0, abs_sum = 0;
            for (unsigned int k = 0; k < d.size(); ++k)
              {
                lo = std::min(lo, d[k]);
                hi = std::max(hi, std::abs(d[k]));
                abs_sum += std::abs(d[k]);
              }
            // the loop counts a pair with a ghost half on each rank
            unsigned int k = 0;
            for (const bool sym : {true, false})
              for (unsigned int a = 0; a < g.n_owned; ++a)
                {
                  const auto &rows = sym ? g.sym_row_start : g.asym_row_start;
                  for (unsigned int q = rows[a]; q < rows[a + 1]; ++q, ++k)
                    {
                      const unsigned int b =
                        sym ? g.sym_col[q] : g.col[g.asym_pair[q]];
                      sum += b < g.n_owned ? d[k] : 0.5 * d[k];
                    }
                }
            lo       = Utilities::MPI::min(lo, comm);
            hi       = Utilities::MPI::max(hi, comm);
            sum      = Utilities::MPI::sum(sum, comm);
            abs_sum  = Utilities::MPI::sum(abs_sum, comm);
            min_pair = std::min(min_pair, lo / hi);
            sum_mismatch =
              std::max(sum_mismatch, std::abs(sum - rate) / abs_sum);
            min_global = std::min(min_global, rate / abs_sum);
          }
        const char *name =
          rec == Stabilisation::Reconstruction::constant ?
            "constant" :
            (rec == Stabilisation::Reconstruction::linear ? "linear" :
                                                            "linear_limited");
        deallog << "reconstruction " << name << ", " << n_states
                << " random states: the pairs' contributions sum to the "
                   "loop's rate (64) to 1e-12: "
                << testing::yes_no(sum_mismatch < 1e-12);
        if (rec == Stabilisation::Reconstruction::linear)
          deallog << ", some pair contributes < 0 (no pair-wise guarantee): "
                  << testing::yes_no(min_pair < -1e-3)
                  << ", the global rate is > 0 on every state: "
                  << testing::yes_no(min_global > 0.) << std::endl;
        else
          deallog << ", every pair's (v_b - v_a) . D_ab >= 0 (to -1e-13 of "
                     "the largest): "
                  << testing::yes_no(min_pair >= -1e-13) << std::endl;
      }
  }
}
