#pragma once

#include <alesph/base/simd.h>
#include <alesph/discretisation/pair_graph.h>
#include <alesph/state/field_layout.h>

#include <cmath>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace alesph
{
  /**
   * The constants of the material force (50), (54b), (67)-(68) of the solved
   * ALE motion (41).
   */
  struct MaterialMotionCoefficients
  {
    /** gamma E of the spring term of (50) [Pa]. */
    double spring = 0;
    /** Wave speeds of the upwinding (68) [m/s]. */
    double c_p = 0;
    double c_s = 0;
    /** The stabilisation factor (as for (66)). */
    double factor = 1;
    /** The spring's stretch: the pair's own, |X_b - X_a| / |chi_b -
     * chi_a| along N_ab = (X_b - X_a) / |X_b - X_a| (true), or the nodes'
     * lambda_Psi along the referential direction (false). */
    bool pair_spring = false;
  };

  namespace pair_loops
  {
    /**
     * The per-pair constants of material_forces(), in the half list's CSR
     * order (PairGraph::col): the referential pair direction
     * N_ab = (chi_b - chi_a) / |chi_b - chi_a| and 1 / |chi_b - chi_a|,
     * 4 per pair. The referential positions never change (DESIGN §1), so
     * the square root and the division of each pair are done once at the
     * set-up, with the expressions the loop used per pair before (the same
     * bits).
     */
    struct MaterialPairGeometry
    {
      std::vector<double> direction;

      void
      reinit(const PairGraph &graph)
      {
        const double *chi = graph.chi.data();
        direction.assign(4 * graph.n_pairs(), 0.);
        for (unsigned int a = 0; a < graph.n_owned; ++a)
          for (unsigned int k = graph.row_start[a]; k < graph.row_start[a + 1];
               ++k)
            {
              const double *xa  = chi + 3 * a;
              const double *xb  = chi + 3 * std::size_t(graph.col[k]);
              double       N[3] = {xb[0] - xa[0], xb[1] - xa[1], xb[2] - xa[2]};
              const double inv_d =
                1. / std::sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
              for (unsigned int i = 0; i < 3; ++i)
                direction[4 * std::size_t(k) + i] = N[i] * inv_d;
              direction[4 * std::size_t(k) + 3] = inv_d;
            }
      }

      /** Whether reinit() was called for (a graph with the pairs of)
       * @p graph. */
      bool
      matches(const PairGraph &graph) const
      {
        return direction.size() == 4 * graph.n_pairs();
      }
    };

    namespace internal
    {
      /** How the spring term of (50) is formed (material_forces()). */
      enum class MaterialSpring
      {
        /** gamma = 0: no spring term (it would add 0 to each force). */
        none,
        /** the nodes' ln(lambda_Psi) / lambda_Psi, pair-averaged */
        node,
        /** the pair's own stretch and material direction */
        pair
      };

      /**
       * T_W^ab of one pair (Number = double) or of simd::width pairs side
       * by side (Number = simd::vdouble), into @p f; returns
       * (W_b - W_a) . D_W^ab. The arithmetic of every lane is the scalar
       * one in the scalar order. @p ma, @p mb: the MaterialLayout records
       * (the position only with SPRING = pair); @p nd: N_ab and
       * 1 / |chi_b - chi_a| (MaterialPairGeometry).
       */
      template <MaterialSpring SPRING, typename Number>
      ALESPH_PAIR_INLINE Number
      material_pair(const Number *ma,
                    const Number *mb,
                    const Number *Wa,
                    const Number *Wb,
                    const Number *cab,
                    const Number *cba,
                    const Number *nd,
                    const Number  area,
                    const double  half_gE,
                    const double  s0,
                    const double  cs,
                    const double  cpcs,
                    Number       *f)
      {
        using M          = MaterialLayout;
        const Number *Pa = ma + M::stress;
        const Number *Pb = mb + M::stress;
        for (unsigned int i = 0; i < 3; ++i)
          f[i] = 0.5 * (Pa[3 * i] * cab[0] + Pa[3 * i + 1] * cab[1] +
                        Pa[3 * i + 2] * cab[2] - Pb[3 * i] * cba[0] -
                        Pb[3 * i + 1] * cba[1] - Pb[3 * i + 2] * cba[2]);
        const Number *N = nd;
        // spring: gamma E (||C|| / 2) (ln lambda / lambda)^Ave N
        Number spring = simd::constant_like(area, 0.);
        Number Ns[3]  = {N[0], N[1], N[2]};
        if constexpr (SPRING == MaterialSpring::node)
          spring = half_gE * area * 0.5 * (ma[M::spring] + mb[M::spring]);
        if constexpr (SPRING == MaterialSpring::pair)
          {
            // the pair's stretch and material direction
            const Number *Xa   = ma + M::position;
            const Number *Xb   = mb + M::position;
            Number        d[3] = {Xb[0] - Xa[0], Xb[1] - Xa[1], Xb[2] - Xa[2]};
            const Number  l =
              simd::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            const Number lambda = l * nd[3];
            spring              = half_gE * area * simd::log(lambda) / lambda;
            for (unsigned int i = 0; i < 3; ++i)
              Ns[i] = d[i] / l;
          }
        // upwinding (67)-(68) on W_b - W_a
        const Number s     = s0 * (ma[M::density] + mb[M::density]) * area;
        const Number dW[3] = {Wb[0] - Wa[0], Wb[1] - Wa[1], Wb[2] - Wa[2]};
        const Number ndW   = N[0] * dW[0] + N[1] * dW[1] + N[2] * dW[2];
        Number       d_ab  = simd::constant_like(area, 0.);
        for (unsigned int i = 0; i < 3; ++i)
          {
            const Number D = s * (cs * dW[i] + cpcs * ndW * N[i]);
            if constexpr (SPRING == MaterialSpring::none)
              f[i] += D;
            else
              f[i] += spring * Ns[i] + D;
            d_ab += dW[i] * D;
          }
        return d_ab;
      }
    } // namespace internal

    /**
     * Material forces T_W^a of (47f) at owned nodes, (50) with the
     * stabilisation of (54b), (67)-(68):
     *
     *   T_W^ab = 1/2 (P_hat_W^a C_ab - P_hat_W^b C_ba)
     *            + gamma E A_ab (ln lambda / lambda)^Ave N_ab
     *            + S_W^ab (W_b - W_a),
     *   S_W^ab = 1/2 rho_chi^Ave ||C|| [c_p N (x) N + c_s (I - N (x) N)],
     *
     * with N_ab = (chi_b - chi_a) / |chi_b - chi_a| the referential pair
     * direction and ||C|| the norm of the symmetric pair vector
     * C = (C_ab - C_ba) / 2 (as in (66)).
     *
     * The spring term, derived as the paper's text says (its (50) prints
     * the result only): with a skew-symmetric pair vector C_ab = -C_ba =
     * ||C|| N and the dominant stretch of F_Psi along N (F_Psi N ~ lambda N),
     * the pair divergence 1/2 (P^a C_ab - P^b C_ba) of the spring stress
     * P_spr = gamma E ln(lambda) / (2 lambda^2) F_Psi of (45) is
     * gamma E (||C|| / 2) (ln(lambda) / lambda)^Ave N_ab, so A_ab = ||C||/2
     * and the factor is the pair average of the two nodes'
     * ln(lambda_Psi) / lambda_Psi, lambda_Psi^2 = F_Psi : F_Psi / 3 (43). A
     * compressed pair (lambda < 1) pushes its nodes apart.
     *
     * With @p coefficients.pair_spring the stretch is the pair's own,
     * lambda_ab = |X_b - X_a| / |chi_b - chi_a| of the nodes' material
     * points X = Psi (MaterialLayout::position), and the direction the
     * material N_ab = (X_b - X_a) / |X_b - X_a| of (50): the force of the
     * pair energy (d/4) E (ln lambda_ab)^2, a spring between the two nodes
     * that, unlike the nodes' mean stretch, resists the folding of the
     * material map in one direction (ln(lambda) / lambda -> -inf as
     * lambda_ab -> 0). It equals the node form where F_Psi is a uniform
     * isotropic stretch.
     *
     * The upwinding acts on the plain difference W_b - W_a as (67) prints
     * it (no reconstruction: the material motion is a smoothing, and its
     * first-order dissipation is what keeps it smooth).
     *
     * @p geometry: N_ab and 1 / |chi_b - chi_a| of every pair
     * (MaterialPairGeometry::reinit() of @p graph); @p material:
     * MaterialLayout per node (ghosts included); @p nodes: the node vector
     * with W at offset @p w_offset, stride @p node_stride. Writes @p force
     * (3 per owned node, overwritten). Returns this rank's share of the
     * dissipation of the material motion, sum over pairs of
     * (W_b - W_a) . D_W^ab >= 0.
     *
     * The pairs of a row go simd::width at a time (pass 1: T_W^ab and the
     * dissipation of the pairs side by side into the row's buffers, the
     * lanes past the row's end repeating its last pair), then the sums in
     * the pair order (pass 2), so that the results are those of the pair
     * by pair loop.
     *
     * With @p rate_J_psi (FLUX = true) the same pass also sums the J_Psi
     * flux of (47d), 1/2 (g_a . C_ab - g_b . C_ba) with g = H_Psi^T W at
     * offset @p g_offset of @p nodes, into @p rate_J_psi (owned nodes,
     * overwritten): the isothermal ALE part of transport_fluxes(), which
     * walks the same half list in the same order, with its arithmetic
     * (the same bits), so that the solved motion's stage reads the pairs
     * once for both.
     */
    template <internal::MaterialSpring SPRING, bool FLUX = false>
    inline double
    material_forces_with(const PairGraph                  &graph,
                         const MaterialPairGeometry       &geometry,
                         const double                     *material,
                         const double                     *nodes,
                         const unsigned int                node_stride,
                         const unsigned int                w_offset,
                         const MaterialMotionCoefficients &coefficients,
                         double                           *force,
                         const unsigned int                g_offset   = 0,
                         double                           *rate_J_psi = nullptr)
    {
      using M = MaterialLayout;
      using simd::vdouble;
      constexpr unsigned int W = simd::width;
      const unsigned int     n = graph.n_owned;
      // (a restricted graph, time/multirate.h: its rows and the nodes they
      // write only)
      const unsigned int n_rows = graph.row_subset ? graph.rows.size() : n;
      if (graph.row_subset)
        for (const unsigned int a : graph.touched)
          {
            force[3 * a] = force[3 * a + 1] = force[3 * a + 2] = 0.;
            if constexpr (FLUX)
              rate_J_psi[a] = 0.;
          }
      else
        {
          for (unsigned int i = 0; i < 3 * n; ++i)
            force[i] = 0.;
          if constexpr (FLUX)
            for (unsigned int a = 0; a < n; ++a)
              rate_J_psi[a] = 0.;
        }
      if constexpr (!FLUX)
        (void)rate_J_psi;
      // g_b[3] may be read (as W_b[3]) when it lies in b's record
      const bool                g_overread = g_offset + 3 < node_stride;
      const double *const       dir        = geometry.direction.data();
      const double *const       c_ab       = graph.c_ab.data();
      const double *const       c_ba       = graph.c_ba.data();
      const double *const       area       = graph.area.data();
      const unsigned int *const row        = graph.row_start.data();
      const unsigned int *const col        = graph.col.data();
      const std::size_t         n_pairs    = graph.n_pairs();
      const double              half_gE    = 0.5 * coefficients.spring;
      const double              s0 = 0.5 * 0.5 * coefficients.factor; // rho^Ave
      const double              cs = coefficients.c_s;
      const double              cpcs = coefficients.c_p - coefficients.c_s;
      // W_b[3] may be read (a 4 x 4 transpose) when it lies in b's record
      const bool w_overread  = w_offset + 3 < node_stride;
      double     dissipation = 0.;
      // the MaterialLayout values a pair reads: P, spring, density (and the
      // position with the pair spring); 12 is whole 4 x 4 transposes
      constexpr unsigned int NM =
        SPRING == internal::MaterialSpring::pair ? M::size : M::position + 1;
      static_assert(NM <= M::size, "reads stay in the node's record");

      constexpr unsigned int chunk = 64;
      alignas(64) double     t0[chunk], t1[chunk], t2[chunk], td[chunk];
      alignas(64) double     tj[FLUX ? chunk : 1];
      for (unsigned int r = 0; r < n_rows; ++r)
        {
          const unsigned int a  = graph.row_subset ? graph.rows[r] : r;
          const double      *ma = material + M::size * a;
          const double *Wa = nodes + node_stride * std::size_t(a) + w_offset;
          const double *ga = nodes + node_stride * std::size_t(a) + g_offset;
          vdouble       ma_v[M::size], Wa_v[3], ga_v[3];
          for (unsigned int i = 0; i < M::size; ++i)
            ma_v[i] = simd::broadcast(ma[i]);
          for (unsigned int i = 0; i < 3; ++i)
            Wa_v[i] = simd::broadcast(Wa[i]);
          for (unsigned int i = 0; i < 3; ++i)
            ga_v[i] = simd::broadcast(FLUX ? ga[i] : 0.);
          const unsigned int k_end = row[a + 1];
          for (unsigned int k0 = row[a]; k0 < k_end; k0 += chunk)
            {
              const unsigned int m = k_end - k0 < chunk ? k_end - k0 : chunk;
              // W pairs from j: FULL, all in the row (k0 + j + l, the
              // per-pair data at consecutive k: fixed offsets from one
              // base), or the row's last ones (the lanes past its end
              // repeating its last pair)
              const auto group = [&](const unsigned int j, auto full_tag) {
                constexpr bool FULL = decltype(full_tag)::value;
                const double  *pm[W], *pw[W], *pab[W], *pba[W], *pd[W];
                const double  *pg[W];
                double         ar[W];
                for (unsigned int l = 0; l < W; ++l)
                  {
                    const std::size_t k =
                      k0 + (FULL || j + l < m ? j + l : m - 1);
                    const std::size_t b = col[k];
                    pm[l]               = material + M::size * b;
                    pw[l]               = nodes + node_stride * b + w_offset;
                    pg[l]               = nodes + node_stride * b + g_offset;
                    pab[l]              = c_ab + 3 * k;
                    pba[l]              = c_ba + 3 * k;
                    pd[l]               = dir + 4 * k;
                    ar[l]               = area[k];
                  }
                vdouble mb_v[M::size], Wb_v[3], cab_v[3], cba_v[3], nd_v[4];
                simd::gather_transpose<NM>(pm, mb_v);
                if (w_overread)
                  simd::gather3_overread(pw, Wb_v);
                else
                  simd::gather<3>(pw, Wb_v);
                // (the 4-value reads of the last pair would pass the end
                // of the arrays)
                if (k0 + m < n_pairs)
                  {
                    simd::gather3_overread(pab, cab_v);
                    simd::gather3_overread(pba, cba_v);
                  }
                else
                  {
                    simd::gather<3>(pab, cab_v);
                    simd::gather<3>(pba, cba_v);
                  }
                simd::gather_transpose<4>(pd, nd_v);
                vdouble       f[3];
                const vdouble d_ab =
                  internal::material_pair<SPRING>(ma_v,
                                                  mb_v,
                                                  Wa_v,
                                                  Wb_v,
                                                  cab_v,
                                                  cba_v,
                                                  nd_v,
                                                  FULL ?
                                                    simd::load(area + k0 + j) :
                                                    simd::load(ar),
                                                  half_gE,
                                                  s0,
                                                  cs,
                                                  cpcs,
                                                  f);
                simd::store(f[0], t0 + j);
                simd::store(f[1], t1 + j);
                simd::store(f[2], t2 + j);
                simd::store(d_ab, td + j);
                if constexpr (FLUX)
                  {
                    // (47d): transport_fluxes()'s fa, fb and fj
                    vdouble gb_v[3];
                    if (g_overread)
                      simd::gather3_overread(pg, gb_v);
                    else
                      simd::gather<3>(pg, gb_v);
                    const vdouble fa = ga_v[0] * cab_v[0] + ga_v[1] * cab_v[1] +
                                       ga_v[2] * cab_v[2];
                    const vdouble fb = gb_v[0] * cba_v[0] + gb_v[1] * cba_v[1] +
                                       gb_v[2] * cba_v[2];
                    simd::store(0.5 * (fa - fb), tj + j);
                  }
              };
              unsigned int j = 0;
              for (; j + W <= m; j += W)
                group(j, std::true_type());
              if (j < m)
                group(j, std::false_type());
              // node a's sum in registers (b != a: no aliasing), the
              // same additions in the same order as into force[3 a]
              double *const fa  = force + 3 * std::size_t(a);
              double        fa0 = fa[0], fa1 = fa[1], fa2 = fa[2];
              double        dJa = FLUX ? rate_J_psi[a] : 0.;
              for (unsigned int j = 0; j < m; ++j)
                {
                  const unsigned int b = col[k0 + j];
                  dissipation += (b < n) ? td[j] : 0.5 * td[j];
                  fa0 += t0[j];
                  fa1 += t1[j];
                  fa2 += t2[j];
                  if constexpr (FLUX)
                    dJa += tj[j];
                  if (b < n)
                    {
                      double *fb = force + 3 * std::size_t(b);
                      fb[0] -= t0[j];
                      fb[1] -= t1[j];
                      fb[2] -= t2[j];
                      if constexpr (FLUX)
                        rate_J_psi[b] -= tj[j];
                    }
                }
              fa[0] = fa0;
              fa[1] = fa1;
              fa[2] = fa2;
              if constexpr (FLUX)
                rate_J_psi[a] = dJa;
            }
        }
      return dissipation;
    }

    /** material_forces_with() for the spring of @p coefficients (one
     * dispatch per loop); with @p rate_J_psi also the J_Psi flux of (47d)
     * (g = H_Psi^T W at @p g_offset), in the same pass. */
    inline double
    material_forces(const PairGraph                  &graph,
                    const MaterialPairGeometry       &geometry,
                    const double                     *material,
                    const double                     *nodes,
                    const unsigned int                node_stride,
                    const unsigned int                w_offset,
                    const MaterialMotionCoefficients &coefficients,
                    double                           *force,
                    const unsigned int                g_offset   = 0,
                    double                           *rate_J_psi = nullptr)
    {
      Assert(geometry.matches(graph),
             dealii::ExcMessage("MaterialPairGeometry::reinit() not called "
                                "for this pair graph"));
      using S        = internal::MaterialSpring;
      const auto run = [&](auto spring) {
        constexpr S s = decltype(spring)::value;
        return rate_J_psi ? material_forces_with<s, true>(graph,
                                                          geometry,
                                                          material,
                                                          nodes,
                                                          node_stride,
                                                          w_offset,
                                                          coefficients,
                                                          force,
                                                          g_offset,
                                                          rate_J_psi) :
                            material_forces_with<s, false>(graph,
                                                           geometry,
                                                           material,
                                                           nodes,
                                                           node_stride,
                                                           w_offset,
                                                           coefficients,
                                                           force);
      };
      if (coefficients.spring == 0.)
        return run(std::integral_constant<S, S::none>());
      return coefficients.pair_spring ?
               run(std::integral_constant<S, S::pair>()) :
               run(std::integral_constant<S, S::node>());
    }
  } // namespace pair_loops
} // namespace alesph
