#pragma once

#include <alesph/discretisation/kernel.h>
#include <alesph/discretisation/pair_graph.h>

#include <cmath>

namespace alesph
{
  namespace pair_loops
  {
    /**
     * The concentration gradient of SPH particle shifting (Lind, Xu,
     * Stansby & Rogers, J. Comput. Phys. 231 (2012) 1499) over the fixed
     * pairs of @p graph, into @p grad_C (3 per owned node, overwritten):
     *
     *   grad C_a = sum_b Omega_b grad W(x_a - x_b),
     *   grad W(r) = W'(|r|) r / |r|,
     *
     * with the uncorrected kernel @p kernel, the referential volumes
     * Omega_b of the graph (ours: the pairs and volumes are the referential
     * ones, fixed at set-up, as every operator of the velocity-shifting
     * form (19) is written on chi) and the positions x at offset
     * @p position_offset of the ghosted node vector @p nodes
     * (@p node_stride doubles per node); with @p nodes = nullptr the
     * referential positions chi of the graph (grad C^0 of the lattice).
     * The half list: each pair once per rank, into a and, when owned, b
     * (grad W(x_b - x_a) = -grad W(x_a - x_b)); no allocation.
     */
    inline void
    concentration_gradient(const PairGraph &graph,
                           const Kernel    &kernel,
                           const double    *nodes,
                           const unsigned   node_stride,
                           const unsigned   position_offset,
                           double          *grad_C)
    {
      const unsigned int n = graph.n_owned;
      for (unsigned int i = 0; i < 3 * n; ++i)
        grad_C[i] = 0.;
      const auto x = [&](const unsigned int a) {
        return nodes ? nodes + node_stride * a + position_offset :
                       graph.chi.data() + 3 * a;
      };
      const double *const volume = graph.volume.data();
      for (unsigned int a = 0; a < n; ++a)
        {
          const double *xa = x(a);
          double        g0 = 0., g1 = 0., g2 = 0.;
          for (unsigned int k = graph.row_start[a]; k < graph.row_start[a + 1];
               ++k)
            {
              const unsigned int b  = graph.col[k];
              const double      *xb = x(b);
              const double r[3] = {xa[0] - xb[0], xa[1] - xb[1], xa[2] - xb[2]};
              const double d =
                std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
              if (!(d > 0.))
                continue;
              // grad W(x_a - x_b) = W'(d) r / d
              const double w = kernel.derivative(d) / d;
              g0 += volume[b] * w * r[0];
              g1 += volume[b] * w * r[1];
              g2 += volume[b] * w * r[2];
              if (b < n)
                {
                  grad_C[3 * b] -= volume[a] * w * r[0];
                  grad_C[3 * b + 1] -= volume[a] * w * r[1];
                  grad_C[3 * b + 2] -= volume[a] * w * r[2];
                }
            }
          grad_C[3 * a] += g0;
          grad_C[3 * a + 1] += g1;
          grad_C[3 * a + 2] += g2;
        }
    }
  } // namespace pair_loops
} // namespace alesph
