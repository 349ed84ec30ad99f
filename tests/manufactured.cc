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
// sizes (doc/ale.md). The Eulerian form (22) with the inflow/outflow
// state on the dummy band (doc/forms.md): its errors against the total
// Lagrangian ones, at the paper's amplitude and at U0 = 0.02 m.

#include <alesph/solver/solver.h>

#include <memory>

#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  std::vector<double>
  errors(const unsigned int n,
         const std::string &formulation,
         const bool         dummies,
         const std::string &end_time  = "1e-3",
         const std::string &amplitude = "5e-4",
         const std::string &update    = "0")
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
      "D - Time/End time=" + end_time,
      "A - Scene/Manufactured amplitude=" + amplitude,
      "C - Discretisation/Reference update interval=" + update,
      "G - Output/Write VTU=false"};
    // Table 2's motion (a total Lagrangian run refuses ALE motion
    // parameters, and so does the Eulerian form, W = -F^-1 v)
    if (formulation != "total_lagrangian" && formulation != "eulerian" &&
        formulation != "updated_reference")
      sets.insert(sets.end(),
                  {"I - ALE motion/Amplitude=1e-4",
                   "I - ALE motion/Period=1e-3"});
    const RunParameters prm = testing::parameters(sets);
    auto solver = std::make_unique<Solver>(prm, MPI_COMM_WORLD, quiet);
    solver->setup();
    while (solver->time() < prm.end_time * (1 - 1e-12))
      {
        solver->step();
        // (the updated reference form's reference update, ours)
        if (solver->reference_update_due())
          solver =
            continue_on_updated_reference(*solver, prm, MPI_COMM_WORLD, quiet);
      }
    return solver->compute_monitors().errors;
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
    // The Eulerian form (22) with the inflow/outflow state (doc/forms.md,
    // ours): the particles are fixed, the material flows through the
    // cube's faces, and the dummy band carries the exact state of the
    // material at x and t (Psi = phi^-1(x, t), v, F_Psi = F^-1,
    // J_Psi = 1/J, theta). At 9^3, to 5e-3 s (10 steps, the waves from
    // the faces cross a third of the cube), its errors are those of the
    // total Lagrangian form to 2% (measured 2026-12-23: v, P, theta 0.07%,
    // 0.12%, 0.13% apart). Checked to fail with the band's F_Psi, J_Psi
    // and Psi left to their own laws (47c), (47d) instead of the exact
    // state: v 14%, P 3.4%, theta 3.1% apart ("no"); and with the band's
    // state taken at X = x instead of phi^-1(x, t): P 2.6%, theta 2.7%
    // apart ("no"). With F_Psi = F instead of F^-1 on the band the stress
    // error at 1e-3 s is 270 times larger.
    const auto tl    = errors(9, "total_lagrangian", true, "5e-3");
    const auto eu    = errors(9, "eulerian", true, "5e-3");
    bool       close = true;
    for (unsigned int f = 0; f < 3; ++f)
      close = close && std::abs(eu[f] - tl[f]) < 0.02 * tl[f];
    deallog << "Eulerian form, dummy band with the inflow/outflow state, "
               "9^3 to 5e-3 s: velocity, stress and temperature errors "
               "within 2% of the total Lagrangian ones: "
            << testing::yes_no(close) << std::endl;
    // With U0 = 0.02 m (A - Scene/Manufactured amplitude, ours) the
    // material moves through the particles by up to 0.028 m and the
    // band's material point matters more: the Eulerian stress error is
    // below the total Lagrangian one (measured 2026-12-24, the test's and
    // the application's set-up alike: 1.533e-2 against 1.597e-2), and
    // with the band's state taken at X = x instead of phi^-1(x, t) above
    // it (1.642e-2: "no", checked once with the test).
    const auto tl_big = errors(9, "total_lagrangian", true, "5e-3", "0.02");
    const auto eu_big = errors(9, "eulerian", true, "5e-3", "0.02");
    deallog << "Eulerian form, U0 = 0.02 m, 9^3 to 5e-3 s: stress error "
               "below the total Lagrangian one: "
            << testing::yes_no(eu_big[1] < tl_big[1]) << std::endl;
  }
  {
    // The updated reference form (20) with the reference update every 2
    // steps (ours, doc/forms.md: chi := x, F_bar_Psi := F^-1, the pair
    // graph and the dummy band's neighbourhoods built again on x), U0 =
    // 0.02 m to 5e-3 s (4 and 9 updates): second order in every field, the
    // errors within 5% of the form without updates (measured 2026-12-24:
    // 9^3 v, P, theta 3.2%, 2.4%, 2.2% below, 17^3 1.3%, 1.7%, 1.1%
    // below; 33^3 in doc/forms.md). Checked to fail (doc/forms.md) with
    // F_bar_Psi left unchanged at the update.
    const auto e9  = errors(9, "updated_reference", true, "5e-3", "0.02", "2");
    const auto e17 = errors(17, "updated_reference", true, "5e-3", "0.02", "2");
    const auto n9  = errors(9, "updated_reference", true, "5e-3", "0.02");
    const auto n17 = errors(17, "updated_reference", true, "5e-3", "0.02");
    bool       close = true;
    for (unsigned int f = 0; f < 3; ++f)
      close = close && std::abs(e9[f] - n9[f]) < 0.05 * n9[f] &&
              std::abs(e17[f] - n17[f]) < 0.05 * n17[f];
    bool second = true;
    for (unsigned int f = 0; f < 3; ++f)
      second = second && order(e9, e17, f) >= 1.8;
    deallog << "updated reference form, reference update every 2 steps, "
               "U0 = 0.02 m, 9^3 and 17^3 to 5e-3 s: every order >= 1.8: "
            << testing::yes_no(second)
            << ", errors within 5% of the form without the update: "
            << testing::yes_no(close) << std::endl;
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
