#pragma once

#include <deal.II/base/point.h>

#include <alesph/physics/mie_gruneisen.h>

namespace alesph
{
  /**
   * Manufactured solution of §11.2 made exact for the nonlinear
   * thermo-elastic model, on the unit cube:
   *
   *   phi(X, t) = X + U0 cos(omega t) u(X),
   *   u = [A s1 c2 c3, B c1 s2 c3, C c1 c2 s3], s_i = sin(pi X_i / 2),
   *   c_i = cos(pi X_i / 2), omega = (sqrt 3 / 2) c_d pi   (86),
   *   theta(X, t) = theta_R (1 - Gamma_0 U0 cos(omega t) DIV u),
   *   DIV u = (pi / 2)(A + B + C) c1 c2 c3,
   *
   * with v = d phi / dt, F = I + U0 cos(omega t) grad u (87) and the entropy
   * eta_X = eta(J, theta) of the Mie-Gruneisen model. theta is the
   * adiabatic temperature of the linearised problem; the paper's (88)
   * prints it without the Gamma_0 factor and with cos(c_d pi t) where the
   * mode's frequency is omega (DESIGN §4). Against the nonlinear model this
   * mapping is not a solution by itself, so the body force and entropy
   * source it implies are added to the equations:
   *
   *   f_X = rho dv/dt - DIV P(F, eta_X),
   *   s_X = theta d eta_X / dt + DIV Q_X,  Q_X = -h J^{-1} H^T H grad theta,
   *
   * which makes the fields above exact for (13)-(17) (total Lagrangian
   * form; the ALE form carries the same physical sources, f_chi = J_Psi f_X
   * and J_Psi s_X at the node's material point). The divergences are
   * evaluated by fourth-order central differences of the closed-form fields
   * (step 1e-3, truncation error far below the discretisation errors).
   */
  class ManufacturedSolution
  {
  public:
    explicit ManufacturedSolution(const MieGruneisen &material,
                                  const double        U0 = 5e-4,
                                  const double        A  = 1.,
                                  const double        B  = 1.,
                                  const double        C  = 1.);

    double
    omega() const
    {
      return w;
    }

    /** phi(X, t) - X */
    dealii::Tensor<1, 3>
    displacement(const dealii::Point<3> &X, const double t) const;
    /** The inverse of the motion, X with phi(X, t) = x (ours, for the
     * Eulerian form's inflow/outflow state): the fixed point of
     * X = x - (phi(X, t) - X), a contraction (|grad u| U0 <= 3 pi U0 / 2,
     * 2.4e-3 at U0 = 5e-4), iterated to round-off. */
    dealii::Point<3>
    material_point(const dealii::Point<3> &x, const double t) const;
    void
    velocity(const dealii::Point<3> &X, const double t, double *v) const;
    void
    deformation_gradient(const dealii::Point<3> &X,
                         const double            t,
                         double                 *F) const;
    double
    temperature(const dealii::Point<3> &X, const double t) const;
    double
    entropy(const dealii::Point<3> &X, const double t) const;
    void
    stress(const dealii::Point<3> &X, const double t, double *P) const;
    /** Heat flux Q_X of (16) in the material description. */
    void
    heat_flux(const dealii::Point<3> &X, const double t, double *Q) const;
    /** Body force per unit material volume. */
    void
    body_force(const dealii::Point<3> &X, const double t, double *f) const;
    /** Entropy source s_X per unit material volume (enters as J s / theta). */
    double
    entropy_source(const dealii::Point<3> &X, const double t) const;

  private:
    MieGruneisen m;
    double       U0, A, B, C, w;
  };
} // namespace alesph
