// Taylor bar (§11.5, Table 5), quarter bar M1 (1530 particles), Hencky von
// Mises plasticity with linear hardening.
// - Total Lagrangian to 15 us: the impact runs stably, most of the kinetic
//   energy lost goes into plastic work, E + numerical + plastic dissipation
//   - W_ext = E(0) to 0.2% (E(0) includes the kinetic energy of the layer
//   on the wall, which the wall removes at t = 0: W_ext(0) < 0), the foot
//   mushrooms and the bar shortens by less than V_0 t.
// - ALE with the solved material motion (41), F-bar (91) and the plastic
//   remap (74), to 20 us (issue 8): the same balance within 0.5% (the
//   return after a remap counted as plastic dissipation), the time step
//   larger than the total Lagrangian one at the same time (the paper's
//   claim, §11.5; its number, 2-2.5 times over the run, Fig. 19d, is for
//   80 us at the paper's resolutions: benchmarks/taylor_bar_ale.sh measures
//   it, doc/ale_plasticity.md; a factor here would be one copied from a
//   run, 1.27-1.40 at 20 us), the particle
//   at the wall's centre less compressed in the spatial map F_Phi than the
//   material is (sigma_min(F_Phi) > sigma_min(F): the referential particles
//   have moved up), the foot radius and length within 1% of TL's.
// (The paper's resolutions to 80 us, against the FE/FV reference:
// benchmarks/taylor_bar.sh.)

#include <alesph/base/tensor_ops.h>
#include <alesph/solver/solver.h>
#include <alesph/time/cfl.h>

#include <limits>
#include <string>
#include <vector>

#include "taylor_bar_parameters.h"
#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  struct Run
  {
    Monitors m;
    double   E0       = 0;
    double   balance  = 0;
    double   min_rate = 1e300;
    /** dt of the last full step before the end time. */
    double dt = 0;
    /** sigma_min of F and F_Phi at the particle at the wall's centre. */
    double sigma_F = 0, sigma_F_phi = 0;
    /** The names of m.extra. */
    std::vector<std::string> extra_names;

    /** The extra monitor @p name (NaN where the run has none). */
    double
    extra(const std::string &name) const
    {
      for (unsigned int i = 0; i < extra_names.size(); ++i)
        if (extra_names[i] == name && i < m.extra.size())
          return m.extra[i];
      return std::numeric_limits<double>::quiet_NaN();
    }
  };

  Run
  run(const RunParameters &prm)
  {
    std::ostream quiet(nullptr);
    Solver       solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    Run r;
    {
      // E(0): the initial data, before the wall removes its layer's v_z
      const Monitors m0 = solver.compute_monitors();
      r.E0              = m0.total_energy - m0.external_work;
    }
    while (solver.time() < prm.end_time * (1 - 1e-12))
      {
        const double dt = solver.step();
        if (solver.time() < prm.end_time * (1 - 1e-12))
          r.dt = dt;
        r.min_rate = std::min(r.min_rate, solver.last_dissipation_rate());
      }
    r.m           = solver.compute_monitors();
    r.extra_names = solver.extra_monitor_names();
    r.balance     = (r.m.total_energy + r.m.accumulated_numerical_dissipation +
                 r.m.plastic_dissipation - r.m.external_work - r.E0) /
                r.E0;
    const PairGraph &g = solver.graph();
    for (unsigned int a = 0; a < g.n_owned; ++a)
      if (g.chi[3 * a] == 0. && g.chi[3 * a + 1] == 0. &&
          g.chi[3 * a + 2] == 0.)
        {
          r.sigma_F = smallest_singular_value(solver.deformation_gradient(a));
          if (solver.formulation().ale)
            r.sigma_F_phi =
              smallest_singular_value(solver.state().F_phi.data() + 9 * a);
        }
    return r;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();

  {
    const RunParameters prm = testing::taylor_bar_table5(15e-6);
    const Run           tl  = run(prm);
    const double        V0t =
      std::stod(prm.value("A - Scene/Impact velocity")) * prm.end_time;
    // probes: top (0, 0, L) then foot (R, 0, 0), 4 values each
    const double shortening = -tl.m.probes[2], foot_growth = tl.m.probes[4];
    deallog << "Taylor bar M1 to 15 us: numerical dissipation rate >= 0 at "
               "every step: "
            << testing::yes_no(tl.min_rate >= 0.) << std::endl;
    deallog << "the wall removes the kinetic energy of its layer at t = 0 "
               "(W_ext between -2% and -0.3% of E(0)): "
            << testing::yes_no(tl.m.external_work < -3e-3 * tl.E0 &&
                               tl.m.external_work > -2e-2 * tl.E0)
            << std::endl;
    deallog << "plastic dissipation more than 3 times the numerical one: "
            << testing::yes_no(tl.m.plastic_dissipation >
                               3. * tl.m.accumulated_numerical_dissipation)
            << ", E + D_num + D_plastic - W_ext = E(0) to 0.2%: "
            << testing::yes_no(std::abs(tl.balance) < 2e-3) << std::endl;
    deallog << "the foot radius grows by more than 1 mm: "
            << testing::yes_no(foot_growth > 1e-3)
            << ", the bar shortens by between V_0 t / 2 and V_0 t: "
            << testing::yes_no(shortening > 0.5 * V0t && shortening < V0t)
            << std::endl;
  }
  {
    // the same bar to 20 us, total Lagrangian and ALE with the solved
    // motion of prm/taylor_bar_ale.prm (Table 5: alpha, gamma, zeta =
    // 1, 0, 0.02; F-bar (91))
    const Run tl = run(testing::taylor_bar_table5(20e-6));
    const Run ale =
      run(testing::taylor_bar_table5(20e-6,
                                     {"C - Discretisation/Formulation=ale",
                                      "I - ALE motion/Motion=solved",
                                      "I - ALE motion/Alpha=1",
                                      "I - ALE motion/Gamma=0",
                                      "I - ALE motion/Zeta=0.02",
                                      "I - ALE motion/F bar=axial_z"}));
    const double radius_tl = 3.2e-3 + tl.m.probes[4];
    const double radius    = 3.2e-3 + ale.m.probes[4];
    const double length_tl = 32.4e-3 + tl.m.probes[2];
    const double length    = 32.4e-3 + ale.m.probes[2];
    deallog << "ALE, solved motion, to 20 us: E + D_num + D_plastic - W_ext "
               "= E(0) to 0.5%: "
            << testing::yes_no(std::abs(ale.balance) < 5e-3)
            << ", numerical dissipation rate >= 0 at every step: "
            << testing::yes_no(ale.min_rate >= 0.) << std::endl;
    deallog << "ALE: the remap changed the stored energy (plastic_remap_energy "
               "!= 0): "
            << testing::yes_no(std::abs(ale.extra("plastic_remap_energy")) >
                               1e-4 * ale.E0)
            << ", the material motion dissipated (> 0): "
            << testing::yes_no(ale.extra("material_motion_dissipation") > 0.)
            << std::endl;
    deallog << "ALE: the wall centre's particle moved up (sigma_min(F_Phi) "
               ">= 1.2 sigma_min(F)): "
            << testing::yes_no(ale.sigma_F_phi >= 1.2 * ale.sigma_F)
            << ", the time step larger than TL's at 20 us: "
            << testing::yes_no(ale.dt > tl.dt) << std::endl;
    deallog << "ALE: the particles are more regular (smallest current over "
               "referential neighbour distance larger than TL's): "
            << testing::yes_no(ale.extra("min_neighbour_distance_ratio") >
                               tl.extra("min_neighbour_distance_ratio"))
            << std::endl;
    deallog << "ALE: foot radius and length within 1% of TL's: "
            << testing::yes_no(std::abs(radius - radius_tl) <
                                 1e-2 * radius_tl &&
                               std::abs(length - length_tl) < 1e-2 * length_tl)
            << std::endl;
  }
  {
    // Plastic remap energy = consistent (ours): the convection of the
    // plastic state makes no deviatoric stored energy. Summed over the
    // particles, the stages' work of the convected F at the fixed plastic
    // state and the remap's change with its correction are sum_a dt T_a,
    // the conservative pair flux, zero to round-off (measured 6e-14 of the
    // stages' |work|; with the correction left out, 7e-2); the correction
    // acts (more than 1e-3 of the remap's energy), and the balance holds
    // as with the paper's remap
    std::ostream        quiet(nullptr);
    const RunParameters prm =
      testing::taylor_bar_table5(10e-6,
                                 {"C - Discretisation/Formulation=ale",
                                  "I - ALE motion/Motion=solved",
                                  "I - ALE motion/F bar=axial_z",
                                  "I - ALE motion/Plastic remap energy="
                                  "consistent"});
    Solver solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    const Monitors m0       = solver.compute_monitors();
    const double   E0       = m0.total_energy - m0.external_work;
    double         residual = 0, work = 0;
    while (solver.time() < prm.end_time * (1 - 1e-12))
      {
        solver.step();
        residual += solver.plastic_convection().last_convection_residual();
        work += solver.plastic_convection().last_convection_work();
      }
    residual         = Utilities::MPI::sum(residual, MPI_COMM_WORLD);
    work             = Utilities::MPI::sum(work, MPI_COMM_WORLD);
    const Monitors m = solver.compute_monitors();
    const double   balance =
      (m.total_energy + m.accumulated_numerical_dissipation +
       m.plastic_dissipation - m.external_work - E0) /
      E0;
    // (the extra columns by name)
    const auto extra = [&](const std::string &name) {
      const auto names = solver.extra_monitor_names();
      for (unsigned int i = 0; i < names.size() && i < m.extra.size(); ++i)
        if (names[i] == name)
          return m.extra[i];
      return std::numeric_limits<double>::quiet_NaN();
    };
    deallog << "ALE, Plastic remap energy = consistent, to 10 us: the "
               "convection of the plastic state makes no deviatoric energy "
               "(to 1e-9 of the stages' |work|, itself > 1e-3 E(0)): "
            << testing::yes_no(work > 1e-3 * E0 &&
                               std::abs(residual) < 1e-9 * work)
            << ", the correction acts (|correction| > 1e-3 |remap energy|): "
            << testing::yes_no(std::abs(extra("plastic_remap_correction")) >
                               1e-3 * std::abs(extra("plastic_remap_energy")))
            << ", E + D_num + D_plastic - W_ext = E(0) to 0.5%: "
            << testing::yes_no(std::abs(balance) < 5e-3) << std::endl;
  }
  {
    // Volumetric convection energy = consistent (ours): the convection of
    // F makes no volumetric stored energy either. Summed over the
    // particles whose target is reached, the stages' volumetric work and
    // the isotropic scaling's change are dt T^vol_a, to round-off (measured
    // 1e-13 of the stages' |volumetric work|; with the scaling left out,
    // 0.99); where the target lies below zero (J = 1 is taken) the rest
    // is small (measured 1.8e-4); the deviatoric part stays closed as
    // without it, and the balance holds
    std::ostream        quiet(nullptr);
    const RunParameters prm = testing::taylor_bar_table5(
      10e-6,
      {"C - Discretisation/Formulation=ale",
       "I - ALE motion/Motion=solved",
       "I - ALE motion/F bar=axial_z",
       "I - ALE motion/Plastic remap energy=consistent",
       "I - ALE motion/Volumetric convection energy=consistent"});
    Solver solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    const Monitors m0       = solver.compute_monitors();
    const double   E0       = m0.total_energy - m0.external_work;
    double         residual = 0, work = 0, residual_dev = 0, work_dev = 0,
           unreached = 0;
    while (solver.time() < prm.end_time * (1 - 1e-12))
      {
        solver.step();
        const PlasticConvection &c = solver.plastic_convection();
        residual += c.last_volumetric_residual();
        unreached += c.last_volumetric_unreached();
        work += std::abs(c.last_volumetric_work());
        residual_dev += c.last_convection_residual();
        work_dev += c.last_convection_work();
      }
    residual         = Utilities::MPI::sum(residual, MPI_COMM_WORLD);
    work             = Utilities::MPI::sum(work, MPI_COMM_WORLD);
    residual_dev     = Utilities::MPI::sum(residual_dev, MPI_COMM_WORLD);
    unreached        = Utilities::MPI::sum(unreached, MPI_COMM_WORLD);
    work_dev         = Utilities::MPI::sum(work_dev, MPI_COMM_WORLD);
    const Monitors m = solver.compute_monitors();
    const double   balance =
      (m.total_energy + m.accumulated_numerical_dissipation +
       m.plastic_dissipation - m.external_work - E0) /
      E0;
    deallog << "ALE, Volumetric convection energy = consistent, to 10 us: "
               "the convection of F makes no volumetric energy (to 1e-9 of "
               "the stages' |volumetric work|, itself > 1e-4 E(0)): "
            << testing::yes_no(work > 1e-4 * E0 &&
                               std::abs(residual) < 1e-9 * work)
            << ", what it cannot remove (J = 1) below 1e-3 of it: "
            << testing::yes_no(unreached < 1e-3 * work)
            << ", nor deviatoric (1e-9): "
            << testing::yes_no(std::abs(residual_dev) < 1e-9 * work_dev)
            << ", E + D_num + D_plastic - W_ext = E(0) to 0.5%: "
            << testing::yes_no(std::abs(balance) < 5e-3) << std::endl;
  }
  {
    // the wall as unilateral contact (A - Scene/Wall = contact): the wall
    // face's particles never go through the plane z = 0 by more than
    // round-off (1e-12 m), some leave it, the balance holds as with the
    // roller
    std::ostream        quiet(nullptr);
    const RunParameters prm =
      testing::taylor_bar_table5(15e-6, {"A - Scene/Wall=contact"});
    Solver solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    const Monitors m0    = solver.compute_monitors();
    const double   E0    = m0.total_energy - m0.external_work;
    double         z_min = 0., z_max = 0.;
    while (solver.time() < prm.end_time * (1 - 1e-12))
      {
        solver.step();
        for (unsigned int a = 0; a < solver.graph().n_owned; ++a)
          if (solver.graph().chi[3 * a + 2] == 0.)
            {
              z_min = std::min(z_min, solver.position(a)[2]);
              z_max = std::max(z_max, solver.position(a)[2]);
            }
      }
    const Monitors m = solver.compute_monitors();
    const double   balance =
      (m.total_energy + m.accumulated_numerical_dissipation +
       m.plastic_dissipation - m.external_work - E0) /
      E0;
    deallog
      << "contact wall: no particle through the wall by more than 1e-12 m: "
      << testing::yes_no(z_min > -1e-12)
      << ", some leave it (by more than 1 um): "
      << testing::yes_no(z_max > 1e-6) << ", E + D - W_ext = E(0) to 0.2%: "
      << testing::yes_no(std::abs(balance) < 2e-3) << std::endl;
  }
  {
    // the paper's remap (72)-(74) of a linear field (Plastic remap energy =
    // free: the consistent correction is checked above): after 40 steps of
    // the ALE bar (W != 0), a uniform unimodular C_p^{-1} and eps_p = 0.3 +
    // k z linear in chi; the corrected gradient is exact for linear fields
    // at every particle (tests/operators), so one remap over the last dt
    // gives eps_p + dt k g_z with g = H_Psi^T W / J_Psi = F_Psi^{-1} W (the
    // material velocity seen from the fixed particle), computed here from
    // the state. (That the uniform C_p^{-1} stays as it was is not checked:
    // its gradient is zero by construction.)
    std::ostream        quiet(nullptr);
    const RunParameters prm =
      testing::taylor_bar_table5(1e-3,
                                 {"C - Discretisation/Formulation=ale",
                                  "I - ALE motion/Motion=solved",
                                  "I - ALE motion/F bar=axial_z",
                                  "I - ALE motion/Plastic remap energy=free"});
    Solver solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    double dt = 0;
    for (unsigned int k = 0; k < 40; ++k)
      dt = solver.step();
    const unsigned int      w     = solver.state().layout().material_velocity;
    double                  W_max = 0;
    HenckyPlasticity::State uniform;
    const double            c[9] = {1.2, 0.1, 0, 0.1, 1. / 1.2, 0, 0, 0, 1};
    const double            det  = 1.2 * (1. / 1.2) - 0.01;
    for (unsigned int i = 0; i < 9; ++i)
      uniform.Cp_inv[i] = c[i] / std::cbrt(det);
    const double slope = 50.; // d eps_p / d z [1/m]: 0.3 to 1.9 on the bar
    std::vector<double> expected(solver.graph().n_owned);
    double              g_max = 0;
    for (unsigned int a = 0; a < solver.graph().n_owned; ++a)
      {
        const double z                = solver.graph().chi[3 * a + 2];
        solver.plastic_state(a)       = uniform;
        solver.plastic_state(a).eps_p = 0.3 + slope * z;
        const double *W               = solver.state().node(a) + w;
        W_max =
          std::max(W_max, std::sqrt(W[0] * W[0] + W[1] * W[1] + W[2] * W[2]));
        double H[9];
        tensor::cofactor(&solver.state().F_psi[9 * a], H);
        double g_z = 0;
        for (unsigned int j = 0; j < 3; ++j)
          g_z += H[3 * j + 2] * W[j] / solver.state().J_psi[a];
        g_max       = std::max(g_max, std::abs(g_z));
        expected[a] = 0.3 + slope * z + dt * slope * g_z;
      }
    W_max = Utilities::MPI::max(W_max, MPI_COMM_WORLD);
    solver.plastic_gradients_at_start_of_step();
    solver.convect_plastic_state(dt);
    double eps_error = 0;
    for (unsigned int a = 0; a < solver.graph().n_owned; ++a)
      eps_error =
        std::max(eps_error,
                 std::abs(solver.plastic_state(a).eps_p - expected[a]));
    // the remap moves eps_p by up to dt slope |g_z|; the error is measured
    // against that increment
    const double increment =
      Utilities::MPI::max(dt * slope * g_max, MPI_COMM_WORLD);
    eps_error = Utilities::MPI::max(eps_error, MPI_COMM_WORLD);
    deallog << "ALE remap: the material moves (|W| > 1 m/s somewhere): "
            << testing::yes_no(W_max > 1.)
            << "; a linear eps_p is convected exactly (eps_p + dt k g_z, to "
               "1e-9 of the largest increment, itself > 1e-6): "
            << testing::yes_no(increment > 1e-6 && eps_error < 1e-9 * increment)
            << std::endl;

    // the remap's safeguard: a plastic state that changes by O(1) over a
    // few spacings along the bar, C_p^{-1} = diag(s, 1/s, 1) with s =
    // 4^sin(2 pi z / 8 dx) (a checkerboard would not do: its centred
    // gradient vanishes), convected over 4 spacings at the largest |W|,
    // where the full increment C^int + dt [grad C] g leaves the positive
    // definite cone: the increment is shortened there (counted), and every
    // C_p^{-1} comes out symmetric positive definite and unimodular, eps_p
    // >= 0. Without the safeguard those nodes keep an indefinite C_p^{-1}.
    const double dx = solver.graph().dx;
    for (unsigned int a = 0; a < solver.graph().n_owned; ++a)
      {
        const double z = solver.graph().chi[3 * a + 2];
        const double s = std::pow(4., std::sin(2. * M_PI * z / (8. * dx)));
        auto        &p = solver.plastic_state(a);
        for (unsigned int i = 0; i < 9; ++i)
          p.Cp_inv[i] = 0.;
        p.Cp_inv[0] = s;
        p.Cp_inv[4] = 1. / s;
        p.Cp_inv[8] = 1.;
        p.eps_p     = 0.25 * (s + 1. / s);
      }
    const unsigned long limited_before = solver.n_remaps_limited();
    solver.plastic_gradients_at_start_of_step();
    solver.convect_plastic_state(4. * dx / W_max);
    const unsigned long limited =
      Utilities::MPI::sum(solver.n_remaps_limited() - limited_before,
                          MPI_COMM_WORLD);
    bool spd = true;
    for (unsigned int a = 0; a < solver.graph().n_owned; ++a)
      {
        const auto   &p  = solver.plastic_state(a);
        const double *C  = p.Cp_inv;
        const double  m2 = C[0] * C[4] - C[1] * C[3];
        spd              = spd && C[0] > 0. && m2 > 0. &&
              std::abs(tensor::det(C) - 1.) < 1e-12 && p.eps_p >= 0. &&
              std::abs(C[1] - C[3]) < 1e-14 && std::abs(C[2] - C[6]) < 1e-14 &&
              std::abs(C[5] - C[7]) < 1e-14;
      }
    spd = Utilities::MPI::min(int(spd), MPI_COMM_WORLD) == 1;
    deallog << "ALE remap of a varying state over 4 spacings: the "
               "safeguard shortens some increments: "
            << testing::yes_no(limited > 0)
            << ", every C_p^-1 symmetric positive definite with det 1 to "
               "1e-12, eps_p >= 0: "
            << testing::yes_no(spd) << std::endl;
  }
  {
    // Plastic remap gradient = upwind (ours): the pair
    // dissipation along g vanishes for a linear field (the same exact
    // eps_p + dt k g_z as the centred remap), and turns the centred
    // difference into an upstream one: a step of eps_p across the bar
    // (0.3 below z_0, 0.6 above, next to the fastest g_z = (F_Psi^-1 W)_z)
    // convected over half a spacing at that speed makes no new extremum beyond
    // 2e-2 of the jump (measured 4e-3 at M1), where the centred remap
    // overshoots by more than 0.1 of it (measured 0.23): without the
    // dissipation the upwind line is the centred one and fails; without the
    // linear part taken off the jump the linear check fails (next to
    // faces; tried).
    for (const std::string gradient : {"centred", "upwind"})
      {
        std::ostream        quiet(nullptr);
        const RunParameters prm =
          testing::taylor_bar_table5(1e-3,
                                     {"C - Discretisation/Formulation=ale",
                                      "I - ALE motion/Motion=solved",
                                      "I - ALE motion/F bar=axial_z",
                                      "I - ALE motion/Plastic remap energy="
                                      "free",
                                      "I - ALE motion/Plastic remap gradient=" +
                                        gradient});
        Solver solver(prm, MPI_COMM_WORLD, quiet);
        solver.setup();
        double dt = 0;
        for (unsigned int k = 0; k < 40; ++k)
          dt = solver.step();
        const unsigned int  w     = solver.state().layout().material_velocity;
        const double        slope = 50.;
        const unsigned int  n     = solver.graph().n_owned;
        std::vector<double> expected(n);
        double              g_max = 0, z_lo = 1e300, z_star = 0;
        for (unsigned int a = 0; a < n; ++a)
          {
            const double z                = solver.graph().chi[3 * a + 2];
            z_lo                          = std::min(z_lo, z);
            solver.plastic_state(a)       = HenckyPlasticity::State();
            solver.plastic_state(a).eps_p = 0.3 + slope * z;
            const double *W               = solver.state().node(a) + w;
            double        H[9];
            tensor::cofactor(&solver.state().F_psi[9 * a], H);
            double g_z = 0;
            for (unsigned int j = 0; j < 3; ++j)
              g_z += H[3 * j + 2] * W[j] / solver.state().J_psi[a];
            if (std::abs(g_z) > g_max)
              z_star = z;
            g_max       = std::max(g_max, std::abs(g_z));
            expected[a] = 0.3 + slope * z + dt * slope * g_z;
          }
        z_lo = Utilities::MPI::min(z_lo, MPI_COMM_WORLD);
        // the z of the fastest g_z (on the rank that has it)
        const auto g_stat = Utilities::MPI::min_max_avg(g_max, MPI_COMM_WORLD);
        z_star =
          Utilities::MPI::broadcast(MPI_COMM_WORLD, z_star, g_stat.max_index);
        solver.plastic_gradients_at_start_of_step();
        solver.convect_plastic_state(dt);
        double eps_error = 0;
        for (unsigned int a = 0; a < n; ++a)
          eps_error =
            std::max(eps_error,
                     std::abs(solver.plastic_state(a).eps_p - expected[a]));
        const double g_max_all = g_stat.max;
        const double increment = dt * slope * g_max_all;
        eps_error              = Utilities::MPI::max(eps_error, MPI_COMM_WORLD);

        // the step, half a spacing above the particle layer of the
        // fastest g_z
        const double dx = solver.graph().dx;
        const double z0 = z_lo + (std::round((z_star - z_lo) / dx) + 0.5) * dx;
        for (unsigned int a = 0; a < n; ++a)
          {
            solver.plastic_state(a) = HenckyPlasticity::State();
            solver.plastic_state(a).eps_p =
              solver.graph().chi[3 * a + 2] < z0 ? 0.3 : 0.6;
          }
        solver.plastic_gradients_at_start_of_step();
        solver.convect_plastic_state(0.5 * dx / g_max_all);
        double overshoot = 0;
        for (unsigned int a = 0; a < n; ++a)
          {
            const double e = solver.plastic_state(a).eps_p;
            overshoot      = std::max({overshoot, e - 0.6, 0.3 - e});
          }
        overshoot = Utilities::MPI::max(overshoot, MPI_COMM_WORLD) / 0.3;
        deallog << "ALE remap, Plastic remap gradient = " << gradient
                << ": a linear eps_p is convected exactly (to 1e-9 of the "
                   "largest increment, itself > 1e-6): "
                << testing::yes_no(increment > 1e-6 &&
                                   eps_error < 1e-9 * increment)
                << "; a step convected over half a spacing "
                << (gradient == "centred" ?
                      std::string("overshoots by more than 0.1 of the jump: ") +
                        testing::yes_no(overshoot > 0.1) :
                      std::string("makes no new extremum beyond 2e-2 of the "
                                  "jump: ") +
                        testing::yes_no(overshoot < 2e-2))
                << std::endl;
      }
  }
}
