#include <deal.II/base/mpi.h>
#include <deal.II/base/symmetric_tensor.h>

#include <alesph/time/cfl.h>

#include <cmath>
#include <limits>

namespace alesph
{
  using namespace dealii;

  double
  smallest_singular_value(const double *A)
  {
    SymmetricTensor<2, 3> C; // A^T A
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = i; j < 3; ++j)
        for (unsigned int k = 0; k < 3; ++k)
          C[i][j] += A[3 * k + i] * A[3 * k + j];
    return std::sqrt(std::max(eigenvalues(C)[2], 0.)); // descending order
  }

  void
  CflCondition::reinit(const PairGraph &graph)
  {
    comm      = graph.comm;
    double h2 = std::numeric_limits<double>::max();
    for (unsigned int a = 0; a < graph.n_owned; ++a)
      for (unsigned int k = graph.row_start[a]; k < graph.row_start[a + 1]; ++k)
        {
          const double *xa = &graph.chi[3 * a];
          const double *xb = &graph.chi[3 * graph.col[k]];
          double        d2 = 0;
          for (unsigned int i = 0; i < 3; ++i)
            d2 += (xb[i] - xa[i]) * (xb[i] - xa[i]);
          h2 = std::min(h2, d2);
        }
    h_min_referential = std::sqrt(Utilities::MPI::min(h2, comm));
  }

  double
  referential_wave_speed(const State       &state,
                         const unsigned int a,
                         const double       c_p)
  {
    const FieldLayout &layout = state.layout();
    if (layout.ale)
      {
        // (18) with the spatial map F_Phi = F F_Psi: a wave moving at
        // c_p relative to the material, whose referential particles
        // move at v_hat - v = F W, crosses the referential
        // configuration at most at (c_p + |F W|) / sigma_min(F_Phi)
        const double *W = state.node(a) + layout.material_velocity;
        double        FW[3];
        for (unsigned int i = 0; i < 3; ++i)
          FW[i] = state.F[9 * a + 3 * i] * W[0] +
                  state.F[9 * a + 3 * i + 1] * W[1] +
                  state.F[9 * a + 3 * i + 2] * W[2];
        return (c_p +
                std::sqrt(FW[0] * FW[0] + FW[1] * FW[1] + FW[2] * FW[2])) /
               std::max(smallest_singular_value(&state.F_phi[9 * a]), 1e-300);
      }
    return c_p / std::max(smallest_singular_value(&state.F[9 * a]), 1e-300);
  }

  double
  CflCondition::time_step(State       &state,
                          const double c_p,
                          const double cfl) const
  {
    state.nodes.update_ghost_values();
    const unsigned int n     = state.n_owned();
    double             c_ref = c_p; // largest c_p^chi
    for (unsigned int a = 0; a < n; ++a)
      c_ref = std::max(c_ref, referential_wave_speed(state, a, c_p));
    if (c_material > 0. && state.layout().solved_motion)
      for (unsigned int a = 0; a < n; ++a)
        c_ref =
          std::max(c_ref,
                   c_material /
                     (std::sqrt(std::max(state.J_psi[a], 1e-300)) *
                      std::max(smallest_singular_value(&state.F_psi[9 * a]),
                               1e-300)));
    c_ref = Utilities::MPI::max(c_ref, comm);
    return cfl * h_min_referential / c_ref;
  }
} // namespace alesph
