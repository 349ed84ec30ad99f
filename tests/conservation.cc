// Rotating column (§11.3), M1, short run, total Lagrangian and with the
// prescribed ALE motion of Table 3: linear momentum stays at round-off (the
// pair forces (48), (54a) are antisymmetric); the angular momentum
// projection (75)-(78) on the stage forces keeps the angular momentum
// constant to 1e-12 relative in both forms, and without it the angular
// momentum drifts measurably (so the projection is what holds it).
//
// With ALE the positions Phi move with v_hat = v + F W, not with v, and the
// stage positions and the convective moments v_hat x P of the projection are
// those derived in MomentumProjection::project_stage_forces (doc/ale.md).
// Nothing resets the momenta after the step: the claim can fail (a wrong
// stage position or convective term leaves a drift of the order of the
// unprojected one, 1e-8 or more here).

#include <alesph/base/exceptions.h>
#include <alesph/solver/solver.h>

#include <array>
#include <iostream>
#include <memory>

#include "taylor_bar_parameters.h"
#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  /**
   * The settings of the free box whose middle the initial velocity crushes,
   * off-centre (rho_X 1100 kg/m^3, E 17 MPa, nu 0.45, 5 x 21 x 5
   * particles, to 4 ms), stepped by @p stepping, with @p more settings.
   */
  std::vector<std::string>
  crushed_box(const std::string &stepping, std::vector<std::string> more)
  {
    std::vector<std::string> sets = {
      "A - Scene/Scene=box",
      "B - Material/Density=1100",
      "B - Material/Young's modulus=17e6",
      "B - Material/Poisson's ratio=0.45",
      "D - Time/End time=0.004",
      "D - Time/Time stepping=" + stepping,
      "E - Box/Lower corner=-0.1, 0, -0.1",
      "E - Box/Upper corner=0.1, 1, 0.1",
      "E - Box/Particles per direction=5, 21, 5",
      "E - Box/Initial velocity=5 * z + 2 * y; -80 * tanh(20 * (y - 0.4)); "
      "5 * x",
      "G - Output/Write VTU=false"};
    sets.insert(sets.end(), more.begin(), more.end());
    return sets;
  }

  /**
   * Run @p prm to its end: the largest drift of the linear momentum over
   * the run (over the body's momentum scale sum_a |p_a|), the most levels
   * a step took (1 with the global step) and the final energy balance over
   * E(0).
   */
  std::array<double, 3>
  momentum_levels_balance(const RunParameters &prm, std::ostream &quiet)
  {
    Solver solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    const Monitors m0         = solver.compute_monitors();
    const double   p_scale    = testing::momentum_scale(solver, prm.density);
    double         max_p      = 0.;
    double         max_levels = 1.;
    while (solver.time() < prm.end_time * (1 - 1e-12))
      {
        solver.take_step();
        const Monitors m = solver.compute_monitors();
        for (unsigned int i = 0; i < 3; ++i)
          max_p =
            std::max(max_p,
                     std::abs(m.linear_momentum[i] - m0.linear_momentum[i]) /
                       p_scale);
        if (prm.time_stepping == "multirate")
          max_levels = std::max(max_levels, m.extra.back());
      }
    const Monitors m = solver.compute_monitors();
    return {{max_p, max_levels, m.energy_balance / m0.total_energy}};
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();
  std::ostream quiet(nullptr);

  // (and the forms of §4, doc/forms.md: the updated reference form (20)
  // with F_bar_Psi = I takes the total Lagrangian stage positions of the
  // projection, W = 0, and gives its energy to round-off (measured
  // 2026-12-23, to 0.05 s: 1e-14 relative; with the ALE stage positions,
  // equivalent for the momenta, 4e-4 of E(0) apart, which this check
  // caught); the velocity-shifting form (19) refuses the projection)
  double tl_energy = 0.;
  for (const std::string formulation :
       {"total_lagrangian", "ale", "updated_reference", "velocity_shifting"})
    for (const bool projection : {true, false})
      {
        if (formulation == "velocity_shifting" && projection)
          continue;
        std::vector<std::string> sets = {
          "A - Scene/Scene=rotating_column",
          "A - Scene/Resolution=M1",
          "D - Time/End time=0.01",
          std::string("D - Time/Angular momentum projection=") +
            (projection ? "true" : "false"),
          "C - Discretisation/Formulation=" + formulation,
          "G - Output/Write VTU=false"};
        // (a total Lagrangian run refuses ALE motion parameters)
        if (formulation == "ale")
          sets.push_back("I - ALE motion/Period=0.5"); // Table 3
        const RunParameters prm = testing::parameters(sets);
        Solver              solver(prm, MPI_COMM_WORLD, quiet);
        solver.setup();
        const Monitors m0      = solver.compute_monitors();
        const double   p_scale = testing::momentum_scale(solver, prm.density);
        const double   A0      = m0.angular_momentum[2];
        double         max_L = 0, max_dA = 0;
        while (solver.time() < prm.end_time * (1 - 1e-12))
          {
            solver.step();
            const Monitors m = solver.compute_monitors();
            for (unsigned int i = 0; i < 3; ++i)
              {
                max_L =
                  std::max(max_L, std::abs(m.linear_momentum[i]) / p_scale);
                max_dA = std::max(max_dA,
                                  std::abs(m.angular_momentum[i] -
                                           m0.angular_momentum[i]) /
                                    std::abs(A0));
              }
          }
        const double E = solver.compute_monitors().total_energy;
        if (formulation == "total_lagrangian" && projection)
          tl_energy = E;
        deallog << formulation << (projection ? ", with" : ", without")
                << " projection";
        deallog << ": linear momentum at round-off (< 1e-14 sum |p|): "
                << testing::yes_no(max_L < 1e-14);
        if (formulation == "updated_reference" && projection)
          deallog << ", energy equal to the total Lagrangian run's to "
                     "1e-12 relative: "
                  << testing::yes_no(std::abs(E - tl_energy) <
                                     1e-12 * std::abs(tl_energy));
        if (projection)
          deallog << ", angular momentum constant to 1e-12 relative: "
                  << testing::yes_no(max_dA < 1e-12) << std::endl;
        else
          deallog << ", angular momentum drifts by more than 1e-8 relative: "
                  << testing::yes_no(max_dA > 1e-8) << std::endl;
      }

  // The reference update of the updated reference form (20) (ours, the
  // re-referencing of the paper's refs. [33, 37]; doc/forms.md): the
  // rotating column with chi := x, F_Phi := I, F_bar_Psi := F^-1 and the
  // pair graph built again every 5 steps. At each update the mass
  // sum Omega J_Psi rho_X, the linear and angular momenta and the kinetic
  // and stored energies are unchanged to round-off (F and v unchanged per
  // particle, Omega_new = J_Phi Omega, the densities per referential
  // volume divided by J_Phi); over the run the linear momentum stays at
  // round-off, the projection (75)-(78) keeps the angular momentum, and
  // the energy balance closes as the total Lagrangian run's does.
  // Measured 2026-12-24 (to 0.02 s, 3 updates): see doc/forms.md. Checked
  // to fail (doc/forms.md): the mass and energy checks when the momentum is
  // not divided by J_Phi at the update, the momentum checks when the
  // volumes are not scaled by J_Phi.
  {
    const auto run = [&](const std::string &formulation,
                         const std::string &interval,
                         const std::string &model) {
      const RunParameters prm = testing::parameters(
        {"A - Scene/Scene=rotating_column",
         "B - Material/Model=" + model,
         "A - Scene/Resolution=M1",
         "D - Time/End time=0.02",
         "D - Time/Angular momentum projection=true",
         "C - Discretisation/Formulation=" + formulation,
         "C - Discretisation/Reference update interval=" + interval,
         "G - Output/Write VTU=false"});
      auto solver = std::make_unique<Solver>(prm, MPI_COMM_WORLD, quiet);
      solver->setup();
      const auto mass = [&]() {
        double m = 0.;
        for (unsigned int a = 0; a < solver->graph().n_owned; ++a)
          m += solver->graph().volume[a] * solver->state().J_psi[a];
        return Utilities::MPI::sum(m, MPI_COMM_WORLD) * prm.density;
      };
      const Monitors m0      = solver->compute_monitors();
      const double   p_scale = testing::momentum_scale(*solver, prm.density);
      const double   A0      = std::abs(m0.angular_momentum[2]);
      const double   E0      = m0.total_energy;
      double jump_M = 0., jump_p = 0., jump_L = 0., jump_E = 0., max_p = 0.,
             max_dA = 0., max_balance = 0.;
      unsigned int updates = 0;
      try
        {
          while (solver->time() < prm.end_time * (1 - 1e-12))
            {
              solver->step();
              if (solver->reference_update_due())
                {
                  const Monitors b  = solver->compute_monitors();
                  const double   Mb = mass();
                  solver            = continue_on_updated_reference(*solver,
                                                         prm,
                                                         MPI_COMM_WORLD,
                                                         quiet);
                  const Monitors a  = solver->compute_monitors();
                  ++updates;
                  jump_M = std::max(jump_M, std::abs(mass() - Mb) / Mb);
                  for (unsigned int i = 0; i < 3; ++i)
                    {
                      jump_p = std::max(jump_p,
                                        std::abs(a.linear_momentum[i] -
                                                 b.linear_momentum[i]) /
                                          p_scale);
                      jump_L = std::max(jump_L,
                                        std::abs(a.angular_momentum[i] -
                                                 b.angular_momentum[i]) /
                                          A0);
                    }
                  jump_E = std::max(
                    {jump_E,
                     std::abs(a.kinetic_energy - b.kinetic_energy) / E0,
                     std::abs(a.internal_energy - b.internal_energy) / E0,
                     std::abs(a.energy_balance - b.energy_balance) / E0});
                }
              const Monitors m = solver->compute_monitors();
              for (unsigned int i = 0; i < 3; ++i)
                {
                  max_p =
                    std::max(max_p, std::abs(m.linear_momentum[i]) / p_scale);
                  max_dA = std::max(max_dA,
                                    std::abs(m.angular_momentum[i] -
                                             m0.angular_momentum[i]) /
                                      A0);
                }
              max_balance =
                std::max(max_balance, std::abs(m.energy_balance) / E0);
            }
        }
      catch (const InstabilityError &)
        {
          // (the run stopped: every check "no")
          jump_M = jump_p = jump_L = jump_E = max_p = max_dA = max_balance =
            1e300;
        }
      return std::array<double, 8>{{double(updates),
                                    jump_M,
                                    jump_p,
                                    jump_L,
                                    jump_E,
                                    max_p,
                                    max_dA,
                                    max_balance}};
    };
    for (const std::string model : {"neo_hookean", "mie_gruneisen"})
      {
        const auto tl = run("total_lagrangian", "0", model);
        const auto ur = run("updated_reference", "5", model);
        deallog
          << "updated_reference (20) with a reference update every 5 "
             "steps, rotating column, "
          << model << ": 3 or more updates: " << testing::yes_no(ur[0] >= 3)
          << "; at each, the mass constant to 1e-14 relative: "
          << testing::yes_no(ur[1] < 1e-14)
          << ", linear momentum to 1e-14 sum |p|: "
          << testing::yes_no(ur[2] < 1e-14)
          << ", angular momentum to 1e-13 relative: "
          << testing::yes_no(ur[3] < 1e-13)
          << ", kinetic and stored energy and the balance to 1e-13 E(0): "
          << testing::yes_no(ur[4] < 1e-13)
          << "; over the run the linear momentum at round-off (< 1e-14 sum "
             "|p|): "
          << testing::yes_no(ur[5] < 1e-14)
          << ", the angular momentum constant to 1e-12: "
          << testing::yes_no(ur[6] < 1e-12)
          << ", the balance within 1.5 times the total Lagrangian run's: "
          << testing::yes_no(ur[7] < 1.5 * tl[7]) << std::endl;
      }
  }

  // The velocity-shifting form (19) (doc/forms.md), Fickian law with
  // A = 0.1 (ten times the default), on a free box whose middle the
  // initial velocity crushes, off-centre (the box of the multirate check
  // below; a mirror-symmetric state would cancel momentum errors): the
  // shift moves mass and momentum between the particles by the pair fluxes
  // of (47d) and (48) with H_Psi = I, antisymmetric pair by pair, so the
  // linear momentum stays at round-off and so does the mass
  // sum_a Omega_a J_Psi rho_X of (19c), while the particles do move
  // through the material (Psi != chi) and the density ratio J_Psi leaves 1.
  // The first check fails when the momentum update divides the force by
  // J_Psi (p_X of (19a) taken per material volume: the forces no longer
  // cancel in sum_a Omega_a p_a: 1.9e-3 of sum |p| measured), the third
  // and fourth when the shift is off. (Measured 2026-12-23: momentum
  // 1.1e-15, mass 2.7e-15, |J_Psi - 1| up to 0.016, Psi - chi up to
  // 8.7e-4 m.)
  {
    const RunParameters prm = testing::parameters(
      {"A - Scene/Scene=box",
       "B - Material/Density=1100",
       "B - Material/Young's modulus=17e6",
       "B - Material/Poisson's ratio=0.45",
       "C - Discretisation/Formulation=velocity_shifting",
       "C - Discretisation/Shifting law=fickian",
       "C - Discretisation/Shifting coefficient=0.1",
       "D - Time/End time=0.004",
       "E - Box/Lower corner=-0.1, 0, -0.1",
       "E - Box/Upper corner=0.1, 1, 0.1",
       "E - Box/Particles per direction=5, 21, 5",
       "E - Box/Initial velocity=5 * z + 2 * y; -80 * tanh(20 * (y - 0.4)); "
       "5 * x",
       "G - Output/Write VTU=false"});
    Solver solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    const auto mass = [&]() {
      double m = 0.;
      for (unsigned int a = 0; a < solver.graph().n_owned; ++a)
        m += solver.graph().volume[a] * solver.state().J_psi[a];
      return Utilities::MPI::sum(m, MPI_COMM_WORLD) * prm.density;
    };
    const Monitors m0      = solver.compute_monitors();
    const double   M0      = mass();
    const double   p_scale = testing::momentum_scale(solver, prm.density);
    double         max_L = 0, max_dM = 0, max_dJ = 0, max_moved = 0;
    while (solver.time() < prm.end_time * (1 - 1e-12))
      {
        solver.step();
        const Monitors m = solver.compute_monitors();
        for (unsigned int i = 0; i < 3; ++i)
          max_L =
            std::max(max_L,
                     std::abs(m.linear_momentum[i] - m0.linear_momentum[i]) /
                       p_scale);
        max_dM = std::max(max_dM, std::abs(mass() - M0) / M0);
      }
    for (unsigned int a = 0; a < solver.graph().n_owned; ++a)
      {
        max_dJ   = std::max(max_dJ, std::abs(solver.state().J_psi[a] - 1.));
        double d = 0.;
        for (unsigned int i = 0; i < 3; ++i)
          d += std::pow(solver.state().material_position[3 * a + i] -
                          solver.graph().chi[3 * a + i],
                        2);
        max_moved = std::max(max_moved, std::sqrt(d));
      }
    max_dJ    = Utilities::MPI::max(max_dJ, MPI_COMM_WORLD);
    max_moved = Utilities::MPI::max(max_moved, MPI_COMM_WORLD);
    deallog << "velocity_shifting (19), Fickian law (A = 0.1), free crushed "
               "box: linear momentum at round-off (< 1e-14 sum |p|): "
            << testing::yes_no(max_L < 1e-14)
            << ", mass sum Omega J_Psi rho_X constant to 1e-13 relative: "
            << testing::yes_no(max_dM < 1e-13)
            << ", J_Psi leaves 1 by more than 1e-4: "
            << testing::yes_no(max_dJ > 1e-4)
            << ", material points move by more than 1e-4 m: "
            << testing::yes_no(max_moved > 1e-4) << std::endl;
  }

  // The Eulerian form (22) (doc/forms.md) in the box with rollers on all six
  // faces (no mass crosses them), a standing longitudinal wave and a shear
  // velocity tangential to the walls: the particles do not move (positions
  // equal to chi and F_Phi = I bit for bit), the material flows through
  // them (Psi != chi, J_Psi != 1), the mass sum Omega_a J_Psi rho_X is
  // constant to round-off, the energy balance closes, and the kinetic
  // energy follows the total Lagrangian run of the same scene (the two
  // forms differ by O(displacement / wavelength) here). Measured
  // 2026-12-23 (23 steps to 4 ms): mass 3.0e-15, |J_Psi - 1| up to 0.055,
  // |Psi - chi| up to 9.0e-3 m, balance up to 5.7e-3 E(0) (the total
  // Lagrangian run's: 5.4e-3), kinetic and total energy 1.6e-3 and 1.4e-3
  // E(0) from the total Lagrangian ones. Checked to fail: the positions
  // check when the particles are integrated (with v_hat = 0 the RK
  // combinations 3/4 x + 1/4 x alone move them by round-off), the J_Psi
  // check when J_Psi is not evolved, and the run stops for energy growth
  // at step 1 when W = +F_Psi v (the wrong sign).
  {
    const auto run = [&](const std::string &formulation) {
      const RunParameters prm = testing::parameters(
        {"A - Scene/Scene=box",
         "B - Material/Density=1100",
         "B - Material/Young's modulus=17e6",
         "B - Material/Poisson's ratio=0.45",
         "C - Discretisation/Formulation=" + formulation,
         "D - Time/End time=0.004",
         "E - Box/Lower corner=-0.1, 0, -0.1",
         "E - Box/Upper corner=0.1, 1, 0.1",
         "E - Box/Particles per direction=5, 21, 5",
         "E - Box/Initial velocity=8 * cos(5 * pi * x) * sin(pi * y); "
         "20 * sin(pi * y); 0",
         "E - Box/Face x-/Condition=roller",
         "E - Box/Face x+/Condition=roller",
         "E - Box/Face y-/Condition=roller",
         "E - Box/Face y+/Condition=roller",
         "E - Box/Face z-/Condition=roller",
         "E - Box/Face z+/Condition=roller",
         "G - Output/Write VTU=false"});
      auto solver = std::make_unique<Solver>(prm, MPI_COMM_WORLD, quiet);
      solver->setup();
      return std::make_pair(prm, std::move(solver));
    };
    auto [prm, eulerian]  = run("eulerian");
    auto [prm_tl, tl]     = run("total_lagrangian");
    const Solver &e       = *eulerian;
    const double  density = prm.density;
    const auto    mass    = [&]() {
      double m = 0.;
      for (unsigned int a = 0; a < e.graph().n_owned; ++a)
        m += e.graph().volume[a] * e.state().J_psi[a];
      return Utilities::MPI::sum(m, MPI_COMM_WORLD) * density;
    };
    const double E0     = e.compute_monitors().total_energy;
    const double M0     = mass();
    double       max_dM = 0., max_balance = 0.;
    bool         fixed = true;
    while (eulerian->time() < prm.end_time * (1 - 1e-12))
      {
        eulerian->step();
        const Monitors m = e.compute_monitors();
        max_dM           = std::max(max_dM, std::abs(mass() - M0) / M0);
        max_balance = std::max(max_balance, std::abs(m.energy_balance) / E0);
        for (unsigned int a = 0; a < e.graph().n_owned; ++a)
          {
            for (unsigned int i = 0; i < 3; ++i)
              fixed = fixed && e.position(a)[i] == e.graph().chi[3 * a + i];
            for (unsigned int i = 0; i < 9; ++i)
              fixed =
                fixed && e.state().F_phi[9 * a + i] == (i % 4 == 0 ? 1. : 0.);
          }
      }
    while (tl->time() < prm_tl.end_time * (1 - 1e-12))
      tl->step();
    const Monitors me = e.compute_monitors(), mt = tl->compute_monitors();
    const double   dK = std::abs(me.kinetic_energy - mt.kinetic_energy) / E0;
    const double   dE = std::abs(me.total_energy - mt.total_energy) / E0;
    double         max_dJ = 0., max_moved = 0.;
    for (unsigned int a = 0; a < e.graph().n_owned; ++a)
      {
        max_dJ   = std::max(max_dJ, std::abs(e.state().J_psi[a] - 1.));
        double d = 0.;
        for (unsigned int i = 0; i < 3; ++i)
          d +=
            std::pow(e.material_position(a)[i] - e.graph().chi[3 * a + i], 2);
        max_moved = std::max(max_moved, std::sqrt(d));
      }
    fixed     = Utilities::MPI::min(fixed ? 1 : 0, MPI_COMM_WORLD) == 1;
    max_dJ    = Utilities::MPI::max(max_dJ, MPI_COMM_WORLD);
    max_moved = Utilities::MPI::max(max_moved, MPI_COMM_WORLD);
    deallog << "eulerian (22), box with rollers on every face: positions and "
               "F_Phi equal to chi and I bit for bit at every step: "
            << testing::yes_no(fixed)
            << ", mass sum Omega J_Psi rho_X constant to 1e-13 relative: "
            << testing::yes_no(max_dM < 1e-13)
            << ", J_Psi leaves 1 by more than 1e-2: "
            << testing::yes_no(max_dJ > 1e-2)
            << ", material points move by more than 5e-3 m: "
            << testing::yes_no(max_moved > 5e-3)
            << ", energy balance within 1e-2 E(0): "
            << testing::yes_no(max_balance < 1e-2)
            << ", kinetic and total energy at 4 ms within 1e-2 E(0) of the "
               "total Lagrangian run: "
            << testing::yes_no(dK < 1e-2 && dE < 1e-2) << std::endl;
  }

  // The projection keeps the momenta exact by correcting the stage forces,
  // and that correction does work: to 0.1 s (M1) +0.74% of E(0) (total
  // Lagrangian) and +3.4% (ALE, T = 0.5 s), against -0.16% / -0.11% for
  // the balance E + D_num - W_projection - E(0) that counts it (measured
  // 2026-12-21); without that work the balance would be off by it
  for (const std::string formulation : {"total_lagrangian", "ale"})
    {
      std::vector<std::string> sets = {
        "A - Scene/Scene=rotating_column",
        "A - Scene/Resolution=M1",
        "D - Time/End time=0.1",
        "D - Time/Angular momentum projection=true",
        "C - Discretisation/Formulation=" + formulation,
        "G - Output/Write VTU=false"};
      if (formulation == "ale")
        sets.push_back("I - ALE motion/Period=0.5");
      const RunParameters prm = testing::parameters(sets);
      Solver              solver(prm, MPI_COMM_WORLD, quiet);
      solver.setup();
      const double E0 = solver.compute_monitors().total_energy;
      while (solver.time() < prm.end_time * (1 - 1e-12))
        solver.step();
      const Monitors m = solver.compute_monitors();
      const double   w = m.extra.empty() ? 0. : m.extra.back();
      deallog << formulation
              << ", the projection's work to 0.1 s: more than 0.5% of E(0): "
              << testing::yes_no(w > 5e-3 * E0)
              << ", the balance that counts it within 0.3% of E(0): "
              << testing::yes_no(std::abs(m.energy_balance) < 3e-3 * E0)
              << std::endl;
    }

  // Multirate time stepping (D - Time/Time stepping = multirate, ours,
  // doc/multirate.md) on a free box (no face condition) whose middle the
  // initial velocity crushes: the particles there slow their stable step,
  // so the macro step spans several levels. The pair impulses across levels
  // are refluxed: the linear momentum stays at round-off (without the
  // reflux this check fails; the crushed zone is off-centre, since a
  // mirror-symmetric state cancels the momentum errors), and the energy
  // balance closes as the global step's does.
  {
    const auto run = [&](const std::string &stepping) {
      return momentum_levels_balance(
        testing::parameters(crushed_box(stepping, {})), quiet);
    };
    const auto global = run("global"), multirate = run("multirate");
    deallog << "multirate, free crushed box: 2 or more levels: "
            << testing::yes_no(multirate[1] >= 2.)
            << ", linear momentum at round-off (< 1e-14 sum |p|): "
            << testing::yes_no(multirate[0] < 1e-14)
            << ", energy balance within 1e-3 E(0) of the global step's: "
            << testing::yes_no(std::abs(multirate[2] - global[2]) < 1e-3)
            << std::endl;
  }

  // The same crushed box under a body force (Gravity, 1e4 m/s^2 along -y)
  // and a traction on its face x+ growing linearly in time (t_B = 1e9 t
  // Pa along z): each node integrates its own sources over its own
  // level's steps. Both are polynomials of degree <= 1 in time at the
  // fixed material points, which SSP-RK3 integrates exactly, so the linear
  // momentum at the end is the global step's to round-off, though the
  // sources change it by the order of the momentum itself; the energy
  // balance, with the sources' work booked per level stage, closes as the
  // global step's does. (Measured 2026-12-24: the momentum difference
  // 5.0e-16 of sum |p|, the change 0.49 of it along y and z.) With the
  // sources added to every node at every level's stages the momentum
  // differs by 1.6e-2 and the balance check fails too (temporary edit,
  // shown).
  {
    const auto run = [&](const std::string &stepping) {
      const RunParameters prm = testing::parameters(
        crushed_box(stepping,
                    {"A - Scene/Gravity=0, -1e4, 0",
                     "E - Box/Face x+/Condition=traction",
                     "E - Box/Face x+/Traction=0; 0; 1e9 * t"}));
      Solver solver(prm, MPI_COMM_WORLD, quiet);
      solver.setup();
      const Monitors m0         = solver.compute_monitors();
      const double   p_scale    = testing::momentum_scale(solver, prm.density);
      double         max_levels = 1.;
      while (solver.time() < prm.end_time * (1 - 1e-12))
        {
          solver.take_step();
          if (stepping == "multirate")
            max_levels =
              std::max(max_levels, solver.compute_monitors().extra.back());
        }
      const Monitors m = solver.compute_monitors();
      return std::array<double, 8>{{m.linear_momentum[0] / p_scale,
                                    m.linear_momentum[1] / p_scale,
                                    m.linear_momentum[2] / p_scale,
                                    m0.linear_momentum[1] / p_scale,
                                    m0.linear_momentum[2] / p_scale,
                                    max_levels,
                                    m.energy_balance / m0.total_energy,
                                    solver.time()}};
    };
    const auto global = run("global"), multirate = run("multirate");
    double     diff = 0.;
    for (unsigned int i = 0; i < 3; ++i)
      diff = std::max(diff, std::abs(multirate[i] - global[i]));
    const double change = std::min(std::abs(global[1] - global[3]),
                                   std::abs(global[2] - global[4]));
    deallog << "multirate, crushed box with gravity and a traction face: 2 "
               "or more levels: "
            << testing::yes_no(multirate[5] >= 2.)
            << ", the sources change the momentum (> 0.1 sum |p| along y "
               "and z): "
            << testing::yes_no(change > 0.1)
            << ", the momentum at the end the global step's to round-off "
               "(< 1e-13 sum |p|): "
            << testing::yes_no(diff < 1e-13 && multirate[7] == global[7])
            << ", energy balance within 1e-3 E(0) of the global step's: "
            << testing::yes_no(std::abs(multirate[6] - global[6]) < 1e-3)
            << std::endl;
    // (the numbers, for the record: on stdout, not in the compared output)
    std::cout << "multirate box with sources: momentum difference " << diff
              << ", change " << change << std::endl;
  }

  // The same crushed box with ALE: the solved material motion (41) (with
  // the spring and the full F-bar, so that W moves) and Hencky plasticity
  // with the remap (74) once per level step. The
  // internal pair forces, the material pair forces (50) and the J_Psi flux
  // of (47d) are refluxed: the linear momentum stays at round-off (without
  // the reflux this check fails) and so does sum_a Omega_a J_Psi,a, the
  // body's volume in the referential map (the flux (47d) is a pair sum;
  // without the reflux it drifts). The p_W sum is no such check: W is made
  // tangential on the faces (Algorithm 1 step 9), in the global step too.
  {
    const auto run = [&](const std::string &stepping) {
      const RunParameters prm = testing::parameters(
        crushed_box(stepping,
                    {"B - Material/Model=hencky_plasticity",
                     "B - Material/Yield stress=0.5e6",
                     "B - Material/Hardening modulus=0.1e6",
                     "C - Discretisation/Formulation=ale",
                     "I - ALE motion/Motion=solved",
                     // (the paper's remap energy, the default,
                     // written out)
                     "I - ALE motion/Plastic remap energy=free",
                     "I - ALE motion/Gamma=0.5",
                     "I - ALE motion/F bar=full"}));
      Solver solver(prm, MPI_COMM_WORLD, quiet);
      solver.setup();
      const Monitors m0      = solver.compute_monitors();
      const double   p_scale = testing::momentum_scale(solver, prm.density);
      const auto     volume  = [&]() {
        double v = 0.;
        for (unsigned int a = 0; a < solver.graph().n_owned; ++a)
          v += solver.graph().volume[a] * solver.state().J_psi[a];
        return Utilities::MPI::sum(v, MPI_COMM_WORLD);
      };
      const double V0         = volume();
      double       max_p      = 0.;
      double       max_V      = 0.;
      double       max_levels = 1.;
      while (solver.time() < prm.end_time * (1 - 1e-12))
        {
          solver.take_step();
          const Monitors m = solver.compute_monitors();
          for (unsigned int i = 0; i < 3; ++i)
            max_p =
              std::max(max_p,
                       std::abs(m.linear_momentum[i] - m0.linear_momentum[i]) /
                         p_scale);
          max_V = std::max(max_V, std::abs(volume() - V0) / V0);
          if (stepping == "multirate")
            max_levels = std::max(max_levels, m.extra.back());
        }
      const Monitors m = solver.compute_monitors();
      return std::array<double, 4>{
        {max_p, max_levels, m.energy_balance / m0.total_energy, max_V}};
    };
    const auto global = run("global"), multirate = run("multirate");
    deallog << "multirate ALE, free crushed box: 2 or more levels: "
            << testing::yes_no(multirate[1] >= 2.)
            << ", linear momentum at round-off (< 1e-14 sum |p|): "
            << testing::yes_no(multirate[0] < 1e-14)
            << ", sum Omega J_Psi at round-off (< 1e-14): "
            << testing::yes_no(multirate[3] < 1e-14)
            << ", energy balance within 2e-4 E(0) of the global step's: "
            << testing::yes_no(std::abs(multirate[2] - global[2]) < 2e-4)
            << std::endl;
  }

  // The same ALE box with Plastic remap energy = consistent (ours; set by
  // the plastic ALE prm files): each level step's remap corrects the
  // deviatoric energy its convection made to the pair flux impulse h T_a,
  // the flux of the pairs across levels refluxed as the pair forces are,
  // so that the impulses sum to zero over the body at every macro step
  // (the convection moves energy and makes none); the energy balance
  // follows the global step's, and moves when the flux is dropped.
  {
    const auto run = [&](const std::string &stepping, const bool flux) {
      const RunParameters prm = testing::parameters(
        crushed_box(stepping,
                    {"B - Material/Model=hencky_plasticity",
                     "B - Material/Yield stress=0.5e6",
                     "B - Material/Hardening modulus=0.1e6",
                     "C - Discretisation/Formulation=ale",
                     "I - ALE motion/Motion=solved",
                     "I - ALE motion/Plastic remap energy=consistent",
                     "I - ALE motion/Gamma=0.5",
                     "I - ALE motion/F bar=full"}));
      Solver solver(prm, MPI_COMM_WORLD, quiet);
      solver.setup();
      solver.set_multirate_remap_flux(flux);
      const Monitors m0         = solver.compute_monitors();
      double         max_sum    = 0.;
      double         total      = 0.;
      double         max_levels = 1.;
      while (solver.time() < prm.end_time * (1 - 1e-12))
        {
          solver.take_step();
          const Monitors m = solver.compute_monitors();
          if (stepping == "multirate")
            {
              max_levels  = std::max(max_levels, m.extra.back());
              double f[2] = {
                solver.plastic_convection().multirate_flux_sum(),
                solver.plastic_convection().multirate_flux_magnitude()};
              Utilities::MPI::sum(ArrayView<const double>(f, 2),
                                  MPI_COMM_WORLD,
                                  ArrayView<double>(f, 2));
              if (f[1] > 0.)
                max_sum = std::max(max_sum, std::abs(f[0]) / f[1]);
              total += f[1];
            }
        }
      const Monitors m = solver.compute_monitors();
      return std::array<double, 5>{{max_levels,
                                    m.energy_balance / m0.total_energy,
                                    max_sum,
                                    total,
                                    m0.total_energy}};
    };
    const auto global    = run("global", true);
    const auto multirate = run("multirate", true);
    const auto no_flux   = run("multirate", false);
    // (measured 2026-12-24: 4 levels; the sum at most 3e-17 of the step's
    // sum of |h T_a|, 3e-16 J; those 9.3 J over the run, 7e-5 E(0); the
    // balance 1.7e-5 E(0) from the global step's, -8.648e-3 E(0) against
    // -8.665e-3; without the flux -8.648e-3 too: on this box the flux is
    // 2e-7 E(0) of the balance, so the magnitude check is what catches a
    // dropped flux, and the sum the dropped reflux: with the finer steps'
    // impulse not replacing the coarser estimate the sum reached 0.09 of
    // the step's magnitude, shown 2026-12-24)
    const double E0 = global[4];
    deallog << "multirate ALE, consistent remap energy, crushed box: 2 or "
               "more levels: "
            << testing::yes_no(multirate[0] >= 2.)
            << ", the remaps' flux impulses sum to round-off over the body "
               "(< 1e-12 of their magnitude) at every macro step: "
            << testing::yes_no(multirate[2] < 1e-12)
            << ", they move more than 1e-5 E(0): "
            << testing::yes_no(multirate[3] > 1e-5 * E0)
            << " (with the flux dropped: "
            << testing::yes_no(no_flux[3] > 1e-5 * E0)
            << "), energy balance within 1e-4 E(0) of the global step's: "
            << testing::yes_no(std::abs(multirate[1] - global[1]) < 1e-4)
            << std::endl;
  }

  // Multirate with heat (ours, doc/multirate.md, "Heat"): the crushed box
  // with thermo-plasticity (Johnson-Cook with the temperature, the plastic
  // heat of Algorithm 1 step 11), a small specific heat (10 J/(kg K): the
  // crushed zone heats by 75 K) and a conductivity (3e4 W/(m K)) large
  // enough that conduction (16) moves heat across the levels within the
  // run; total Lagrangian and ALE (the solved motion, the consistent remap
  // energy). The entropy rate of (47e) of a pair across levels (conduction
  // and, ALE, the convective flux) is integrated at its finer level and
  // refluxed. Linear momentum stays at round-off, and the energy balance
  // follows the global step's: measured 2026-12-24 (4 levels) 1.2e-5 E(0)
  // (TL) and 2.5e-5 E(0) (ALE) from it, where the global step's own
  // balance is -6.75e-3 and -6.41e-3 E(0); with the entropy reflux removed
  // (a temporary edit) 4.0e-4 and 3.7e-4 E(0) from it, so the check at
  // 1e-4 E(0) fails (shown 2026-12-24).
  for (const bool ale : {false, true})
    {
      const auto run = [&](const std::string &stepping) {
        std::vector<std::string> more = {
          "B - Material/Model=thermo_plasticity",
          "B - Material/Yield stress=0.5e6",
          "B - Material/Hardening modulus=0.1e6",
          "B - Material/Specific heat=10",
          "B - Material/Thermal conductivity=3e4"};
        if (ale)
          more.insert(more.end(),
                      {"C - Discretisation/Formulation=ale",
                       "I - ALE motion/Motion=solved",
                       "I - ALE motion/Gamma=0.5",
                       "I - ALE motion/F bar=full",
                       "I - ALE motion/Plastic remap energy=consistent"});
        return momentum_levels_balance(
          testing::parameters(crushed_box(stepping, more)), quiet);
      };
      const auto global = run("global"), multirate = run("multirate");
      deallog << (ale ? "multirate ALE" : "multirate")
              << ", thermo-plasticity with conduction, crushed box: 2 or more "
                 "levels: "
              << testing::yes_no(multirate[1] >= 2.)
              << ", linear momentum at round-off (< 1e-14 sum |p|): "
              << testing::yes_no(multirate[0] < 1e-14)
              << ", energy balance within 1e-4 E(0) of the global step's: "
              << testing::yes_no(std::abs(multirate[2] - global[2]) < 1e-4)
              << std::endl;
    }

  // Coining with ALE (prm/coining.prm's solved motion, M1, to its 600 us):
  // the tool drives a velocity face, whose work is counted per level. Its
  // material motion (zeta = gamma = 1, volumetric weight 1) has waves
  // faster than the physical ones; the global step stays below their limit
  // because the stiffest particle sets it, a multirate particle would not:
  // before their speed entered every particle's stable step the multirate
  // run stopped at 568 us (J <= 0 at the tool's edge). The coin's probe,
  // the tool's work and the plastic dissipation within 0.5%, 1% and 1% of
  // the global step's (measured 0.07%, 0.37%, 0.50%).
  {
    const auto run = [&](const std::string &stepping) {
      const RunParameters prm =
        testing::parameters({"A - Scene/Scene=coining",
                             "A - Scene/Resolution=M1",
                             "A - Scene/Tool velocity=10",
                             "A - Scene/Tool width=0.01",
                             "B - Material/Model=hencky_plasticity",
                             "B - Material/Density=8930",
                             "B - Material/Young's modulus=1e6",
                             "B - Material/Poisson's ratio=0.3",
                             "B - Material/Yield stress=250",
                             "B - Material/Hardening modulus=1000",
                             "C - Discretisation/Formulation=ale",
                             "D - Time/End time=600e-6",
                             "D - Time/Time stepping=" + stepping,
                             "H - Stability/Clumping fraction=0",
                             "I - ALE motion/Motion=solved",
                             "I - ALE motion/Alpha=1",
                             "I - ALE motion/Gamma=1",
                             "I - ALE motion/Zeta=1",
                             "I - ALE motion/F bar=stretch_y",
                             "I - ALE motion/Volumetric weight=1",
                             "I - ALE motion/Spring stretch=pair",
                             "I - ALE motion/F bar stretch limit=1",
                             "I - ALE motion/Plastic remap=elastic_strain",
                             "I - ALE motion/Plastic remap energy=free",
                             "G - Output/Write VTU=false"});
      Solver solver(prm, MPI_COMM_WORLD, quiet);
      solver.setup();
      bool   completed = true;
      double levels    = 1.;
      try
        {
          while (solver.time() < prm.end_time * (1 - 1e-12))
            {
              solver.take_step();
              if (stepping == "multirate")
                levels =
                  std::max(levels, solver.compute_monitors().extra.back());
            }
        }
      catch (const std::exception &)
        {
          completed = false;
        }
      const Monitors m = solver.compute_monitors();
      return std::array<double, 5>{{completed ? 1. : 0.,
                                    m.probes[1],
                                    m.external_work,
                                    m.plastic_dissipation,
                                    levels}};
    };
    const auto global = run("global"), multirate = run("multirate");
    const auto within = [&](const unsigned int i, const double tol) {
      return std::abs(multirate[i] - global[i]) < tol * std::abs(global[i]);
    };
    deallog << "multirate ALE, coining M1 to 600 us: runs to the end on 3 or "
               "more levels: "
            << testing::yes_no(multirate[0] == 1. && multirate[4] >= 3.)
            << ", the coin's u_y within 0.5% of the global step's: "
            << testing::yes_no(within(1, 5e-3))
            << ", the tool's work and the plastic dissipation within 1%: "
            << testing::yes_no(within(2, 1e-2) && within(3, 1e-2)) << std::endl;
  }

  // The Taylor bar (Table 5, M1) to 30 us: the foot radius and the length
  // within 0.3% of the global step's (issue 22), on 3 or more levels (the
  // wall's corner particles at 1/4 of the macro step or less)
  // (also with ALE: prm/taylor_bar_ale.prm's solved motion)
  for (const bool ale : {false, true})
    {
      const auto run = [&](const std::string &stepping) {
        std::vector<std::string> more = {"D - Time/Time stepping=" + stepping};
        if (ale)
          more.insert(more.end(),
                      {"C - Discretisation/Formulation=ale",
                       "I - ALE motion/Motion=solved",
                       "I - ALE motion/Alpha=1",
                       "I - ALE motion/Gamma=0",
                       "I - ALE motion/Zeta=0.02",
                       "I - ALE motion/F bar=axial_z",
                       "I - ALE motion/Plastic remap energy=consistent"});
        const RunParameters prm = testing::taylor_bar_table5(30e-6, more);
        Solver              solver(prm, MPI_COMM_WORLD, quiet);
        solver.setup();
        const double E0     = solver.compute_monitors().total_energy;
        double       levels = 1.;
        while (solver.time() < prm.end_time * (1 - 1e-12))
          {
            solver.take_step();
            if (stepping == "multirate")
              levels = std::max(levels, solver.compute_monitors().extra.back());
          }
        const Monitors m = solver.compute_monitors();
        // probes: top (0, 0, L) then foot (R, 0, 0), 4 values each
        return std::array<double, 4>{{3.2e-3 + m.probes[4],
                                      32.4e-3 + m.probes[2],
                                      m.energy_balance / E0,
                                      levels}};
      };
      const auto global = run("global"), multirate = run("multirate");
      deallog << (ale ? "multirate ALE" : "multirate")
              << ", Taylor bar M1 to 30 us: 3 or more levels: "
              << testing::yes_no(multirate[3] >= 3.)
              << ", foot radius and length within 0.3% of the global step's: "
              << testing::yes_no(
                   std::abs(multirate[0] - global[0]) < 3e-3 * global[0] &&
                   std::abs(multirate[1] - global[1]) < 3e-3 * global[1])
              << ", balance within " << (ale ? "0.5" : "0.2") << "% of E(0): "
              << testing::yes_no(std::abs(multirate[2]) < (ale ? 5e-3 : 2e-3));
      // (ALE, prm/taylor_bar_ale.prm's consistent remap energy: the global
      // step's own balance is -0.3% of E(0) at 30 us, multirate's within
      // 1e-5 of it; before the return after the remap had its loss booked
      // apart (remap_return_loss, 2026-12-24) they were 1.5e-3 E(0) apart:
      // the loss grows with the remap's step, doc/multirate.md)
      if (ale)
        deallog << ", within 1e-4 E(0) of the global step's: "
                << testing::yes_no(std::abs(multirate[2] - global[2]) < 1e-4);
      deallog << std::endl;
    }
}
