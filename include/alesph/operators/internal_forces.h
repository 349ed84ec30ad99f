#pragma once

#include <alesph/discretisation/pair_graph.h>
#include <alesph/operators/upwinding.h>

#include <cstddef>
#include <type_traits>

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
     *
     * UNIT_PSI (with UM != 0): F_Psi = I, the velocity-shifting form (19)
     * (referential_speeds<true>()).
     */
    template <Stabilisation::Reconstruction RECONSTRUCTION,
              unsigned int                  VS       = 0,
              unsigned int                  GS       = 0,
              unsigned int                  UM       = 0,
              bool                          UPWIND   = true,
              bool                          UNIT_PSI = false>
    inline double
    internal_forces_with(const PairGraph     &graph,
                         const double        *vp,
                         const unsigned       vp_stride_,
                         const double        *grad,
                         const unsigned       grad_stride_,
                         const Stabilisation &stab,
                         double              *force)
    {
      using simd::vdouble;
      constexpr unsigned int W           = simd::width;
      const unsigned int     vp_stride   = VS ? VS : vp_stride_;
      const unsigned int     grad_stride = GS ? GS : grad_stride_;
      const unsigned int     n           = graph.n_owned;
      if (graph.row_subset)
        for (const unsigned int a : graph.touched)
          force[3 * a] = force[3 * a + 1] = force[3 * a + 2] = 0.;
      else
        for (unsigned int i = 0; i < 3 * n; ++i)
          force[i] = 0.;
      const unsigned int  n_rows = graph.row_subset ? graph.rows.size() : n;
      const double *const chi    = graph.chi.data();
      const double        s0     = 0.5 * stab.factor * stab.rho;
      const double        cs     = stab.c_s;
      const double        cpcs   = stab.c_p - stab.c_s;
      double              dissipation = 0.;

      const unsigned int *const sym_row  = graph.sym_row_start.data();
      const unsigned int *const sym_col  = graph.sym_col.data();
      const double *const       sym_n    = graph.sym_normal.data();
      const double *const       sym_area = graph.sym_area.data();
      const unsigned int *const asym_row = graph.asym_row_start.data();
      const unsigned int *const asym_col = graph.asym_col.data();
      const double *const       asym_cab = graph.asym_c_ab.data();
      const double *const       asym_cba = graph.asym_c_ba.data();
      const double *const       asym_n   = graph.asym_normal.data();
      const double *const       asym_ar  = graph.asym_area.data();

      // The upwinding of one pair (or of W pairs side by side, Number =
      // vdouble), added to f: ua, ub the node data at offset UM (ALE),
      // returns (v_b - v_a) . D_ab
      const auto upwind = [&](const auto *va,
                              const auto *vb,
                              const auto *ua,
                              const auto *ub,
                              const auto *Ga,
                              const auto *Gb,
                              const auto *xa,
                              const auto *xb,
                              const auto *nv,
                              const auto  area,
                              auto       *f) {
        using Number =
          std::remove_const_t<std::remove_reference_t<decltype(area)>>;
        Number s  = s0 * area;
        Number c1 = simd::constant_like(area, cs);
        Number c2 = simd::constant_like(area, cpcs);
        if constexpr (UM != 0)
          {
            // (66) with the ALE pair averages: s = 1/2 factor rho_chi^Ave
            // ||C||, c_s^Ave and c_p^Ave - c_s^Ave
            Number rho, cp_ave, cs_ave;
            referential_speeds<UNIT_PSI>(
              ua, ub, nv, stab.c_p, stab.c_s, rho, cp_ave, cs_ave);
            s  = 0.5 * stab.factor * rho * area;
            c1 = cs_ave;
            c2 = cp_ave - cs_ave;
          }
        else
          {
            (void)ua;
            (void)ub;
          }
        return upwind_term<RECONSTRUCTION, Number>(
          va, vb, Ga, Gb, xa, xb, nv, s, c1, c2, f);
      };

      // The symmetric pairs W at a time (pass 1: T_ab and the dissipation
      // of W pairs side by side into the row's buffers, no scattered
      // writes; the lanes past the row's end repeat its last pair), then
      // the sums in the pair order of the one-pass loop (pass 2: the same
      // additions in the same order, so that the results are those of the
      // scalar loop). Rows longer than the buffers go in chunks.
      constexpr unsigned int chunk   = 64;
      const std::size_t      n_sym   = graph.sym_col.size();
      const std::size_t      n_asym  = graph.asym_col.size();
      const std::size_t      n_nodes = graph.chi.size() / 3;
      alignas(64) double     t0[chunk], t1[chunk], t2[chunk], td[chunk];
      // node a's data, and the neighbours' (v, P, the ALE data), gathered
      constexpr unsigned int NA = UM != 0 ? 22 : 12;
      const auto load_node = [&](const double *v, const double *u, auto *out) {
        for (unsigned int i = 0; i < 12; ++i)
          out[i] = v[i];
        if constexpr (UM != 0)
          for (unsigned int i = 0; i < 10; ++i)
            out[12 + i] = u[i];
        else
          (void)u;
      };

      for (unsigned int r = 0; r < n_rows; ++r)
        {
          const unsigned int a   = graph.row_subset ? graph.rows[r] : r;
          const double      *va  = vp + vp_stride * a;
          const double      *Ga  = grad + grad_stride * a;
          const double      *xa  = chi + 3 * a;
          double             fa0 = 0, fa1 = 0, fa2 = 0;
          // T_ab into a, -T_ab into b when b is owned (the half list)
          const auto add_pair = [&](const double       f0,
                                    const double       f1,
                                    const double       f2,
                                    const unsigned int b) {
            fa0 += f0;
            fa1 += f1;
            fa2 += f2;
            if (b < n)
              {
                double *fb = force + 3 * b;
                fb[0] -= f0;
                fb[1] -= f1;
                fb[2] -= f2;
              }
          };
          // W pairs of one list side by side (pass 1), then their sums in
          // the pair order (pass 2). ASYM = false: the pairs with
          // C_ba = -C_ab (to 1e-12 relative), C_ab = ||C|| n,
          // T_ab = 1/2 (P_a + P_b) C_ab; ASYM = true: the others (next to
          // the boundary), T_ab = 1/2 (P_a C_ab - P_b C_ba) with their own
          // C_ab, C_ba. Every lane does the pair-by-pair loop's operations
          // in its order, and pass 2 adds in the pair order (the same bits
          // as one pair at a time).
          // node a's data in every lane, for both lists
          vdouble na_v[NA], Ga_v[9], xa_v[3];
          {
            double na_s[NA];
            load_node(va, va + UM, na_s);
            for (unsigned int i = 0; i < NA; ++i)
              na_v[i] = simd::broadcast(na_s[i]);
            for (unsigned int i = 0; i < 9; ++i)
              Ga_v[i] = simd::broadcast(UPWIND ? Ga[i] : 0.);
            for (unsigned int i = 0; i < 3; ++i)
              xa_v[i] = simd::broadcast(xa[i]);
          }
          const auto pairs = [&](auto asym_tag) {
            constexpr bool      ASYM   = decltype(asym_tag)::value;
            const unsigned int *l_row  = ASYM ? asym_row : sym_row;
            const unsigned int *l_col  = ASYM ? asym_col : sym_col;
            const double       *l_n    = ASYM ? asym_n : sym_n;
            const double       *l_area = ASYM ? asym_ar : sym_area;
            const std::size_t   l_size = ASYM ? n_asym : n_sym;
            const unsigned int  q_end  = l_row[a + 1];
            if (!(l_row[a] < q_end))
              return;
            for (unsigned int q0 = l_row[a]; q0 < q_end; q0 += chunk)
              {
                const unsigned int m = q_end - q0 < chunk ? q_end - q0 : chunk;
                for (unsigned int k = 0; k < m; k += W)
                  {
                    const double *pb[W], *pu[W], *pg[W], *px[W], *pn[W];
                    const double *pab[W], *pba[W];
                    double        area[W];
                    std::size_t   b_max = 0;
                    for (unsigned int l = 0; l < W; ++l)
                      {
                        const unsigned int q = q0 + (k + l < m ? k + l : m - 1);
                        const std::size_t  b = l_col[q];
                        pb[l]                = vp + vp_stride * b;
                        pu[l]                = pb[l] + UM;
                        pg[l]                = grad + grad_stride * b;
                        px[l]                = chi + 3 * b;
                        pn[l]                = l_n + 3 * std::size_t(q);
                        if constexpr (ASYM)
                          {
                            pab[l] = asym_cab + 3 * std::size_t(q);
                            pba[l] = asym_cba + 3 * std::size_t(q);
                          }
                        area[l] = l_area[q];
                        b_max   = b > b_max ? b : b_max;
                      }
                    vdouble nb_v[NA], nv[3];
                    simd::gather_transpose<12>(pb, nb_v);
                    if constexpr (UM != 0)
                      simd::gather_transpose<10>(pu, nb_v + 12);
                    // (the 4-value reads of the last pair or node would
                    // pass the end of the arrays)
                    const bool last = !(q0 + m < l_size);
                    if (!last)
                      simd::gather3_overread(pn, nv);
                    else
                      simd::gather<3>(pn, nv);
                    const vdouble  ar   = simd::load(area);
                    const vdouble *Pa_v = na_v + 3, *Pb_v = nb_v + 3;
                    vdouble        f[3];
                    if constexpr (ASYM)
                      {
                        vdouble cab[3], cba[3];
                        if (!last)
                          {
                            simd::gather3_overread(pab, cab);
                            simd::gather3_overread(pba, cba);
                          }
                        else
                          {
                            simd::gather<3>(pab, cab);
                            simd::gather<3>(pba, cba);
                          }
                        for (unsigned int i = 0; i < 3; ++i)
                          f[i] =
                            0.5 *
                            (Pa_v[3 * i] * cab[0] + Pa_v[3 * i + 1] * cab[1] +
                             Pa_v[3 * i + 2] * cab[2] - Pb_v[3 * i] * cba[0] -
                             Pb_v[3 * i + 1] * cba[1] -
                             Pb_v[3 * i + 2] * cba[2]);
                      }
                    else
                      {
                        (void)pab;
                        (void)pba;
                        const vdouble h    = 0.5 * ar;
                        const vdouble c[3] = {h * nv[0], h * nv[1], h * nv[2]};
                        for (unsigned int i = 0; i < 3; ++i)
                          f[i] = (Pa_v[3 * i] + Pb_v[3 * i]) * c[0] +
                                 (Pa_v[3 * i + 1] + Pb_v[3 * i + 1]) * c[1] +
                                 (Pa_v[3 * i + 2] + Pb_v[3 * i + 2]) * c[2];
                      }
                    vdouble d_ab = simd::broadcast(0.);
                    if constexpr (UPWIND)
                      {
                        vdouble Gb_v[9], xb_v[3];
                        simd::gather_transpose<9>(pg, Gb_v);
                        if (b_max + 1 < n_nodes)
                          simd::gather3_overread(px, xb_v);
                        else
                          simd::gather<3>(px, xb_v);
                        d_ab = upwind(na_v,
                                      nb_v,
                                      na_v + 12,
                                      nb_v + 12,
                                      Ga_v,
                                      Gb_v,
                                      xa_v,
                                      xb_v,
                                      nv,
                                      ar,
                                      f);
                      }
                    simd::store(f[0], t0 + k);
                    simd::store(f[1], t1 + k);
                    simd::store(f[2], t2 + k);
                    simd::store(d_ab, td + k);
                  }
                for (unsigned int k = 0; k < m; ++k)
                  {
                    const unsigned int b = l_col[q0 + k];
                    if constexpr (UPWIND)
                      dissipation += (b < n) ? td[k] : 0.5 * td[k];
                    add_pair(t0[k], t1[k], t2[k], b);
                  }
              }
          };
          pairs(std::false_type());
          pairs(std::true_type());
          force[3 * a] += fa0;
          force[3 * a + 1] += fa1;
          force[3 * a + 2] += fa2;
        }
      return dissipation;
    }
    /** internal_forces_with() for the reconstruction of @p stab (one
     * dispatch per loop); UNIT_PSI: the velocity-shifting form's
     * referential speeds (referential_speeds()). */
    template <unsigned int VS       = 0,
              unsigned int GS       = 0,
              unsigned int UM       = 0,
              bool         UNIT_PSI = false>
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
      if (!(stab.factor > 0.)) // no upwinding: (48) alone, no dissipation
        return internal_forces_with<R::constant, VS, GS, UM, false, UNIT_PSI>(
          graph, vp, vp_stride, grad, grad_stride, stab, force);
      switch (stab.reconstruction)
        {
          case R::linear:
            return internal_forces_with<R::linear, VS, GS, UM, true, UNIT_PSI>(
              graph, vp, vp_stride, grad, grad_stride, stab, force);
          case R::linear_limited:
            return internal_forces_with<R::linear_limited,
                                        VS,
                                        GS,
                                        UM,
                                        true,
                                        UNIT_PSI>(
              graph, vp, vp_stride, grad, grad_stride, stab, force);
          default:
            return internal_forces_with<R::constant,
                                        VS,
                                        GS,
                                        UM,
                                        true,
                                        UNIT_PSI>(
              graph, vp, vp_stride, grad, grad_stride, stab, force);
        }
    }
  } // namespace pair_loops
} // namespace alesph
