// Manufactured solution (§11.2) made exact for the nonlinear Mie-Gruneisen
// model by body force and entropy source, to t = 1e-3 s, on 5^3, 9^3 and
// 17^3 particles in the cube.
//
// With the exact Dirichlet data on a band of dummy particles outside the
// cube (the default), every field converges at second order, total
// Lagrangian and ALE. With the data on the face particles instead, their
// neighbours see one-sided neighbourhoods: the corrected gradient there is
// first-order accurate only (a diagonal-norm summation-by-parts operator
// cannot be more), and the stress and temperature orders stay lower at these
// sizes (doc/ale.md).

#include <alesph/solver/solver.h>

#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  std::vector<double>
  errors(const unsigned int n,
         const std::string &formulation,
         const bool         dummies)
  {
    std::ostream             quiet(nullptr);
    const std::string        nn   = std::to_string(n);
    std::vector<std::string> sets = {
      "A - Scene/Scene=manufactured",
      "B - Material/Model=mie_gruneisen",
      "B - Material/Poisson's ratio=0.3",
      "C - Discretisation/Formulation=" + formulation,
      "E - Box/Particles per direction=" + nn + ", " + nn + ", " + nn,
      std::string("A - Scene/Manufactured boundary=") +
        (dummies ? "dummy_particles" : "face_particles"),
      std::string("C - Discretisation/Boundary-consistent pairs=") +
        (dummies ? "false" : "true"),
      "D - Time/End time=1e-3",
      "G - Output/Write VTU=false"};
    // Table 2's motion (a total Lagrangian run refuses ALE motion
    // parameters)
    if (formulation != "total_lagrangian")
      sets.insert(sets.end(),
                  {"I - ALE motion/Amplitude=1e-4",
                   "I - ALE motion/Period=1e-3"});
    const RunParameters prm = testing::parameters(sets);
    Solver              solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    while (solver.time() < prm.end_time * (1 - 1e-12))
      solver.step();
    return solver.compute_monitors().errors;
  }

  double
  order(const std::vector<double> &coarse,
        const std::vector<double> &fine,
        const unsigned int         field)
  {
    return std::log(coarse[field] / fine[field]) / std::log(2.);
  }

  const char *names[3] = {"velocity", "stress", "temperature"};
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();

  {
    const auto e5  = errors(5, "total_lagrangian", true);
    const auto e9  = errors(9, "total_lagrangian", true);
    const auto e17 = errors(17, "total_lagrangian", true);
    for (unsigned int f = 0; f < 3; ++f)
      deallog << "total Lagrangian, dummy particles: " << names[f]
              << " order >= 1.8 from 5^3 to 9^3 and from 9^3 to 17^3: "
              << testing::yes_no(order(e5, e9, f) >= 1.8 &&
                                 order(e9, e17, f) >= 1.8)
              << std::endl;
  }
  {
    const auto e9  = errors(9, "ale", true);
    const auto e17 = errors(17, "ale", true);
    for (unsigned int f = 0; f < 3; ++f)
      deallog << "ALE, dummy particles: " << names[f]
              << " order >= 1.8 from 9^3 to 17^3: "
              << testing::yes_no(order(e9, e17, f) >= 1.8) << std::endl;
  }
  {
    const auto e9  = errors(9, "total_lagrangian", false);
    const auto e17 = errors(17, "total_lagrangian", false);
    deallog << "face particles: velocity order >= 1.8 from 9^3 to 17^3: "
            << testing::yes_no(order(e9, e17, 0) >= 1.8) << std::endl;
    for (unsigned int f = 1; f < 3; ++f)
      deallog << "face particles: " << names[f]
              << " order >= 1.4 from 9^3 to 17^3: "
              << testing::yes_no(order(e9, e17, f) >= 1.4) << std::endl;
  }
}
