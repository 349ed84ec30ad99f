#pragma once

#include <alesph/discretisation/pair_graph.h>
#include <alesph/operators/upwinding.h>

namespace alesph
{
  namespace pair_loops
  {
    /**
     * Internal forces T_a of (47a), (48), (54a) at owned nodes:
     * T_ab = 1/2 (P_a C_ab - P_b C_ba) + S_ab [[v]], summed into @p force
     * (3 per owned node, overwritten). Returns this rank's share of the
     * numerical dissipation rate (64), sum over pairs of (v_b - v_a) . D_ab.
     *
     * @p vp: per node v (3 doubles) at offset 0 and P (9, row-major) at
     * offset 3, stride @p vp_stride; @p grad: grad v per node (ghosts
     * included) at offset 0, stride @p grad_stride.
     *
     * S_ab of (66): with @p UM = 0 (total Lagrangian) rho, c_p, c_s of
     * @p stab for every pair; otherwise (ALE) the pair averages of
     * rho_chi = J_Psi rho_X and of the referential speeds (18) of each node,
     * from the node data at offset @p UM of @p vp (referential_speeds()).
     *
     * UPWIND = false: (48) alone, T_ab = 1/2 (P_a C_ab - P_b C_ba), the
     * classical form's force (doc/ctlf.md); @p grad and @p stab are not
     * read (null and anything), and the dissipation returned is 0.
     */
    template <Stabilisation::Reconstruction RECONSTRUCTION,
              unsigned int                  VS     = 0,
              unsigned int                  GS     = 0,
              unsigned int                  UM     = 0,
              bool                          UPWIND = true>
    inline double
    internal_forces_with(const PairGraph     &graph,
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
      const double       *chi         = graph.chi.data();
      const double        s0          = 0.5 * stab.factor * stab.rho;
      const double        cs          = stab.c_s;
      const double        cpcs        = stab.c_p - stab.c_s;
      const bool          upwind      = stab.factor > 0.;
      double              dissipation = 0.;
      // (66) with the ALE pair averages: s = 1/2 factor rho_chi^Ave ||C||,
      // c_s^Ave and c_p^Ave - c_s^Ave
      [[maybe_unused]] const auto local_speeds = [&](const double *va,
                                                     const double *vb,
                                                     const double *nv,
                                                     const double  area,
                                                     double       &s,
                                                     double       &c1,
                                                     double       &c2) {
        double rho, cp_ave, cs_ave;
        referential_speeds(
          va + UM, vb + UM, nv, stab.c_p, stab.c_s, rho, cp_ave, cs_ave);
        s  = 0.5 * stab.factor * rho * area;
        c1 = cs_ave;
        c2 = cp_ave - cs_ave;
      };

      const unsigned int *sym_row  = graph.sym_row_start.data();
      const unsigned int *sym_col  = graph.sym_col.data();
      const double       *sym_n    = graph.sym_normal.data();
      const double       *sym_area = graph.sym_area.data();
      const unsigned int *asym_row = graph.asym_row_start.data();
      const unsigned int *asym_col = graph.asym_col.data();
      const double       *asym_cab = graph.asym_c_ab.data();
      const double       *asym_cba = graph.asym_c_ba.data();
      const double       *asym_n   = graph.asym_normal.data();
      const double       *asym_ar  = graph.asym_area.data();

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
              if constexpr (UPWIND)
              if (upwind)
                {
                  double s = s0 * sym_area[q], c1 = cs, c2 = cpcs;
                  if constexpr (UM != 0)
                    local_speeds(va, vb, nv, sym_area[q], s, c1, c2);
                  const double d_ab =
                    upwind_term<RECONSTRUCTION>(va,
                                                vb,
                                                Ga,
                                                grad + grad_stride * b,
                                                xa,
                                                chi + 3 * b,
                                                nv,
                                                s,
                                                c1,
                                                c2,
                                                f);
                  dissipation += (b < n) ? d_ab : 0.5 * d_ab;
                }
              add_pair(f, b);
            }
          // the other pairs (next to the boundary)
          for (unsigned int q = asym_row[a]; q < asym_row[a + 1]; ++q)
            {
              const unsigned int b   = asym_col[q];
              const double      *vb  = vp + vp_stride * b;
              const double      *Pb  = vb + 3;
              const double      *cab = asym_cab + 3 * q;
              const double      *cba = asym_cba + 3 * q;
              double             f[3];
              for (unsigned int i = 0; i < 3; ++i)
                f[i] = 0.5 * (Pa[3 * i] * cab[0] + Pa[3 * i + 1] * cab[1] +
                              Pa[3 * i + 2] * cab[2] - Pb[3 * i] * cba[0] -
                              Pb[3 * i + 1] * cba[1] - Pb[3 * i + 2] * cba[2]);
              if constexpr (UPWIND)
              if (upwind)
                {
                  double s = s0 * asym_ar[q], c1 = cs, c2 = cpcs;
                  if constexpr (UM != 0)
                    local_speeds(
                      va, vb, asym_n + 3 * q, asym_ar[q], s, c1, c2);
                  const double d_ab =
                    upwind_term<RECONSTRUCTION>(va,
                                                vb,
                                                Ga,
                                                grad + grad_stride * b,
                                                xa,
                                                chi + 3 * b,
                                                asym_n + 3 * q,
                                                s,
                                                c1,
                                                c2,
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
    /** internal_forces_with() for the reconstruction of @p stab (one
     * dispatch per loop). */
    template <unsigned int VS = 0, unsigned int GS = 0, unsigned int UM = 0>
    inline double
    internal_forces(const PairGraph     &graph,
                    const double        *vp,
                    const unsigned       vp_stride,
                    const double        *grad,
                    const unsigned       grad_stride,
                    const Stabilisation &stab,
                    double              *force)
    {
      using R = Stabilisation::Reconstruction;
      switch (stab.reconstruction)
        {
          case R::linear:
            return internal_forces_with<R::linear, VS, GS, UM>(
              graph, vp, vp_stride, grad, grad_stride, stab, force);
          case R::linear_limited:
            return internal_forces_with<R::linear_limited, VS, GS, UM>(
              graph, vp, vp_stride, grad, grad_stride, stab, force);
          default:
            return internal_forces_with<R::constant, VS, GS, UM>(
              graph, vp, vp_stride, grad, grad_stride, stab, force);
        }
    }
  } // namespace pair_loops
} // namespace alesph
