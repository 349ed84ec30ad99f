// Manufactured solution (§11.2) made exact for the nonlinear Mie-Gruneisen
// model by body force and entropy source, total Lagrangian, on 5^3, 9^3 and
// 17^3 particles to t = 1e-3 s, with boundary-consistent pair vectors and
// exact Dirichlet data on the face particles: the velocity converges at
// second order; stress and temperature are still pre-asymptotic at these
// sizes (orders 1.3-1.6, rising with refinement, doc/ale.md).

#include <alesph/solver/solver.h>

#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  std::vector<double>
  errors(const unsigned int n, const bool consistent)
  {
    std::ostream  quiet(nullptr);
    RunParameters prm;
    prm.scene               = "manufactured";
    prm.material            = "mie_gruneisen";
    prm.poisson             = 0.3;
    prm.box_particles       = {{n, n, n}};
    prm.boundary_consistent = consistent;
    prm.end_time            = 1e-3;
    prm.write_vtu           = false;
    Solver solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    while (solver.time() < prm.end_time * (1 - 1e-12))
      solver.step();
    return solver.compute_monitors().errors;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();

  const std::vector<unsigned int>  sizes = {5, 9, 17};
  std::vector<std::vector<double>> e;
  for (const unsigned int n : sizes)
    e.push_back(errors(n, true));
  const char *names[3] = {"velocity", "stress", "temperature"};
  double      order[3][2];
  for (unsigned int f = 0; f < 3; ++f)
    for (unsigned int k = 1; k < 3; ++k)
      order[f][k - 1] = std::log(e[k - 1][f] / e[k][f]) / std::log(2.);
  deallog << "velocity: order >= 1.8 between 9^3 and 17^3: "
          << testing::yes_no(order[0][1] >= 1.8) << std::endl;
  for (unsigned int f = 1; f < 3; ++f)
    deallog << names[f] << ": order >= 1.4 between 9^3 and 17^3 and rising: "
            << testing::yes_no(order[f][1] >= 1.4 && order[f][1] > order[f][0])
            << std::endl;
}
