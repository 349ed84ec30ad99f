#pragma once

#include <alesph/discretisation/pair_graph.h>
#include <alesph/state/state.h>

namespace alesph
{
  /** Smallest singular value of a 3x3 matrix (row-major). */
  double
  smallest_singular_value(const double *A);

  /**
   * The time step (70), dt = alpha_CFL h_min / max_a c_a, with h_min the
   * smallest referential distance between neighbours (fixed with the
   * graph) and c_a = (c_p / sigma_min(F_a) + |W_a|) / sigma_min(F_Psi,a):
   * the finite-strain material speed carried to the referential
   * configuration by (18). Derivation and its limits: doc/ale.md ("CFL").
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

    double
    h_min() const
    {
      return h_min_referential;
    }

  private:
    MPI_Comm comm              = MPI_COMM_SELF;
    double   h_min_referential = 0;
  };
} // namespace alesph
