#pragma once

#include <limits>

namespace alesph
{
  /**
   * Johnson-Cook yield stress, paper (24)-(25):
   * \f$ \bar\tau_y = (\bar\tau_y^0 + H \bar\epsilon_p^N)
   *     [1 + C \ln(\dot{\bar\epsilon}_p / \dot\epsilon_0)] [1 - g(\theta)^M]
   * \f$.
   *
   * Two readings of the printed law, stated here:
   * - the rate factor uses max(rate / rate0, 1), so that it is >= 1 and
   *   stays finite as the plastic rate tends to zero (the printed logarithm
   *   diverges there; the usual Johnson-Cook practice);
   * - g = (theta - theta_transition) / (theta_melting - theta_transition)
   *   between the two temperatures. The extracted (25) prints theta_R in
   *   the denominator, which would not make g continuous (g = 1) at
   *   theta_melting unless theta_transition = theta_R.
   *
   * With N = 1, C = 0 and theta_transition = infinity this is the linear
   * hardening law (26), the default.
   */
  struct JohnsonCook
  {
    double tau_y0           = 0.4e9;
    double H                = 0.1e9;
    double N                = 1.;
    double C                = 0.;
    double rate0            = 1.;
    double M                = 1.;
    double theta_transition = std::numeric_limits<double>::infinity();
    double theta_melting    = std::numeric_limits<double>::infinity();

    /** Thermal factor 1 - g(theta)^M of (24)-(25), in [0, 1]. */
    double
    thermal_factor(const double theta) const;
    /** Rate factor 1 + C ln(max(rate / rate0, 1)) of (24). */
    double
    rate_factor(const double rate) const;
    /** tau_y(eps_p, rate, theta) of (24). */
    double
    yield_stress(const double eps_p,
                 const double rate,
                 const double theta) const;
    /** d tau_y / d delta_gamma along eps_p = eps_p0 + dg, rate =
     * max(dg / dt, @p rate_floor). */
    double
    yield_stress_derivative(const double eps_p0,
                            const double dg,
                            const double dt,
                            const double theta,
                            const double rate_floor = 0.) const;
  };

  /**
   * Hencky-based von Mises elasto-plasticity, paper §5 (23)-(30) and the
   * return mapping of (73a)-(73b) (Lagrangian phase; the ALE convection of
   * (74) is the solver's).
   *
   * State per particle: the inverse plastic right Cauchy-Green tensor
   * C_p^{-1} and the equivalent plastic strain eps_p. Given the new F:
   * - trial elastic left Cauchy-Green b_e = F C_p^{-1} F^T = sum lambda_i^2
   *   n_i (x) n_i, logarithmic stretches e_i = ln lambda_i;
   * - Hencky energy psi = mu sum (e_i')^2 + kappa / 2 (ln J)^2, Kirchhoff
   *   stress tau = sum (2 mu e_i' + kappa ln J) n_i (x) n_i;
   * - von Mises yield function (23) with the Johnson-Cook yield stress;
   *   if the trial state is plastic, the radial return in principal
   *   logarithmic strains: the flow direction (27) is
   *   nu = df/dtau = (3/2) tau' / tau_bar, e^{n+1} = e^trial - dg nu, so
   *   tau_bar^{n+1} = tau_bar^trial - 3 mu dg, with dg from the yield
   *   condition tau_bar^trial - 3 mu dg = tau_y(eps_p^n + dg, dg / dt,
   *   theta) (closed form for linear hardening, safeguarded Newton for
   *   Johnson-Cook);
   * - updated state C_p^{-1} = F^{-1} b_e^{n+1} F^{-T} (73a),
   *   eps_p^{n+1} = eps_p^n + dg (73b), P = tau F^{-T}, and the plastic
   *   dissipation per unit material volume over the step,
   *   tau_bar^{n+1} dg >= 0 ((27), (29)).
   * The return is exact for proportional loading with linear hardening, in
   * any number of increments, and keeps det C_p^{-1} (plastic
   * incompressibility).
   *
   * Evaluation without eigenvectors: tau and b_e^{n+1} are isotropic
   * functions of the trial b_e with the same principal directions, so both
   * are formed as matrix functions of b_e = q I + B. For small elastic
   * strains (|eigenvalues of B / q| <= 0.05, every trial state of metal
   * plasticity) ln(I + B / q) and the exponential of the returned
   * deviatoric log strain are power series reduced to I, B, B^2 by
   * Cayley-Hamilton. Otherwise f(b_e) = c_0 I + c_1 (B - m_0 I) +
   * c_2 (B - m_0 I)(B - m_1 I) from the divided differences c_k of f on
   * the closed-form (trigonometric) eigenvalues m_k of B, with the
   * logarithmic-stretch differences taken as atanh of the eigenvalue
   * differences. Both stay accurate at and near repeated eigenvalues
   * (b_e = I included); doc/plasticity.md gives the argument and the cost.
   */
  struct HenckyPlasticity
  {
    double      rho   = 8930;
    double      mu    = 0;
    double      kappa = 0;
    JohnsonCook hardening;

    static HenckyPlasticity
    from_young_poisson(const double       rho,
                       const double       E,
                       const double       nu,
                       const JohnsonCook &hardening);

    /** Per particle: C_p^{-1} (row-major 3x3, symmetric) and eps_p. */
    struct State
    {
      double Cp_inv[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
      double eps_p     = 0;
    };

    /** What one return mapping produced besides P. */
    struct Update
    {
      /** Plastic multiplier increment Delta gamma (0 if elastic). */
      double delta_gamma = 0;
      /** Plastic dissipation per unit material volume over the step. */
      double dissipation = 0;
      /** von Mises stress tau_bar after the return. */
      double tau_bar = 0;
      /** Yield stress at the returned state. */
      double yield_stress = 0;
    };

    /** Small-strain pressure wave speed sqrt((kappa + 4/3 mu) / rho). */
    double
    pressure_wave_speed() const;
    /** Small-strain shear wave speed sqrt(mu / rho). */
    double
    shear_wave_speed() const;

    /**
     * Return mapping at deformation gradient @p F from state @p old over a
     * step @p dt at temperature @p theta: writes the first Piola-Kirchhoff
     * stress into @p P and the state after the step into @p updated;
     * returns J = det F. For J <= 0, P is zero, @p updated = @p old and the
     * caller stops the run. The plastic rate in Johnson-Cook's rate factor
     * is max(Delta gamma / dt, @p rate_floor): a state returned over a step
     * and evaluated again with no time passing (dt = 0, after the remap or
     * the heat of the step) keeps the step's rate as its floor, so that it
     * stays on the yield surface it was returned to (with the rate-free
     * surface, C > 0 would make it flow again at once).
     */
    double
    stress(const double *F,
           const State  &old,
           const double  dt,
           const double  theta,
           State        &updated,
           double       *P,
           Update       *info       = nullptr,
           const double  rate_floor = 0.) const;

    /** Elastic (Hencky) stored energy per unit material volume at F with
     * plastic state @p state: psi(b_e), b_e = F C_p^{-1} F^T. */
    double
    energy(const double *F, const State &state) const;

    /** Its deviatoric part mu dev(ln V_e) : dev(ln V_e) (the part a
     * change of C_p^{-1} at fixed F can change: det C_p^{-1} = 1 keeps
     * J_e = det F). */
    double
    deviatoric_energy(const double *F, const State &state) const;
    /** energy() and, into @p deviatoric, deviatoric_energy() from one
     * evaluation of the elastic stretches. */
    double
    energy(const double *F, const State &state, double &deviatoric) const;

    /** Scale the deviatoric logarithmic elastic stretches of @p state at
     * @p F by @p scale >= 0, keeping their principal frame and J_e (so
     * det C_p^{-1}) and eps_p: the deviatoric energy becomes scale^2 times
     * deviatoric_energy(). The radial return (73) is this map with scale =
     * 1 - 3 mu Delta gamma / tau_bar_trial. False (state unchanged) for
     * det F <= 0 or a negative scale. */
    bool
    scale_elastic_deviator(const double *F,
                           const double  scale,
                           State        &state) const;
  };
} // namespace alesph
