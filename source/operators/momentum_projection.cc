#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <alesph/base/tensor_ops.h>
#include <alesph/operators/momentum_projection.h>
#include <alesph/time/ssp_rk3.h>

#include <cmath>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    /** Solve the dense n x n system A x = b by Gaussian elimination with
     * partial pivoting (A, b overwritten; x returned in b). */
    void
    dense_solve(const unsigned int n, double *A, double *b)
    {
      for (unsigned int k = 0; k < n; ++k)
        {
          unsigned int piv = k;
          for (unsigned int i = k + 1; i < n; ++i)
            if (std::abs(A[i * n + k]) > std::abs(A[piv * n + k]))
              piv = i;
          if (piv != k)
            {
              for (unsigned int j = 0; j < n; ++j)
                std::swap(A[k * n + j], A[piv * n + j]);
              std::swap(b[k], b[piv]);
            }
          const double d = A[k * n + k];
          AssertThrow(d != 0., ExcMessage("Singular projection system."));
          for (unsigned int i = k + 1; i < n; ++i)
            {
              const double m = A[i * n + k] / d;
              if (m == 0.)
                continue;
              for (unsigned int j = k; j < n; ++j)
                A[i * n + j] -= m * A[k * n + j];
              b[i] -= m * b[k];
            }
        }
      for (int k = n - 1; k >= 0; --k)
        {
          double s = b[k];
          for (unsigned int j = k + 1; j < n; ++j)
            s -= A[k * n + j] * b[j];
          b[k] = s / A[k * n + k];
        }
    }

    /**
     * The least-squares projection of (76)-(78): the correction
     * c_a = lambda x X_a + mu, weighted by w_a, that changes sum_a w_a c_a by
     * dL and sum_a w_a X_a x c_a by dA, i.e. the 6 x 6 system
     * [I2, [M1]x; -[M1]x, M0] [lambda; mu] = [dA; dL] with M0 = sum w,
     * M1 = sum w X, I2 = sum w ((X.X) I - X (x) X), summed over ranks.
     * X has 3 values per node at stride @p stride.
     */
    void
    projection_multipliers(const unsigned int n,
                           const double      *X,
                           const unsigned int stride,
                           const double      *w,
                           const double      *dA,
                           const double      *dL,
                           MPI_Comm           comm,
                           double            *lambda,
                           double            *mu)
    {
      double sums[13] = {};
      for (unsigned int a = 0; a < n; ++a)
        {
          const double *x  = X + stride * a;
          const double  xx = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
          sums[0] += w[a];
          for (unsigned int i = 0; i < 3; ++i)
            {
              sums[1 + i] += w[a] * x[i];
              for (unsigned int j = 0; j < 3; ++j)
                sums[4 + 3 * i + j] +=
                  w[a] * ((i == j ? xx : 0.) - x[i] * x[j]);
            }
        }
      Utilities::MPI::sum(ArrayView<const double>(sums, 13),
                          comm,
                          ArrayView<double>(sums, 13));
      const double *M1 = sums + 1;
      // [m]_x such that [m]_x y = m x y
      const double Mx[9] = {
        0, -M1[2], M1[1], M1[2], 0, -M1[0], -M1[1], M1[0], 0};
      double A[36], b[6];
      for (unsigned int i = 0; i < 3; ++i)
        {
          for (unsigned int j = 0; j < 3; ++j)
            {
              A[6 * i + j]           = sums[4 + 3 * i + j];
              A[6 * i + 3 + j]       = Mx[3 * i + j];
              A[6 * (3 + i) + j]     = -Mx[3 * i + j];
              A[6 * (3 + i) + 3 + j] = (i == j) ? sums[0] : 0.;
            }
          b[i]     = dA[i];
          b[3 + i] = dL[i];
        }
      dense_solve(6, A, b);
      for (unsigned int i = 0; i < 3; ++i)
        {
          lambda[i] = b[i];
          mu[i]     = b[3 + i];
        }
    }

  } // namespace

  void
  MomentumProjection::reinit(const unsigned int n)
  {
    for (auto &v : stage_velocity)
      v.assign(3 * n, 0.);
    for (auto &f : stage_force)
      f.assign(3 * n, 0.);
    scratch.assign(3 * n, 0.);
  }

  void
  MomentumProjection::record_velocity(const unsigned int k, const State &state)
  {
    const FieldLayout &l = state.layout();
    // the velocity the positions Phi move with: v_hat with ALE, else v
    const unsigned int o = l.ale ? l.v_hat : l.velocity;
    for (unsigned int a = 0; a < state.n_owned(); ++a)
      for (unsigned int i = 0; i < 3; ++i)
        stage_velocity[k][3 * a + i] = state.node(a)[o + i];
  }

  double
  MomentumProjection::project_stage_forces(const unsigned int stage,
                                           const double       dt,
                                           const PairGraph   &graph,
                                           State             &state) const
  {
    const unsigned int         n     = graph.n_owned;
    const std::vector<double> &x0    = state.base("position");
    std::vector<double>       &X     = scratch;
    std::vector<double>       &force = state.force;
    // (the updated reference form (20) has W = 0: its particles move
    // with v, as the total Lagrangian ones do, and it takes their stage
    // positions)
    const bool ale = state.layout().ale && !state.layout().updated_reference;
    if (ale)
      // (75) derived for Phi moving with v_hat (doc/ale.md): with V =
      // v_hat^n + v_hat* + 4 v_hat** and F = f^n + f* + 4 f**, A^{n+1} - A^n
      // = dt/6 sum_a [Phi^n x F + V x P^n + dt/6 V x F], P = Omega p. The
      // terms are grouped by the last stage whose data they need:
      //   stage n:  (Phi^n + dt/6 v_hat^n) x f^n + v_hat^n x P^n
      //   stage *:  (Phi^n + dt/6 (v_hat^n + v_hat*)) x f*
      //             + v_hat* x (P^n + dt/6 f^n)
      //   stage **: (Phi^n + dt/6 V) x f** + v_hat** x (P^n + dt/6 (f^n +
      //             f*)),   times 4,
      // and each group is made zero. With W = 0 (v_hat = v = P / m) the
      // second terms become those of the total Lagrangian positions below.
      for (unsigned int i = 0; i < 3 * n; ++i)
        {
          double V = stage_velocity[0][i];
          if (stage >= 1)
            V += stage_velocity[1][i];
          if (stage == 2)
            V += 4. * stage_velocity[2][i];
          X[i] = x0[i] + dt / 6. * V;
        }
    else
      for (unsigned int i = 0; i < 3 * n; ++i)
        X[i] = SspRk3::projection_position(stage,
                                           dt,
                                           x0[i],
                                           stage_velocity[0][i],
                                           stage_velocity[1][i],
                                           stage_velocity[2][i]);
    // required changes: the projected forces sum to zero, and so do their
    // moments about the stage positions (plus, with ALE, the convective
    // moments of the group)
    double                     fm[6] = {0, 0, 0, 0, 0, 0};
    const std::vector<double> &p0    = state.base("momentum");
    for (unsigned int a = 0; a < n; ++a)
      {
        double c[3];
        tensor::cross(&X[3 * a], &force[3 * a], c);
        for (unsigned int i = 0; i < 3; ++i)
          {
            fm[i] -= c[i];
            fm[3 + i] -= force[3 * a + i];
          }
        if (ale)
          {
            const double w = graph.volume[a];
            double       P[3];
            for (unsigned int i = 0; i < 3; ++i)
              {
                P[i] = w * p0[3 * a + i];
                if (stage >= 1)
                  P[i] += dt / 6. * stage_force[0][3 * a + i];
                if (stage == 2)
                  P[i] += dt / 6. * stage_force[1][3 * a + i];
              }
            tensor::cross(&stage_velocity[stage][3 * a], P, c);
            for (unsigned int i = 0; i < 3; ++i)
              fm[i] -= c[i];
          }
      }
    Utilities::MPI::sum(ArrayView<const double>(fm, 6),
                        graph.comm,
                        ArrayView<double>(fm, 6));
    double lambda[3], mu[3];
    projection_multipliers(
      n, X.data(), 3, graph.volume.data(), fm, fm + 3, graph.comm, lambda, mu);
    const unsigned int vo    = state.layout().velocity;
    double             power = 0.;
    for (unsigned int a = 0; a < n; ++a)
      {
        double c[3];
        tensor::cross(lambda, &X[3 * a], c);
        const double  w = graph.volume[a];
        const double *v = state.node(a) + vo;
        for (unsigned int i = 0; i < 3; ++i)
          {
            const double df = w * (c[i] + mu[i]);
            force[3 * a + i] += df;
            power += v[i] * df;
          }
      }
    if (ale && stage < 2)
      stage_force[stage] = force;
    return power;
  }

  void
  MomentumProjection::project_momenta(const double    *L_target,
                                      const double    *A_target,
                                      const PairGraph &graph,
                                      State           &state) const
  {
    const unsigned int   n      = graph.n_owned;
    const unsigned int   stride = state.layout().node_size;
    const double        *x      = state.nodes.begin() + state.layout().position;
    std::vector<double> &p      = state.momentum;
    double               d[6]   = {0, 0, 0, 0, 0, 0}; // dA, dL
    for (unsigned int a = 0; a < n; ++a)
      {
        const double w = graph.volume[a];
        double       c[3];
        tensor::cross(x + stride * a, &p[3 * a], c);
        for (unsigned int i = 0; i < 3; ++i)
          {
            d[i] -= w * c[i];
            d[3 + i] -= w * p[3 * a + i];
          }
      }
    Utilities::MPI::sum(ArrayView<const double>(d, 6),
                        graph.comm,
                        ArrayView<double>(d, 6));
    for (unsigned int i = 0; i < 3; ++i)
      {
        d[i] += A_target[i];
        d[3 + i] += L_target[i];
      }
    double lambda[3], mu[3];
    projection_multipliers(
      n, x, stride, graph.volume.data(), d, d + 3, graph.comm, lambda, mu);
    for (unsigned int a = 0; a < n; ++a)
      {
        double c[3];
        tensor::cross(lambda, x + stride * a, c);
        for (unsigned int i = 0; i < 3; ++i)
          p[3 * a + i] += c[i] + mu[i];
      }
  }
} // namespace alesph
