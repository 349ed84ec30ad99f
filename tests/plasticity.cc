// Hencky-based von Mises plasticity (§5, (23)-(30)) with the return mapping
// of (73a)-(73b), copper of Table 5 (linear hardening) and a Johnson-Cook
// variant:
// - below yield, P is the derivative of the Hencky energy and the state is
//   untouched; P is objective, C_p^{-1} invariant under rotation;
// - a plastic step ends on the yield surface and keeps det C_p^{-1} = 1
//   (plastic incompressibility);
// - isochoric uniaxial stretching with linear hardening: the return is exact
//   for proportional loading, so one increment and fifty give the same
//   stress and plastic strain, equal to the closed form, and the dissipation
//   summed over 200 increments tends to the integral of tau_y d eps_p;
// - the Johnson-Cook derivative used by Newton equals a finite difference;
// - Johnson-Cook: faster straining raises the flow stress, heating lowers
//   it, and above the melting temperature the deviatoric stress vanishes;
// - thermo-plasticity (Hencky deviatoric + Mie-Gruneisen volumetric and
//   thermal parts, §11.6): P = d E / dF and theta = d E / d eta at a plastic
//   state away from the reference temperature, the deviatoric stress is
//   Hencky's, free heating gives the linear thermal stress -3 kappa alpha
//   d theta, and the entropy increment of a dissipation D adds exactly D.

#include <deal.II/base/mpi.h>

#include <alesph/base/tensor_ops.h>
#include <alesph/operators/plastic_remap.h>
#include <alesph/physics/hencky_plasticity.h>
#include <alesph/physics/thermo_plasticity.h>

#include <random>

#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  // Kirchhoff stress tau = P F^T
  void
  kirchhoff(const double *P, const double *F, double *tau)
  {
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        {
          tau[3 * i + j] = 0;
          for (unsigned int k = 0; k < 3; ++k)
            tau[3 * i + j] += P[3 * i + k] * F[3 * j + k];
        }
  }

  double
  von_mises(const double *tau)
  {
    const double p  = (tau[0] + tau[4] + tau[8]) / 3.;
    double       d2 = 0;
    for (unsigned int i = 0; i < 9; ++i)
      {
        const double d = tau[i] - (i % 4 == 0 ? p : 0.);
        d2 += d * d;
      }
    return std::sqrt(1.5 * d2);
  }

  // isochoric uniaxial stretch F = diag(l, l^-1/2, l^-1/2)
  void
  uniaxial(const double l, double *F)
  {
    for (unsigned int i = 0; i < 9; ++i)
      F[i] = 0.;
    F[0] = l;
    F[4] = F[8] = 1. / std::sqrt(l);
  }

  void
  rotation(const double a, const double b, double *Q)
  {
    const double R1[9] = {
      std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
    const double R2[9] = {
      1, 0, 0, 0, std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b)};
    tensor::mult(R1, R2, Q);
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();

  // Table 5: copper, E 117 GPa, nu 0.35, rho 8930, yield 0.4 GPa, H 0.1 GPa
  JohnsonCook linear;
  linear.tau_y0 = 0.4e9;
  linear.H      = 0.1e9;
  const HenckyPlasticity m =
    HenckyPlasticity::from_young_poisson(8930., 117e9, 0.35, linear);
  const double dt = 1e-7, theta = 293.15;

  // elastic: P = d psi / dF, state unchanged; objectivity
  {
    std::mt19937                           gen(3);
    std::uniform_real_distribution<double> u(-1e-3, 1e-3);
    double                                 err = 0, obj = 0;
    bool                                   untouched = true;
    for (unsigned int trial = 0; trial < 20; ++trial)
      {
        double F[9];
        for (unsigned int i = 0; i < 9; ++i)
          F[i] = (i % 4 == 0 ? 1. : 0.) + u(gen);
        HenckyPlasticity::State  s0, s1;
        HenckyPlasticity::Update info;
        double                   P[9];
        m.stress(F, s0, dt, theta, s1, P, &info);
        untouched    = untouched && info.delta_gamma == 0. && s1.eps_p == 0.;
        double scale = 0;
        for (unsigned int i = 0; i < 9; ++i)
          scale = std::max(scale, std::abs(P[i]));
        err = std::max(
          err,
          testing::stress_fd_error(
            [&](const double *G) { return m.energy(G, s0); }, F, P, 1e-7));
        double Q[9], QF[9], QP[9], PQ[9];
        rotation(0.3 + trial, 1.1 * trial, Q);
        tensor::mult(Q, F, QF);
        HenckyPlasticity::State s2;
        m.stress(QF, s0, dt, theta, s2, PQ);
        tensor::mult(Q, P, QP);
        for (unsigned int i = 0; i < 9; ++i)
          obj = std::max(obj, std::abs(PQ[i] - QP[i]) / scale);
      }
    deallog << "elastic steps: state untouched: " << testing::yes_no(untouched)
            << ", P = d psi / dF to 1e-5: " << testing::yes_no(err < 1e-5)
            << ", P(QF) = Q P(F) to 1e-12: " << testing::yes_no(obj < 1e-12)
            << std::endl;
  }

  // plastic steps from random large deformations
  {
    std::mt19937                           gen(7);
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    double       yield_err = 0, det_err = 0, obj = 0, cp_obj = 0;
    unsigned int plastic = 0;
    for (unsigned int trial = 0; trial < 20; ++trial)
      {
        double F[9];
        for (unsigned int i = 0; i < 9; ++i)
          F[i] = (i % 4 == 0 ? 1. : 0.) + u(gen);
        if (tensor::det(F) < 0.5)
          continue;
        HenckyPlasticity::State  s0, s1, s2;
        HenckyPlasticity::Update info;
        double                   P[9], tau[9];
        m.stress(F, s0, dt, theta, s1, P, &info);
        if (info.delta_gamma > 0.)
          ++plastic;
        kirchhoff(P, F, tau);
        yield_err = std::max(yield_err,
                             std::abs(von_mises(tau) - info.yield_stress) /
                               info.yield_stress);
        det_err   = std::max(det_err, std::abs(tensor::det(s1.Cp_inv) - 1.));
        // objectivity of the plastic step: P(QF) = Q P(F), same C_p^{-1}
        double Q[9], QF[9], QP[9], PQ[9];
        rotation(0.7 * trial, 0.2 + trial, Q);
        tensor::mult(Q, F, QF);
        m.stress(QF, s0, dt, theta, s2, PQ);
        tensor::mult(Q, P, QP);
        for (unsigned int i = 0; i < 9; ++i)
          {
            obj    = std::max(obj, std::abs(PQ[i] - QP[i]) / m.mu);
            cp_obj = std::max(cp_obj, std::abs(s2.Cp_inv[i] - s1.Cp_inv[i]));
          }
      }
    deallog << "plastic steps (" << (plastic >= 10 ? "at least 10" : "too few")
            << "): on the yield surface to 1e-10: "
            << testing::yes_no(yield_err < 1e-10)
            << ", det C_p^-1 = 1 to 1e-12: " << testing::yes_no(det_err < 1e-12)
            << ", P(QF) = Q P(F) and C_p^-1 unchanged to 1e-12: "
            << testing::yes_no(obj < 1e-12 && cp_obj < 1e-12) << std::endl;
  }

  // scale_elastic_deviator (the energy-consistent remap's correction):
  // from a plastic state, the deviatoric energy becomes scale^2 times its
  // value, the volumetric part, det C_p^{-1} = 1 and eps_p stay, scale 1
  // is the identity; and the radial return (73) is this map with scale =
  // tau_bar / tau_bar_trial (its own code path: a shared helper that broke
  // would fail one of the two)
  {
    std::mt19937                           gen(11);
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    double dev_err = 0, vol_err = 0, det_err = 0, id_err = 0, return_err = 0;
    double drop_err = 0, loss_share = 0;
    unsigned int tried = 0;
    for (unsigned int trial = 0; trial < 20; ++trial)
      {
        double F[9], G[9];
        for (unsigned int i = 0; i < 9; ++i)
          {
            F[i] = (i % 4 == 0 ? 1. : 0.) + u(gen);
            G[i] = (i % 4 == 0 ? 1. : 0.) + 0.5 * u(gen);
          }
        if (tensor::det(F) < 0.5 || tensor::det(G) < 0.5)
          continue;
        ++tried;
        // a plastic state from F, then seen at G (a trial that is off the
        // yield surface)
        HenckyPlasticity::State s0, s1;
        double                  P[9];
        m.stress(F, s0, dt, theta, s1, P);
        const double dev = m.deviatoric_energy(G, s1);
        const double vol = m.energy(G, s1) - dev;
        for (const double scale : {0., 0.3, 1., 1.7})
          {
            HenckyPlasticity::State s2 = s1;
            m.scale_elastic_deviator(G, scale, s2);
            dev_err = std::max(
              dev_err,
              std::abs(m.deviatoric_energy(G, s2) - scale * scale * dev) / dev);
            vol_err = std::max(vol_err,
                               std::abs(m.energy(G, s2) -
                                        m.deviatoric_energy(G, s2) - vol) /
                                 std::max(vol, dev));
            det_err = std::max(det_err, std::abs(tensor::det(s2.Cp_inv) - 1.));
            if (scale == 1.)
              for (unsigned int i = 0; i < 9; ++i)
                id_err =
                  std::max(id_err, std::abs(s2.Cp_inv[i] - s1.Cp_inv[i]));
            if (s2.eps_p != s1.eps_p)
              det_err = 1.;
          }
        // the return from s1 at G over dt
        HenckyPlasticity::State  s3;
        HenckyPlasticity::Update info;
        m.stress(G, s1, dt, theta, s3, P, &info);
        if (info.delta_gamma > 0.)
          {
            const double tau_trial = 2. * m.mu * std::sqrt(1.5 * dev / m.mu);
            HenckyPlasticity::State s4 = s1;
            m.scale_elastic_deviator(G, info.tau_bar / tau_trial, s4);
            for (unsigned int i = 0; i < 9; ++i)
              return_err =
                std::max(return_err, std::abs(s4.Cp_inv[i] - s3.Cp_inv[i]));
          }
        else
          return_err = 1.;
        // the return at dt = 0 from the stored state s1 at G (the return
        // after the remap (74)): its deviatoric energy drop is the booked
        // dissipation tau_bar dg plus 3/2 mu dg^2, which Solver books apart
        // (remap_return_loss)
        HenckyPlasticity::State  s5;
        HenckyPlasticity::Update info0;
        m.stress(G, s1, 0., theta, s5, P, &info0);
        if (info0.delta_gamma > 0.)
          {
            const double drop = dev - m.deviatoric_energy(G, s5);
            const double loss =
              1.5 * m.mu * info0.delta_gamma * info0.delta_gamma;
            drop_err =
              std::max(drop_err,
                       std::abs(drop - info0.dissipation - loss) / drop);
            loss_share = std::max(loss_share, loss / drop);
          }
        else
          drop_err = 1.;
      }
    deallog << "the return at dt = 0: energy drop = tau_bar dg + 3/2 mu dg^2 "
               "to 1e-10: "
            << testing::yes_no(drop_err < 1e-10)
            << ", the second part more than 1% of the drop somewhere: "
            << testing::yes_no(loss_share > 1e-2) << std::endl;
    deallog << "scale_elastic_deviator ("
            << (tried >= 10 ? "at least 10" : "too few")
            << " states): deviatoric energy times scale^2 to 1e-10: "
            << testing::yes_no(dev_err < 1e-10)
            << ", volumetric energy, det C_p^-1 = 1 and eps_p kept to 1e-12: "
            << testing::yes_no(vol_err < 1e-12 && det_err < 1e-12)
            << ", scale 1 the identity to 1e-12: "
            << testing::yes_no(id_err < 1e-12)
            << ", the radial return is the map with scale tau_bar / "
               "tau_bar_trial to 1e-12: "
            << testing::yes_no(return_err < 1e-12) << std::endl;
  }

  // isochoric uniaxial stretch to lambda = 1.2 in 1 and in 50 increments
  {
    const double lambda = 1.2;
    double       result[3][2], dissipated = 0;
    for (const unsigned int n : {1u, 50u, 200u})
      {
        HenckyPlasticity::State  s;
        HenckyPlasticity::Update info;
        double                   P[9], F[9], tau[9];
        for (unsigned int k = 1; k <= n; ++k)
          {
            uniaxial(std::pow(lambda, double(k) / n), F);
            HenckyPlasticity::State next;
            m.stress(F, s, dt, theta, next, P, &info);
            s = next;
            if (n == 200)
              dissipated += info.dissipation;
          }
        kirchhoff(P, F, tau);
        const unsigned int r = n == 1 ? 0 : (n == 50 ? 1 : 2);
        result[r][0]         = von_mises(tau);
        result[r][1]         = s.eps_p;
      }
    // closed form: tau_bar_trial = 3 mu ln(lambda), eps_p = (3 mu ln lambda -
    // tau_y0) / (3 mu + H), tau_bar = tau_y0 + H eps_p
    const double eps_p =
      (3. * m.mu * std::log(lambda) - linear.tau_y0) / (3. * m.mu + linear.H);
    const double tau_bar = linear.tau_y0 + linear.H * eps_p;
    deallog << "uniaxial stretch 1.2: 1 and 50 increments agree to 1e-12: "
            << testing::yes_no(
                 std::abs(result[0][0] - result[1][0]) < 1e-12 * tau_bar &&
                 std::abs(result[0][1] - result[1][1]) < 1e-12 * eps_p)
            << ", equal the closed form to 1e-12: "
            << testing::yes_no(std::abs(result[1][0] - tau_bar) <
                                 1e-12 * tau_bar &&
                               std::abs(result[1][1] - eps_p) < 1e-12 * eps_p)
            << ", the stretch yields (closed-form eps_p > 0.1): "
            << testing::yes_no(eps_p > 0.1) << std::endl;
    // integral of tau_y0 + H eps over [0, eps_p]; backward Euler sums
    // tau_y at the end of each increment, an O(1 / n) excess
    const double integral =
      linear.tau_y0 * eps_p + 0.5 * linear.H * eps_p * eps_p;
    deallog << "plastic dissipation over 200 increments within 0.1% of the "
               "integral of tau_y d eps_p: "
            << testing::yes_no(std::abs(dissipated - integral) <
                               1e-3 * integral)
            << std::endl;
  }

  // Johnson-Cook: rate and temperature
  {
    JohnsonCook jc;
    jc.tau_y0           = 0.4e9;
    jc.H                = 0.177e9;
    jc.N                = 0.12;
    jc.C                = 0.016;
    jc.rate0            = 1.;
    jc.M                = 1.;
    jc.theta_transition = 293.15;
    jc.theta_melting    = 1356.;
    const HenckyPlasticity mj =
      HenckyPlasticity::from_young_poisson(8930., 117e9, 0.35, jc);
    // the derivative along eps_p = 0.05 + dg, rate dg / 1e-6, at 600 K
    double d_err = 0;
    for (const double dg : {1e-4, 1e-3, 1e-2})
      {
        const double h = 1e-7 * dg;
        const double fd =
          (jc.yield_stress(0.05 + dg + h, (dg + h) / 1e-6, 600.) -
           jc.yield_stress(0.05 + dg - h, (dg - h) / 1e-6, 600.)) /
          (2. * h);
        const double d = jc.yield_stress_derivative(0.05, dg, 1e-6, 600.);
        d_err          = std::max(d_err, std::abs(d - fd) / std::abs(fd));
      }
    deallog << "Johnson-Cook: d tau_y / d delta_gamma = finite difference to "
               "1e-6: "
            << testing::yes_no(d_err < 1e-6) << std::endl;
    double F[9];
    uniaxial(1.02, F);
    const auto flow =
      [&](const double step, const double temperature, double &residual) {
        HenckyPlasticity::State  s0, s1;
        HenckyPlasticity::Update info;
        double                   P[9], tau[9];
        mj.stress(F, s0, step, temperature, s1, P, &info);
        kirchhoff(P, F, tau);
        residual = std::abs(von_mises(tau) - info.yield_stress) / mj.mu;
        return von_mises(tau);
      };
    // (24)-(25) in closed form, written out here independently of
    // JohnsonCook: tau_y = (tau_y0 + H eps^N) [1 + C ln(rate / rate0)]
    // [1 - g^M], g = (theta - theta_tr) / (theta_m - theta_tr) in [0, 1]
    // (the ln only above rate0, where it is positive: doc/plasticity.md)
    const auto closed_form =
      [&jc](const double eps, const double rate, const double theta) {
        const double hardening = 0.4e9 + 0.177e9 * std::pow(eps, 0.12);
        const double rate_part =
          rate > 1. ? 1. + 0.016 * std::log(rate / 1.) : 1.;
        const double g = theta <= 293.15 ? 0. :
                         theta >= 1356.  ? 1. :
                                           (theta - 293.15) / (1356. - 293.15);
        (void)jc;
        return hardening * rate_part * (1. - std::pow(g, 1.));
      };
    double cf_err = 0;
    for (const double eps : {0., 0.01, 0.3, 2.})
      for (const double rate : {0.1, 1., 1e3, 1e6})
        for (const double theta : {200., 293.15, 600., 1300., 1400.})
          {
            const double expected = closed_form(eps, rate, theta);
            cf_err =
              std::max(cf_err,
                       std::abs(jc.yield_stress(eps, rate, theta) - expected) /
                         jc.tau_y0);
          }
    // the return at a given rate and temperature lands on the closed form
    // at its own eps_p and rate Delta gamma / dt
    double return_err = 0;
    for (const double step : {1e-2, 1e-7})
      for (const double theta : {293.15, 900.})
        {
          HenckyPlasticity::State  s0, s1;
          HenckyPlasticity::Update info;
          double                   P[9], tau[9];
          mj.stress(F, s0, step, theta, s1, P, &info);
          kirchhoff(P, F, tau);
          const double expected =
            closed_form(s1.eps_p, info.delta_gamma / step, theta);
          return_err = std::max(return_err,
                                std::abs(von_mises(tau) - expected) / expected);
        }
    deallog << "Johnson-Cook: (24)-(25) equal their closed form at 80 "
               "(eps_p, rate, theta) to 1e-14 tau_y0: "
            << testing::yes_no(cf_err < 1e-14)
            << "; the return at dt = 1e-2 and 1e-7 s, 293 and 900 K lands "
               "on it at its eps_p and rate to 1e-10: "
            << testing::yes_no(return_err < 1e-10) << std::endl;
    double       r1, r2, r3, r4;
    const double slow = flow(1e-2, 293.15, r1), fast = flow(1e-7, 293.15, r2);
    const double hot = flow(1e-7, 900., r3), molten = flow(1e-7, 1400., r4);
    deallog << "Johnson-Cook: yield condition to 1e-12 mu: "
            << testing::yes_no(std::max({r1, r2, r3}) < 1e-12)
            << ", faster straining flows higher: "
            << testing::yes_no(fast > 1.05 * slow)
            << ", heating softens: " << testing::yes_no(hot < 0.7 * fast)
            << ", molten: no deviatoric stress (< 1e-9 of the cold one): "
            << testing::yes_no(molten < 1e-9 * fast) << std::endl;
  }

  // thermo-plasticity, Table 6 (copper, Johnson-Cook, heat)
  {
    JohnsonCook jc;
    jc.tau_y0                 = 90e6;
    jc.H                      = 292e6;
    jc.N                      = 0.31;
    jc.C                      = 0.025;
    jc.M                      = 1.09;
    jc.theta_transition       = 298.15;
    jc.theta_melting          = 1356.;
    const ThermoPlasticity tp = ThermoPlasticity::from_parameters(
      8960., 124e9, 0.34, jc, 383., 5e-5, 573.15, 386.);
    // a plastic state from a large uniaxial stretch
    double F[9];
    uniaxial(1.3, F);
    HenckyPlasticity::State s0, s1;
    double                  P[9], theta;
    tp.stress(F, 0., s0, 1e-6, 573.15, s1, P, theta);
    const bool flowed = s1.eps_p > 0.1;
    // elastic trial from there, with heat: P = dE/dF, theta = dE/deta
    double G[9];
    for (unsigned int i = 0; i < 9; ++i)
      G[i] = F[i] + (i == 1 ? 2e-4 : 0.) - (i == 0 ? 1e-3 : 0.); // unloading
    const double             eta = 1500.; // about 30 K above theta_R
    HenckyPlasticity::State  s2;
    HenckyPlasticity::Update info;
    tp.stress(G, eta, s1, 1e-6, 573.15, s2, P, theta, &info);
    const double err_P = testing::stress_fd_error(
      [&](const double *H) { return tp.energy(H, s1, eta); }, G, P, 1e-7);
    const double theta_G = theta, h_eta = 1.;
    const double fd_theta =
      (tp.energy(G, s1, eta + h_eta) - tp.energy(G, s1, eta - h_eta)) /
      (2. * h_eta);
    // the deviatoric Kirchhoff stress is Hencky's
    double                  Ph[9], tau[9], tau_h[9];
    HenckyPlasticity::State s3;
    tp.plastic.stress(G, s1, 1e-6, 573.15, s3, Ph);
    kirchhoff(P, G, tau);
    kirchhoff(Ph, G, tau_h);
    const double dev_diff = std::abs(von_mises(tau) - von_mises(tau_h));
    // free heating by d theta at F = I: Cauchy stress -3 kappa alpha d theta
    const double            I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    HenckyPlasticity::State r0, r1;
    const double            dtheta = 0.01;
    tp.stress(I, tp.entropy(1., 573.15 + dtheta), r0, 0., 573.15, r1, P, theta);
    const double expected = -3. * tp.thermal.kappa * 5e-5 * dtheta;
    // the entropy increment of a dissipation D adds D to the energy
    const double D = 2e7, th = tp.temperature(tensor::det(G), eta);
    const double d_eta = tp.entropy_increment(D, th);
    const double added = tp.energy(G, s1, eta + d_eta) - tp.energy(G, s1, eta);
    deallog << "thermo-plasticity: the stretch flows: "
            << testing::yes_no(flowed)
            << ", P = dE/dF to 1e-6: " << testing::yes_no(err_P < 1e-6)
            << ", theta = dE/deta to 1e-8: "
            << testing::yes_no(std::abs(fd_theta - theta_G) < 1e-8 * theta_G)
            << ", elastic trial: " << testing::yes_no(info.delta_gamma == 0.)
            << ", deviatoric stress Hencky's to 1e-12: "
            << testing::yes_no(dev_diff < 1e-12 * von_mises(tau_h))
            << ", free heating: -3 kappa alpha dtheta to 1e-4: "
            << testing::yes_no(std::abs(P[0] - expected) <
                                 1e-4 * std::abs(expected) &&
                               std::abs(P[1]) < 1e-9 * std::abs(expected))
            << ", entropy increment adds D to 1e-9: "
            << testing::yes_no(std::abs(added - D) < 1e-9 * D) << std::endl;
  }

  {
    // The ALE remap's choices (PlasticRemap): a unimodular C_p^{-1} with
    // the spread of the Taylor bar's wall (eigenvalues 50, 1/25, 1/2),
    // rotated; a large increment of every entry (a centred remap across a
    // steep plastic front)
    const double c = std::cos(0.7), sn = std::sin(0.7);
    const double R[9] = {
      c, -sn, 0, sn * 0.6, c * 0.6, -0.8, sn * 0.8, c * 0.8, 0.6};
    const double D[9] = {50, 0, 0, 0, 0.04, 0, 0, 0, 0.5};
    double       RD[9], Rt[9], C[9];
    tensor::mult(R, D, RD);
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        Rt[3 * i + j] = R[3 * j + i];
    tensor::mult(RD, Rt, C);
    double L[9], E[9];
    tensor::symmetric_log(C, L);
    tensor::symmetric_exp(L, E);
    double round_trip = 0.;
    for (unsigned int i = 0; i < 9; ++i)
      round_trip = std::max(round_trip, std::abs(E[i] - C[i]) / 50.);
    const double trace = L[0] + L[4] + L[8];
    const auto   spd   = [](const double *A) {
      return A[0] > 0. && A[0] * A[4] - A[1] * A[3] > 0. && tensor::det(A) > 0.;
    };
    const double            F[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    HenckyPlasticity::State s0;
    for (unsigned int i = 0; i < 9; ++i)
      s0.Cp_inv[i] = C[i];
    s0.eps_p = 0.3;
    // logarithmic: an O(1) increment of ln C_p^{-1}, with a trace that is
    // removed; eps_p pushed below 0 is clipped. (The result's entries reach
    // 90 with eigenvalues 1e-2 to 1e2: its determinant is computed to
    // about 4e-12, hence 1e-10.)
    double dl[10] = {1.5, 0.8, -0.4, 0.8, -2., 0.3, -0.4, 0.3, 1., -1.};
    HenckyPlasticity::State sl = s0;
    const bool              full_log =
      PlasticRemap(PlasticRemap::Kind::logarithmic).correct(F, dl, sl);
    double Ll[9];
    tensor::symmetric_log(sl.Cp_inv, Ll);
    // its logarithm moved by the trace-free symmetric part of the increment
    double       moved = 0.;
    const double tr    = (1.5 - 2. + 1.) / 3.;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        moved = std::max(moved,
                         std::abs(Ll[3 * i + j] - L[3 * i + j] -
                                  (dl[3 * i + j] - (i == j ? tr : 0.))));
    // plastic_metric: an increment of C_p^{-1} that would make it
    // indefinite (-1.2 C_p^{-1}) is shortened until it is not
    double dm[10];
    for (unsigned int i = 0; i < 9; ++i)
      dm[i] = -1.2 * C[i];
    dm[9]                      = 0.1;
    HenckyPlasticity::State sm = s0;
    const bool              full_metric =
      PlasticRemap(PlasticRemap::Kind::plastic_metric).correct(F, dm, sm);
    deallog << "remap: exp(ln C_p^{-1}) = C_p^{-1} to 1e-13: "
            << testing::yes_no(round_trip < 1e-13)
            << ", tr ln C_p^{-1} = ln det = 0 to 1e-13: "
            << testing::yes_no(std::abs(trace) < 1e-13)
            << "; logarithmic, an O(1) increment: taken whole: "
            << testing::yes_no(full_log)
            << ", positive definite with det 1 to 1e-10: "
            << testing::yes_no(spd(sl.Cp_inv) &&
                               std::abs(tensor::det(sl.Cp_inv) - 1.) < 1e-10)
            << ", ln moved by the increment's trace-free part to 1e-12: "
            << testing::yes_no(moved < 1e-12)
            << ", eps_p kept >= 0: " << testing::yes_no(sl.eps_p == 0.)
            << "; plastic_metric, an increment into the indefinite: shortened: "
            << testing::yes_no(!full_metric)
            << ", positive definite with det 1 to 1e-12: "
            << testing::yes_no(spd(sm.Cp_inv) &&
                               std::abs(tensor::det(sm.Cp_inv) - 1.) < 1e-12)
            << std::endl;
  }
}
