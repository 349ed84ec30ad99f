#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <alesph/base/tensor_ops.h>
#include <alesph/physics/hencky_plasticity.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace alesph
{
  using dealii::SymmetricTensor;
  using dealii::Tensor;

  double
  JohnsonCook::thermal_factor(const double theta) const
  {
    if (!(theta > theta_transition))
      return 1.;
    if (theta >= theta_melting)
      return 0.;
    const double g =
      (theta - theta_transition) / (theta_melting - theta_transition);
    return 1. - std::pow(g, M);
  }

  double
  JohnsonCook::rate_factor(const double rate) const
  {
    if (C == 0.)
      return 1.;
    return 1. + C * std::log(std::max(rate / rate0, 1.));
  }

  double
  JohnsonCook::yield_stress(const double eps_p,
                            const double rate,
                            const double theta) const
  {
    const double hardening =
      tau_y0 + (H != 0. ? H * std::pow(std::max(eps_p, 0.), N) : 0.);
    return hardening * rate_factor(rate) * thermal_factor(theta);
  }

  double
  JohnsonCook::yield_stress_derivative(const double eps_p0,
                                       const double dg,
                                       const double dt,
                                       const double theta) const
  {
    const double eps = std::max(eps_p0 + dg, 0.);
    // N < 1 makes d(eps^N)/d eps infinite at eps = 0: evaluate just above
    const double d_hard =
      H == 0. ? 0. : H * N * std::pow(std::max(eps, 1e-12), N - 1.);
    const double hard   = tau_y0 + (H != 0. ? H * std::pow(eps, N) : 0.);
    const double rate   = dg / dt;
    double       d_rate = 0.;
    if (C != 0. && rate > rate0)
      d_rate = C / std::max(dg, 1e-300);
    return (d_hard * rate_factor(rate) + hard * d_rate) * thermal_factor(theta);
  }

  HenckyPlasticity
  HenckyPlasticity::from_young_poisson(const double       rho,
                                       const double       E,
                                       const double       nu,
                                       const JohnsonCook &hardening)
  {
    HenckyPlasticity m;
    m.rho       = rho;
    m.mu        = E / (2. * (1. + nu));
    m.kappa     = E / (3. * (1. - 2. * nu));
    m.hardening = hardening;
    return m;
  }

  double
  HenckyPlasticity::pressure_wave_speed() const
  {
    return std::sqrt((kappa + 4. / 3. * mu) / rho);
  }

  double
  HenckyPlasticity::shear_wave_speed() const
  {
    return std::sqrt(mu / rho);
  }

  namespace
  {
    /** b_e = F C_p^{-1} F^T as a symmetric tensor. */
    SymmetricTensor<2, 3>
    elastic_left_cauchy_green(const double *F, const double *Cp_inv)
    {
      double FC[9];
      tensor::mult(F, Cp_inv, FC);
      SymmetricTensor<2, 3> b;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = i; j < 3; ++j)
          {
            double s = 0;
            for (unsigned int k = 0; k < 3; ++k)
              s += FC[3 * i + k] * F[3 * j + k];
            b[i][j] = s;
          }
      return b;
    }
  } // namespace

  double
  HenckyPlasticity::energy(const double *F, const State &state) const
  {
    const auto b = elastic_left_cauchy_green(F, state.Cp_inv);
    const auto e = dealii::eigenvalues(b);
    double     l[3], sum = 0;
    for (unsigned int i = 0; i < 3; ++i)
      {
        l[i] = 0.5 * std::log(e[i]);
        sum += l[i];
      }
    double dev2 = 0;
    for (unsigned int i = 0; i < 3; ++i)
      dev2 += (l[i] - sum / 3.) * (l[i] - sum / 3.);
    return mu * dev2 + 0.5 * kappa * sum * sum;
  }

  double
  HenckyPlasticity::stress(const double *F,
                           const State  &old,
                           const double  dt,
                           const double  theta,
                           State        &updated,
                           double       *P,
                           Update       *info) const
  {
    double       Finv[9];
    const double J = tensor::invert(F, Finv);
    if (!(J > 0.))
      {
        for (unsigned int i = 0; i < 9; ++i)
          P[i] = 0.;
        updated = old;
        return J;
      }
    // a step of zero length (the set-up's evaluation at t = 0) has no rate
    const double step = dt > 0. ? dt : std::numeric_limits<double>::infinity();
    // trial state: principal logarithmic elastic stretches of b_e
    const auto pairs =
      dealii::eigenvectors(elastic_left_cauchy_green(F, old.Cp_inv),
                           dealii::SymmetricTensorEigenvectorMethod::jacobi);
    double e[3], lnJ = 0;
    for (unsigned int i = 0; i < 3; ++i)
      {
        e[i] = 0.5 * std::log(pairs[i].first);
        lnJ += e[i];
      }
    double dev[3], tau_dev2 = 0;
    for (unsigned int i = 0; i < 3; ++i)
      {
        dev[i] = 2. * mu * (e[i] - lnJ / 3.); // tau'_i
        tau_dev2 += dev[i] * dev[i];
      }
    const double tau_bar_trial = std::sqrt(1.5 * tau_dev2);
    const auto  &hd            = hardening;
    double       dg            = 0.;
    double       ty = hd.yield_stress(old.eps_p, 0., theta); // rate 0 below
    if (tau_bar_trial > ty)
      {
        // yield condition r(dg) = tau_bar_trial - 3 mu dg - tau_y = 0; r is
        // decreasing, r(0) > 0 >= r(tau_bar_trial / (3 mu))
        const bool linear =
          hd.N == 1. && hd.C == 0. && !(theta > hd.theta_transition);
        if (linear)
          dg = (tau_bar_trial - ty) / (3. * mu + hd.H);
        else
          {
            double lo = 0., hi = tau_bar_trial / (3. * mu);
            dg = 0.5 * hi;
            for (unsigned int it = 0; it < 100; ++it)
              {
                const double r =
                  tau_bar_trial - 3. * mu * dg -
                  hd.yield_stress(old.eps_p + dg, dg / step, theta);
                if (std::abs(r) <= 1e-13 * tau_bar_trial)
                  break;
                (r > 0. ? lo : hi) = dg;
                const double drdg =
                  -3. * mu -
                  hd.yield_stress_derivative(old.eps_p, dg, step, theta);
                double next = dg - r / drdg;
                if (!(next > lo && next <= hi)) // safeguard: bisect
                  next = 0.5 * (lo + hi);
                dg = next;
              }
          }
        ty = hd.yield_stress(old.eps_p + dg, dg / step, theta);
        // radial return: tau' scales by (1 - 3 mu dg / tau_bar_trial), the
        // principal logarithmic strains by the same flow direction
        const double scale = 1. - 3. * mu * dg / tau_bar_trial;
        for (unsigned int i = 0; i < 3; ++i)
          {
            const double nu_i = 1.5 * dev[i] / tau_bar_trial;
            e[i] -= dg * nu_i;
            dev[i] *= scale;
          }
      }
    const double tau_bar = tau_bar_trial - 3. * mu * dg;

    // Kirchhoff stress and b_e^{n+1} in the principal frame
    double tau[9] = {}, be[9] = {};
    for (unsigned int k = 0; k < 3; ++k)
      {
        const Tensor<1, 3> &n  = pairs[k].second;
        const double        tk = dev[k] + kappa * lnJ;
        const double        bk = std::exp(2. * e[k]);
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            {
              tau[3 * i + j] += tk * n[i] * n[j];
              be[3 * i + j] += bk * n[i] * n[j];
            }
      }
    // P = tau F^{-T}
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        {
          double s = 0;
          for (unsigned int k = 0; k < 3; ++k)
            s += tau[3 * i + k] * Finv[3 * j + k];
          P[3 * i + j] = s;
        }
    // C_p^{-1} = F^{-1} b_e F^{-T} (73a), symmetrised
    updated.eps_p = old.eps_p + dg; // (73b)
    if (dg > 0.)
      {
        double Fb[9], C[9];
        tensor::mult(Finv, be, Fb);
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            {
              double s = 0;
              for (unsigned int k = 0; k < 3; ++k)
                s += Fb[3 * i + k] * Finv[3 * j + k];
              C[3 * i + j] = s;
            }
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            updated.Cp_inv[3 * i + j] = 0.5 * (C[3 * i + j] + C[3 * j + i]);
      }
    else
      for (unsigned int i = 0; i < 9; ++i)
        updated.Cp_inv[i] = old.Cp_inv[i];
    if (info)
      {
        info->delta_gamma  = dg;
        info->dissipation  = tau_bar * dg;
        info->tau_bar      = tau_bar;
        info->yield_stress = ty;
      }
    return J;
  }
} // namespace alesph
