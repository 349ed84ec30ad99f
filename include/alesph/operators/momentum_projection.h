#pragma once

#include <alesph/discretisation/pair_graph.h>
#include <alesph/state/state.h>

#include <vector>

namespace alesph
{
  /**
   * The angular momentum projection (75)-(78): the least-squares
   * correction f_a += Omega_a (lambda x X_a + mu) (77) with the 6 x 6
   * system (78) summed over ranks.
   * - Total Lagrangian: of the stage forces, about the stage positions of
   *   (75) (SspRk3::projection_position), so that a free body's linear and
   *   angular momenta after the whole step equal those before it.
   * - ALE: of the stage forces too, with the stage positions and the
   *   convective moments v_hat x P derived for positions Phi that move
   *   with v_hat (project_stage_forces(), doc/ale.md), so that the momenta
   *   after the step equal those before it as in the total Lagrangian
   *   case. project_momenta() (a correction of the momenta after the
   *   step) is what the solver did before; it stays for comparison.
   */
  class MomentumProjection
  {
  public:
    /** Allocate the stage velocities for @p n owned nodes. */
    void
    reinit(const unsigned int n);

    /** Keep the velocity the positions move with (v, or v_hat with ALE)
     * for the stage positions: @p k = 0 at t^n, 1 and 2 after the first
     * and second stages. */
    void
    record_velocity(const unsigned int k, const State &state);

    /** Project the stage forces of @p state (after record_velocity() of
     * this stage). Returns the power of the correction on this rank, sum_a
     * v_a . delta f_a at the stage's velocities: the correction makes the
     * momenta exact and does work that the pair forces do not (the
     * energy balance counts it, EnergyBudget::projection_work()). */
    double
    project_stage_forces(const unsigned int stage,
                         const double       dt,
                         const PairGraph   &graph,
                         State             &state) const;

    /** Correct the momenta of @p state so that sum Omega p = L_target and
     * sum Omega Phi x p = A_target (ALE); derived fields are left to the
     * caller. */
    void
    project_momenta(const double    *L_target,
                    const double    *A_target,
                    const PairGraph &graph,
                    State           &state) const;

  private:
    std::vector<double> stage_velocity[3];
    /** ALE: the projected forces of the first two stages. */
    mutable std::vector<double> stage_force[2];
    /** The stage positions (no allocation in a stage). */
    mutable std::vector<double> scratch;
  };
} // namespace alesph
