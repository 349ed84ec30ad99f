#pragma once

#include <alesph/base/simd.h>
#include <alesph/discretisation/pair_graph.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <type_traits>

namespace alesph
{
  namespace pair_loops
  {
    /** Where one gradient of a gather goes: 3 NC values per owned node
     * (component-major, d f_c / d chi_J at 3 c + J), @p stride apart. */
    struct GradientTarget
    {
      double      *data;
      unsigned int stride;
    };

    /**
     * The corrected difference-form gradient of (47b)-(47c) and (72),
     * Omega_a grad f_a = sum_b 1/2 (f_b - f_a) (x) C_ab, gathered over the
     * full directed list (no scattered writes) for NG fields of NC
     * consecutive node values each, at @p offsets in the node vector of
     * @p stride_ doubles per node (STRIDE when non-zero: the solver's
     * layouts, known at compile time). One pass over the pairs serves all
     * NG fields: grad v (NG = 1, NC = 3), grad theta (NC = 1), and the ALE
     * stage's grad v, grad v_hat, grad W (NG = 3). Exact for linear f
     * (test `sph_graph`). A lean graph without the full list (the total
     * Lagrangian isothermal time loop) is served by gradient_half_list().
     *
     * NT scalar fields (one node value each, at @p scalar_offsets, 3
     * values per node into @p scalar_targets) may ride along in the same
     * pass: the thermal stage's grad theta with grad v (and grad v_hat,
     * grad W). Every sum is the one of a gather of its own (the same pairs
     * in the same order), so the fused pass gives the same bits.
     */
    template <unsigned int NG, unsigned int NC, unsigned int STRIDE = 0>
    inline void
    gradient_half_list(const PairGraph                      &graph,
                       const double                         *nodes,
                       const unsigned int                    stride_,
                       const std::array<unsigned int, NG>   &offsets,
                       const std::array<GradientTarget, NG> &targets);

    template <unsigned int NG,
              unsigned int NC,
              unsigned int STRIDE = 0,
              unsigned int NT     = 0>
    inline void
    gradient_gather(const PairGraph                      &graph,
                    const double                         *nodes,
                    const unsigned int                    stride_,
                    const std::array<unsigned int, NG>   &offsets,
                    const std::array<GradientTarget, NG> &targets,
                    const std::array<unsigned int, NT>   &scalar_offsets = {},
                    const std::array<GradientTarget, NT> &scalar_targets = {})
    {
      if (!graph.has_full_list())
        {
          // a lean graph (PairGraph::has_full_list()): the same sum from
          // the force loop's lists
          gradient_half_list<NG, NC, STRIDE>(
            graph, nodes, stride_, offsets, targets);
          for (unsigned int t = 0; t < NT; ++t)
            gradient_half_list<1, 1, STRIDE>(graph,
                                             nodes,
                                             stride_,
                                             {{scalar_offsets[t]}},
                                             {{scalar_targets[t]}});
          return;
        }
      const unsigned int     stride = STRIDE ? STRIDE : stride_;
      const unsigned int     n      = graph.n_owned;
      const unsigned int    *col    = graph.full_col.data();
      const double          *c      = graph.full_c.data();
      const unsigned int    *row    = graph.full_row_start.data();
      constexpr unsigned int NF     = NG * NC;
      constexpr unsigned int NV     = NF + NT;
      // The node values (NG fields of NC, then the NT scalars) in chunks of
      // simd::width lanes (lane l of chunk h: value 4 h + l, the lanes past NV
      // zero); acc[J][h] sums (f_b - f_a) C_ab[J] of the chunk's values: every
      // lane does the scalar sum's operations in the pair order (the same
      // bits).
      using simd::vdouble;
      constexpr unsigned int W  = simd::width;
      constexpr unsigned int NH = (NV + W - 1) / W;
      // the value index of each lane, relative to the node (-1: none)
      int idx[NH * W];
      for (unsigned int i = 0; i < NH * W; ++i)
        idx[i] = -1;
      for (unsigned int g = 0; g < NG; ++g)
        for (unsigned int i = 0; i < NC; ++i)
          idx[NC * g + i] = offsets[g] + i;
      for (unsigned int t = 0; t < NT; ++t)
        idx[NF + t] = scalar_offsets[t];
      // One field of NC consecutive values (the remap's 10 of (72), the
      // classical form's positions): chunk h is instead the W contiguous
      // doubles of the record from start[h] = offset + W h (the last one
      // moved back to end in the record), one load and no lane inserts,
      // and value i is lane lane_of[i] % W of chunk lane_of[i] / W; the
      // other lanes sum record values nobody reads. Each value's lane does
      // the same operations on the same numbers as in the lane-by-lane
      // chunks (the same bits). (With several fields at offsets known at
      // compile time, the ALE stage's v, v_hat, W, GCC already loads the
      // runs whole: measured, the lane-by-lane chunks are no slower there.)
      unsigned int start[NH]       = {};
      unsigned int lane_of[NH * W] = {};
      const bool   contiguous      = NG == 1 && NT == 0 && stride >= W;
      if (contiguous)
        for (unsigned int i = 0; i < NV; ++i)
          {
            const unsigned int h = i / W, o = offsets[0] + i;
            start[h]   = std::min(offsets[0] + W * h, stride - W);
            lane_of[i] = W * h + (o - start[h]);
          }
      // the row loop, once per way of loading (no branch in the pair loop)
      const auto rows = [&](auto contiguous_loads) {
        constexpr bool CONTIGUOUS = decltype(contiguous_loads)::value;
        const auto     chunks     = [&](const double *node, vdouble *out) {
          if constexpr (CONTIGUOUS)
            for (unsigned int h = 0; h < NH; ++h)
              out[h] = simd::load(node + start[h]);
          else
            for (unsigned int h = 0; h < NH; ++h)
              {
                double v[W];
                for (unsigned int l = 0; l < W; ++l)
                  v[l] = W * h + l < NV ? node[idx[W * h + l]] : 0.;
                out[h] = vdouble{v[0], v[1], v[2], v[3]};
              }
        };
        const auto lane = [&](const unsigned int i) {
          return CONTIGUOUS ? lane_of[i] : i;
        };
        for (unsigned int a = 0; a < n; ++a)
          {
            vdouble Fa[NH], acc[3][NH];
            chunks(nodes + stride * a, Fa);
            for (unsigned int j = 0; j < 3; ++j)
              for (unsigned int h = 0; h < NH; ++h)
                acc[j][h] = simd::broadcast(0.);
            for (unsigned int k = row[a]; k < row[a + 1]; ++k)
              {
                const double *nb = nodes + stride * col[k];
                const double *ck = c + 3 * std::size_t(k);
                vdouble       d[NH];
                chunks(nb, d);
                for (unsigned int h = 0; h < NH; ++h)
                  d[h] -= Fa[h];
                for (unsigned int j = 0; j < 3; ++j)
                  {
                    const vdouble cj = simd::broadcast(ck[j]);
                    for (unsigned int h = 0; h < NH; ++h)
                      acc[j][h] += d[h] * cj;
                  }
              }
            double sum[3][NH * W];
            for (unsigned int j = 0; j < 3; ++j)
              for (unsigned int h = 0; h < NH; ++h)
                simd::store(acc[j][h], sum[j] + W * h);
            const double s = 0.5 / graph.volume[a];
            for (unsigned int g = 0; g < NG; ++g)
              {
                double *out = targets[g].data + targets[g].stride * a;
                for (unsigned int i = 0; i < NC; ++i)
                  for (unsigned int j = 0; j < 3; ++j)
                    out[3 * i + j] = s * sum[j][lane(NC * g + i)];
              }
            if constexpr (NT > 0)
              for (unsigned int t = 0; t < NT; ++t)
                {
                  double *out =
                    scalar_targets[t].data + scalar_targets[t].stride * a;
                  for (unsigned int j = 0; j < 3; ++j)
                    out[j] = s * sum[j][lane(NF + t)];
                }
          }
      };
      static_assert(W == 4, "the chunks' initialiser has 4 lanes");
      if (contiguous)
        rows(std::true_type());
      else
        rows(std::false_type());
    }

    /**
     * The gradient of gradient_gather() over the half list of a lean graph
     * (no full directed list: the total Lagrangian isothermal time loop,
     * PairGraph::has_full_list()), from the force loop's lists: each
     * owned-owned pair once, written to both ends. A pair of the symmetric
     * list has C_ba = -C_ab to 1e-12 relative (PairGraph::sym_col), and its
     * C_ab is taken as C = ||C|| n; then both ends receive the same
     * 1/2 (f_b - f_a) (x) C (node b: 1/2 (f_a - f_b) (x) C_ba). A pair of
     * the asymmetric list uses its own C_ab and C_ba. An owned-ghost pair
     * writes its owned end only, as in the gather. The sums are those of the
     * gather but in another order and with C for C_ab: equal to round-off,
     * still exact for linear f (test `sph_graph`). A node's gradient is
     * complete when its own row is done (the rows of its owned neighbours
     * b < a come first), so it is scaled by 1/(2 Omega_a) there.
     */
    template <unsigned int NG, unsigned int NC, unsigned int STRIDE>
    inline void
    gradient_half_list(const PairGraph                      &graph,
                       const double                         *nodes,
                       const unsigned int                    stride_,
                       const std::array<unsigned int, NG>   &offsets,
                       const std::array<GradientTarget, NG> &targets)
    {
      const unsigned int     stride = STRIDE ? STRIDE : stride_;
      const unsigned int     n      = graph.n_owned;
      constexpr unsigned int NV     = NG * NC;
      // (a restricted graph: its rows and the nodes they write only)
      const unsigned int n_rows = graph.row_subset ? graph.rows.size() : n;
      const unsigned int n_zero = graph.row_subset ? graph.touched.size() : n;
      for (unsigned int g = 0; g < NG; ++g)
        for (unsigned int k = 0; k < n_zero; ++k)
          {
            const unsigned int a = graph.row_subset ? graph.touched[k] : k;
            for (unsigned int i = 0; i < 3 * NC; ++i)
              targets[g].data[targets[g].stride * a + i] = 0.;
          }
      const unsigned int *sym_row  = graph.sym_row_start.data();
      const unsigned int *sym_col  = graph.sym_col.data();
      const double       *sym_n    = graph.sym_normal.data();
      const double       *sym_area = graph.sym_area.data();
      const unsigned int *asym_row = graph.asym_row_start.data();
      const unsigned int *asym_col = graph.asym_col.data();
      const double       *asym_cab = graph.asym_c_ab.data();
      const double       *asym_cba = graph.asym_c_ba.data();
      if constexpr (NG == 1 && NC == 3 && simd::width == 4)
        {
          // grad v (the total Lagrangian stage): the 9 values d_i c_J of a
          // pair, at 3 i + J, as two 4-lane vectors and one scalar, so
          // that node b's update is two vector read-modify-writes and one
          // scalar one. Every value is the scalar loop's d_i c_J into the
          // same sum, equal to round-off (measured against the scalar loop:
          // the total Lagrangian elastic cases of compare_builds move by up
          // to 1.9e-13, the Taylor bar not at all; the compiler contracts
          // the multiply-adds differently).
          using simd::vdouble;
          using vindex          = long long __attribute__((vector_size(32)));
          const vindex       m0 = {0, 0, 0, 1}, m1 = {1, 1, 2, 2};
          const vindex       c0 = {0, 1, 2, 0}, c1 = {1, 2, 0, 1};
          const unsigned int off = offsets[0];
          // 4-value reads of a node's 3 values (the 4th in the record)
          const bool         overread = off + 3 < stride;
          const std::size_t  n_sym    = graph.sym_col.size();
          const std::size_t  n_asym   = graph.asym_col.size();
          double *const      out      = targets[0].data;
          const unsigned int ostride  = targets[0].stride;
          const auto         three    = [](const double *p, const bool over) {
            return over ? simd::load(p) : vdouble{p[0], p[1], p[2], 0.};
          };
          for (unsigned int r = 0; r < n_rows; ++r)
            {
              const unsigned int a  = graph.row_subset ? graph.rows[r] : r;
              const vdouble      fa = three(nodes + stride * a + off, overread);
              vdouble            s0 = simd::broadcast(0.), s1 = s0;
              double             s2 = 0.;
              // one pair: C_a, C_b as (c0, c1, c2, c0), (c1, c2, c0, c1),
              // c2; sign = -1 negates d at node b
              const auto pair = [&](const unsigned int b,
                                    const vdouble      ca0,
                                    const vdouble      ca1,
                                    const double       ca2,
                                    const vdouble      cb0,
                                    const vdouble      cb1,
                                    const double       cb2,
                                    const bool         negate) {
                const vdouble d =
                  three(nodes + stride * std::size_t(b) + off, overread) - fa;
                const vdouble d0 = __builtin_shuffle(d, m0);
                const vdouble d1 = __builtin_shuffle(d, m1);
                const double  d2 = d[2];
                s0 += d0 * ca0;
                s1 += d1 * ca1;
                s2 += d2 * ca2;
                if (b < n)
                  {
                    double *o = out + ostride * std::size_t(b);
                    if (negate)
                      {
                        simd::store(simd::load(o) + (-d0) * cb0, o);
                        simd::store(simd::load(o + 4) + (-d1) * cb1, o + 4);
                        o[8] += (-d2) * cb2;
                      }
                    else
                      {
                        simd::store(simd::load(o) + d0 * cb0, o);
                        simd::store(simd::load(o + 4) + d1 * cb1, o + 4);
                        o[8] += d2 * cb2;
                      }
                  }
              };
              // symmetric pairs: C_ab = ||C|| n at both ends
              for (unsigned int q = sym_row[a]; q < sym_row[a + 1]; ++q)
                {
                  const double *nv = sym_n + 3 * std::size_t(q);
                  const vdouble nn = three(nv, q + 1 < n_sym);
                  const double  ar = sym_area[q];
                  const vdouble c  = simd::broadcast(ar);
                  const vdouble k0 = c * __builtin_shuffle(nn, c0);
                  const vdouble k1 = c * __builtin_shuffle(nn, c1);
                  const double  k2 = ar * nv[2];
                  pair(sym_col[q], k0, k1, k2, k0, k1, k2, false);
                }
              // the others: C_ab at a, -C_ba at b
              for (unsigned int q = asym_row[a]; q < asym_row[a + 1]; ++q)
                {
                  const double *ca = asym_cab + 3 * std::size_t(q);
                  const double *cb = asym_cba + 3 * std::size_t(q);
                  const vdouble va = three(ca, q + 1 < n_asym);
                  const vdouble vb = three(cb, q + 1 < n_asym);
                  pair(asym_col[q],
                       __builtin_shuffle(va, c0),
                       __builtin_shuffle(va, c1),
                       ca[2],
                       __builtin_shuffle(vb, c0),
                       __builtin_shuffle(vb, c1),
                       cb[2],
                       true);
                }
              const double s = 0.5 / graph.volume[a];
              double      *o = out + ostride * std::size_t(a);
              simd::store(s * (simd::load(o) + s0), o);
              simd::store(s * (simd::load(o + 4) + s1), o + 4);
              o[8] = s * (o[8] + s2);
            }
          return;
        }
      // out[g] += sign * d (x) c at node b (component-major, 3 NC per field)
      const auto add_to = [&](const unsigned int b,
                              const double      *d,
                              const double      *c,
                              const double       sign) {
        for (unsigned int g = 0; g < NG; ++g)
          {
            double *out = targets[g].data + targets[g].stride * b;
            for (unsigned int i = 0; i < NC; ++i)
              {
                const double di = sign * d[NC * g + i];
                out[3 * i] += di * c[0];
                out[3 * i + 1] += di * c[1];
                out[3 * i + 2] += di * c[2];
              }
          }
      };
      for (unsigned int r = 0; r < n_rows; ++r)
        {
          const unsigned int a  = graph.row_subset ? graph.rows[r] : r;
          const double      *na = nodes + stride * a;
          double             fa[NV];
          for (unsigned int g = 0; g < NG; ++g)
            for (unsigned int i = 0; i < NC; ++i)
              fa[NC * g + i] = na[offsets[g] + i];
          double sum[3 * NV] = {};
          // one pair: d = f_b - f_a, d (x) c_a into node a's sum and
          // sign d (x) c_b into node b when b is owned
          const auto pair = [&](const unsigned int b,
                                const double      *c_a,
                                const double      *c_b,
                                const double       sign) {
            const double *nb = nodes + stride * b;
            double        d[NV];
            for (unsigned int g = 0; g < NG; ++g)
              for (unsigned int i = 0; i < NC; ++i)
                d[NC * g + i] = nb[offsets[g] + i] - fa[NC * g + i];
#pragma GCC unroll 9
            for (unsigned int i = 0; i < NV; ++i)
              {
                sum[3 * i] += d[i] * c_a[0];
                sum[3 * i + 1] += d[i] * c_a[1];
                sum[3 * i + 2] += d[i] * c_a[2];
              }
            if (b < n)
              add_to(b, d, c_b, sign);
          };
          // symmetric pairs: C_ab = ||C|| n at both ends
          for (unsigned int q = sym_row[a]; q < sym_row[a + 1]; ++q)
            {
              const double *nv   = sym_n + 3 * q;
              const double  c[3] = {sym_area[q] * nv[0],
                                    sym_area[q] * nv[1],
                                    sym_area[q] * nv[2]};
              pair(sym_col[q], c, c, 1.);
            }
          // the others: C_ab at a, -C_ba at b
          for (unsigned int q = asym_row[a]; q < asym_row[a + 1]; ++q)
            pair(asym_col[q], asym_cab + 3 * q, asym_cba + 3 * q, -1.);
          const double s = 0.5 / graph.volume[a];
          for (unsigned int g = 0; g < NG; ++g)
            {
              double *out = targets[g].data + targets[g].stride * a;
              for (unsigned int i = 0; i < 3 * NC; ++i)
                out[i] = s * (out[i] + sum[3 * NC * g + i]);
            }
        }
    }

    /** grad v of (47b) with W = 0: the velocity (3 values at offset 0,
     * node stride @p v_stride) into 9 values per node, @p grad_stride
     * apart. */
    template <unsigned int VS = 0>
    inline void
    velocity_gradient(const PairGraph   &graph,
                      const double      *v,
                      const unsigned int v_stride,
                      double            *grad,
                      const unsigned int grad_stride)
    {
      gradient_gather<1, 3, VS>(
        graph, v, v_stride, {{0u}}, {{{grad, grad_stride}}});
    }

    /** The gradient of NC consecutive node values at @p offset. */
    template <unsigned int NC>
    inline void
    component_gradient(const PairGraph   &graph,
                       const double      *nodes,
                       const unsigned int stride,
                       const unsigned int offset,
                       double            *out,
                       const unsigned int out_stride)
    {
      gradient_gather<1, NC>(
        graph, nodes, stride, {{offset}}, {{{out, out_stride}}});
    }
  } // namespace pair_loops
} // namespace alesph
