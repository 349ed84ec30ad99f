#include <alesph/base/exceptions.h>
#include <alesph/base/tensor_ops.h>
#include <alesph/operators/material_stress.h>

#include <algorithm>
#include <cmath>

namespace alesph
{
  namespace
  {
    /** dPsi_hat/dA of the isochoric neo-Hookean (46),
     * mu_hat J_A^{-2/3} (A - (A : A) / 3 A^{-T}), added with weight @p w
     * (row-major). */
    void
    add_isochoric_stress(const double *A, const double mu_hat_w, double *P)
    {
      const double J  = tensor::det(A);
      double       AA = 0.;
      for (unsigned int i = 0; i < 9; ++i)
        AA += A[i] * A[i];
      double H[9]; // cofactor J A^{-T}
      tensor::cofactor(A, H);
      const double c = mu_hat_w * std::pow(J, -2. / 3.);
      for (unsigned int i = 0; i < 9; ++i)
        P[i] += c * (A[i] - AA / (3. * J) * H[i]);
    }

    /** Psi_hat(A) of (46) with shear modulus @p mu_hat. */
    double
    isochoric_energy(const double *A, const double mu_hat)
    {
      double AA = 0.;
      for (unsigned int i = 0; i < 9; ++i)
        AA += A[i] * A[i];
      return 0.5 * mu_hat * (std::pow(tensor::det(A), -2. / 3.) * AA - 3.);
    }
  } // namespace

  MaterialMotionStress::FBar
  MaterialMotionStress::parse(const std::string &name)
  {
    const std::pair<const char *, FBar> names[] = {
      {"identity", FBar::identity},
      {"axial_x", FBar::axial_x},
      {"axial_y", FBar::axial_y},
      {"axial_z", FBar::axial_z},
      {"full", FBar::full},
      {"stretch_x", FBar::stretch_x},
      {"stretch_y", FBar::stretch_y},
      {"stretch_z", FBar::stretch_z}};
    for (const auto &[n, k] : names)
      if (name == n)
        return k;
    throw InputError("I - ALE motion/F bar",
                     name,
                     "identity | axial_x | axial_y | axial_z | stretch_x | "
                     "stretch_y | stretch_z | full");
  }

  MaterialMotionStress::MaterialMotionStress(const double alpha,
                                             const double mu_hat,
                                             const double bulk,
                                             const FBar   f_bar,
                                             const double limit)
      : alpha(alpha)
      , mu_hat(mu_hat)
      , bulk(bulk)
      , kind(f_bar)
      , limit(limit)
  {
  }

  void
  MaterialMotionStress::f_bar(const double *F, double *Fbar) const
  {
    for (unsigned int i = 0; i < 9; ++i)
      Fbar[i] = (i % 4 == 0) ? 1. : 0.;
    const int k = static_cast<int>(kind) - 1; // axial 0-2, full 3, stretch 4-6
    if (kind == FBar::full)
      for (unsigned int i = 0; i < 9; ++i)
        Fbar[i] = F[i];
    else if (kind != FBar::identity)
      {
        // axial_*: the entry F_ii; stretch_*: the stretch |F e_i| of the
        // material fibre along the axis, > 0 however the material shears
        // or rotates; at most F bar stretch limit (no gathering of the
        // particles where the fibre is stretched beyond it)
        const unsigned int c = k % 4;
        double             s = F[4 * c];
        if (k >= 4)
          s =
            std::sqrt(F[c] * F[c] + F[3 + c] * F[3 + c] + F[6 + c] * F[6 + c]);
        if (limit > 0.)
          s = std::min(s, limit);
        Fbar[4 * c] = s;
      }
  }

  void
  MaterialMotionStress::stress(const double *F,
                               const double *F_psi,
                               const double  J_psi,
                               double       *P) const
  {
    // (45) without the spring, P_hat_W = (1 - alpha) dPsi_hat(F_Psi)/dF_Psi
    // + alpha F_bar^T dPsi_hat(F_bar_Phi)/dF_bar_Phi, F_bar_Phi =
    // F_bar(F) F_Psi, F_bar held fixed (44)
    for (unsigned int i = 0; i < 9; ++i)
      P[i] = 0.;
    if (alpha < 1.)
      add_isochoric_stress(F_psi, (1. - alpha) * mu_hat, P);
    if (alpha > 0.)
      {
        double Fbar[9];
        f_bar(F, Fbar);
        double A[9], dA[9] = {};
        tensor::mult(Fbar, F_psi, A);
        add_isochoric_stress(A, alpha * mu_hat, dA);
        for (unsigned int i = 0; i < 3; ++i) // F_bar^T dA
          for (unsigned int j = 0; j < 3; ++j)
            for (unsigned int k = 0; k < 3; ++k)
              P[3 * i + j] += Fbar[3 * k + i] * dA[3 * k + j];
      }
    // the optional volumetric term delta E / 2 (ln J_Psi)^2 (not in the
    // paper): delta E ln(J_Psi) F_Psi^{-T}, with the evolved J_Psi of (47d)
    // (the one the referential density rho_chi = J_Psi rho_X uses)
    if (bulk > 0.)
      {
        double H[9];
        tensor::cofactor(F_psi, H);
        const double c = bulk * std::log(J_psi) / tensor::det(F_psi);
        for (unsigned int i = 0; i < 9; ++i)
          P[i] += c * H[i];
      }
  }

  double
  MaterialMotionStress::potential(const double *F,
                                  const double *F_psi,
                                  const double  J_psi) const
  {
    double Fbar[9], A[9];
    f_bar(F, Fbar);
    tensor::mult(Fbar, F_psi, A);
    const double l = std::log(J_psi);
    return (1. - alpha) * isochoric_energy(F_psi, mu_hat) +
           alpha * isochoric_energy(A, mu_hat) + 0.5 * bulk * l * l;
  }

  double
  MaterialMotionStress::spring_factor(const double *F_psi)
  {
    double FF = 0.;
    for (unsigned int i = 0; i < 9; ++i)
      FF += F_psi[i] * F_psi[i];
    const double lambda = std::sqrt(FF / 3.);
    return std::log(lambda) / lambda;
  }
} // namespace alesph
