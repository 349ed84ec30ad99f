#include <deal.II/base/mpi.h>

#include <alesph/base/tensor_ops.h>
#include <alesph/io/probes.h>

#include <cmath>
#include <limits>

namespace alesph
{
  using namespace dealii;

  void
  Probes::reinit(const std::vector<Probe> &probes_,
                 const PairGraph          &graph,
                 const std::vector<char>  &is_dummy)
  {
    probes                  = &probes_;
    const unsigned int rank = Utilities::MPI::this_mpi_process(graph.comm);
    const unsigned int n    = graph.n_owned;
    local.assign(probes->size(), -1);
    twist.assign(probes->size(), 0.);
    last_direction.assign(3 * probes->size(), 0.);
    nearest.assign(probes->size(), 0.);
    for (unsigned int q = 0; q < probes->size(); ++q)
      {
        const auto &pt   = (*probes)[q].point;
        double      best = std::numeric_limits<double>::max();
        int         arg  = -1;
        for (unsigned int a = 0; a < n; ++a)
          {
            const double *chi = &graph.chi[3 * a];
            const double  d   = Point<3>(chi[0], chi[1], chi[2]).distance(pt);
            if (d < best && !is_dummy[a])
              {
                best = d;
                arg  = a;
              }
          }
        const double gbest = Utilities::MPI::min(best, graph.comm);
        nearest[q]         = gbest;
        const unsigned int owner =
          Utilities::MPI::min(best == gbest ? rank : 1u << 30, graph.comm);
        if (owner == rank)
          local[q] = arg;
      }
  }

  void
  Probes::track(const double      *x_all,
                const unsigned int stride,
                const bool         first)
  {
    for (unsigned int q = 0; q < local.size(); ++q)
      {
        if (local[q] < 0)
          continue;
        const auto   &pr = (*probes)[q];
        const double *x  = x_all + stride * local[q];
        double        r[3];
        for (unsigned int i = 0; i < 3; ++i)
          r[i] = x[i] - pr.axis_point[i];
        const double ra = r[0] * pr.axis_direction[0] +
                          r[1] * pr.axis_direction[1] +
                          r[2] * pr.axis_direction[2];
        for (unsigned int i = 0; i < 3; ++i)
          r[i] -= ra * pr.axis_direction[i];
        double *last = &last_direction[3 * q];
        if (!first)
          {
            double c[3];
            tensor::cross(last, r, c);
            const double sn = c[0] * pr.axis_direction[0] +
                              c[1] * pr.axis_direction[1] +
                              c[2] * pr.axis_direction[2];
            const double cs = last[0] * r[0] + last[1] * r[1] + last[2] * r[2];
            twist[q] += std::atan2(sn, cs);
          }
        for (unsigned int i = 0; i < 3; ++i)
          last[i] = r[i];
      }
  }

  std::vector<double>
  Probes::values(const double      *x,
                 const unsigned int stride,
                 const double      *X,
                 MPI_Comm           comm) const
  {
    std::vector<double> pr(4 * local.size(), 0.);
    for (unsigned int q = 0; q < local.size(); ++q)
      if (local[q] >= 0)
        {
          const unsigned int a = local[q];
          for (unsigned int i = 0; i < 3; ++i)
            pr[4 * q + i] = x[stride * a + i] - X[3 * a + i];
          pr[4 * q + 3] = twist[q];
        }
    if (!pr.empty())
      Utilities::MPI::sum(ArrayView<const double>(pr.data(), pr.size()),
                          comm,
                          ArrayView<double>(pr.data(), pr.size()));
    return pr;
  }
} // namespace alesph
