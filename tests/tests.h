#pragma once

// Minimal stand-in for deal.II's tests/tests.h (not installed by Debian):
// deallog goes to the file "output" that the test macros compare.

#include <deal.II/base/logstream.h>
#include <deal.II/base/mpi.h>

#include <cmath>
#include <fstream>
#include <string>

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

  inline const char *
  yes_no(const bool b)
  {
    return b ? "yes" : "no";
  }

  /** A number rounded to @p digits significant digits, as text. */
  inline std::string
  rounded(const double x, const int digits = 3)
  {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.*g", digits, x);
    return buf;
  }
} // namespace testing
