// The forming benchmarks of issue 8 at coarse resolution.
// - The rapid stretching of a bar (§11.6, Table 6) with thermo-plasticity
//   (Hencky deviatoric, Mie-Gruneisen volumetric and thermal parts,
//   Johnson-Cook at the temperature, the plastic dissipation as the heat
//   source of (47e)), M1 to 8 us, total Lagrangian and ALE (solved motion,
//   F-bar (91)): the bar yields (the plastic dissipation is several % of
//   E(0)), and because that dissipation is heat the total energy closes
//   without it, E + D_num - W_ext = E(0) to 0.3% (an isothermal
//   bookkeeping would be off by the plastic dissipation); the Ballistic
//   energy (31) never grows (Fig. 23a); the neck heats; the neck radius of
//   ALE lies within 3% of TL's. ALE with Plastic remap energy = consistent:
//   the convection of the plastic state makes no deviatoric energy.
// - Coining (§11.7, Table 7), M1, total Lagrangian, to 100 us: the nodes of
//   the top face under the tool (X <= 0.01) follow it exactly, those beside
//   it do not, and E + D_num + D_plastic - W_ext = E(0) to 1% of the work
//   of the tool (W_ext > 0; at CFL 0.3: 0.05%, at 0.9 with its eight
//   steps 3%). ALE with prm/coining.prm's solved motion (F bar =
//   stretch_y): W acts (with identity F-bar it would not, and the run
//   would equal TL), the nodes under the tool's edge move towards the punch
//   in the material, and the particles stay more regular than TL's.
//   With the F-bar stretch limit of prm/coining.prm (1) to 450 us: J_Psi
//   stays higher than without it and the largest eps_p, at the tool's
//   edge, within 50% of TL's (measured 0.62 against 0.32; 12.9 against TL's
//   11.2, without the limit 75.8).
// - The stretching bar at Table 6's zeta = 0.02 with the pair spring, M1 to
//   20 us, with the volumetric term (prm/stretching_bar.prm) and without:
//   the term keeps J_Psi higher (measured 0.497 against 0.195).
// - Coining in plane strain (the scene's default): no node moves across
//   the slice (exactly, the constraint's property); with the rollers on
//   its faces alone the inner nodes do.
// - The weak face loads of (47a) and (47e) on a box: a traction t_B on one
//   face gives the body the momentum t_B A t (A the face's area: the nodes'
//   shares of the discrete boundary area sum to it), and its work is the
//   W_ext of the balance; an inward heat flux Q_B on one face of a thermal
//   box raises E + D_num by -Q_B A t (to 1e-8; measured 4e-10).

#include <alesph/solver/solver.h>

#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  std::vector<std::string>
  stretching_bar(const bool ale, const std::vector<std::string> &extra = {})
  {
    std::vector<std::string> s = {"A - Scene/Scene=stretching_bar",
                                  "A - Scene/Resolution=M1",
                                  "B - Material/Model=thermo_plasticity",
                                  "B - Material/Density=8960",
                                  "B - Material/Young's modulus=124e9",
                                  "B - Material/Poisson's ratio=0.34",
                                  "B - Material/Yield stress=90e6",
                                  "B - Material/Hardening modulus=292e6",
                                  "B - Material/Hardening exponent=0.31",
                                  "B - Material/Strain rate coefficient=0.025",
                                  "B - Material/Softening exponent=1.09",
                                  "B - Material/Transition temperature=298.15",
                                  "B - Material/Melting temperature=1356",
                                  "B - Material/Thermal conductivity=386",
                                  "B - Material/Specific heat=383",
                                  "B - Material/Thermal expansion=5e-5",
                                  "B - Material/Reference temperature=573.15",
                                  "D - Time/End time=8e-6",
                                  "G - Output/Write VTU=false"};
    if (ale)
      for (const char *x : {"C - Discretisation/Formulation=ale",
                            "I - ALE motion/Motion=solved",
                            "I - ALE motion/Gamma=0.005",
                            "I - ALE motion/Zeta=0.005",
                            "I - ALE motion/F bar=axial_z",
                            "I - ALE motion/Plastic remap energy=consistent"})
        s.emplace_back(x);
    s.insert(s.end(), extra.begin(), extra.end());
    return s;
  }

  struct Result
  {
    double E0 = 0, balance = 0, plastic = 0, ballistic_growth = 0;
    double theta_max = 0, neck = 0, J_psi_min = 1;
    /** ALE: the deviatoric energy the convection of the plastic state made
     * (PlasticConvection::last_convection_residual()) and the stages'
     * |work| that scales it, summed over the run. */
    double convection_residual = 0, convection_work = 0;
    bool   stable = true;
  };

  Result
  run_stretching(const bool ale, const std::vector<std::string> &extra = {})
  {
    const RunParameters prm = testing::parameters(stretching_bar(ale, extra));
    std::ostream        quiet(nullptr);
    Solver              solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    Result         r;
    const Monitors m0 = solver.compute_monitors();
    r.E0              = m0.total_energy - m0.external_work;
    double B          = m0.ballistic_energy;
    try
      {
        while (solver.time() < prm.end_time * (1 - 1e-12))
          {
            solver.step();
            if (ale)
              {
                r.convection_residual +=
                  solver.plastic_convection().last_convection_residual();
                r.convection_work +=
                  solver.plastic_convection().last_convection_work();
              }
            const Monitors m = solver.compute_monitors();
            r.ballistic_growth =
              std::max(r.ballistic_growth, (m.ballistic_energy - B) / r.E0);
            B = m.ballistic_energy;
          }
      }
    catch (const std::exception &)
      {
        r.stable = false;
      }
    const Monitors m = solver.compute_monitors();
    r.balance        = (m.total_energy + m.accumulated_numerical_dissipation -
                 m.external_work - r.E0) /
                r.E0;
    r.plastic   = m.plastic_dissipation / r.E0;
    r.theta_max = m.extra.back();
    r.neck      = 3.2e-3 + m.probes[4]; // R + u_x of probe "neck"
    if (ale)
      {
        r.convection_residual =
          Utilities::MPI::sum(r.convection_residual, MPI_COMM_WORLD);
        r.convection_work =
          Utilities::MPI::sum(r.convection_work, MPI_COMM_WORLD);
        for (unsigned int a = 0; a < solver.graph().n_owned; ++a)
          r.J_psi_min = std::min(r.J_psi_min, solver.material_jacobian(a));
        r.J_psi_min = Utilities::MPI::min(r.J_psi_min, MPI_COMM_WORLD);
      }
    return r;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();

  const Result tl = run_stretching(false), ale = run_stretching(true);
  for (const auto &[name, r] : {std::pair{"TL", tl}, std::pair{"ALE", ale}})
    deallog << "stretching bar " << name
            << ": stable: " << testing::yes_no(r.stable)
            << ", plastic dissipation > 3% E(0): "
            << testing::yes_no(r.plastic > 0.03)
            << ", E + D_num - W_ext = E(0) to 0.3% (the heat): "
            << testing::yes_no(std::abs(r.balance) < 3e-3)
            << ", Ballistic energy never grows (1e-9 E(0)): "
            << testing::yes_no(r.ballistic_growth < 1e-9)
            << ", the neck heats by > 20 K: "
            << testing::yes_no(r.theta_max > 573.15 + 20.) << std::endl;
  // I - ALE motion/Plastic remap energy = consistent with thermo-plasticity
  // (its deviatoric part is Hencky's): the stages' work of the convected F
  // at the fixed plastic state and the remap's change with its correction
  // sum to the conservative pair flux, zero to round-off (measured 4e-14 of
  // the stages' |work| at 8 us; without the correction, 2.4e-2)
  deallog << "stretching bar ALE (Plastic remap energy = consistent): the "
             "convection of the plastic state makes no deviatoric energy "
             "(to 1e-9 of the stages' |work|, itself > 1e-4 E(0)): "
          << testing::yes_no(ale.convection_work > 1e-4 * ale.E0 &&
                             std::abs(ale.convection_residual) <
                               1e-9 * ale.convection_work)
          << std::endl;
  deallog << "stretching bar: ALE neck radius within 3% of TL's: "
          << testing::yes_no(std::abs(ale.neck - tl.neck) < 0.03 * tl.neck)
          << ", the neck narrows (TL radius < 0.95 R): "
          << testing::yes_no(tl.neck < 0.95 * 3.2e-3) << std::endl;

  // Table 6's zeta = 0.02 with the pair stretch in the spring of (50),
  // with the volumetric term delta E / 2 (ln J_Psi)^2, delta = 0.02
  // (prm/stretching_bar.prm), and without it (the paper's potential (42)),
  // M1 to 20 us. The term is there to keep the material map from folding
  // (doc/ale_plasticity.md, "Necking": without it J_Psi -> 0 next to the
  // neck and the run stops at 22 us): what is checked is that it does
  // what it is for, J_Psi's smallest value larger with it than without it
  // at the same time (measured 0.497 against 0.195), not a number copied
  // from a run; and the energy balance of the heat (the reference E(0)).
  {
    const std::vector<std::string> paper = {
      "I - ALE motion/Zeta=0.02",
      "I - ALE motion/Spring stretch=pair",
      "D - Time/End time=20e-6"};
    std::vector<std::string> ours = paper;
    ours.emplace_back("I - ALE motion/Volumetric weight=0.02");
    const Result with    = run_stretching(true, ours);
    const Result without = run_stretching(true, paper);
    deallog << "stretching bar ALE, zeta = 0.02, 20 us, with and without the "
               "volumetric weight 0.02: both stable: "
            << testing::yes_no(with.stable && without.stable)
            << ", the smallest J_Psi larger with it: "
            << testing::yes_no(with.J_psi_min > without.J_psi_min)
            << ", E + D_num - W_ext = E(0) to 0.3% with it: "
            << testing::yes_no(std::abs(with.balance) < 3e-3) << std::endl;
  }

  // face loads on a 1 x 2 x 1 m box of the column's neo-Hookean solid
  {
    const std::vector<std::string> box = {
      "A - Scene/Scene=box",
      "E - Box/Lower corner=0, 0, 0",
      "E - Box/Upper corner=1, 2, 1",
      "E - Box/Particles per direction=5, 9, 5",
      "D - Time/End time=2e-2",
      "D - Time/CFL=0.3",
      "G - Output/Write VTU=false"};
    std::vector<std::string> traction = box;
    traction.emplace_back("E - Box/Face x+/Condition=traction");
    traction.emplace_back("E - Box/Face x+/Traction=1e4; 2e3*(1+100*t); 0");
    {
      const RunParameters prm = testing::parameters(traction);
      std::ostream        quiet(nullptr);
      Solver              solver(prm, MPI_COMM_WORLD, quiet);
      solver.setup();
      while (solver.time() < prm.end_time * (1 - 1e-12))
        solver.step();
      const Monitors m = solver.compute_monitors();
      const double   T = solver.time(), A = 2.;
      // p = A int t_B dt
      const double px = 1e4 * A * T, py = 2e3 * A * (T + 50. * T * T);
      const double err = std::max(std::abs(m.linear_momentum[0] - px) / px,
                                  std::abs(m.linear_momentum[1] - py) / py);
      const double balance =
        (m.total_energy + m.accumulated_numerical_dissipation -
         m.external_work) /
        m.external_work;
      deallog << "traction face: momentum = A int t_B dt to 1e-10: "
              << testing::yes_no(err < 1e-10) << ", the traction works ("
              << "W_ext > 0): " << testing::yes_no(m.external_work > 0.)
              << ", E + D_num = W_ext to 1e-3: "
              << testing::yes_no(std::abs(balance) < 1e-3) << std::endl;
    }
    std::vector<std::string> heat = box;
    for (const char *x : {"B - Material/Model=mie_gruneisen",
                          "B - Material/Thermal conductivity=10",
                          "B - Material/Specific heat=1000",
                          "E - Box/Face x+/Thermal condition=heat_flux",
                          "E - Box/Face x+/Heat flux=-1e7"})
      heat.emplace_back(x);
    {
      const RunParameters prm = testing::parameters(heat);
      std::ostream        quiet(nullptr);
      Solver              solver(prm, MPI_COMM_WORLD, quiet);
      solver.setup();
      const double E0 = solver.compute_monitors().total_energy;
      while (solver.time() < prm.end_time * (1 - 1e-12))
        solver.step();
      const Monitors m       = solver.compute_monitors();
      const double   gain    = 1e7 * 2. * solver.time();
      double         hottest = 0.;
      for (unsigned int a = 0; a < solver.graph().n_owned; ++a)
        hottest = std::max(hottest, solver.temperature(a));
      hottest = Utilities::MPI::max(hottest, MPI_COMM_WORLD);
      const double error =
        (m.total_energy + m.accumulated_numerical_dissipation - E0 - gain) /
        gain;
      deallog << "heat-flux face: E + D_num - E(0) = -Q_B A t to 1e-8: "
              << testing::yes_no(std::abs(error) < 1e-8)
              << ", the face heats up (> 1 K): "
              << testing::yes_no(hottest > prm.theta_R + 1.) << std::endl;
    }
  }

  // coining, total Lagrangian and ALE (F bar = stretch_y, volumetric
  // weight 1, pair spring, the F-bar's stretch limited to 1, the remap of
  // b_e: prm/coining.prm), to 100 us
  const auto coining = [](const bool         ale,
                          const double       end_time = 100e-6,
                          const std::string &cfl      = "0.3",
                          const std::string &limit    = "1") {
    std::vector<std::string> s = {"A - Scene/Scene=coining",
                                  "A - Scene/Resolution=M1",
                                  "B - Material/Model=hencky_plasticity",
                                  "B - Material/Density=8930",
                                  "B - Material/Young's modulus=1e6",
                                  "B - Material/Poisson's ratio=0.3",
                                  "B - Material/Yield stress=250",
                                  "B - Material/Hardening modulus=1000",
                                  "D - Time/End time=" +
                                    std::to_string(end_time),
                                  "D - Time/CFL=" + cfl,
                                  "H - Stability/Clumping fraction=0",
                                  "G - Output/Write VTU=false"};
    if (ale)
      for (const char *x : {"C - Discretisation/Formulation=ale",
                            "I - ALE motion/Motion=solved",
                            "I - ALE motion/Alpha=1",
                            "I - ALE motion/Gamma=1",
                            "I - ALE motion/Zeta=1",
                            "I - ALE motion/F bar=stretch_y",
                            "I - ALE motion/Volumetric weight=1",
                            "I - ALE motion/Spring stretch=pair",
                            "I - ALE motion/Plastic remap=elastic_strain"})
        s.emplace_back(x);
    if (ale)
      s.emplace_back("I - ALE motion/F bar stretch limit=" + limit);
    const RunParameters prm = testing::parameters(s);
    std::ostream        quiet(nullptr);
    Solver              solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    const Monitors m0 = solver.compute_monitors();
    const double   E0 = m0.total_energy - m0.external_work;
    while (solver.time() < prm.end_time * (1 - 1e-12))
      solver.step();
    const Monitors   m          = solver.compute_monitors();
    const PairGraph &g          = solver.graph();
    double           tool_error = 0, beside = 1e300, shift = 0, to_punch = 0;
    double           J_psi_min = 1e300, eps_p_max = 0;
    for (unsigned int a = 0; a < g.n_owned; ++a)
      {
        const double *chi = &g.chi[3 * a];
        eps_p_max         = std::max(eps_p_max, solver.plastic_state(a).eps_p);
        if (ale)
          J_psi_min = std::min(J_psi_min, solver.material_jacobian(a));
        if (ale)
          {
            const double *X = solver.material_position(a);
            for (unsigned int i = 0; i < 3; ++i)
              shift = std::max(shift, std::abs(X[i] - chi[i]));
            // the nodes below the tool's edge: their material points
            // now lie nearer the punch's axis than they started
            if (chi[1] >= 0.008 && chi[0] > 0.008 && chi[0] < 0.012)
              to_punch += X[0] - chi[0];
          }
        if (chi[1] == 0.01)
          {
            const double uy = solver.position(a)[1] - 0.01;
            // (with ALE the nodes slide over the material: those near the
            // tool's edge, where its surface bends, are left out)
            if (solver.material_point(a)[0] <= (ale ? 0.008 : 0.01 + 1e-12))
              tool_error =
                std::max(tool_error, std::abs(uy + 10. * solver.time()));
            else if (chi[0] >= 0.02)
              beside = std::min(beside, std::abs(uy + 10. * solver.time()));
          }
      }
    struct
    {
      double tool_error, beside, balance, work, plastic, shift, to_punch, ratio,
        J_psi_min, eps_p_max;
    } r;
    r.J_psi_min  = Utilities::MPI::min(J_psi_min, MPI_COMM_WORLD);
    r.eps_p_max  = Utilities::MPI::max(eps_p_max, MPI_COMM_WORLD);
    r.tool_error = Utilities::MPI::max(tool_error, MPI_COMM_WORLD);
    r.beside     = Utilities::MPI::min(beside, MPI_COMM_WORLD);
    r.shift      = Utilities::MPI::max(shift, MPI_COMM_WORLD);
    r.to_punch   = Utilities::MPI::sum(to_punch, MPI_COMM_WORLD);
    r.balance    = (m.total_energy + m.accumulated_numerical_dissipation +
                 m.plastic_dissipation - m.external_work - E0) /
                m.external_work;
    r.work    = m.external_work;
    r.plastic = m.plastic_dissipation;
    r.ratio   = solver.smallest_neighbour_ratio();
    return r;
  };
  const auto ctl = coining(false);
  deallog << "coining TL: the tool's nodes follow it to 1e-12 m: "
          << testing::yes_no(ctl.tool_error < 1e-12)
          << ", the nodes beside it do not (by > 0.1 mm): "
          << testing::yes_no(ctl.beside > 1e-4)
          << ", the tool does work: " << testing::yes_no(ctl.work > 0.)
          << ", E + D_num + D_plastic - W_ext = E(0) to 1% of W_ext: "
          << testing::yes_no(std::abs(ctl.balance) < 1e-2)
          << ", plastic: " << testing::yes_no(ctl.plastic > 0.) << std::endl;
  // ALE: the solved motion acts (W = 0 and Psi = chi with F bar = identity,
  // the run then equal to TL), the nodes under the tool's edge move towards
  // the punch in the material, and the particles stay farther apart than
  // TL's (the smallest |x_b - x_a| / |chi_b - chi_a| of the run)
  const auto cale = coining(true);
  deallog << "coining ALE: the tool's nodes follow it to 1e-6 m: "
          << testing::yes_no(cale.tool_error < 1e-6)
          << ", the material map moved (max |Psi - chi| > 10 um): "
          << testing::yes_no(cale.shift > 1e-5)
          << ", the nodes under the tool's edge towards the punch: "
          << testing::yes_no(cale.to_punch < 0.)
          << ", the particles more regular than TL's: "
          << testing::yes_no(cale.ratio > ctl.ratio)
          << ", plastic: " << testing::yes_no(cale.plastic > 0.) << std::endl;
  // the F-bar stretch limit (prm/coining.prm: 1), M1 at the CFL of the prm
  // file to 450 us: the material map does not gather the particles where
  // the tool's edge stretches the free surface, and the plastic strain at
  // the edge does not run away. Checked against the same ALE without the
  // limit (0, the F-bar as (91) prints it), which gathers them (J_Psi
  // lower) and runs away at the edge (the run stops at 504 us), and
  // against the total Lagrangian run, the reference for the material's
  // plastic strain at the same resolution: the largest eps_p with the
  // limit within 50% of TL's, without it not.
  const auto climit = coining(true, 450e-6, "0.9", "1");
  const auto cfree  = coining(true, 450e-6, "0.9", "0");
  const auto ctl450 = coining(false, 450e-6, "0.9");
  deallog << "coining ALE, 450 us, F bar stretch limit 1 against none: the "
             "smallest J_Psi larger with it: "
          << testing::yes_no(climit.J_psi_min > cfree.J_psi_min)
          << ", the largest eps_p (at the tool's edge) within 50% of TL's "
             "with it: "
          << testing::yes_no(std::abs(climit.eps_p_max - ctl450.eps_p_max) <
                             0.5 * ctl450.eps_p_max)
          << ", and not without it: "
          << testing::yes_no(std::abs(cfree.eps_p_max - ctl450.eps_p_max) >=
                             0.5 * ctl450.eps_p_max)
          << std::endl;

  // plane strain (A - Scene/Plane strain, coining's default): every node
  // is held at v_z = 0, so every node keeps x_z = chi_z, exactly (a
  // property of the constraint, not a measurement: the reference is 0).
  // With the rollers on the slice's two faces alone the continuum solution
  // is in plane strain too (the slice is a symmetric cut of a thick
  // plate), but the discrete one is not: the inner nodes (M2: 4 across the
  // slice) move across it (measured 40 um by 50 us), so the constraint is
  // what holds them; checked against round-off (1e-12 m, the positions
  // being 1e-2 m). TL, 50 us.
  const auto across = [](const bool plane_strain) {
    const RunParameters prm =
      testing::parameters({"A - Scene/Scene=coining",
                           "A - Scene/Resolution=M2",
                           std::string("A - Scene/Plane strain=") +
                             (plane_strain ? "true" : "false"),
                           "B - Material/Model=hencky_plasticity",
                           "B - Material/Density=8930",
                           "B - Material/Young's modulus=1e6",
                           "B - Material/Poisson's ratio=0.3",
                           "B - Material/Yield stress=250",
                           "B - Material/Hardening modulus=1000",
                           "D - Time/End time=50e-6",
                           "G - Output/Write VTU=false"});
    std::ostream quiet(nullptr);
    Solver       solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    while (solver.time() < prm.end_time * (1 - 1e-12))
      solver.step();
    double uz = 0.;
    for (unsigned int a = 0; a < solver.graph().n_owned; ++a)
      uz = std::max(uz,
                    std::abs(solver.position(a)[2] -
                             solver.graph().chi[3 * a + 2]));
    return Utilities::MPI::max(uz, MPI_COMM_WORLD);
  };
  const double uz_plane = across(true), uz_rollers = across(false);
  deallog << "coining, plane strain: every node keeps x_z = chi_z: "
          << testing::yes_no(uz_plane == 0.)
          << "; with the rollers alone the inner nodes move across the "
             "slice (by more than round-off, 1e-12 m): "
          << testing::yes_no(uz_rollers > 1e-12) << std::endl;
}
