#pragma once

#include <alesph/base/tensor_ops.h>
#include <alesph/physics/hencky_plasticity.h>
#include <alesph/physics/mie_gruneisen.h>

#include <cmath>

namespace alesph
{
  /**
   * Thermo-elasto-plasticity for the necking bar (§11.6): the paper uses
   * "a Hencky-based von Mises plasticity model along with a nonlinear
   * Johnson-Cook hardening law" with heat, and names no volumetric or
   * thermal part for it. The combined model used here, stated (issue 8):
   *
   * \f$ \mathcal{E}(F, C_p^{-1}, \eta) = \mu \sum_i (e_i')^2
   *   + \tfrac12 \kappa (J-1)^2 + c_v \Gamma_0 \theta_R (J-1)
   *   + c_v \theta_R (e^{(\eta - \bar\eta(J))/c_v} - 1) \f$,
   *
   * the deviatoric Hencky energy of §5 in the elastic logarithmic
   * stretches e_i' of b_e = F C_p^{-1} F^T, and the volumetric and thermal
   * parts of the Mie-Gruneisen solid (81)-(84) (the same J: det C_p^{-1} =
   * 1). So
   * - theta = d E / d eta = theta_R exp((eta - etabar(J)) / c_v), (17);
   * - tau = tau'_Hencky + J p I, p = kappa (J - 1) + c_v Gamma_0 (theta_R -
   *   theta J^{q-1}), P = tau F^{-T};
   * - the von Mises yield function (23) acts on tau' alone, so the return
   *   mapping is the isothermal one of HenckyPlasticity at the yield
   *   temperature passed in (Johnson-Cook (24)-(25));
   * - the plastic dissipation tau_bar Delta gamma is the heat source
   *   D_phys of (47e).
   * theta_R here is the stress-free temperature of the Mie-Gruneisen part
   * (B - Material/Reference temperature, also the initial temperature); the
   * theta_R of Johnson-Cook's (25) is the transition temperature.
   */
  struct ThermoPlasticity
  {
    HenckyPlasticity plastic;
    /** Volumetric and thermal parts (its mu is unused: the deviatoric
     * part is Hencky's). */
    MieGruneisen thermal;

    static ThermoPlasticity
    from_parameters(const double       rho,
                    const double       E,
                    const double       nu,
                    const JohnsonCook &hardening,
                    const double       specific_heat,
                    const double       expansion,
                    const double       theta_R,
                    const double       conductivity,
                    const double       q = 1.)
    {
      ThermoPlasticity m;
      m.plastic = HenckyPlasticity::from_young_poisson(rho, E, nu, hardening);
      m.thermal = MieGruneisen::from_parameters(
        rho, E, nu, specific_heat, expansion, theta_R, conductivity, q);
      return m;
    }

    double
    temperature(const double J, const double eta) const
    {
      return thermal.temperature(J, eta);
    }
    double
    entropy(const double J, const double theta) const
    {
      return thermal.entropy(J, theta);
    }
    /** Adiabatic pressure wave speed at the reference state (the same as
     * the Mie-Gruneisen solid's: the Hencky shear modulus is mu). */
    double
    pressure_wave_speed() const
    {
      return thermal.pressure_wave_speed();
    }

    /**
     * Entropy increment (per unit material volume) that adds exactly the
     * energy @p dissipation to the thermal part at fixed F and plastic
     * state, from temperature @p theta: c_v theta_R e^{(eta + d -
     * etabar)/c_v} - c_v theta_R e^{(eta - etabar)/c_v} = D gives d = c_v
     * ln(1 + D / (c_v theta)) (>= 0, and D / theta to first order: the
     * source J_Psi D_phys / theta of (47e) over the step, Algorithm 1 step
     * 11, taken so that the step conserves the total energy exactly).
     */
    double
    entropy_increment(const double dissipation, const double theta) const
    {
      return thermal.c_v * std::log1p(dissipation / (thermal.c_v * theta));
    }

    /**
     * P at (F, eta) from the plastic state @p old over @p dt with the
     * Johnson-Cook temperature @p theta_yield: P into @p P, the
     * temperature (17) into @p theta, the state after the step into
     * @p updated; returns J (P = 0 for J <= 0).
     */
    double
    stress(const double                  *F,
           const double                   eta,
           const HenckyPlasticity::State &old,
           const double                   dt,
           const double                   theta_yield,
           HenckyPlasticity::State       &updated,
           double                        *P,
           double                        &theta,
           HenckyPlasticity::Update      *info       = nullptr,
           const double                   rate_floor = 0.) const
    {
      const double J =
        plastic.stress(F, old, dt, theta_yield, updated, P, info, rate_floor);
      if (!(J > 0.))
        {
          theta = thermal.theta_R;
          return J;
        }
      theta = thermal.temperature(J, eta);
      // replace Hencky's volumetric Kirchhoff stress kappa ln J I, i.e.
      // (kappa ln J / J) H in P, by the Mie-Gruneisen J p I
      double H[9];
      tensor::cofactor(F, H);
      const double p =
        thermal.kappa * (J - 1.) +
        thermal.c_v * thermal.gamma0 *
          (thermal.theta_R - theta * std::pow(J, thermal.q - 1.));
      const double c = p - plastic.kappa * std::log(J) / J;
      for (unsigned int i = 0; i < 9; ++i)
        P[i] += c * H[i];
      return J;
    }

    /** The part of energy() that the plastic state does not set, per unit
     * material volume: the Mie-Gruneisen volumetric and thermal energy
     * 1/2 kappa (J-1)^2 + c_v Gamma_0 theta_R (J-1) + c_v theta_R
     * (e^{(eta - etabar(J))/c_v} - 1) at (J, eta) (energy() less the
     * deviatoric Hencky energy). */
    double
    volumetric_energy(const double J, const double eta) const
    {
      return 0.5 * thermal.kappa * (J - 1.) * (J - 1.) +
             thermal.c_v * thermal.gamma0 * thermal.theta_R * (J - 1.) +
             thermal.c_v * thermal.theta_R *
               (std::exp((eta - thermal.entropy_reference(J)) / thermal.c_v) -
                1.);
    }

    /** Internal energy per unit material volume at (F, state, eta). */
    double
    energy(const double                  *F,
           const HenckyPlasticity::State &state,
           const double                   eta) const
    {
      const double J   = tensor::det(F);
      const double lnJ = std::log(J);
      return plastic.energy(F, state) - 0.5 * plastic.kappa * lnJ * lnJ +
             0.5 * thermal.kappa * (J - 1.) * (J - 1.) +
             thermal.c_v * thermal.gamma0 * thermal.theta_R * (J - 1.) +
             thermal.c_v * thermal.theta_R *
               (std::exp((eta - thermal.entropy_reference(J)) / thermal.c_v) -
                1.);
    }
  };
} // namespace alesph
