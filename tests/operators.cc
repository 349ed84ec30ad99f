// Pair operators of the Total Lagrangian scheme on a deformed, moving state:
// the internal forces (48), (54a) sum to zero (linear momentum), the central
// part conserves energy exactly in the semi-discrete sense,
//   sum_a v_a . T_a + sum_a Omega_a P_a : grad v_a = 0,
// and the upwind part removes exactly the dissipation (64), which is >= 0
// pair by pair for the first-order and the limited linear jump.

#include <alesph/discretisation/sph_graph_builder.h>
#include <alesph/operators/tl_pair_loops.h>
#include <alesph/physics/neo_hookean.h>

#include <random>

#include "tests.h"

using namespace alesph;
using namespace dealii;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  MPI_Comm                         comm = MPI_COMM_WORLD;
  testing::initlog();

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
