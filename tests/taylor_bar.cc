// Taylor bar (§11.5, Table 5), quarter bar M1 (1530 particles), total
// Lagrangian, Hencky von Mises plasticity with linear hardening, to 15 us:
// the impact runs stably, most of the kinetic energy lost goes into plastic
// work, E + numerical + plastic dissipation = E(0) to 0.2%, the foot
// mushrooms and the bar shortens by less than V_0 t. (The paper's
// resolutions to 80 us, against the FE/FV reference: benchmarks/taylor_bar.sh.)

#include <alesph/solver/solver.h>

#include "taylor_bar_parameters.h"
#include "tests.h"

using namespace alesph;
using namespace dealii;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();

  std::ostream        quiet(nullptr);
  const RunParameters prm = testing::taylor_bar_table5(15e-6);
  Solver              solver(prm, MPI_COMM_WORLD, quiet);
  solver.setup();
  const double E0       = solver.compute_monitors().total_energy;
  double       min_rate = 1e300;
  while (solver.time() < prm.end_time * (1 - 1e-12))
    {
      solver.step();
      min_rate = std::min(min_rate, solver.last_dissipation_rate());
    }
  const Monitors m     = solver.compute_monitors();
  const double balance = (m.total_energy + m.accumulated_numerical_dissipation +
                          m.plastic_dissipation - E0) /
                         E0;
  const double V0t =
    std::stod(prm.value("A - Scene/Impact velocity")) * prm.end_time;
  // probes: top (0, 0, L) then foot (R, 0, 0), 4 values each
  const double shortening = -m.probes[2], foot_growth = m.probes[4];
  deallog << "Taylor bar M1 to 15 us: numerical dissipation rate >= 0 at "
             "every step: "
          << testing::yes_no(min_rate >= 0.) << std::endl;
  deallog << "plastic dissipation more than 3 times the numerical one: "
          << testing::yes_no(m.plastic_dissipation >
                             3. * m.accumulated_numerical_dissipation)
          << ", E + D_num + D_plastic = E(0) to 0.2%: "
          << testing::yes_no(std::abs(balance) < 2e-3) << std::endl;
  deallog << "the foot radius grows by more than 1 mm: "
          << testing::yes_no(foot_growth > 1e-3)
          << ", the bar shortens by between V_0 t / 2 and V_0 t: "
          << testing::yes_no(shortening > 0.5 * V0t && shortening < V0t)
          << std::endl;
}
