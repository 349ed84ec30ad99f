#pragma once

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
     * The upwind term of one pair, (54a), (65)-(66): D_ab = S_ab [[v]] with
     * S x = s (c_s x + (c_p - c_s) (n . x) n), s = 1/2 factor rho ||C||,
     * added to @p f; returns (v_b - v_a) . D_ab, the pair's share of the
     * dissipation rate (64). The jump [[v]] is that of the linearly
     * reconstructed velocities at the pair midpoint,
     * (v_b - v_a) - 1/2 (grad v_a + grad v_b)(chi_b - chi_a), limited pair
     * by pair (linear_limited) so that (v_b - v_a) . D_ab >= 0, or the plain
     * difference (constant). doc/architecture.md, "Reconstruction options".
     */
    template <Stabilisation::Reconstruction RECONSTRUCTION>
    inline double
    upwind_term(const double *va,
                const double *vb,
                const double *Ga,
                const double *Gb,
                const double *xa,
                const double *xb,
                const double *nv,
                const double  s,
                const double  cs,
                const double  cpcs,
                double       *f)
    {
      constexpr bool recon =
        RECONSTRUCTION != Stabilisation::Reconstruction::constant;
      constexpr bool limited =
        RECONSTRUCTION == Stabilisation::Reconstruction::linear_limited;

      const double dv[3] = {vb[0] - va[0], vb[1] - va[1], vb[2] - va[2]};
      // S x = s (c_s x + (c_p - c_s) (n . x) n)
      double j[3] = {dv[0], dv[1], dv[2]};
      if constexpr (recon)
        {
          const double d[3] = {xb[0] - xa[0], xb[1] - xa[1], xb[2] - xa[2]};
          double       R[3];
          for (unsigned int i = 0; i < 3; ++i)
            R[i] = 0.5 * ((Ga[3 * i] + Gb[3 * i]) * d[0] +
                          (Ga[3 * i + 1] + Gb[3 * i + 1]) * d[1] +
                          (Ga[3 * i + 2] + Gb[3 * i + 2]) * d[2]);
          double phi = 1.;
          if constexpr (limited)
            {
              // pair-wise entropy condition: (v_b - v_a) . S j >= 0
              const double ndv = nv[0] * dv[0] + nv[1] * dv[1] + nv[2] * dv[2];
              const double nR  = nv[0] * R[0] + nv[1] * R[1] + nv[2] * R[2];
              const double dSd =
                cs * (dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]) +
                cpcs * ndv * ndv;
              const double dSR =
                cs * (dv[0] * R[0] + dv[1] * R[1] + dv[2] * R[2]) +
                cpcs * ndv * nR;
              if (dSR > dSd)
                phi = dSd / dSR;
            }
          for (unsigned int i = 0; i < 3; ++i)
            j[i] -= phi * R[i];
        }
      const double nj   = nv[0] * j[0] + nv[1] * j[1] + nv[2] * j[2];
      double       d_ab = 0;
      for (unsigned int i = 0; i < 3; ++i)
        {
          const double D = s * (cs * j[i] + cpcs * nj * nv[i]);
          f[i] += D;
          d_ab += dv[i] * D;
        }
      return d_ab;
    }
  } // namespace pair_loops
} // namespace alesph
