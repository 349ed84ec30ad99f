// Pair operators of the Total Lagrangian scheme on a deformed, moving state:
// the internal forces (48), (54a) sum to zero (linear momentum), the central
// part conserves energy exactly in the semi-discrete sense,
//   sum_a v_a . T_a + sum_a Omega_a P_a : grad v_a = 0,
// and the upwind part removes exactly the dissipation (64), which is >= 0
// pair by pair for the first-order and the limited linear jump.
// Discrete GCL: under a linear material motion W = A chi + b, F_Psi updated
// by (47c) with SSP-RK3 equals the exact gradient I + A t at every particle,
// and J_Psi updated by (47d) equals det(I + A t) at particles whose
// neighbourhood does not reach the boundary (the pair form of (47d) carries
// the boundary flux H_Psi^T W . N implicitly, zero for the tangential
// motions the ALE formulations use), both to round-off.

#include <alesph/discretisation/sph_graph_builder.h>
#include <alesph/operators/transport.h>
#include <alesph/operators/gradient.h>
#include <alesph/operators/internal_forces.h>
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
}
