#pragma once

#include <string>

namespace alesph
{
  /**
   * The stress of the solved ALE motion's potential (42)-(46), the part of
   * the material-motion system (41), (47f) that is local to a node.
   *
   * The potential per unit referential volume, without the spring (43)
   * (which (50) turns into a pair force):
   *
   *   Pi_hat(F_Psi) = (1 - alpha) Psi_hat(F_Psi) + alpha Psi_hat(F_bar F_Psi)
   *                   + delta E / 2 (ln J_Psi)^2,
   *   Psi_hat(A)    = mu_hat / 2 (J_A^{-2/3} A : A - 3)    (isochoric (46)),
   *
   * with F_bar = F_bar(F) the selective F-bar (91) (or its variants, below)
   * held fixed (44), mu_hat = zeta mu, and the volumetric term ours (not in
   * the paper; Volumetric weight, default 0). Its derivative is P_hat_W of
   * (45): (1 - alpha) dPsi_hat(F_Psi) + alpha F_bar^T dPsi_hat(F_bar F_Psi)
   * + delta E ln(J_Psi) F_Psi^{-T} (tests/ale_patch checks it against a
   * finite difference of potential() for every F-bar choice). The volumetric
   * term reads the evolved J_Psi of (47d), the one the referential density
   * uses, which equals det F_Psi up to the time integration error away
   * from the faces; next to them (47d)'s pair divergence is not exact for
   * a linear flux (C_ba != -C_ab), and J_Psi departs from det F_Psi by
   * O(1) under a non-uniform W (doc/ale_plasticity.md, "Tests of item 6").
   */
  class MaterialMotionStress
  {
  public:
    /** F_bar(F) of (42): the identity, the selective (91) on one axis
     * (its entry F_ii), the stretch |F e_i| of the material fibre along the
     * axis (ours), or F itself. */
    enum class FBar
    {
      identity,
      axial_x,
      axial_y,
      axial_z,
      full,
      stretch_x,
      stretch_y,
      stretch_z
    };

    /** FBar from the text of I - ALE motion/F bar. */
    static FBar
    parse(const std::string &name);

    MaterialMotionStress() = default;
    /** @p limit: the largest stretch the axial / stretch F-bar takes from F
     * (0: none; F bar stretch limit, ours). */
    MaterialMotionStress(double alpha,
                         double mu_hat,
                         double bulk,
                         FBar   f_bar,
                         double limit);

    /** F_bar(F) of (42), row-major. */
    void
    f_bar(const double *F, double *Fbar) const;

    /** P_hat_W of (45) without the spring, into @p P (row-major). */
    void
    stress(const double *F,
           const double *F_psi,
           const double  J_psi,
           double       *P) const;

    /** Pi_hat(F_Psi) above (with J_Psi given separately, as stress()). */
    double
    potential(const double *F, const double *F_psi, const double J_psi) const;

    /** The spring factor ln(lambda) / lambda of (50) at a node, lambda^2 =
     * F_Psi : F_Psi / 3 of (43). */
    static double
    spring_factor(const double *F_psi);

    double alpha  = 1;
    double mu_hat = 0;
    /** delta E of the volumetric term. */
    double bulk  = 0;
    FBar   kind  = FBar::identity;
    double limit = 0;
  };
} // namespace alesph
