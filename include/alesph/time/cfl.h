#pragma once

#include <alesph/discretisation/pair_graph.h>
#include <alesph/state/state.h>

namespace alesph
{
  /** Smallest singular value of a 3x3 matrix (row-major). */
  double
  smallest_singular_value(const double *A);

  /** c_a of (70) for particle @p a (see CflCondition): the referential
   * speed of the fastest wave at it. */
  double
  referential_wave_speed(const State       &state,
                         const unsigned int a,
                         const double       c_p);

  /**
   * The time step (70), dt = alpha_CFL h_min / max_a c_a, with h_min the
   * smallest referential distance between neighbours (fixed with the
   * graph) and c_a = (c_p + |F_a W_a|) / sigma_min(F_Phi,a): the largest
   * referential speed of (18) of a wave moving at c_p relative to the
   * material, the referential particles moving at v_hat - v = F W in the
   * spatial configuration (total Lagrangian: c_p / sigma_min(F_a)).
   * Bounding F_Phi = F F_Psi as a whole, not F and F_Psi one by one,
   * matters where the ALE motion compensates the deformation (the Taylor
   * bar's wall: sigma_min(F) ~ 0.1, sigma_min(F_Phi) ~ 0.5). Derivation and
   * its limits: doc/ale.md ("CFL").
   * The current distances between particles do not enter.
   */
  class CflCondition
  {
  public:
    /** h_min over the pairs of @p graph (global). */
    void
    reinit(const PairGraph &graph);

    /** dt of (70) for the state (ghost values of the node vector are
     * brought up to date first, for the stage that follows). Global. */
    double
    time_step(State &state, const double c_p, const double cfl) const;

    /**
     * Ours, not in the paper (D - Time/Material motion CFL): also bound the
     * waves of the solved material motion (47f), whose system in chi has
     * the density rho_chi = J_Psi rho_X and the stiffness of the potential
     * (42): per node c_hat_p / (sqrt(J_Psi) sigma_min(F_Psi)), c_hat_p^2 =
     * (4/3 mu_hat + gamma E / 6 + delta E) / rho_X the fictitious speed at
     * F_Psi = I (as (70) bounds the physical one by c_p / sigma_min(F)).
     * 0 (the default): the paper's (70) alone.
     */
    void
    set_material_motion_speed(const double c_hat_p)
    {
      c_material = c_hat_p;
    }

    double
    h_min() const
    {
      return h_min_referential;
    }

    /** The material motion's c_hat_p of set_material_motion_speed() (0:
     * none). */
    double
    material_motion_speed() const
    {
      return c_material;
    }

  private:
    MPI_Comm comm              = MPI_COMM_SELF;
    double   h_min_referential = 0;
    double   c_material        = 0;
  };
} // namespace alesph
