#pragma once

#include <alesph/base/simd.h>
#include <alesph/base/tensor_ops.h>

#include <cmath>

namespace alesph
{
  /**
   * Upwind stabilisation of (54a), (65)-(66) and the jump it acts on.
   *
   * S_ab = 1/2 rho ||C|| [c_p n (x) n + c_s (I - n (x) n)], with
   * C = (C_ab - C_ba) / 2 so that S_ab = S_ba and D_ba = -D_ab (conservation)
   * also next to the boundary, where C_ba != -C_ab.
   */
  struct Stabilisation
  {
    enum class Reconstruction
    {
      linear_limited,
      linear,
      constant
    } reconstruction = Reconstruction::linear;
    /** rho, c_p, c_s in the referential description, times the factor. */
    double rho    = 0;
    double c_p    = 0;
    double c_s    = 0;
    double factor = 1;
  };

  namespace pair_loops
  {
    /**
     * The referential wave speeds of one pair for the ALE upwinding (66),
     * from (18): a wave that moves at the material speed U_X (c_p or c_s of
     * the reference state, the speeds of the total Lagrangian upwinding)
     * relative to the material, whose referential particles move at W
     * relative to it, crosses the referential configuration along the
     * pair direction n at
     *
     *   U_chi = (Lambda_H / J_Psi) (U_X + |W . N_X|),  Lambda_H N_X = H_Psi n
     *
     * (the sign of W . N_X taken for the faster of the two waves along
     * +-n; the PDF prints "Lambda_{H_Psi} N_X = H_Psi N_X", which we read
     * as Nanson's map of the referential normal n to the material N_X).
     * With m = H_Psi n / J_Psi = F_Psi^-T n, Lambda_H / J_Psi = |m| and
     * (Lambda_H / J_Psi) W . N_X = W . m = (F_Psi^-1 W) . n, so per node
     * only B = F_Psi^-1 F_Psi^-T (|m|^2 = n . B n) and w = F_Psi^-1 W are
     * needed: U_chi = U_X sqrt(n . B n) + |w . n|.
     *
     * @p ua, @p ub: per node B (6: xx, yy, zz, xy, xz, yz), w (3) and
     * rho_chi = J_Psi rho_X (1). Writes the pair averages
     * [.]^Ave = ([.]_a + [.]_b) / 2 of (66): @p rho, @p c_p, @p c_s. With
     * F_Psi = I and W = 0 they are rho_X, c_p and c_s.
     *
     * UNIT_PSI: the velocity-shifting form (19), where F_Psi = I is not
     * carried: sqrt(n . B n) = 1 exactly (not the rounded |n|), so that
     * with W = 0 the speeds are c_p and c_s bit for bit (the total
     * Lagrangian upwinding), and U_chi = U_X + |W . n|.
     */
    template <bool UNIT_PSI = false, typename Number>
    ALESPH_PAIR_INLINE void
    referential_speeds(const Number *ua,
                       const Number *ub,
                       const Number *nv,
                       const double  c_p,
                       const double  c_s,
                       Number       &rho,
                       Number       &cp_ave,
                       Number       &cs_ave)
    {
      const auto stretch = [nv](const Number *B) {
        return simd::sqrt(B[0] * nv[0] * nv[0] + B[1] * nv[1] * nv[1] +
                          B[2] * nv[2] * nv[2] +
                          2. * (B[3] * nv[0] * nv[1] + B[4] * nv[0] * nv[2] +
                                B[5] * nv[1] * nv[2]));
      };
      const Number one = simd::constant_like(ua[9], 1.);
      const Number la  = UNIT_PSI ? one : stretch(ua);
      const Number lb  = UNIT_PSI ? one : stretch(ub);
      const Number wa =
        simd::abs(ua[6] * nv[0] + ua[7] * nv[1] + ua[8] * nv[2]);
      const Number wb =
        simd::abs(ub[6] * nv[0] + ub[7] * nv[1] + ub[8] * nv[2]);
      const Number l = 0.5 * (la + lb), w = 0.5 * (wa + wb);
      rho    = 0.5 * (ua[9] + ub[9]);
      cp_ave = c_p * l + w;
      cs_ave = c_s * l + w;
    }

    /** The node data referential_speeds() reads, from F_Psi, J_Psi, W and
     * rho_X: @p u = B (6), w (3), rho_chi (1). */
    inline void
    upwind_metric(const double *F_psi,
                  const double  J_psi,
                  const double *W,
                  const double  rho_X,
                  double       *u)
    {
      // F_Psi^-T = H_Psi / det F_Psi (3), so B = F_Psi^-1 F_Psi^-T =
      // H^T H / det^2 and w = F_Psi^-1 W = H^T W / det (the geometric
      // determinant; the evolved J_Psi of (47d) gives rho_chi)
      double h[9];
      tensor::cofactor(F_psi, h);
      const double det = F_psi[0] * h[0] + F_psi[1] * h[1] + F_psi[2] * h[2];
      const double inv = 1. / det;
      const auto   hth = [&](const unsigned int i, const unsigned int j) {
        return (h[i] * h[j] + h[3 + i] * h[3 + j] + h[6 + i] * h[6 + j]) * inv *
               inv;
      };
      u[0] = hth(0, 0);
      u[1] = hth(1, 1);
      u[2] = hth(2, 2);
      u[3] = hth(0, 1);
      u[4] = hth(0, 2);
      u[5] = hth(1, 2);
      for (unsigned int i = 0; i < 3; ++i)
        u[6 + i] = (h[i] * W[0] + h[3 + i] * W[1] + h[6 + i] * W[2]) * inv;
      u[9] = J_psi * rho_X;
    }

    /**
     * The upwind term of one pair, (54a), (65)-(66): D_ab = S_ab [[v]] with
     * S x = s (c_s x + (c_p - c_s) (n . x) n), s = 1/2 factor rho ||C||,
     * added to @p f; returns (v_b - v_a) . D_ab, the pair's share of the
     * dissipation rate (64). The jump [[v]] is that of the linearly
     * reconstructed velocities at the pair midpoint,
     * (v_b - v_a) - 1/2 (grad v_a + grad v_b)(chi_b - chi_a), limited pair
     * by pair (linear_limited) so that (v_b - v_a) . D_ab >= 0, or the plain
     * difference (constant). doc/architecture.md, "Reconstruction options".
     */
    template <Stabilisation::Reconstruction RECONSTRUCTION, typename Number>
    ALESPH_PAIR_INLINE Number
    upwind_term(const Number *va,
                const Number *vb,
                const Number *Ga,
                const Number *Gb,
                const Number *xa,
                const Number *xb,
                const Number *nv,
                const Number  s,
                const Number  cs,
                const Number  cpcs,
                Number       *f)
    {
      constexpr bool recon =
        RECONSTRUCTION != Stabilisation::Reconstruction::constant;
      constexpr bool limited =
        RECONSTRUCTION == Stabilisation::Reconstruction::linear_limited;

      const Number dv[3] = {vb[0] - va[0], vb[1] - va[1], vb[2] - va[2]};
      // S x = s (c_s x + (c_p - c_s) (n . x) n)
      Number j[3] = {dv[0], dv[1], dv[2]};
      if constexpr (recon)
        {
          const Number d[3] = {xb[0] - xa[0], xb[1] - xa[1], xb[2] - xa[2]};
          Number       R[3];
          for (unsigned int i = 0; i < 3; ++i)
            R[i] = 0.5 * ((Ga[3 * i] + Gb[3 * i]) * d[0] +
                          (Ga[3 * i + 1] + Gb[3 * i + 1]) * d[1] +
                          (Ga[3 * i + 2] + Gb[3 * i + 2]) * d[2]);
          if constexpr (limited)
            {
              // pair-wise entropy condition: (v_b - v_a) . S j >= 0
              const Number ndv = nv[0] * dv[0] + nv[1] * dv[1] + nv[2] * dv[2];
              const Number nR  = nv[0] * R[0] + nv[1] * R[1] + nv[2] * R[2];
              const Number dSd =
                cs * (dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]) +
                cpcs * ndv * ndv;
              const Number dSR =
                cs * (dv[0] * R[0] + dv[1] * R[1] + dv[2] * R[2]) +
                cpcs * ndv * nR;
              const Number one = simd::constant_like(cs, 1.);
              const Number phi = simd::select_greater(dSR, dSd, dSd / dSR, one);
              for (unsigned int i = 0; i < 3; ++i)
                j[i] -= phi * R[i];
            }
          else
            for (unsigned int i = 0; i < 3; ++i)
              j[i] -= 1. * R[i];
        }
      const Number nj   = nv[0] * j[0] + nv[1] * j[1] + nv[2] * j[2];
      Number       d_ab = simd::constant_like(cs, 0.);
      for (unsigned int i = 0; i < 3; ++i)
        {
          const Number D = s * (cs * j[i] + cpcs * nj * nv[i]);
          f[i] += D;
          d_ab += dv[i] * D;
        }
      return d_ab;
    }
  } // namespace pair_loops
} // namespace alesph
