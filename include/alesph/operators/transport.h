#pragma once

#include <alesph/discretisation/pair_graph.h>
#include <alesph/state/field_layout.h>

namespace alesph
{
  namespace pair_loops
  {
    /**
     * Transport and heat terms over the half list, added to @p dJ and
     * @p deta (owned nodes; zeroed here):
     *
     * - ALE: the J_Psi flux of (47d), 1/2 (g_a . C_ab - g_b . C_ba) with
     *   g = H_Psi^T W at offset @p g_off;
     * - ALE and THERMAL: the convective entropy flux of (47e),
     *   1/2 (eta_a g_a . C_ab - eta_b g_b . C_ba), with eta the entropy per
     *   unit *material* volume eta_X at @p eta_off: this is the flux
     *   eta_X H_Psi^T W of (9e), (14) (the extracted (47e) prints eta_chi
     *   there, which would not convect a uniform eta_X uniformly);
     * - THERMAL: conduction, -1/(2 theta_a) (Q_a . C_ab - Q_b . C_ba) into
     *   node a and +1/(2 theta_b) (...) into b (not antisymmetric: it
     *   produces entropy), with Q per node in @p gradients (laid out by
     *   GradientLayout<THERMAL>, @p gradient_stride apart) and theta at
     *   @p theta_off of the node vector.
     *
     * @p nodes: the ghosted node vector, @p node_stride doubles per node.
     * A restricted @p graph (PairGraph::row_subset, multirate) visits its
     * rows and zeroes only the nodes they write.
     */
    template <bool ALE, bool THERMAL>
    inline void
    transport_fluxes(const PairGraph &graph,
                     const double    *nodes,
                     const unsigned   node_stride,
                     const unsigned   g_off,
                     const unsigned   eta_off,
                     const unsigned   theta_off,
                     const double    *gradients,
                     const unsigned   gradient_stride,
                     double          *dJ,
                     double          *deta)
    {
      const unsigned int n = graph.n_owned;
      // (a restricted graph, time/multirate.h: its rows and the nodes they
      // write only)
      const unsigned int n_rows = graph.row_subset ? graph.rows.size() : n;
      const unsigned int n_zero = graph.row_subset ? graph.touched.size() : n;
      for (unsigned int k = 0; k < n_zero; ++k)
        {
          const unsigned int a = graph.row_subset ? graph.touched[k] : k;
          if (ALE)
            dJ[a] = 0.;
          if (THERMAL)
            deta[a] = 0.;
        }
      const unsigned int *col = graph.col.data();
      const double       *cab = graph.c_ab.data();
      const double       *cba = graph.c_ba.data();
      for (unsigned int r = 0; r < n_rows; ++r)
        {
          const unsigned int a  = graph.row_subset ? graph.rows[r] : r;
          const double      *na = nodes + node_stride * a;
          // node a's sums in registers over its row (b != a: the same
          // additions in the same order as into dJ[a], deta[a])
          double dJa = ALE ? dJ[a] : 0., deta_a = THERMAL ? deta[a] : 0.;
          for (unsigned int k = graph.row_start[a]; k < graph.row_start[a + 1];
               ++k)
            {
              const unsigned int b  = col[k];
              const double      *nb = nodes + node_stride * b;
              const double      *c1 = cab + 3 * k;
              const double      *c2 = cba + 3 * k;
              if constexpr (ALE)
                {
                  const double *ga = na + g_off, *gb = nb + g_off;
                  const double  fa =
                    ga[0] * c1[0] + ga[1] * c1[1] + ga[2] * c1[2];
                  const double fb =
                    gb[0] * c2[0] + gb[1] * c2[1] + gb[2] * c2[2];
                  const double fj = 0.5 * (fa - fb);
                  dJa += fj;
                  if (b < n)
                    dJ[b] -= fj;
                  if constexpr (THERMAL)
                    {
                      const double fe =
                        0.5 * (na[eta_off] * fa - nb[eta_off] * fb);
                      deta_a += fe;
                      if (b < n)
                        deta[b] -= fe;
                    }
                }
              if constexpr (THERMAL)
                {
                  constexpr unsigned int qo =
                    GradientLayout<THERMAL>::heat_flux;
                  const double *Qa = gradients + gradient_stride * a + qo;
                  const double *Qb = gradients + gradient_stride * b + qo;
                  const double  q =
                    0.5 * ((Qa[0] * c1[0] + Qa[1] * c1[1] + Qa[2] * c1[2]) -
                           (Qb[0] * c2[0] + Qb[1] * c2[1] + Qb[2] * c2[2]));
                  deta_a -= q / na[theta_off];
                  if (b < n)
                    deta[b] += q / nb[theta_off];
                }
            }
          if constexpr (ALE)
            dJ[a] = dJa;
          if constexpr (THERMAL)
            deta[a] = deta_a;
        }
    }
  } // namespace pair_loops
} // namespace alesph
