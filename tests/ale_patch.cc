// Translation with heat (§11.1), M1, one period of the ALE motion
// (t = 0.5 s): with the complete ALE system the velocity and temperature
// errors stay at round-off (the discrete geometric conservation laws); the
// reduced systems of Fig. 3 do not: without J_Psi the errors are
// discretisation-sized, without F_Psi and J_Psi the run breaks down.

#include <alesph/base/exceptions.h>
#include <alesph/solver/solver.h>

#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  struct Result
  {
    double error_v = 0, error_theta = 0, error_P = 0, min_rate = 1e300;
    bool   broke = false;
  };

  Result
  run(const std::string &formulation)
  {
    std::ostream  quiet(nullptr);
    RunParameters prm;
    prm.scene       = "translation_patch";
    prm.material    = "mie_gruneisen";
    prm.poisson     = 0.3;
    prm.formulation = formulation;
    prm.ale_period  = 0.5;
    prm.end_time    = 0.5;
    prm.write_vtu   = false;
    Solver solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    Result r;
    try
      {
        while (solver.time() < prm.end_time * (1 - 1e-12))
          {
            solver.step();
            const Monitors m = solver.compute_monitors();
            r.error_v        = std::max(r.error_v, m.errors[0]);
            r.error_P        = std::max(r.error_P, m.errors[1]);
            r.error_theta    = std::max(r.error_theta, m.errors[2]);
            r.min_rate = std::min(r.min_rate, solver.last_dissipation_rate());
          }
      }
    catch (const InstabilityError &)
      {
        r.broke = true;
      }
    return r;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();

  const Result complete = run("ale");
  deallog << "complete ALE system: velocity, stress and temperature errors "
             "below 1e-10 at every step: "
          << testing::yes_no(!complete.broke && complete.error_v < 1e-10 &&
                             complete.error_P < 1e-10 &&
                             complete.error_theta < 1e-10)
          << ", numerical dissipation >= 0: "
          << testing::yes_no(complete.min_rate >= 0.) << std::endl;

  const Result no_J = run("ale_without_J");
  deallog << "without J_Psi: velocity error above 1e-4: "
          << testing::yes_no(no_J.error_v > 1e-4)
          << ", temperature error above 1e-5: "
          << testing::yes_no(no_J.error_theta > 1e-5) << std::endl;

  const Result no_FJ = run("ale_without_F_J");
  deallog << "without F_Psi and J_Psi: the run breaks down: "
          << testing::yes_no(no_FJ.broke) << std::endl;
}
