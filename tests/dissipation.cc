// Twisting column (§11.4), M1, to t = 0.1 s in the Total Lagrangian form:
// the numerical dissipation (64) is >= 0 at every step, and it is what the
// body loses: E(t) + accumulated dissipation = E(0) up to the time
// discretisation error, which falls at third order with the CFL number.
// A block driven by a prescribed face velocity: E(t) + D(t) = E(0) + W_ext(t)
// with W_ext the work of the support reactions (monitor external_work), to
// the same third-order error; an unstable driven run is stopped by the
// energy check, which accounts for that work; the same block with ALE
// (prescribed and solved motion) closes the same balance. A cantilever under
// gravity: the same balance with the work of the body force.

#include <alesph/base/exceptions.h>
#include <alesph/solver/solver.h>

#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  struct Result
  {
    double min_rate = 1e300;
    double gap      = 0;
    double lost     = 0;
    double twist    = 0;
  };

  Result
  run(const double       cfl,
      const std::string &reconstruction,
      const std::string &formulation = "total_lagrangian",
      const std::string &material    = "neo_hookean",
      const std::string &resolution  = "M1")
  {
    std::ostream        quiet(nullptr);
    const RunParameters prm = testing::parameters(
      {"A - Scene/Resolution=" + resolution,
       testing::assign("D - Time/CFL", cfl),
       "C - Discretisation/Reconstruction=" + reconstruction,
       "C - Discretisation/Formulation=" + formulation,
       "B - Material/Model=" + material,
       "G - Output/Write VTU=false"});
    Solver solver(prm, MPI_COMM_WORLD, quiet);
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
    return r;
  }

  // unit block at rest, clamped at y = 0, its face y = 1 pulled and sheared
  // by a prescribed velocity, to t = 0.02 s
  RunParameters
  driven_block(const double cfl, std::vector<std::string> sets = {})
  {
    // (the defaults first: @p sets override them)
    sets.insert(sets.begin(),
                {"A - Scene/Scene=box",
                 "E - Box/Lower corner=0, 0, 0",
                 "E - Box/Upper corner=1, 1, 1",
                 "E - Box/Particles per direction=7, 7, 7",
                 "E - Box/Face y-/Condition=clamped",
                 "E - Box/Face y+/Condition=velocity",
                 "E - Box/Face y+/Velocity=2*sin(pi*t/0.01); "
                 "5*sin(pi*t/0.02); 0",
                 "D - Time/End time=0.02",
                 testing::assign("D - Time/CFL", cfl),
                 "G - Output/Write VTU=false"});
    return testing::parameters(sets);
  }

  // a 1 x 4 x 1 m cantilever clamped at y = 0, pulled down by gravity
  RunParameters
  hanging_cantilever(const double cfl)
  {
    return testing::parameters({"A - Scene/Scene=box",
                                "E - Box/Lower corner=0, 0, 0",
                                "E - Box/Upper corner=1, 4, 1",
                                "E - Box/Particles per direction=5, 17, 5",
                                "E - Box/Face y-/Condition=clamped",
                                "A - Scene/Gravity=0, 0, -500",
                                "D - Time/End time=0.05",
                                testing::assign("D - Time/CFL", cfl),
                                "G - Output/Write VTU=false"});
  }

  struct DrivenResult
  {
    double gap = 0, work = 0, energy = 0;
    /** the balance was tracked and W_ext finite at every step */
    bool tracked = true;
  };

  DrivenResult
  run_driven(const RunParameters &prm)
  {
    std::ostream quiet(nullptr);
    Solver       solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    DrivenResult r;
    while (solver.time() < prm.end_time * (1 - 1e-12))
      {
        solver.step();
        const Monitors m = solver.compute_monitors();
        r.work           = std::max(r.work, std::abs(m.external_work));
        r.gap            = std::max(r.gap,
                         std::abs(m.total_energy +
                                  m.accumulated_numerical_dissipation -
                                  m.external_work));
        r.energy         = m.total_energy;
        r.tracked =
          r.tracked && m.energy_tracked && std::isfinite(m.external_work) &&
          std::abs(m.energy_balance -
                   (m.total_energy + m.accumulated_numerical_dissipation -
                    m.external_work)) <=
            1e-12 * std::max(1., std::abs(m.external_work));
      }
    r.gap /= r.work;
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
  deallog << "linear reconstruction, CFL 0.9: dissipation rate >= 0 at "
             "every step: "
          << testing::yes_no(r1.min_rate >= 0.) << std::endl;
  deallog << "energy balance E + D = E(0) within 5% at CFL 0.9: "
          << testing::yes_no(std::abs(r1.gap) < 0.05)
          << ", within 1% at CFL 0.45: "
          << testing::yes_no(std::abs(r2.gap) < 0.01)
          << ", error ratio >= 6 (third order in time): "
          << testing::yes_no(std::abs(r1.gap / r2.gap) >= 6.) << std::endl;
  // The numerical dissipation is a discretisation error: from M1 (dx =
  // 1/4 m) to M2 (dx = 1/6 m) the dissipated fraction of E(0) must fall at
  // an order >= 1.5 in dx (measured: 20.3% -> 9.3%, order 1.9; M3 4.2%,
  // doc/architecture.md). The tip twist at probe A at t = 0.1 s: the M3 run
  // of benchmarks/foundation.sh reaches 6.254 rad (doc/architecture.md);
  // M1 and M2 are within 3.7% of it, asserted to 5% (a change of the
  // dynamics, e.g. a wrong shear stiffness or a lost upwinding factor,
  // moves it by more).
  const Result m2 = run(0.9, "linear", "total_lagrangian", "neo_hookean", "M2");
  const double twist_ref = 6.254; // M3, doc/architecture.md
  deallog << "dissipated fraction of E(0) falls from M1 to M2 at order >= "
             "1.5 in dx: "
          << testing::yes_no(m2.lost > 0. &&
                             std::log(r1.lost / m2.lost) / std::log(1.5) >= 1.5)
          << ", tip twist at probe A within 5% of the M3 reference "
             "6.254 rad at M1: "
          << testing::yes_no(std::abs(r1.twist - twist_ref) < 0.05 * twist_ref)
          << ", at M2: "
          << testing::yes_no(std::abs(m2.twist - twist_ref) < 0.05 * twist_ref)
          << std::endl;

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

  {
    const DrivenResult d1 = run_driven(driven_block(0.9)),
                       d2 = run_driven(driven_block(0.45));
    deallog << "driven block: E + D - W_ext = E(0) = 0 within 0.1% of the work "
               "at CFL 0.9: "
            << testing::yes_no(d1.gap < 1e-3)
            << ", error ratio >= 6 at CFL 0.45: "
            << testing::yes_no(d1.gap / d2.gap >= 6.)
            << ", work put in > 0 and the body holds most of it: "
            << testing::yes_no(d1.work > 0. && d1.energy > 0.5 * d1.work)
            << std::endl;

    // the same block with ALE: the reactions' power with the node's
    // momentum Omega J_Psi rho v and its rate (EnergyBudget::
    // external_power); the prescribed motion (79) and a solved one that
    // moves (F bar = full, zeta = 0.5, gamma = 0.1). Measured 2026-12-21:
    // balance 2.5e-4 / 2.8e-4 of the work, W_ext 0.14% above the total
    // Lagrangian run's; without the mass rate Omega dJ_Psi/dt in the
    // reaction the solved case's balance is 8.3e-4
    const DrivenResult p1 =
      run_driven(driven_block(0.9,
                              {"C - Discretisation/Formulation=ale",
                               "I - ALE motion/Motion=sinusoidal"}));
    const DrivenResult s1 =
      run_driven(driven_block(0.9,
                              {"C - Discretisation/Formulation=ale",
                               "I - ALE motion/Motion=solved",
                               "I - ALE motion/F bar=full",
                               "I - ALE motion/Zeta=0.5",
                               "I - ALE motion/Gamma=0.1"}));
    deallog << "driven block with ALE: W_ext tracked and finite, prescribed "
               "motion: "
            << testing::yes_no(p1.tracked)
            << ", solved motion: " << testing::yes_no(s1.tracked)
            << "; E + D - W_ext = 0 within 5e-4 of the work, prescribed: "
            << testing::yes_no(p1.gap < 5e-4)
            << ", solved: " << testing::yes_no(s1.gap < 5e-4)
            << "; W_ext within 1% of the total Lagrangian run's: "
            << testing::yes_no(std::abs(p1.work - d1.work) < 0.01 * d1.work &&
                               std::abs(s1.work - d1.work) < 0.01 * d1.work)
            << std::endl;

    // heat put in through a face (Mie-Gruneisen, Q_B = -1e7 W/m^2 on the
    // 0.2 x 0.2 m face y+ of prm/box.prm's block at rest, to 0.01 s): W_ext
    // counts it, -Q_B A t = 4000 J, and the balance closes (measured
    // -4.4e-5 of it)
    {
      const RunParameters prm =
        testing::parameters({"A - Scene/Scene=box",
                             "B - Material/Model=mie_gruneisen",
                             "E - Box/Lower corner=-0.1, 0, -0.1",
                             "E - Box/Upper corner=0.1, 1, 0.1",
                             "E - Box/Particles per direction=5, 21, 5",
                             "E - Box/Face y-/Condition=clamped",
                             "E - Box/Face y+/Thermal condition=heat_flux",
                             "E - Box/Face y+/Heat flux=-1e7",
                             "D - Time/End time=0.01",
                             "G - Output/Write VTU=false"});
      const DrivenResult h = run_driven(prm);
      deallog << "heated block: W_ext = -Q_B A t to 1e-9: "
              << testing::yes_no(std::abs(h.work - 4000.) < 4e-6)
              << ", E + D - W_ext = E(0) within 1e-3 of it: "
              << testing::yes_no(h.tracked && h.gap < 1e-3) << std::endl;
    }

    const DrivenResult g1 = run_driven(hanging_cantilever(0.9)),
                       g2 = run_driven(hanging_cantilever(0.45));
    deallog << "cantilever under gravity: E + D - W_ext = E(0) within 1e-4 "
               "of the work at CFL 0.9: "
            << testing::yes_no(g1.gap < 1e-4)
            << ", error ratio >= 6 at CFL 0.45: "
            << testing::yes_no(g1.gap / g2.gap >= 6.)
            << ", gravity did work: " << testing::yes_no(g1.work > 0.)
            << std::endl;

    // without upwinding at CFL 1.5 the block is unstable: E - W_ext stays
    // within 0.2% of the work to 0.02 s (the first step's start-up error,
    // 14% of that step's work, stopped the check of before, which had no
    // allowance for it), then grows from about step 20 on: stopped at step
    // 31 (0.031 s), 14% of the work (measured 2026-12-21)
    const auto stopped = [](const double end_time) {
      const RunParameters prm =
        driven_block(1.5,
                     {"C - Discretisation/Stabilisation factor=0",
                      testing::assign("D - Time/End time", end_time)});
      std::ostream quiet(nullptr);
      Solver       solver(prm, MPI_COMM_WORLD, quiet);
      solver.setup();
      std::string message;
      try
        {
          while (solver.time() < prm.end_time * (1 - 1e-12))
            solver.step();
        }
      catch (const InstabilityError &e)
        {
          message = e.what();
        }
      return message;
    };
    const std::string early = stopped(0.02), late = stopped(0.1);
    deallog << "driven block without upwinding at CFL 1.5: not stopped by "
               "0.02 s: "
            << testing::yes_no(early.empty())
            << ", stopped by the energy check, net of the external work, by "
               "0.1 s: "
            << testing::yes_no(
                 late.find("energy growth") != std::string::npos &&
                 late.find("minus the external work") != std::string::npos)
            << std::endl;
  }

  const Result r3 = run(0.9, "linear_limited");
  deallog << "limited linear reconstruction: dissipation rate >= 0 at every "
             "step: "
          << testing::yes_no(r3.min_rate >= 0.)
          << ", dissipates more than unlimited: "
          << testing::yes_no(r3.lost > r1.lost) << std::endl;
}
