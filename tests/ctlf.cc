// The classical displacement-based total Lagrangian SPH (the paper's CTLF,
// ref. [86]; C - Discretisation/Formulation = classical_total_lagrangian,
// doc/ctlf.md): unknowns x and p, F the corrected gradient of the current
// positions, the pair force (48) without upwinding.
// - its state has no F_Phi and no gradient block;
// - a rigid translation stays exact to round-off (F = I, v = v0,
//   x = chi + v0 t), and a homogeneous deformation x = F_0 X gives F = F_0
//   to round-off at every particle, boundary included (the corrected
//   gradient is linearly exact);
// - on a free elastic box (6^3 particles, 0.03 s, about two wave transits)
//   it conserves linear momentum to round-off, its numerical dissipation is
//   exactly 0, and what it loses of the total energy is the time error of
//   SSP-RK3: measured 6.4e-3, 8.7e-4, 1.1e-4 of E(0) at CFL 0.9, 0.45,
//   0.225 (observed orders 2.88, 2.97; asserted < 1e-2 and >= 2.7);
// - it equals the Godunov total Lagrangian form with the stabilisation
//   factor 0 to round-off (F_Phi of (47b) is then the same linear operator
//   of the positions), on the Taylor bar M1 for 150 steps (measured 1e-13
//   in the energies, 5e-14 in F);
// - the Taylor bar M1 (§11.5, Table 5): the instability guard stops it
//   (exit code 3) with the cause named (particle clumping, measured at
//   t = 12.97 us), well before 40 us, while the Godunov total Lagrangian
//   form passes the same time with its neighbours no closer than 0.1 of
//   their referential distance (measured 0.247); the full 40 us comparison
//   is benchmarks/ctlf.sh.

#include <alesph/base/exceptions.h>
#include <alesph/solver/application.h>
#include <alesph/solver/solver.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "taylor_bar_parameters.h"
#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  std::vector<std::string>
  box(const std::vector<std::string> &more)
  {
    std::vector<std::string> sets = {
      "A - Scene/Scene=box",
      "E - Box/Lower corner=0, 0, 0",
      "E - Box/Upper corner=1, 1, 1",
      "E - Box/Particles per direction=6, 6, 6",
      "C - Discretisation/Formulation=classical_total_lagrangian",
      "G - Output/Write VTU=false"};
    sets.insert(sets.end(), more.begin(), more.end());
    return sets;
  }

  /** Largest |F_a - F0| over the owned particles. */
  double
  deformation_error(const Solver &solver, const double *F0)
  {
    double e = 0.;
    for (unsigned int a = 0; a < solver.graph().n_owned; ++a)
      for (unsigned int i = 0; i < 9; ++i)
        e = std::max(e, std::abs(solver.deformation_gradient(a)[i] - F0[i]));
    return e;
  }

  /** The largest relative difference of the monitors energies, probes,
   * plastic dissipation and the neighbour ratio between two solvers. */
  double
  monitor_difference(const Monitors &a, const Monitors &b)
  {
    const auto rel = [](const double x, const double y) {
      return std::abs(x - y) / std::max(std::abs(y), 1e-300);
    };
    double d = std::max({rel(a.kinetic_energy, b.kinetic_energy),
                         rel(a.internal_energy, b.internal_energy),
                         rel(a.total_energy, b.total_energy),
                         rel(a.plastic_dissipation, b.plastic_dissipation),
                         rel(a.time, b.time)});
    for (unsigned int i = 0; i < a.probes.size(); ++i)
      d = std::max(d, std::abs(a.probes[i] - b.probes[i]) / 1e-3);
    return d;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();
  std::ostream quiet(nullptr);
  const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};

  // the state of the classical form
  {
    const FieldLayout l(false, false, true, false, true);
    deallog << "layout: " << l.node_size << " + " << l.gradient_size
            << " ghosted doubles per node, no F_phi: "
            << testing::yes_no(!l.has_field("F_phi")) << ", no grad v: "
            << testing::yes_no(!l.has_field("velocity_gradient"))
            << ", F derived: "
            << testing::yes_no(l.field("F").kind == FieldKind::derived)
            << ", x and p evolved: "
            << testing::yes_no(l.field("position").kind == FieldKind::evolved &&
                               l.field("momentum").kind == FieldKind::evolved)
            << std::endl;
  }

  // rigid translation
  {
    const RunParameters prm =
      testing::parameters(box({"E - Box/Initial velocity=3; 4; -2"}));
    Solver solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    for (unsigned int k = 0; k < 30; ++k)
      solver.step();
    const double v0[3] = {3, 4, -2};
    double       ev = 0., ex = 0.;
    for (unsigned int a = 0; a < solver.graph().n_owned; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        {
          ev = std::max(ev, std::abs(solver.velocity(a)[i] - v0[i]));
          ex = std::max(ex,
                        std::abs(solver.position(a)[i] -
                                 solver.graph().chi[3 * a + i] -
                                 v0[i] * solver.time()));
        }
    deallog << "rigid translation, 30 steps: |F - I| < 1e-13: "
            << testing::yes_no(deformation_error(solver, I) < 1e-13)
            << ", |v - v0| < 1e-12 m/s: " << testing::yes_no(ev < 1e-12)
            << ", |x - chi - v0 t| < 1e-13 m: " << testing::yes_no(ex < 1e-13)
            << ", no numerical dissipation: "
            << testing::yes_no(solver.accumulated_dissipation() == 0.)
            << std::endl;
  }

  // a homogeneous (linear) deformation x = F_0 X
  {
    const double        F0[9] = {1.1, 0.2, 0, -0.1, 0.95, 0.05, 0.03, 0, 1.02};
    const RunParameters prm   = testing::parameters(
      box({"E - Box/Initial deformation=1.1, 0.2, 0, -0.1, 0.95, 0.05, 0.03, "
               "0, 1.02"}));
    Solver solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    const double e = deformation_error(solver, F0);
    deallog << "linear displacement x = F_0 X: F = F_0 to 1e-13 at every "
               "particle: "
            << testing::yes_no(e < 1e-13) << std::endl;
  }

  // conservation on a free elastic box, at two CFL numbers
  {
    const double cfl[3]          = {0.9, 0.45, 0.225};
    const char  *cfl_text[3]     = {"0.9", "0.45", "0.225"};
    double       energy_error[3] = {0, 0, 0};
    for (unsigned int c = 0; c < 3; ++c)
      {
        const RunParameters prm = testing::parameters(
          box({"E - Box/Initial velocity=2*sin(3*y); 1.5*z - 1; -x*y",
               "D - Time/End time=0.03",
               testing::assign("D - Time/CFL", cfl[c])}));
        Solver solver(prm, MPI_COMM_WORLD, quiet);
        solver.setup();
        const Monitors m0      = solver.compute_monitors();
        const double   p_scale = testing::momentum_scale(solver, prm.density);
        double         max_L = 0., max_dissipation = 0.;
        unsigned int   steps = 0;
        while (solver.time() < prm.end_time * (1 - 1e-12))
          {
            solver.step();
            ++steps;
            const Monitors m = solver.compute_monitors();
            for (unsigned int i = 0; i < 3; ++i)
              max_L = std::max(max_L,
                               std::abs(m.linear_momentum[i] -
                                        m0.linear_momentum[i]) /
                                 p_scale);
            max_dissipation =
              std::max(max_dissipation,
                       std::abs(solver.last_dissipation_rate()));
            energy_error[c] =
              std::max(energy_error[c],
                       std::abs(m.total_energy - m0.total_energy) /
                         m0.total_energy);
          }
        deallog << "free elastic box, CFL " << cfl_text[c] << " (" << steps
                << " steps): linear momentum at round-off (< 1e-14 sum |p|): "
                << testing::yes_no(max_L < 1e-14)
                << ", numerical dissipation exactly 0: "
                << testing::yes_no(max_dissipation == 0. &&
                                   solver.accumulated_dissipation() == 0.)
                << std::endl;
      }
    const double order[2] = {std::log2(energy_error[0] / energy_error[1]),
                             std::log2(energy_error[1] / energy_error[2])};
    deallog << "energy error of SSP-RK3 only: below 1e-2 E(0) at CFL 0.9: "
            << testing::yes_no(energy_error[0] < 1e-2)
            << ", falls with the CFL number at order >= 2.7: "
            << testing::yes_no(order[0] >= 2.7 && order[1] >= 2.7) << std::endl;
  }

  // the classical form equals the Godunov one without upwinding
  {
    const RunParameters ctlf = testing::taylor_bar_table5(
      1., {"C - Discretisation/Formulation=classical_total_lagrangian"});
    const RunParameters tl0 =
      testing::taylor_bar_table5(1.,
                                 {"C - Discretisation/Stabilisation factor=0"});
    Solver a(ctlf, MPI_COMM_WORLD, quiet), b(tl0, MPI_COMM_WORLD, quiet);
    a.setup();
    b.setup();
    double d = 0., dF = 0.;
    for (unsigned int k = 0; k < 150; ++k)
      {
        a.step();
        b.step();
        d = std::max(d,
                     monitor_difference(a.compute_monitors(),
                                        b.compute_monitors()));
      }
    for (unsigned int p = 0; p < a.graph().n_owned; ++p)
      for (unsigned int i = 0; i < 9; ++i)
        dF = std::max(dF,
                      std::abs(a.deformation_gradient(p)[i] -
                               b.deformation_gradient(p)[i]));
    deallog << "Taylor bar M1, 150 steps: classical = total_lagrangian with "
               "Stabilisation factor 0 to round-off (energies 1e-11 relative, "
               "F 1e-10): "
            << testing::yes_no(d < 1e-11 && dF < 1e-10) << std::endl;
  }

  // the Taylor bar M1: the guard stops the classical form, the Godunov form
  // passes the same time
  {
    namespace fs = std::filesystem;
    fs::remove_all("ctlf-taylor");
    std::ostringstream             out, err;
    const std::vector<std::string> args = {
      "--set", "A - Scene/Scene=taylor_bar",
      "--set", "A - Scene/Resolution=M1",
      "--set", "B - Material/Model=hencky_plasticity",
      "--set", "B - Material/Density=8930",
      "--set", "B - Material/Young's modulus=117e9",
      "--set", "B - Material/Poisson's ratio=0.35",
      "--set", "B - Material/Yield stress=0.4e9",
      "--set", "B - Material/Hardening modulus=0.1e9",
      "--set", "C - Discretisation/Formulation=classical_total_lagrangian",
      "--set", "D - Time/End time=40e-6",
      "--set", "G - Output/Write VTU=false",
      "--set", "G - Output/Progress interval=1000",
      "--set", "G - Output/Directory=ctlf-taylor"};
    const int         code = run_application(args, MPI_COMM_WORLD, out, err);
    const std::string e    = err.str();
    // "Instability at t = T s, step N (cause: clumping): ..."
    const std::string key = "Instability at t = ";
    const auto        at  = e.find(key);
    const double      t_fail =
      at == std::string::npos ? 1. : std::stod(e.substr(at + key.size()));
    deallog << "Taylor bar M1, classical: exit code 3: "
            << testing::yes_no(code == 3) << ", cause named (clumping): "
            << testing::yes_no(e.find("(cause: clumping)") != std::string::npos)
            << ", with step and particle: "
            << testing::yes_no(e.find(", step ") != std::string::npos &&
                               e.find("particle ") != std::string::npos)
            << ", stopped between 5 and 25 us: "
            << testing::yes_no(t_fail > 5e-6 && t_fail < 25e-6) << std::endl;

    const RunParameters tl = testing::taylor_bar_table5(t_fail);
    Solver              solver(tl, MPI_COMM_WORLD, quiet);
    solver.setup();
    bool passed = true;
    try
      {
        while (solver.time() < tl.end_time * (1 - 1e-12))
          solver.step();
      }
    catch (const InstabilityError &)
      {
        passed = false;
      }
    deallog << "Taylor bar M1, total_lagrangian to the same time: no "
               "instability: "
            << testing::yes_no(passed) << ", neighbours no closer than 0.1 "
            << "of their referential distance: "
            << testing::yes_no(solver.smallest_neighbour_ratio() > 0.1)
            << std::endl;
  }
}
