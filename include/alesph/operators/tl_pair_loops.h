#pragma once

#include <alesph/discretisation/pair_graph.h>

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
     * Corrected velocity gradient at owned nodes, (47b) with W = 0:
     * Omega_a grad v_a = sum_b 1/2 (v_b - v_a) (x) C_ab.
     *
     * @p v: velocity of owned and ghost nodes, @p v_stride_ doubles per node
     * (or VS when non-zero; likewise GS for @p grad_stride_).
     * @p grad: 9 doubles per owned node (row-major), overwritten.
     */
    template <unsigned int VS = 0, unsigned int GS = 0>
    inline void
    velocity_gradient(const PairGraph &graph,
                      const double    *v,
                      const unsigned   v_stride_,
                      double          *grad,
                      const unsigned   grad_stride_)
    {
      // compile-time strides when given (the solver's layouts), else runtime
      const unsigned int  v_stride    = VS ? VS : v_stride_;
      const unsigned int  grad_stride = GS ? GS : grad_stride_;
      const unsigned int  n           = graph.n_owned;
      const unsigned int *col         = graph.full_col.data();
      const double       *c           = graph.full_c.data();
      const unsigned int *row         = graph.full_row_start.data();
      for (unsigned int a = 0; a < n; ++a)
        {
          const double va0 = v[v_stride * a], va1 = v[v_stride * a + 1],
                       va2 = v[v_stride * a + 2];
          double g0 = 0, g1 = 0, g2 = 0, g3 = 0, g4 = 0, g5 = 0, g6 = 0, g7 = 0,
                 g8 = 0;
          for (unsigned int k = row[a]; k < row[a + 1]; ++k)
            {
              const double *vb = v + v_stride * col[k];
              const double *ck = c + 3 * k;
              const double d0 = vb[0] - va0, d1 = vb[1] - va1, d2 = vb[2] - va2;
              g0 += d0 * ck[0];
              g1 += d0 * ck[1];
              g2 += d0 * ck[2];
              g3 += d1 * ck[0];
              g4 += d1 * ck[1];
              g5 += d1 * ck[2];
              g6 += d2 * ck[0];
              g7 += d2 * ck[1];
              g8 += d2 * ck[2];
            }
          const double s  = 0.5 / graph.volume[a];
          double      *ga = grad + grad_stride * a;
          ga[0]           = s * g0;
          ga[1]           = s * g1;
          ga[2]           = s * g2;
          ga[3]           = s * g3;
          ga[4]           = s * g4;
          ga[5]           = s * g5;
          ga[6]           = s * g6;
          ga[7]           = s * g7;
          ga[8]           = s * g8;
        }
    }

    /**
     * Internal forces T_a of (47a), (48), (54a) at owned nodes:
     * T_ab = 1/2 (P_a C_ab - P_b C_ba) + S_ab [[v]], summed into @p force
     * (3 per owned node, overwritten). Returns this rank's share of the
     * numerical dissipation rate (64), sum over pairs of (v_b - v_a) . D_ab.
     *
     * @p vp: per node v (3 doubles) at offset 0 and P (9, row-major) at
     * offset 3, stride @p vp_stride; @p grad: grad v per node (ghosts
     * included) at offset 0, stride @p grad_stride.
     */
    template <unsigned int VS = 0, unsigned int GS = 0>
    inline double
    internal_forces(const PairGraph     &graph,
                    const double        *vp,
                    const unsigned       vp_stride_,
                    const double        *grad,
                    const unsigned       grad_stride_,
                    const Stabilisation &stab,
                    double              *force)
    {
      const unsigned int vp_stride   = VS ? VS : vp_stride_;
      const unsigned int grad_stride = GS ? GS : grad_stride_;
      const unsigned int n           = graph.n_owned;
      for (unsigned int i = 0; i < 3 * n; ++i)
        force[i] = 0.;
      const unsigned int *col    = graph.col.data();
      const double       *cab_   = graph.c_ab.data();
      const double       *cba_   = graph.c_ba.data();
      const double       *chi    = graph.chi.data();
      const double       *normal = graph.normal.data();
      const double       *area   = graph.area.data();
      const double        s0     = 0.5 * stab.factor * stab.rho;
      const double        cs     = stab.c_s;
      const double        cpcs   = stab.c_p - stab.c_s;
      const bool          upwind = stab.factor > 0.;
      const bool          recon =
        stab.reconstruction != Stabilisation::Reconstruction::constant;
      const bool limited =
        stab.reconstruction == Stabilisation::Reconstruction::linear_limited;
      double dissipation = 0.;

      // The upwind term S_ab [[v]] of one pair, added to f; returns
      // (v_b - v_a) . D_ab.
      const auto upwind_term = [&](const double *va,
                                   const double *vb,
                                   const double *Ga,
                                   const double *Gb,
                                   const double *xa,
                                   const double *xb,
                                   const double *nv,
                                   const double  s,
                                   double       *f) -> double {
        const double dv[3] = {vb[0] - va[0], vb[1] - va[1], vb[2] - va[2]};
        // S x = s (c_s x + (c_p - c_s) (n . x) n)
        double j[3] = {dv[0], dv[1], dv[2]};
        if (recon)
          {
            const double d[3] = {xb[0] - xa[0], xb[1] - xa[1], xb[2] - xa[2]};
            double       R[3];
            for (unsigned int i = 0; i < 3; ++i)
              R[i] = 0.5 * ((Ga[3 * i] + Gb[3 * i]) * d[0] +
                            (Ga[3 * i + 1] + Gb[3 * i + 1]) * d[1] +
                            (Ga[3 * i + 2] + Gb[3 * i + 2]) * d[2]);
            double phi = 1.;
            if (limited)
              {
                // pair-wise entropy condition: (v_b - v_a) . S j >= 0
                const double ndv =
                  nv[0] * dv[0] + nv[1] * dv[1] + nv[2] * dv[2];
                const double nR = nv[0] * R[0] + nv[1] * R[1] + nv[2] * R[2];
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
      };

      const unsigned int *sym_row  = graph.sym_row_start.data();
      const unsigned int *sym_col  = graph.sym_col.data();
      const double       *sym_n    = graph.sym_normal.data();
      const double       *sym_area = graph.sym_area.data();
      const unsigned int *asym_row = graph.asym_row_start.data();
      const unsigned int *asym_k   = graph.asym_pair.data();

      for (unsigned int a = 0; a < n; ++a)
        {
          const double *va  = vp + vp_stride * a;
          const double *Pa  = va + 3;
          const double *Ga  = grad + grad_stride * a;
          const double *xa  = chi + 3 * a;
          double        fa0 = 0, fa1 = 0, fa2 = 0;
          // T_ab into a, -T_ab into b when b is owned (the half list)
          const auto add_pair = [&](const double *f, const unsigned int b) {
            fa0 += f[0];
            fa1 += f[1];
            fa2 += f[2];
            if (b < n)
              {
                double *fb = force + 3 * b;
                fb[0] -= f[0];
                fb[1] -= f[1];
                fb[2] -= f[2];
              }
          };
          // pairs with C_ba = -C_ab (to 1e-12 relative): C_ab = ||C|| n,
          // T_ab = 1/2 (P_a + P_b) C_ab
          for (unsigned int q = sym_row[a]; q < sym_row[a + 1]; ++q)
            {
              const unsigned int b    = sym_col[q];
              const double      *vb   = vp + vp_stride * b;
              const double      *Pb   = vb + 3;
              const double      *nv   = sym_n + 3 * q;
              const double       h    = 0.5 * sym_area[q];
              const double       c[3] = {h * nv[0], h * nv[1], h * nv[2]};
              double             f[3];
              for (unsigned int i = 0; i < 3; ++i)
                f[i] = (Pa[3 * i] + Pb[3 * i]) * c[0] +
                       (Pa[3 * i + 1] + Pb[3 * i + 1]) * c[1] +
                       (Pa[3 * i + 2] + Pb[3 * i + 2]) * c[2];
              if (upwind)
                {
                  const double d_ab = upwind_term(va,
                                                  vb,
                                                  Ga,
                                                  grad + grad_stride * b,
                                                  xa,
                                                  chi + 3 * b,
                                                  nv,
                                                  s0 * sym_area[q],
                                                  f);
                  dissipation += (b < n) ? d_ab : 0.5 * d_ab;
                }
              add_pair(f, b);
            }
          // the other pairs (next to the boundary)
          for (unsigned int q = asym_row[a]; q < asym_row[a + 1]; ++q)
            {
              const unsigned int k   = asym_k[q];
              const unsigned int b   = col[k];
              const double      *vb  = vp + vp_stride * b;
              const double      *Pb  = vb + 3;
              const double      *cab = cab_ + 3 * k;
              const double      *cba = cba_ + 3 * k;
              double             f[3];
              for (unsigned int i = 0; i < 3; ++i)
                f[i] = 0.5 * (Pa[3 * i] * cab[0] + Pa[3 * i + 1] * cab[1] +
                              Pa[3 * i + 2] * cab[2] - Pb[3 * i] * cba[0] -
                              Pb[3 * i + 1] * cba[1] - Pb[3 * i + 2] * cba[2]);
              if (upwind)
                {
                  const double d_ab = upwind_term(va,
                                                  vb,
                                                  Ga,
                                                  grad + grad_stride * b,
                                                  xa,
                                                  chi + 3 * b,
                                                  normal + 3 * k,
                                                  s0 * area[k],
                                                  f);
                  dissipation += (b < n) ? d_ab : 0.5 * d_ab;
                }
              add_pair(f, b);
            }
          force[3 * a] += fa0;
          force[3 * a + 1] += fa1;
          force[3 * a + 2] += fa2;
        }
      return dissipation;
    }
  } // namespace pair_loops
} // namespace alesph
