#pragma once

#include <alesph/base/tensor_ops.h>

#include <cmath>

namespace alesph
{
  /**
   * Mie-Gruneisen thermo-elastic solid, paper (81)-(84), with the entropy
   * eta (per unit material volume) as the thermal variable:
   *
   * \f$ \mathcal{E}(F, \eta) = \tfrac12 \mu [J^{-2/3} F:F - 3]
   *   + \tfrac12 \kappa (J-1)^2 + c_v \Gamma_0 \theta_R (J-1)
   *   + c_v \theta_R (e^{(\eta - \bar\eta(J))/c_v} - 1) \f$,
   * \f$ \bar\eta(J) = c_v \Gamma_0 (J^q - 1)/q \f$,
   *
   * so that theta = d E / d eta = theta_R exp((eta - etabar(J)) / c_v), (17),
   * and P = d E / d F = P_NH(F) + c_v Gamma_0 (theta_R - theta J^{q-1}) H.
   *
   * Gamma_0 relation used here (DESIGN §4): linearising at the reference
   * state, the Cauchy stress at fixed strain changes with temperature as
   * d sigma / d theta = -c_v Gamma_0 I, which linear thermo-elasticity writes
   * -3 kappa alpha I; hence Gamma_0 = 3 kappa alpha / c_v with c_v = rho C_v.
   * The adiabatic (isentropic) bulk modulus is then kappa + c_v Gamma_0^2
   * theta_R, which is the dilatational wave speed c_d of the paper's (86).
   * With Gamma_0 = 0 the model is the neo-Hookean solid (85) plus a
   * decoupled heat capacity.
   */
  struct MieGruneisen
  {
    double rho     = 1100;
    double mu      = 0;
    double kappa   = 0;
    double c_v     = 0; ///< heat capacity per unit material volume, rho C_v
    double gamma0  = 0;
    double q       = 1;
    double theta_R = 293.15;
    double conductivity = 0; ///< h of (16) [W/(m K)]

    static MieGruneisen
    from_parameters(const double rho,
                    const double E,
                    const double nu,
                    const double specific_heat,
                    const double expansion,
                    const double theta_R,
                    const double conductivity,
                    const double q = 1.)
    {
      MieGruneisen m;
      m.rho          = rho;
      m.mu           = E / (2. * (1. + nu));
      m.kappa        = E / (3. * (1. - 2. * nu));
      m.c_v          = rho * specific_heat;
      m.gamma0       = m.c_v > 0 ? 3. * m.kappa * expansion / m.c_v : 0.;
      m.q            = q;
      m.theta_R      = theta_R;
      m.conductivity = conductivity;
      return m;
    }

    /** etabar(J) of (84). */
    double
    entropy_reference(const double J) const
    {
      if (q == 0.)
        return c_v * gamma0 * std::log(J);
      return c_v * gamma0 * (std::pow(J, q) - 1.) / q;
    }

    /** Temperature (17) from J and the entropy per material volume. */
    double
    temperature(const double J, const double eta) const
    {
      return theta_R * std::exp((eta - entropy_reference(J)) / c_v);
    }

    /** Entropy per material volume from J and the temperature (inverse of
     * (17)). */
    double
    entropy(const double J, const double theta) const
    {
      return entropy_reference(J) + c_v * std::log(theta / theta_R);
    }

    /** Adiabatic pressure wave speed at the reference state. */
    double
    pressure_wave_speed() const
    {
      return std::sqrt(
        (kappa + 4. / 3. * mu + c_v * gamma0 * gamma0 * theta_R) / rho);
    }

    double
    shear_wave_speed() const
    {
      return std::sqrt(mu / rho);
    }

    /** Internal energy per unit material volume (81). */
    double
    energy(const double *F, const double eta) const
    {
      const double J  = tensor::det(F);
      const double FF = tensor::ddot(F, F);
      return 0.5 * mu * (std::pow(J, -2. / 3.) * FF - 3.) +
             0.5 * kappa * (J - 1.) * (J - 1.) +
             c_v * gamma0 * theta_R * (J - 1.) +
             c_v * theta_R *
               (std::exp((eta - entropy_reference(J)) / c_v) - 1.);
    }

    /**
     * P(F, eta) into @p P, the temperature into @p theta; returns J. For
     * J <= 0 the stress is undefined: P is zero and the caller stops.
     */
    double
    stress(const double *F, const double eta, double *P, double &theta) const
    {
      double H[9];
      tensor::cofactor(F, H);
      const double J = F[0] * H[0] + F[1] * H[1] + F[2] * H[2];
      if (!(J > 0.))
        {
          for (unsigned int i = 0; i < 9; ++i)
            P[i] = 0;
          theta = theta_R;
          return J;
        }
      theta             = temperature(J, eta);
      const double FF   = tensor::ddot(F, F);
      const double Jm23 = std::cbrt(1. / (J * J));
      const double s    = mu * Jm23;
      const double tFF  = FF / (3. * J);
      const double p    = kappa * (J - 1.) +
                       c_v * gamma0 * (theta_R - theta * std::pow(J, q - 1.));
      for (unsigned int i = 0; i < 9; ++i)
        P[i] = s * (F[i] - tFF * H[i]) + p * H[i];
      return J;
    }
  };
} // namespace alesph
