#pragma once

#include <alesph/discretisation/pair_graph.h>

namespace alesph
{
  /** Outcome of make_pairs_consistent(). */
  struct ConsistencyReport
  {
    unsigned int iterations       = 0;
    double       initial_residual = 0;
    double       final_residual   = 0;
  };

  /**
   * Replace the pseudo-area vectors of every pair by antisymmetric ones,
   * C_ab = -C_ba = Cbar_ab + delta_ab with Cbar = (C_ab - C_ba) / 2, where
   * delta is the smallest correction (least squares over all pairs) such
   * that
   *
   * - every particle keeps linear exactness of the difference-form gradient,
   *   sum_b 1/2 (chi_b - chi_a) (x) C_ab = Omega_a I, and
   * - every interior particle (no boundary face) is closed,
   *   sum_b C_ab = 0, so that the discrete boundary area
   *   B_a = -sum_b C_ab lives on the boundary particles only.
   *
   * With such vectors the conservative pair forces 1/2 (P_a + P_b) C_ab
   * equal Omega_a DIV P to first order at every interior particle (the
   * kernel vectors spread B_a over two supports, where a boundary traction
   * then acts as an O(1/dx) force), the power balance and momentum
   * conservation are kept, and traction-free faces stay natural. The
   * multipliers (12 per particle) solve A A^T y = r by conjugate gradients,
   * matrix-free with pair loops, in parallel with ghost updates.
   *
   * A singular system that is consistent only to round-off (the FV
   * cylinder meshes of build_fv_graph(), whose pairs join adjacent layers
   * only) makes CG diverge past its floor: the iterate of the smallest
   * residual is kept and returned once the residual has grown by 1e6 from
   * it (a solve that converges does the same arithmetic as without this).
   */
  ConsistencyReport
  make_pairs_consistent(PairGraph &graph, const double tolerance = 1e-14);
} // namespace alesph
