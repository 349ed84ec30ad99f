// Neo-Hookean (85): P equals the finite-difference derivative of the energy,
// P(I) = 0 and objectivity; SSP-RK3 (69) is third order on an ODE.

#include <deal.II/base/mpi.h>

#include <alesph/physics/mie_gruneisen.h>
#include <alesph/physics/neo_hookean.h>
#include <alesph/time/ssp_rk3.h>

#include <random>

#include "tests.h"

using namespace alesph;
using namespace dealii;

using testing::stress_fd_error;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();
  const NeoHookean m = NeoHookean::from_young_poisson(1100., 17e6, 0.45);

  std::mt19937                           gen(42);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  double                                 max_err = 0, max_obj = 0;
  for (unsigned int trial = 0; trial < 50; ++trial)
    {
      double F[9];
      for (unsigned int i = 0; i < 9; ++i)
        F[i] = (i % 4 == 0 ? 1. : 0.) + u(gen);
      if (tensor::det(F) < 0.2)
        continue;
      double P[9];
      m.stress(F, P);
      double scale = 0;
      for (unsigned int i = 0; i < 9; ++i)
        scale = std::max(scale, std::abs(P[i]));
      max_err = std::max(
        max_err,
        stress_fd_error([&](const double *G) { return m.energy(G); }, F, P));
      // objectivity: P(Q F) = Q P(F) for a rotation Q
      const double th = u(gen) * 4, c = std::cos(th), s = std::sin(th);
      const double Q[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
      double       QF[9], PQ[9], QP[9];
      tensor::mult(Q, F, QF);
      m.stress(QF, PQ);
      tensor::mult(Q, P, QP);
      for (unsigned int i = 0; i < 9; ++i)
        max_obj = std::max(max_obj, std::abs(PQ[i] - QP[i]) / scale);
    }
  const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double       P0[9];
  m.stress(I, P0);
  double p0 = 0;
  for (const double x : P0)
    p0 = std::max(p0, std::abs(x));
  deallog << "neo-Hookean: P equals the finite-difference derivative of the "
             "energy to 1e-6 (relative): "
          << testing::yes_no(max_err < 1e-6) << std::endl;
  deallog << "neo-Hookean: P(Q F) = Q P(F) to 1e-13: "
          << testing::yes_no(max_obj < 1e-13)
          << ", P(I) = 0: " << testing::yes_no(p0 < 1e-9)
          << ", energy(I) = 0: " << testing::yes_no(m.energy(I) == 0.)
          << std::endl;
  double Fs[9] = {1, 0, 0, 0, 1, 0, 0, 0, -0.1}, Ps[9];
  deallog << "neo-Hookean: J <= 0 is reported: "
          << testing::yes_no(m.stress(Fs, Ps) <= 0.) << std::endl;

  // Mie-Gruneisen (81)-(84), Table 1 parameters
  for (const double q : {1., 0.5, 0.})
    {
      const MieGruneisen mg = MieGruneisen::from_parameters(
        1100., 17e6, 0.3, 1., 2.223e-4, 293.15, 10., q);
      double err_P = 0, err_theta = 0, err_trip = 0;
      for (unsigned int trial = 0; trial < 40; ++trial)
        {
          double F[9];
          for (unsigned int i = 0; i < 9; ++i)
            F[i] = (i % 4 == 0 ? 1. : 0.) + 0.5 * u(gen);
          if (tensor::det(F) < 0.3)
            continue;
          const double eta = 500. * u(gen); // entropy per material volume
          double       P[9], theta;
          mg.stress(F, eta, P, theta);
          err_P = std::max(
            err_P,
            stress_fd_error([&](const double *G) { return mg.energy(G, eta); },
                            F,
                            P));
          const double e = 1e-2; // entropy scale c_v = 1100 J/(m^3 K)
          const double fd =
            (mg.energy(F, eta + e) - mg.energy(F, eta - e)) / (2 * e);
          err_theta = std::max(err_theta, std::abs(fd - theta) / mg.theta_R);
          const double J = tensor::det(F);
          err_trip =
            std::max(err_trip,
                     std::abs(mg.entropy(J, mg.temperature(J, eta)) - eta) /
                       (std::abs(eta) + mg.c_v));
        }
      deallog << "Mie-Gruneisen q = " << q
              << ": P = dE/dF to 1e-6: " << testing::yes_no(err_P < 1e-6)
              << ", theta = dE/deta to 1e-8 theta_R: "
              << testing::yes_no(err_theta < 1e-8)
              << ", temperature-entropy round trip to 1e-13: "
              << testing::yes_no(err_trip < 1e-13) << std::endl;
    }
  {
    // Gamma_0 = 3 kappa alpha / c_v; the adiabatic wave speed is the c_d of
    // (86); the reference state is stress free at theta_R; Gamma_0 = 0
    // recovers neo-Hookean stresses
    const MieGruneisen mg = MieGruneisen::from_parameters(
      1100., 17e6, 0.3, 1., 2.223e-4, 293.15, 10.);
    const double lambda = mg.kappa - 2. / 3. * mg.mu;
    const double c_d =
      std::sqrt((2 * mg.mu + lambda) / mg.rho +
                mg.theta_R * mg.gamma0 * mg.gamma0 * mg.c_v / mg.rho);
    const double Ii[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    double       P[9], theta;
    mg.stress(Ii, 0., P, theta);
    double p_max = 0;
    for (const double x : P)
      p_max = std::max(p_max, std::abs(x));
    MieGruneisen cold   = mg;
    cold.gamma0         = 0;
    const NeoHookean nh = NeoHookean::from_young_poisson(1100., 17e6, 0.3);
    double F[9] = {1.1, 0.2, 0, -0.1, 0.9, 0.05, 0, 0.1, 1.05}, Pc[9], Pn[9];
    cold.stress(F, 0., Pc, theta);
    nh.stress(F, Pn);
    double d = 0;
    for (unsigned int i = 0; i < 9; ++i)
      d = std::max(d, std::abs(Pc[i] - Pn[i]) / std::abs(Pn[0]));
    deallog << "Mie-Gruneisen: Gamma_0 = " << testing::rounded(mg.gamma0, 4)
            << ", adiabatic wave speed equals c_d of (86): "
            << testing::yes_no(std::abs(mg.pressure_wave_speed() - c_d) <
                               1e-12 * c_d)
            << ", stress free at (I, theta_R): "
            << testing::yes_no(p_max < 1e-6)
            << ", Gamma_0 = 0 gives the neo-Hookean stress: "
            << testing::yes_no(d < 1e-14) << std::endl;
  }

  // SSP-RK3 on y' = y cos t, y(0) = 1, exact y = exp(sin t), to t = 2
  std::vector<double> errors;
  for (unsigned int n : {10u, 20u, 40u, 80u})
    {
      const double dt = 2. / n;
      double       y = 1, t = 0;
      for (unsigned int k = 0; k < n; ++k)
        {
          const double y0 = y;
          for (unsigned int s = 0; s < SspRk3::n_stages; ++s)
            {
              // stage s is evaluated at the time its input state represents
              const double ts = t + (s == 0 ? 0. : SspRk3::c[s - 1] * dt);
              const double r  = y * std::cos(ts);
              SspRk3::update(s, dt, 1, &y0, &r, &y);
            }
          t += dt;
        }
      errors.push_back(std::abs(y - std::exp(std::sin(2.))));
    }
  double min_order = 10;
  for (unsigned int i = 1; i < errors.size(); ++i)
    min_order = std::min(min_order, std::log2(errors[i - 1] / errors[i]));
  deallog << "SSP-RK3: observed order " << testing::rounded(min_order, 2)
          << " (>= 2.9: " << testing::yes_no(min_order >= 2.9) << ")"
          << std::endl;
  double wsum = 0;
  for (const double w : SspRk3::weight)
    wsum += w;
  deallog << "SSP-RK3: stage weights sum to 1: "
          << testing::yes_no(std::abs(wsum - 1.) < 1e-15) << std::endl;
}
