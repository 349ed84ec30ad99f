// Neo-Hookean (85): P equals the finite-difference derivative of the energy,
// P(I) = 0 and objectivity. Mie-Gruneisen (81)-(84): P and theta are the
// derivatives of the energy; its wave speeds are those of the acoustic
// tensor of that energy and of linear thermo-elasticity. SSP-RK3 (69) is
// third order on an ODE, and its stage weights are those of its updates.

#include <deal.II/base/mpi.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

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
    // Mie-Gruneisen at the reference state, Table 1 parameters, against
    // quantities that do not use the code's Gamma_0 or wave-speed formulas:
    // - the acoustic tensor Q_ik(N) = A_iJkL N_J N_L, A = dP/dF at fixed
    //   entropy by central differences of the stress, has for every
    //   direction N the eigenvalues rho c_d^2 (along N) and rho c_s^2
    //   (twice): pressure_wave_speed() (the c_d of (86), which the
    //   manufactured solution's frequency uses) and shear_wave_speed() must
    //   be those. A wrong thermal term (isothermal instead of adiabatic, a
    //   missing theta_R) changes c_d by ~30% here;
    // - the small-strain closed form of linear thermo-elasticity from
    //   Young, Poisson, alpha and C_v: rho c_d^2 = M_T + K_T^2 (3 alpha)^2
    //   theta_R / (rho C_v) (adiabatic minus isothermal bulk modulus),
    //   M_T = E (1 - nu) / ((1 + nu) (1 - 2 nu)), K_T = E / (3 (1 - 2 nu));
    // - the thermal stress at fixed strain, d P / d theta at F = I, equals
    //   -3 K_T alpha I (the relation the Gamma_0 of the code is derived
    //   from); a Gamma_0 off by any factor fails it;
    // - the reference state is stress free at theta_R; Gamma_0 = 0 recovers
    //   the neo-Hookean stresses.
    const double E = 17e6, nu = 0.3, rho = 1100., C_v = 1., alpha = 2.223e-4,
                 theta_R = 293.15;
    const MieGruneisen mg =
      MieGruneisen::from_parameters(rho, E, nu, C_v, alpha, theta_R, 10.);
    const double Ii[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double eta0  = mg.entropy(1., theta_R);
    double       A[81]; // A[9 * (3 i + J) + 3 k + L] = d P_iJ / d F_kL
    const double h = 1e-6;
    for (unsigned int kl = 0; kl < 9; ++kl)
      {
        double Fp[9], Fm[9], Pp[9], Pm[9], th;
        for (unsigned int j = 0; j < 9; ++j)
          Fp[j] = Fm[j] = Ii[j];
        Fp[kl] += h;
        Fm[kl] -= h;
        mg.stress(Fp, eta0, Pp, th);
        mg.stress(Fm, eta0, Pm, th);
        for (unsigned int iJ = 0; iJ < 9; ++iJ)
          A[9 * iJ + kl] = (Pp[iJ] - Pm[iJ]) / (2 * h);
      }
    double err_cd = 0, err_cs = 0;
    for (unsigned int trial = 0; trial < 20; ++trial)
      {
        Tensor<1, 3> N({u(gen), u(gen), u(gen)});
        N /= N.norm();
        SymmetricTensor<2, 3> Q;
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int k = i; k < 3; ++k)
            for (unsigned int J = 0; J < 3; ++J)
              for (unsigned int L = 0; L < 3; ++L)
                Q[i][k] += A[9 * (3 * i + J) + 3 * k + L] * N[J] * N[L];
        const auto ev = eigenvalues(Q); // descending
        err_cd =
          std::max(err_cd,
                   std::abs(std::sqrt(ev[0] / rho) - mg.pressure_wave_speed()) /
                     mg.pressure_wave_speed());
        for (const unsigned int e : {1u, 2u})
          err_cs =
            std::max(err_cs,
                     std::abs(std::sqrt(ev[e] / rho) - mg.shear_wave_speed()) /
                       mg.shear_wave_speed());
      }
    const double K_T        = E / (3. * (1. - 2. * nu));
    const double M_T        = E * (1. - nu) / ((1. + nu) * (1. - 2. * nu));
    const double c_d_closed = std::sqrt(
      (M_T + K_T * K_T * 9. * alpha * alpha * theta_R / (rho * C_v)) / rho);
    // thermal stress coefficient: entropy +- a small step at F = I
    double Pp[9], Pm[9], th_p, th_m;
    mg.stress(Ii, eta0 + 1., Pp, th_p);
    mg.stress(Ii, eta0 - 1., Pm, th_m);
    double err_thermal = 0;
    for (unsigned int i = 0; i < 9; ++i)
      err_thermal = std::max(err_thermal,
                             std::abs((Pp[i] - Pm[i]) / (th_p - th_m) +
                                      (i % 4 == 0 ? 3. * K_T * alpha : 0.)) /
                               (3. * K_T * alpha));
    double P[9], theta;
    mg.stress(Ii, eta0, P, theta);
    double p_max = 0;
    for (const double x : P)
      p_max = std::max(p_max, std::abs(x));
    MieGruneisen cold   = mg;
    cold.gamma0         = 0;
    const NeoHookean nh = NeoHookean::from_young_poisson(rho, E, nu);
    double F[9] = {1.1, 0.2, 0, -0.1, 0.9, 0.05, 0, 0.1, 1.05}, Pc[9], Pn[9];
    cold.stress(F, 0., Pc, theta);
    nh.stress(F, Pn);
    double d = 0;
    for (unsigned int i = 0; i < 9; ++i)
      d = std::max(d, std::abs(Pc[i] - Pn[i]) / std::abs(Pn[0]));
    deallog << "Mie-Gruneisen at (I, theta_R): c_d and c_s equal the "
               "acoustic-tensor speeds (finite differences of P at fixed "
               "entropy, 20 directions) to 1e-6: "
            << testing::yes_no(err_cd < 1e-6 && err_cs < 1e-6)
            << ", c_d equals the adiabatic small-strain closed form to 1e-12: "
            << testing::yes_no(std::abs(mg.pressure_wave_speed() - c_d_closed) <
                               1e-12 * c_d_closed)
            << std::endl;
    deallog << "Mie-Gruneisen: dP/dtheta at F = I is -3 K alpha I to 1e-6: "
            << testing::yes_no(err_thermal < 1e-6)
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
  // a second-order scheme (or a stage evaluated at the wrong time) gives 2
  deallog << "SSP-RK3 on y' = y cos t: observed order >= 2.9 at every "
             "halving of dt from 10 to 80 steps: "
          << testing::yes_no(min_order >= 2.9) << std::endl;

  // The weights of the stage rates in the step, which the solver uses for
  // the RK-weighted dissipation and external power: for rates r_s that do
  // not depend on the state, the three stage updates must give exactly
  // u0 + dt sum_s weight[s] r_s (weights inconsistent with a, b fail this).
  // With the stage times t + (0, c[0], c[1]) dt this is the quadrature
  // (1/6, 1/6, 2/3) at (0, 1, 1/2): exact for polynomials up to degree 3
  // (Simpson), and not for degree 4 (which shows the check discriminates).
  double err_weights = 0;
  for (unsigned int trial = 0; trial < 10; ++trial)
    {
      const double dt = 0.1 + std::abs(u(gen)), u0 = u(gen);
      double       r[3], y = u0, expected = u0;
      for (unsigned int s = 0; s < SspRk3::n_stages; ++s)
        {
          r[s] = u(gen);
          SspRk3::update(s, dt, 1, &u0, &r[s], &y);
          expected += dt * SspRk3::weight[s] * r[s];
        }
      err_weights = std::max(err_weights, std::abs(y - expected));
    }
  double err_quadrature = 0, err_degree_4 = 0;
  for (unsigned int degree = 0; degree <= 4; ++degree)
    {
      // y' = (degree + 1) t^degree from y(t0) = t0^(degree + 1), one step
      const double t0 = 0.3, dt = 0.7;
      double       y  = std::pow(t0, degree + 1.);
      const double y0 = y;
      for (unsigned int s = 0; s < SspRk3::n_stages; ++s)
        {
          const double ts = t0 + (s == 0 ? 0. : SspRk3::c[s - 1] * dt);
          const double r  = (degree + 1.) * std::pow(ts, degree);
          SspRk3::update(s, dt, 1, &y0, &r, &y);
        }
      const double err = std::abs(y - std::pow(t0 + dt, degree + 1.));
      (degree < 4 ? err_quadrature : err_degree_4) =
        std::max(degree < 4 ? err_quadrature : err_degree_4, err);
    }
  deallog << "SSP-RK3: a step with state-independent rates is u0 + dt "
             "sum weight_s r_s to 1e-14: "
          << testing::yes_no(err_weights < 1e-14)
          << ", integrates t^k exactly (1e-14) for k <= 3: "
          << testing::yes_no(err_quadrature < 1e-14)
          << ", not for k = 4 (error > 1e-4): "
          << testing::yes_no(err_degree_4 > 1e-4) << std::endl;
}
