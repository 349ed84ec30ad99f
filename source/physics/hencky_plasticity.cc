#include <alesph/base/tensor_ops.h>
#include <alesph/physics/hencky_plasticity.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace alesph
{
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
    const double e = std::max(eps_p, 0.);
    // N = 1 (linear hardening (26)) spares the pow call; pow(e, 1) = e
    const double hardening =
      tau_y0 + (H != 0. ? H * (N == 1. ? e : std::pow(e, N)) : 0.);
    return hardening * rate_factor(rate) * thermal_factor(theta);
  }

  double
  JohnsonCook::yield_stress_derivative(const double eps_p0,
                                       const double dg,
                                       const double dt,
                                       const double theta,
                                       const double rate_floor) const
  {
    const double eps = std::max(eps_p0 + dg, 0.);
    // N < 1 makes d(eps^N)/d eps infinite at eps = 0: evaluate just above
    const double d_hard =
      H == 0. ? 0. : H * N * std::pow(std::max(eps, 1e-12), N - 1.);
    const double hard   = tau_y0 + (H != 0. ? H * std::pow(eps, N) : 0.);
    const double rate   = std::max(dg / dt, rate_floor);
    double       d_rate = 0.;
    if (C != 0. && rate > rate0 && dg / dt > rate_floor)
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
    /**
     * What the Hencky model (23)-(30) needs of the trial elastic left
     * Cauchy-Green tensor b_e = F C_p^{-1} F^T, found without eigenvectors:
     * D = dev(ln V_e), D : D and ln J_e. For small strains (series = true)
     * D comes from the series of ln(I + B / q) and nothing below is used;
     * otherwise as follows.
     *
     * b_e = q I + B with q = tr b_e / 3 and the deviator B. The eigenvalues
     * m_0 >= m_1 >= m_2 of B come from the trigonometric solution of its
     * characteristic polynomial x^3 - 3 p^2 x - det B with
     * p^2 = tr(B^2) / 6: m_k = 2 p cos(phi + 2 pi k' / 3),
     * phi = acos(det B / (2 p^3)) / 3. Working with the deviator keeps the
     * near-identity states accurate (B is formed from b_e's entries, not
     * from the polynomial's coefficients, so a triple root is no worse than
     * a simple one). Near a repeated eigenvalue the computed m_k split by
     * O(sqrt(eps) p), but they stay the exact roots of a polynomial whose
     * constant term is off by O(eps p^3); any function of b_e evaluated
     * through its interpolating polynomial on these nodes (spectral()) is
     * therefore accurate to O(eps) whatever the splitting.
     *
     * The principal logarithmic stretches e_i = ln(lambda_i) / 2,
     * lambda_i = q + m_i, enter only through their differences
     * e_i - e_{i+1} = atanh((lambda_i - lambda_{i+1}) /
     * (lambda_i + lambda_{i+1})), which are accurate for close eigenvalues,
     * and ln J_e = ln(det b_e) / 2.
     *
     * Symmetric storage: 00, 11, 22, 01, 02, 12.
     */
    struct ElasticStretch
    {
      double q;
      double B[6];
      double B2[6];
      /** Eigenvalues of B, descending. */
      double m[3];
      /** e_0 - e_1 and e_1 - e_2. */
      double de[2];
      /** Divided differences (e_i - e_{i+1}) / (lambda_i - lambda_{i+1}). */
      double dd[2];
      /** Deviatoric logarithmic stretches e_i' = e_i - ln J_e / 3. */
      double e_dev[3];
      double lnJ;
      /** False when B vanishes (to 1e-100 q): then m = 0 and the second
       * divided differences, which multiply B^2, are dropped. */
      bool anisotropic;
      /** True when the small-strain series gave D (m, de, dd, e_dev unset). */
      bool series;
      /** D = dev(ln V_e) = dev(ln b_e) / 2, symmetric storage. */
      double D[6];
      /** D : D = sum e_i'^2. */
      double dev2;
    };

    /** Weights of the two series below: (-1)^{k+1} / k and 1 / k!. */
    struct SeriesWeights
    {
      double log[41], exp[41];
      SeriesWeights()
      {
        log[0] = 0.;
        exp[0] = 1.;
        for (unsigned int k = 1; k < 41; ++k)
          {
            log[k] = (k % 2 ? 1. : -1.) / k;
            exp[k] = exp[k - 1] / k;
          }
      }
    };
    const SeriesWeights series_weights;

    /**
     * Coefficients (alpha, beta, gamma) of sum_k w_k Y^k = alpha I + beta Y +
     * gamma Y^2 for a traceless symmetric Y with s2 = tr(Y^2) / 2 and
     * d = det Y, from k = k0 on, with the powers reduced by Cayley-Hamilton,
     * Y^3 = s2 Y + d I: if Y^k = a I + b Y + c Y^2 then
     * Y^{k+1} = c d I + (a + c s2) Y + b Y^2. The sum stops when
     * rho^k |w_k| falls below 1e-17 of @p scale, where the caller gives
     * @p rho = 2 sqrt(s2 / 3) >= |eigenvalues of Y| (it has the square root
     * already).
     */
    void
    power_series(const double  s2,
                 const double  d,
                 const double  rho,
                 const double *w,
                 const bool    from_zero,
                 const double  scale,
                 double       *coef)
    {
      const double tol = 1e-17 * scale;
      double a = from_zero, b = !from_zero, c = 0, rk = from_zero ? 1. : rho;
      coef[0] = coef[1] = coef[2] = 0.;
      for (unsigned int k = from_zero ? 0 : 1; k < 40; ++k)
        {
          coef[0] += w[k] * a;
          coef[1] += w[k] * b;
          coef[2] += w[k] * c;
          if (rk * std::abs(w[k]) <= tol)
            break;
          const double an = c * d, bn = a + c * s2;
          c = b;
          a = an;
          b = bn;
          rk *= rho;
        }
    }

    /** atanh(z) / z, accurate as z -> 0. */
    inline double
    atanh_over(const double z)
    {
      const double z2 = z * z;
      if (z2 < 4e-6) // truncation error z^8 / 9 < 3e-23
        return 1. + z2 * (1. / 3. + z2 * (1. / 5. + z2 * (1. / 7.)));
      return std::atanh(z) / z;
    }

    /** expm1(x) / x, accurate as x -> 0. */
    inline double
    expm1_over(const double x)
    {
      if (std::abs(x) < 1e-5) // truncation error x^4 / 120 < 1e-22
        return 1. + x * (0.5 + x * (1. / 6. + x * (1. / 24.)));
      return std::expm1(x) / x;
    }

    /**
     * The matrix function f(b_e) from the divided differences of f on the
     * spectrum, c0 = f(lambda_0), c1 = f[lambda_0, lambda_1],
     * c2 = f[lambda_0, lambda_1, lambda_2]: the Newton form
     * c0 I + c1 (B - m_0 I) + c2 (B - m_0 I)(B - m_1 I) of the polynomial
     * that interpolates f on the eigenvalues, which equals f(b_e) for a
     * symmetric b_e (Cayley-Hamilton). Symmetric storage.
     */
    void
    spectral(const ElasticStretch &S,
             const double          c0,
             const double          c1,
             const double          c2,
             double               *out)
    {
      const double m0 = S.m[0], m1 = S.m[1];
      const double a = c0 - c1 * m0 + c2 * m0 * m1, b = c1 - c2 * (m0 + m1);
      for (unsigned int k = 0; k < 6; ++k)
        out[k] = b * S.B[k] + c2 * S.B2[k] + (k < 3 ? a : 0.);
    }

    ElasticStretch
    elastic_stretch(const double *F, const double *Cp_inv)
    {
      ElasticStretch                S;
      double                        b[6];
      static constexpr unsigned int row[6] = {0, 1, 2, 0, 0, 1};
      static constexpr unsigned int col[6] = {0, 1, 2, 1, 2, 2};
      // a virgin particle (C_p^{-1} = I, never yielded) has b_e = F F^T:
      // F I is F exactly (products with 1 and 0, sums with 0), so this
      // spares 27 multiply-adds and gives the same bits
      const bool virgin = Cp_inv[0] == 1. && Cp_inv[4] == 1. &&
                          Cp_inv[8] == 1. && Cp_inv[1] == 0. &&
                          Cp_inv[2] == 0. && Cp_inv[3] == 0. &&
                          Cp_inv[5] == 0. && Cp_inv[6] == 0. && Cp_inv[7] == 0.;
      double        FC[9];
      const double *G = F;
      if (!virgin)
        {
          tensor::mult(F, Cp_inv, FC);
          G = FC;
        }
      for (unsigned int k = 0; k < 6; ++k)
        b[k] = G[3 * row[k]] * F[3 * col[k]] +
               G[3 * row[k] + 1] * F[3 * col[k] + 1] +
               G[3 * row[k] + 2] * F[3 * col[k] + 2];
      // b_e = q I + B: the differences b_ii - q are exact; removing their
      // mean (the rounding of q) leaves B traceless to round-off of B
      const double q = (b[0] + b[1] + b[2]) / 3.;
      double      *B = S.B, *B2 = S.B2;
      S.q = q;
      for (unsigned int k = 0; k < 6; ++k)
        B[k] = k < 3 ? b[k] - q : b[k];
      const double shift = (B[0] + B[1] + B[2]) / 3.;
      for (unsigned int k = 0; k < 3; ++k)
        B[k] -= shift;
      B2[0]             = B[0] * B[0] + B[3] * B[3] + B[4] * B[4];
      B2[1]             = B[3] * B[3] + B[1] * B[1] + B[5] * B[5];
      B2[2]             = B[4] * B[4] + B[5] * B[5] + B[2] * B[2];
      B2[3]             = B[0] * B[3] + B[3] * B[1] + B[4] * B[5];
      B2[4]             = B[0] * B[4] + B[3] * B[5] + B[4] * B[2];
      B2[5]             = B[3] * B[4] + B[1] * B[5] + B[5] * B[2];
      const double p2   = (B2[0] + B2[1] + B2[2]) / 6.;
      const double detB = B[0] * (B[1] * B[2] - B[5] * B[5]) -
                          B[3] * (B[3] * B[2] - B[5] * B[4]) +
                          B[4] * (B[3] * B[5] - B[1] * B[4]);
      // ln J_e = ln(det b_e) / 2 = log1p(tr A + sigma_2(A) + det A) / 2 with
      // A = b_e - I (exact differences): accurate to round-off of A, not of
      // 1, near the identity
      {
        const double A0 = b[0] - 1., A1 = b[1] - 1., A2 = b[2] - 1.;
        const double sigma2 =
          A0 * A1 + A0 * A2 + A1 * A2 - b[3] * b[3] - b[4] * b[4] - b[5] * b[5];
        const double detA = A0 * (A1 * A2 - b[5] * b[5]) -
                            b[3] * (b[3] * A2 - b[5] * b[4]) +
                            b[4] * (b[3] * b[5] - A1 * b[4]);
        S.lnJ = 0.5 * std::log1p(A0 + A1 + A2 + sigma2 + detA);
      }
      S.anisotropic = p2 > 1e-200 * q * q;
      // small elastic strains (all of them in metal plasticity, where
      // |e'| <~ tau_y / 2 mu): ln(b_e) = ln(q) I + ln(I + X), X = B / q,
      // as the series sum (-1)^{k+1} X^k / k, no transcendental function;
      // |eigenvalues of X| <= rho = 2 sqrt(p2) / q <= 0.05: <= 14 terms
      S.series = p2 <= 6.25e-4 * q * q;
      if (S.series)
        {
          // rho = 2 sqrt(s2 / 3) = 2 sqrt(p2) / q: one square root
          const double iq = 1. / q, s2 = 3. * p2 * iq * iq;
          const double rho = 2. * std::sqrt(p2) * iq;
          double       c[3];
          power_series(
            s2, detB * iq * iq * iq, rho, series_weights.log, false, rho, c);
          // dev(ln b_e) / 2 = (beta X + gamma dev(X^2)) / 2,
          // dev(X^2) = (B^2 - 2 p2 I) / q^2
          const double u = 0.5 * c[1] * iq, v = 0.5 * c[2] * iq * iq;
          for (unsigned int k = 0; k < 6; ++k)
            S.D[k] = u * B[k] + v * (B2[k] - (k < 3 ? 2. * p2 : 0.));
          S.dev2 = S.D[0] * S.D[0] + S.D[1] * S.D[1] + S.D[2] * S.D[2] +
                   2. * (S.D[3] * S.D[3] + S.D[4] * S.D[4] + S.D[5] * S.D[5]);
          return S;
        }
      if (S.anisotropic)
        {
          const double p   = std::sqrt(p2);
          const double r   = std::clamp(detB / (2. * p2 * p), -1., 1.);
          const double phi = std::acos(r) / 3.;
          const double c = std::cos(phi), s = std::sqrt(3.) * std::sin(phi);
          S.m[0] = 2. * p * c;
          S.m[2] = -p * (c + s);
          S.m[1] = -(S.m[0] + S.m[2]);
        }
      else
        S.m[0] = S.m[1] = S.m[2] = 0.;
      for (unsigned int i = 0; i < 2; ++i)
        {
          const double sum = 2. * q + S.m[i] + S.m[i + 1];
          const double z   = (S.m[i] - S.m[i + 1]) / sum;
          const double a   = atanh_over(z);
          S.de[i]          = z * a;
          S.dd[i]          = a / sum;
        }
      S.e_dev[0] = (2. * S.de[0] + S.de[1]) / 3.;
      S.e_dev[1] = (S.de[1] - S.de[0]) / 3.;
      S.e_dev[2] = -(S.de[0] + 2. * S.de[1]) / 3.;
      S.dev2     = S.e_dev[0] * S.e_dev[0] + S.e_dev[1] * S.e_dev[1] +
               S.e_dev[2] * S.e_dev[2];
      // D: f(lambda) = ln(lambda) / 2 - ln J_e / 3 on the spectrum
      spectral(S,
               S.e_dev[0],
               S.dd[0],
               S.anisotropic ? (S.dd[0] - S.dd[1]) / (S.m[0] - S.m[2]) : 0.,
               S.D);
      return S;
    }

    /** Full row-major 3x3 from symmetric storage. */
    void
    unpack(const double *s, double *A)
    {
      A[0] = s[0];
      A[4] = s[1];
      A[8] = s[2];
      A[1] = A[3] = s[3];
      A[2] = A[6] = s[4];
      A[5] = A[7] = s[5];
    }

    /** C_p^{-1} = F^{-1} b_e^{n+1} F^{-T} (73a), symmetrised. */
    void
    plastic_right_cauchy_green(const double *Finv,
                               const double *be,
                               double       *Cp_inv)
    {
      double Fb[9], C[9];
      tensor::mult(Finv, be, Fb);
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          C[3 * i + j] = Fb[3 * i] * Finv[3 * j] +
                         Fb[3 * i + 1] * Finv[3 * j + 1] +
                         Fb[3 * i + 2] * Finv[3 * j + 2];
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          Cp_inv[3 * i + j] = 0.5 * (C[3 * i + j] + C[3 * j + i]);
    }

    /**
     * The plastic metric C_p^{-1} = F^{-1} b_e F^{-T} whose b_e has the
     * volumetric part of the trial @p S and its deviatoric logarithmic
     * stretches scaled by @p scale: b_e = exp(2 ln J_e / 3 + 2 scale
     * dev(ln V_e)) on the trial's principal frame (the radial return's
     * (73) with scale = 1 - 3 mu Delta gamma / tau_bar_trial).
     */
    void
    scaled_plastic_metric(const ElasticStretch &S,
                          const double         *Finv,
                          const double          scale,
                          double               *Cp_inv)
    {
      if (S.series)
        {
          // b_e^{n+1} = J_e^{2/3} exp(Y), Y = 2 scale D (traceless, small),
          // as the series sum Y^k / k!
          const double *D = S.D;
          double        D2[6];
          D2[0]             = D[0] * D[0] + D[3] * D[3] + D[4] * D[4];
          D2[1]             = D[3] * D[3] + D[1] * D[1] + D[5] * D[5];
          D2[2]             = D[4] * D[4] + D[5] * D[5] + D[2] * D[2];
          D2[3]             = D[0] * D[3] + D[3] * D[1] + D[4] * D[5];
          D2[4]             = D[0] * D[4] + D[3] * D[5] + D[4] * D[2];
          D2[5]             = D[3] * D[4] + D[1] * D[5] + D[5] * D[2];
          const double detD = D[0] * (D[1] * D[2] - D[5] * D[5]) -
                              D[3] * (D[3] * D[2] - D[5] * D[4]) +
                              D[4] * (D[3] * D[5] - D[1] * D[4]);
          const double y  = 2. * scale;
          const double s2 = 0.5 * y * y * (D2[0] + D2[1] + D2[2]);
          double       c[3];
          power_series(s2,
                       y * y * y * detD,
                       2. * std::sqrt(s2 / 3.),
                       series_weights.exp,
                       true,
                       1.,
                       c);
          const double J23 = std::exp(2. * S.lnJ / 3.);
          double       be_s[6], be[9];
          for (unsigned int k = 0; k < 6; ++k)
            be_s[k] = J23 * (c[1] * y * D[k] + c[2] * y * y * D2[k] +
                             (k < 3 ? c[0] : 0.));
          unpack(be_s, be);
          plastic_right_cauchy_green(Finv, be, Cp_inv);
        }
      else
        {
          // b_e^{n+1} = exp(2 e^{n+1}) on the principal frame of the trial
          // b_e: f(lambda) = exp(2 ln J_e / 3 + 2 scale e'(lambda)); its
          // divided differences from f_i - f_{i+1} = f_{i+1} expm1(x_i),
          // x_i = 2 scale (e_i - e_{i+1})
          double f[3], df[2];
          f[0] = std::exp(2. * S.lnJ / 3. + 2. * scale * S.e_dev[0]);
          for (unsigned int i = 0; i < 2; ++i)
            {
              const double x = 2. * scale * S.de[i];
              const double a = expm1_over(x);
              f[i + 1]       = f[i] / (1. + x * a);
              df[i]          = f[i + 1] * 2. * scale * a * S.dd[i];
            }
          const double c2 =
            S.anisotropic ? (df[0] - df[1]) / (S.m[0] - S.m[2]) : 0.;
          double be_s[6], be[9];
          spectral(S, f[0], df[0], c2, be_s);
          unpack(be_s, be);
          plastic_right_cauchy_green(Finv, be, Cp_inv);
        }
    }
  } // namespace

  double
  HenckyPlasticity::energy(const double *F, const State &state) const
  {
    const ElasticStretch S = elastic_stretch(F, state.Cp_inv);
    return mu * S.dev2 + 0.5 * kappa * S.lnJ * S.lnJ;
  }

  double
  HenckyPlasticity::energy(const double *F,
                           const State  &state,
                           double       &deviatoric) const
  {
    const ElasticStretch S = elastic_stretch(F, state.Cp_inv);
    deviatoric             = mu * S.dev2;
    return deviatoric + 0.5 * kappa * S.lnJ * S.lnJ;
  }

  double
  HenckyPlasticity::deviatoric_energy(const double *F, const State &state) const
  {
    return mu * elastic_stretch(F, state.Cp_inv).dev2;
  }

  bool
  HenckyPlasticity::scale_elastic_deviator(const double *F,
                                           const double  scale,
                                           State        &state) const
  {
    double Finv[9];
    if (!(tensor::invert(F, Finv) > 0.) || !(scale >= 0.))
      return false;
    const ElasticStretch S = elastic_stretch(F, state.Cp_inv);
    double               Cp_inv[9];
    scaled_plastic_metric(S, Finv, scale, Cp_inv);
    for (unsigned int i = 0; i < 9; ++i)
      state.Cp_inv[i] = Cp_inv[i];
    return true;
  }

  double
  HenckyPlasticity::stress(const double *F,
                           const State  &old,
                           const double  dt,
                           const double  theta,
                           State        &updated,
                           double       *P,
                           Update       *info,
                           const double  rate_floor) const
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
    // trial state: the principal logarithmic elastic stretches of b_e
    const ElasticStretch S = elastic_stretch(F, old.Cp_inv);
    // tau' = 2 mu e', tau_bar = sqrt(3/2 tau' : tau')
    const double tau_bar_trial = 2. * mu * std::sqrt(1.5 * S.dev2);
    const auto  &hd            = hardening;
    double       dg            = 0.;
    // rate 0 below (or the floor the caller gives)
    double ty = hd.yield_stress(old.eps_p, rate_floor, theta);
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
                  hd.yield_stress(old.eps_p + dg,
                                  std::max(dg / step, rate_floor),
                                  theta);
                if (std::abs(r) <= 1e-13 * tau_bar_trial)
                  break;
                (r > 0. ? lo : hi) = dg;
                const double drdg =
                  -3. * mu - hd.yield_stress_derivative(
                               old.eps_p, dg, step, theta, rate_floor);
                double next = dg - r / drdg;
                if (!(next > lo && next <= hi)) // safeguard: bisect
                  next = 0.5 * (lo + hi);
                dg = next;
              }
          }
        ty = hd.yield_stress(old.eps_p + dg,
                             std::max(dg / step, rate_floor),
                             theta);
      }
    const double tau_bar = tau_bar_trial - 3. * mu * dg;
    // radial return: e'^{n+1} = scale e'^trial, the flow direction (27)
    // being (3/2) tau' / tau_bar; e^{n+1} = ln J_e / 3 + scale e'
    const double scale = dg > 0. ? 1. - 3. * mu * dg / tau_bar_trial : 1.;

    // Kirchhoff stress tau = 2 mu scale dev(ln V_e) + kappa ln J_e I
    double       tau_s[6], tau[9];
    const double g = 2. * mu * scale, pressure = kappa * S.lnJ;
    for (unsigned int k = 0; k < 6; ++k)
      tau_s[k] = g * S.D[k] + (k < 3 ? pressure : 0.);
    unpack(tau_s, tau);
    // P = tau F^{-T}
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        P[3 * i + j] = tau[3 * i] * Finv[3 * j] +
                       tau[3 * i + 1] * Finv[3 * j + 1] +
                       tau[3 * i + 2] * Finv[3 * j + 2];
    updated.eps_p = old.eps_p + dg; // (73b)
    if (dg > 0.)
      scaled_plastic_metric(S, Finv, scale, updated.Cp_inv);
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
