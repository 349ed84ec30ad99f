#pragma once

#include <deal.II/base/mpi.h>

#include <ostream>
#include <string>
#include <vector>

namespace alesph
{
  /**
   * The command line application `alesph` as a function, so tests can run it
   * in-process:
   *
   *   alesph [FILE.prm] [--set "Subsection/Name=value"]...
   *   alesph --help | --print-parameters
   *
   * With no file it runs the embedded default scene (twisting column, M1).
   * Returns the exit code: 0 success, 2 bad input (nothing written), 3 the
   * run became unstable (last good state written).
   */
  int
  run_application(const std::vector<std::string> &args,
                  MPI_Comm                        comm,
                  std::ostream                   &out,
                  std::ostream                   &err);
} // namespace alesph
