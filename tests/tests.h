#pragma once

// Minimal stand-in for deal.II's tests/tests.h (not installed by Debian):
// deallog goes to the file "output" that the test macros compare.

#include <deal.II/base/logstream.h>
#include <deal.II/base/mpi.h>

#include <alesph/io/parameters.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

namespace testing
{
  inline std::ofstream logfile;

  /** Send deallog to "output" (on rank 0 only for MPI tests). */
  inline void
  initlog(const MPI_Comm comm = MPI_COMM_WORLD)
  {
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      {
        logfile.open("output");
        dealii::deallog.attach(logfile);
      }
    dealii::deallog.depth_console(0);
  }

  /**
   * Run parameters the way a user gives them: @p prm_text as a parameter
   * file, then each "Subsection/Name=value" of @p sets as with alesph
   * --set, parsed and validated by alesph::parse_parameters().
   */
  inline alesph::RunParameters
  parameters(const std::vector<std::string> &sets,
             const std::string              &prm_text = "")
  {
    return alesph::parse_parameters(prm_text, sets, "test");
  }

  /** "path=value" with @p value written so that it reads back exactly. */
  inline std::string
  assign(const std::string &path, const double value)
  {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.17g", value);
    return path + "=" + buf;
  }

  inline const char *
  yes_no(const bool b)
  {
    return b ? "yes" : "no";
  }

  /**
   * Largest |dE/dF_i (central difference, step @p h) - P_i| / max |P| at F:
   * how far a stress is from the derivative of its energy.
   */
  template <typename Energy>
  double
  stress_fd_error(const Energy &energy,
                  const double *F,
                  const double *P,
                  const double  h = 1e-6)
  {
    double scale = 0, err = 0;
    for (unsigned int i = 0; i < 9; ++i)
      scale = std::max(scale, std::abs(P[i]));
    for (unsigned int i = 0; i < 9; ++i)
      {
        double Fp[9], Fm[9];
        for (unsigned int j = 0; j < 9; ++j)
          Fp[j] = Fm[j] = F[j];
        Fp[i] += h;
        Fm[i] -= h;
        const double fd = (energy(Fp) - energy(Fm)) / (2 * h);
        err             = std::max(err, std::abs(fd - P[i]) / scale);
      }
    return err;
  }

  /** A number rounded to @p digits significant digits, as text. */
  inline std::string
  rounded(const double x, const int digits = 3)
  {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.*g", digits, x);
    return buf;
  }
  /** The momentum scale sum_a Omega_a rho |v_a| of a solver's state (all
   * ranks), against which a linear momentum at round-off is judged. */
  template <typename SolverType>
  inline double
  momentum_scale(const SolverType &solver, const double density)
  {
    double p = 0;
    for (unsigned int a = 0; a < solver.graph().n_owned; ++a)
      {
        const double *v = solver.velocity(a);
        p += solver.graph().volume[a] * density *
             std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      }
    return dealii::Utilities::MPI::sum(p, MPI_COMM_WORLD);
  }
} // namespace testing
