// Twisting column (§11.4), M1, to t = 0.1 s in the Total Lagrangian form:
// the numerical dissipation (64) is >= 0 at every step, and it is what the
// body loses: E(t) + accumulated dissipation = E(0) up to the time
// discretisation error, which falls at third order with the CFL number.

#include <alesph/solver/solver.h>

#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  struct Result
  {
    double       min_rate = 1e300;
    double       gap      = 0;
    double       lost     = 0;
    double       twist    = 0;
    unsigned int steps    = 0;
  };

  Result
  run(const double       cfl,
      const std::string &reconstruction,
      const std::string &formulation = "total_lagrangian",
      const std::string &material    = "neo_hookean")
  {
    std::ostream  quiet(nullptr);
    RunParameters prm;
    prm.cfl            = cfl;
    prm.reconstruction = reconstruction;
    prm.formulation    = formulation;
    prm.material       = material;
    prm.write_vtu      = false;
    TotalLagrangianSolver solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    const double E0 = solver.compute_monitors().total_energy;
    Result       r;
    while (solver.time() < prm.end_time * (1 - 1e-12))
      {
        solver.step();
        r.min_rate = std::min(r.min_rate, solver.last_dissipation_rate());
      }
    const Monitors m = solver.compute_monitors();
    r.gap   = (m.total_energy + m.accumulated_numerical_dissipation - E0) / E0;
    r.lost  = m.accumulated_numerical_dissipation / E0;
    r.twist = m.probes[3];
    r.steps = solver.n_steps();
    return r;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();

  const Result r1 = run(0.9, "linear");
  const Result r2 = run(0.45, "linear");
  deallog << "linear reconstruction, CFL 0.9, " << r1.steps
          << " steps: dissipation rate >= 0 at every step: "
          << testing::yes_no(r1.min_rate >= 0.) << std::endl;
  deallog << "energy balance E + D = E(0) within 5% at CFL 0.9: "
          << testing::yes_no(std::abs(r1.gap) < 0.05)
          << ", within 1% at CFL 0.45: "
          << testing::yes_no(std::abs(r2.gap) < 0.01)
          << ", error ratio >= 6 (third order in time): "
          << testing::yes_no(std::abs(r1.gap / r2.gap) >= 6.) << std::endl;
  deallog << "dissipated fraction of the initial energy: "
          << testing::rounded(r1.lost, 2)
          << ", tip twist angle at probe A [rad]: "
          << testing::rounded(r1.twist, 2) << std::endl;

  // the ALE system with the prescribed motion of Table 4 (beta = 0.02 m,
  // T = 0.1 s), isothermal and thermal
  const Result a1 = run(0.9, "linear", "ale");
  const Result a2 = run(0.9, "linear", "ale", "mie_gruneisen");
  deallog << "ALE (beta = 0.02 m): dissipation rate >= 0 at every step, "
             "isothermal: "
          << testing::yes_no(a1.min_rate >= 0.)
          << ", Mie-Gruneisen: " << testing::yes_no(a2.min_rate >= 0.)
          << "; energy balance within 5%: "
          << testing::yes_no(std::abs(a1.gap) < 0.05 && std::abs(a2.gap) < 0.05)
          << std::endl;

  const Result r3 = run(0.9, "linear_limited");
  deallog << "limited linear reconstruction: dissipation rate >= 0 at every "
             "step: "
          << testing::yes_no(r3.min_rate >= 0.)
          << ", dissipates more than unlimited: "
          << testing::yes_no(r3.lost > r1.lost) << std::endl;
}
