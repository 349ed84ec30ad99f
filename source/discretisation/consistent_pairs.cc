#include <deal.II/base/mpi.h>

#include <alesph/discretisation/consistent_pairs.h>

#include <cmath>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    constexpr unsigned int NY = 12; // Y (3x3, row-major) and z (3)

    /** delta of pair k from the multipliers (ghosted, stride NY). */
    inline void
    pair_delta(const PairGraph &g,
               const double    *y,
               const double     scale,
               const unsigned   a,
               const unsigned   k,
               double          *delta)
    {
      const unsigned int b  = g.col[k];
      const double      *ya = y + NY * a, *yb = y + NY * b;
      double             d[3];
      for (unsigned int i = 0; i < 3; ++i)
        d[i] = (g.chi[3 * b + i] - g.chi[3 * a + i]) * scale;
      for (unsigned int j = 0; j < 3; ++j)
        {
          double s = 0;
          for (unsigned int i = 0; i < 3; ++i)
            s += (ya[3 * i + j] + yb[3 * i + j]) * d[i];
          delta[j] = 0.5 * s + ya[9 + j] - yb[9 + j];
        }
    }

    /** Constraint values A delta into out (owned, stride NY), delta given
     * per pair by the callable. */
    template <typename Delta>
    void
    apply_constraints(const PairGraph &g,
                      const double     scale,
                      const Delta     &delta_of,
                      double          *out)
    {
      const unsigned int n = g.n_owned;
      for (unsigned int i = 0; i < NY * n; ++i)
        out[i] = 0.;
      for (unsigned int a = 0; a < n; ++a)
        for (unsigned int k = g.row_start[a]; k < g.row_start[a + 1]; ++k)
          {
            const unsigned int b = g.col[k];
            double             delta[3];
            delta_of(a, k, delta);
            double d[3];
            for (unsigned int i = 0; i < 3; ++i)
              d[i] = (g.chi[3 * b + i] - g.chi[3 * a + i]) * scale;
            // linear exactness rows (scaled by 1/dx through d): same sign at
            // both ends; closure rows: +delta at a, -delta at b
            double *oa = out + NY * a;
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = 0; j < 3; ++j)
                oa[3 * i + j] += 0.5 * d[i] * delta[j];
            for (unsigned int j = 0; j < 3; ++j)
              oa[9 + j] += delta[j];
            if (b < n)
              {
                double *ob = out + NY * b;
                for (unsigned int i = 0; i < 3; ++i)
                  for (unsigned int j = 0; j < 3; ++j)
                    ob[3 * i + j] += 0.5 * d[i] * delta[j];
                for (unsigned int j = 0; j < 3; ++j)
                  ob[9 + j] -= delta[j];
              }
          }
      // closure is imposed at interior particles only
      for (unsigned int a = 0; a < n; ++a)
        if (g.faces[a] != 0)
          for (unsigned int j = 0; j < 3; ++j)
            out[NY * a + 9 + j] = 0.;
    }
  } // namespace

  ConsistencyReport
  make_pairs_consistent(PairGraph &g, const double tolerance)
  {
    const unsigned int n     = g.n_owned;
    const double       scale = 1. / g.dx; // balance the two kinds of rows
    const std::size_t  np    = g.n_pairs();

    // Cbar per pair, and the residual r = target - A Cbar
    std::vector<double> cbar(3 * np);
    for (std::size_t k = 0; k < np; ++k)
      for (unsigned int i = 0; i < 3; ++i)
        cbar[3 * k + i] = 0.5 * (g.c_ab[3 * k + i] - g.c_ba[3 * k + i]);
    std::vector<double> r(NY * n);
    apply_constraints(
      g,
      scale,
      [&](const unsigned, const unsigned k, double *delta) {
        for (unsigned int i = 0; i < 3; ++i)
          delta[i] = cbar[3 * k + i];
      },
      r.data());
    for (unsigned int a = 0; a < n; ++a)
      {
        for (unsigned int i = 0; i < 9; ++i)
          r[NY * a + i] =
            ((i % 4 == 0) ? g.volume[a] * scale : 0.) - r[NY * a + i];
        for (unsigned int j = 0; j < 3; ++j)
          r[NY * a + 9 + j] = -r[NY * a + 9 + j];
      }

    // preconditioned CG on (A A^T) y = r, y ghosted; Jacobi: the diagonal
    // of A A^T is 1/4 sum_b d_i^2 for the exactness rows (a, ij) and the
    // neighbour count for the closure rows
    std::vector<double> diag(NY * n, 0.);
    for (unsigned int a = 0; a < n; ++a)
      for (unsigned int k = g.row_start[a]; k < g.row_start[a + 1]; ++k)
        {
          const unsigned int b = g.col[k];
          for (unsigned int i = 0; i < 3; ++i)
            {
              const double d  = (g.chi[3 * b + i] - g.chi[3 * a + i]) * scale;
              const double dd = 0.25 * d * d;
              for (unsigned int j = 0; j < 3; ++j)
                {
                  diag[NY * a + 3 * i + j] += dd;
                  if (b < n)
                    diag[NY * b + 3 * i + j] += dd;
                }
            }
          for (unsigned int j = 0; j < 3; ++j)
            {
              diag[NY * a + 9 + j] += 1.;
              if (b < n)
                diag[NY * b + 9 + j] += 1.;
            }
        }
    for (unsigned int a = 0; a < n; ++a)
      for (unsigned int j = 0; j < NY; ++j)
        diag[NY * a + j] =
          (g.faces[a] != 0 && j >= 9) || diag[NY * a + j] == 0. ?
            0. :
            1. / diag[NY * a + j];

    LinearAlgebra::distributed::Vector<double> y, pdir;
    g.reinit_vector(y, NY);
    g.reinit_vector(pdir, NY);
    std::vector<double> Ap(NY * n), res = r, zvec(NY * n);
    const auto dot = [&](const std::vector<double> &u, const double *v) {
      double s = 0;
      for (unsigned int i = 0; i < NY * n; ++i)
        s += u[i] * v[i];
      return Utilities::MPI::sum(s, g.comm);
    };
    const auto apply_K = [&](LinearAlgebra::distributed::Vector<double> &x,
                             std::vector<double>                        &out) {
      x.update_ghost_values();
      const double *xv = x.begin();
      apply_constraints(
        g,
        scale,
        [&](const unsigned a, const unsigned k, double *delta) {
          pair_delta(g, xv, scale, a, k, delta);
        },
        out.data());
    };
    for (unsigned int i = 0; i < NY * n; ++i)
      {
        zvec[i]               = diag[i] * res[i];
        pdir.local_element(i) = zvec[i];
      }
    double            rz = dot(res, zvec.data());
    double            rr = dot(res, res.data());
    ConsistencyReport report;
    report.initial_residual = std::sqrt(rr);
    // the target's scale: Omega * scale per particle
    double vol_scale = 0;
    for (unsigned int a = 0; a < n; ++a)
      vol_scale += g.volume[a] * g.volume[a] * scale * scale * 3.;
    vol_scale = std::sqrt(Utilities::MPI::sum(vol_scale, g.comm));
    const unsigned int max_iter = 20000;
    unsigned int       it       = 0;
    // stop at the tolerance, or when 2000 iterations did not halve the
    // residual (the round-off floor of a large system)
    double check_rr = rr;
    // a singular system (the FV cylinder meshes: pairs between adjacent
    // layers only, so the z rows of alternate layers are dependent) is
    // consistent only to round-off, and CG diverges beyond that floor:
    // keep the iterate of the smallest residual and return it when the
    // residual has grown a thousandfold from there
    double              best_rr = rr;
    std::vector<double> best_y(NY * n, 0.);
    bool                diverged = false;
    for (; it < max_iter && std::sqrt(rr) > tolerance * vol_scale; ++it)
      {
        if (it > 0 && it % 2000 == 0)
          {
            if (rr > 0.25 * check_rr)
              break;
            check_rr = rr;
          }
        if (rr < best_rr)
          {
            best_rr = rr;
            for (unsigned int i = 0; i < NY * n; ++i)
              best_y[i] = y.local_element(i);
          }
        else if (rr > 1e6 * best_rr)
          {
            diverged = true;
            break;
          }
        apply_K(pdir, Ap);
        const double alpha = rz / dot(Ap, pdir.begin());
        for (unsigned int i = 0; i < NY * n; ++i)
          {
            y.local_element(i) += alpha * pdir.local_element(i);
            res[i] -= alpha * Ap[i];
            zvec[i] = diag[i] * res[i];
          }
        const double rz_new = dot(res, zvec.data());
        rr                  = dot(res, res.data());
        const double beta   = rz_new / rz;
        rz                  = rz_new;
        for (unsigned int i = 0; i < NY * n; ++i)
          pdir.local_element(i) = zvec[i] + beta * pdir.local_element(i);
      }
    if (diverged)
      {
        for (unsigned int i = 0; i < NY * n; ++i)
          y.local_element(i) = best_y[i];
        rr = best_rr;
      }
    report.iterations     = it;
    report.final_residual = std::sqrt(rr) / vol_scale;
    report.initial_residual /= vol_scale;

    // the corrected, antisymmetric pair vectors
    y.update_ghost_values();
    for (unsigned int a = 0; a < n; ++a)
      for (unsigned int k = g.row_start[a]; k < g.row_start[a + 1]; ++k)
        {
          double delta[3];
          pair_delta(g, y.begin(), scale, a, k, delta);
          for (unsigned int i = 0; i < 3; ++i)
            {
              const double c    = cbar[3 * k + i] + delta[i];
              g.c_ab[3 * k + i] = c;
              g.c_ba[3 * k + i] = -c;
            }
        }
    g.finalise_pairs();
    return report;
  }
} // namespace alesph
