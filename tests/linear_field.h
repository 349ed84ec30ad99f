#pragma once

// The linear field f = A chi + c of the graph tests (fv_graph, sph_graph):
// its corrected gradient (47b) must be A at every node of a linearly
// consistent graph.

#include <deal.II/base/mpi.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <alesph/base/tensor_ops.h>
#include <alesph/discretisation/pair_graph.h>
#include <alesph/operators/gradient.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace testing
{
  /** A of the linear field, row-major; its largest entry is 2.1. */
  inline constexpr double linear_field_A[9] =
    {0.3, -1.2, 0.7, 2.1, 0.4, -0.5, -0.8, 1.5, 0.9};

  /**
   * The relative error max_ij |grad f_a - A|_ij / max |A| of the corrected
   * gradient of f = A chi + 0.25 (1, 2, 3) at each owned node a of @p g.
   */
  inline std::vector<double>
  linear_field_gradient_errors(const alesph::PairGraph &g)
  {
    const double                                      *A = linear_field_A;
    dealii::LinearAlgebra::distributed::Vector<double> f;
    g.reinit_vector(f, 3);
    for (unsigned int a = 0; a < g.n_owned; ++a)
      {
        double y[3];
        alesph::tensor::vmult(A, &g.chi[3 * a], y);
        for (unsigned int i = 0; i < 3; ++i)
          f.local_element(3 * a + i) = y[i] + 0.25 * (i + 1);
      }
    f.update_ghost_values();
    std::vector<double> grad(9 * g.n_owned);
    alesph::pair_loops::velocity_gradient(g, f.begin(), 3, grad.data(), 9);
    std::vector<double> err(g.n_owned, 0.);
    for (unsigned int a = 0; a < g.n_owned; ++a)
      for (unsigned int i = 0; i < 9; ++i)
        err[a] = std::max(err[a], std::abs(grad[9 * a + i] - A[i]) / 2.1);
    return err;
  }
} // namespace testing
