#pragma once

#include <alesph/base/tensor_ops.h>

#include <cmath>

namespace alesph
{
  /**
   * Compressible neo-Hookean solid, paper (85):
   * \f$ \mathcal{E}(F) = \tfrac12 \mu [J^{-2/3} F:F - 3] + \tfrac12 \kappa
   * (J-1)^2 \f$.
   *
   * The first Piola-Kirchhoff stress is its derivative,
   * \f$ P = \mu J^{-2/3} (F - \tfrac13 (F:F) F^{-T}) + \kappa (J-1) H \f$,
   * with the cofactor \f$ H = J F^{-T} \f$ of (3).
   */
  struct NeoHookean
  {
    double rho   = 1100;
    double mu    = 0;
    double kappa = 0;

    static NeoHookean
    from_young_poisson(const double rho, const double E, const double nu)
    {
      NeoHookean m;
      m.rho   = rho;
      m.mu    = E / (2. * (1. + nu));
      m.kappa = E / (3. * (1. - 2. * nu));
      return m;
    }

    /** Lame's first parameter. */
    double
    lambda() const
    {
      return kappa - 2. / 3. * mu;
    }

    /** Small-strain pressure wave speed sqrt((lambda + 2 mu) / rho). */
    double
    pressure_wave_speed() const
    {
      return std::sqrt((kappa + 4. / 3. * mu) / rho);
    }

    /** Small-strain shear wave speed sqrt(mu / rho). */
    double
    shear_wave_speed() const
    {
      return std::sqrt(mu / rho);
    }

    /** Strain energy per unit referential volume. */
    double
    energy(const double *F) const
    {
      const double J  = tensor::det(F);
      const double FF = tensor::ddot(F, F);
      return 0.5 * mu * (std::pow(J, -2. / 3.) * FF - 3.) +
             0.5 * kappa * (J - 1.) * (J - 1.);
    }

    /**
     * First Piola-Kirchhoff stress P(F) into @p P; returns J. For J <= 0 the
     * stress is undefined: P is left as zero and the caller stops the run.
     */
    double
    stress(const double *F, double *P) const
    {
      double H[9];
      tensor::cofactor(F, H);
      const double J = F[0] * H[0] + F[1] * H[1] + F[2] * H[2];
      if (!(J > 0.))
        {
          for (unsigned int i = 0; i < 9; ++i)
            P[i] = 0;
          return J;
        }
      const double FF   = tensor::ddot(F, F);
      const double Jm23 = std::cbrt(1. / (J * J));
      const double s    = mu * Jm23;
      const double tFF  = FF / (3. * J); // F^{-T} = H / J
      const double p    = kappa * (J - 1.);
      for (unsigned int i = 0; i < 9; ++i)
        P[i] = s * (F[i] - tFF * H[i]) + p * H[i];
      return J;
    }
  };
} // namespace alesph
