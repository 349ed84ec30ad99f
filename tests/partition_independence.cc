// The same scene on 2 ranks and on 1 rank gives the same monitors to 1e-10
// relative at every step: twisting column M1 (clamped, upwinding, probes),
// rotating column M1 with the angular momentum projection, and the twisting
// column with the prescribed ALE motion and Mie-Gruneisen thermo-elasticity
// (entropy transport and heat conduction across the partition), and the
// Taylor bar M1 with Hencky plasticity (plastic dissipation monitored),
// total Lagrangian and ALE, and the ALE one with multirate steps (ours,
// doc/multirate.md: every rank runs the same level recursion) to 10 us,
// where its steps span 2 levels, with the free and the consistent remap
// energy; the 2 ranks move to the partition of the levels on the way
// (Multirate partition = levels). And with heat: the necking bar of
// prm/stretching_bar.prm (ALE, the solved motion, thermo-plasticity with
// conduction, the consistent remap energy) with multirate steps to 13 us,
// where they span 2 levels (from 12 us on): the entropy (47e) of the level
// steps, its pair rates across levels refluxed, across the partition.

#include <alesph/scenes/ale_motion.h>
#include <alesph/solver/solver.h>

#include <memory>

#include "taylor_bar_parameters.h"
#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  /** The monitors at every step; on several ranks with multirate steps
   * the run moves to the partition of its levels when repartition_due()
   * says so (as the application does), counted in @p repartitions. */
  std::vector<Monitors>
  run(const RunParameters &prm, MPI_Comm comm, unsigned int *repartitions)
  {
    std::ostream            quiet(nullptr);
    std::unique_ptr<Solver> solver = std::make_unique<Solver>(prm, comm, quiet);
    solver->setup();
    std::vector<Monitors> history{solver->compute_monitors()};
    while (solver->time() < prm.end_time * (1 - 1e-12))
      {
        solver->take_step();
        history.push_back(solver->compute_monitors());
        if (solver->repartition_due())
          solver = continue_repartitioned(*solver, prm, comm, quiet);
      }
    if (repartitions)
      *repartitions = solver->n_repartitions();
    return history;
  }

  double
  difference(const std::vector<Monitors> &a, const std::vector<Monitors> &b)
  {
    if (a.size() != b.size())
      return 1e300;
    double     d   = 0;
    const auto rel = [&](const double x, const double y, const double scale) {
      d = std::max(d, std::abs(x - y) / std::max(scale, 1e-300));
    };
    for (unsigned int k = 0; k < a.size(); ++k)
      {
        const auto  &x = a[k], &y = b[k];
        const double e = std::max(std::abs(x.total_energy), 1e-300);
        rel(x.time, y.time, x.time + 1e-300);
        rel(x.kinetic_energy, y.kinetic_energy, e);
        rel(x.internal_energy, y.internal_energy, e);
        rel(x.plastic_dissipation, y.plastic_dissipation, e);
        if (x.extra.size() != y.extra.size())
          return 1e300;
        for (unsigned int i = 0; i < x.extra.size(); ++i)
          rel(x.extra[i], y.extra[i], e);
        rel(x.numerical_dissipation,
            y.numerical_dissipation,
            std::abs(x.numerical_dissipation) + 1e-300);
        double A = 0, P = 0;
        for (unsigned int i = 0; i < 3; ++i)
          {
            A = std::max(A, std::abs(x.angular_momentum[i]));
            P = std::max(P, std::sqrt(2. * x.kinetic_energy)); // momentum scale
          }
        for (unsigned int i = 0; i < 3; ++i)
          {
            rel(x.angular_momentum[i], y.angular_momentum[i], A);
            rel(x.linear_momentum[i], y.linear_momentum[i], P);
          }
        for (unsigned int i = 0; i < x.probes.size(); ++i)
          rel(x.probes[i], y.probes[i], std::abs(x.probes[i]) + 1e-3);
      }
    return d;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();

  const RunParameters twisting = testing::parameters(
    {"D - Time/End time=0.03", "G - Output/Write VTU=false"});
  const RunParameters rotating =
    testing::parameters({"A - Scene/Scene=rotating_column",
                         "D - Time/End time=0.01",
                         "D - Time/Angular momentum projection=true",
                         "G - Output/Write VTU=false"});

  const RunParameters ale_thermal =
    testing::parameters({// twisting column, ALE motion, Mie-Gruneisen
                         "C - Discretisation/Formulation=ale",
                         "B - Material/Model=mie_gruneisen",
                         "I - ALE motion/Period=0.1",
                         "D - Time/End time=0.01",
                         "G - Output/Write VTU=false"});

  const RunParameters taylor = testing::taylor_bar_table5(3e-6);
  // ALE plasticity: the solved motion (41) and the plastic remap (74)
  const RunParameters taylor_ale =
    testing::taylor_bar_table5(3e-6,
                               {"C - Discretisation/Formulation=ale",
                                "I - ALE motion/Motion=solved",
                                "I - ALE motion/F bar=axial_z"});

  const RunParameters taylor_ale_multirate =
    testing::taylor_bar_table5(10e-6,
                               {"C - Discretisation/Formulation=ale",
                                "I - ALE motion/Motion=solved",
                                "I - ALE motion/F bar=axial_z",
                                "I - ALE motion/Plastic remap energy=free",
                                "D - Time/Time stepping=multirate"});

  // (and with the consistent remap energy and volumetric convection
  // energy, ours: their pair fluxes at every level step)
  const RunParameters taylor_ale_multirate_consistent =
    testing::taylor_bar_table5(
      10e-6,
      {"C - Discretisation/Formulation=ale",
       "I - ALE motion/Motion=solved",
       "I - ALE motion/F bar=axial_z",
       "I - ALE motion/Plastic remap energy=consistent",
       "I - ALE motion/Volumetric convection energy=consistent",
       "D - Time/Time stepping=multirate"});

  // (the settings of prm/stretching_bar.prm)
  const RunParameters necking_multirate =
    testing::parameters({"A - Scene/Scene=stretching_bar",
                         "A - Scene/Resolution=M1",
                         "A - Scene/Stretching velocity=227",
                         "B - Material/Model=thermo_plasticity",
                         "B - Material/Density=8960",
                         "B - Material/Young's modulus=124e9",
                         "B - Material/Poisson's ratio=0.34",
                         "B - Material/Yield stress=90e6",
                         "B - Material/Hardening modulus=292e6",
                         "B - Material/Hardening exponent=0.31",
                         "B - Material/Strain rate coefficient=0.025",
                         "B - Material/Reference strain rate=1",
                         "B - Material/Softening exponent=1.09",
                         "B - Material/Transition temperature=298.15",
                         "B - Material/Melting temperature=1356",
                         "B - Material/Thermal conductivity=386",
                         "B - Material/Specific heat=383",
                         "B - Material/Thermal expansion=5e-5",
                         "B - Material/Reference temperature=573.15",
                         "C - Discretisation/Formulation=ale",
                         "D - Time/End time=13e-6",
                         "D - Time/Time stepping=multirate",
                         "G - Output/Write VTU=false",
                         "I - ALE motion/Motion=solved",
                         "I - ALE motion/Alpha=1",
                         "I - ALE motion/Gamma=0.005",
                         "I - ALE motion/Zeta=0.02",
                         "I - ALE motion/F bar=axial_z",
                         "I - ALE motion/Volumetric weight=0.02",
                         "I - ALE motion/Spring stretch=pair",
                         "I - ALE motion/Plastic remap energy=consistent"});

  for (const auto &prm : {twisting,
                          rotating,
                          ale_thermal,
                          taylor,
                          taylor_ale,
                          taylor_ale_multirate,
                          taylor_ale_multirate_consistent,
                          necking_multirate})
    {
      unsigned int repartitions = 0;
      const auto   parallel     = run(prm, MPI_COMM_WORLD, &repartitions);
      const auto   serial       = run(prm, MPI_COMM_SELF, nullptr);
      const double d            = difference(parallel, serial);
      deallog << prm.scene << " (" << prm.formulation << ", " << prm.material
              << (prm.time_stepping == "multirate" ? ", multirate" : "")
              << (prm.time_stepping == "multirate" &&
                      prm.ale_motion->plastic_remap_energy == "consistent" ?
                    ", consistent remap energy" :
                    "")
              << "): the same steps, and monitors on "
              << Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
              << " ranks equal to those on 1 rank to 1e-10 relative at every "
                 "step: "
              << testing::yes_no(d < 1e-10);
      // (multirate, Multirate partition = levels: the 2 ranks moved to a
      // partition of the levels on the way, 1 time measured, 2026-12-24)
      if (prm.time_stepping == "multirate" && prm.scene == "taylor_bar")
        deallog << ", repartitioned by the levels on the way: "
                << testing::yes_no(repartitions >= 1);
      // (with heat: 2 levels at the end, on 1 rank and on 2)
      if (prm.time_stepping == "multirate" && prm.scene == "stretching_bar")
        deallog << ", 2 levels at the end: "
                << testing::yes_no(parallel.back().extra.back() == 2. &&
                                   serial.back().extra.back() == 2.);
      deallog << std::endl;
    }
}
