// Translation with heat (§11.1), M1, one period of the ALE motion
// (t = 0.5 s): with the complete ALE system the velocity and temperature
// errors stay at round-off (the discrete geometric conservation laws); the
// reduced systems of Fig. 3 do not: without J_Psi the errors are
// discretisation-sized, without F_Psi and J_Psi the run breaks down.
// The time step of the complete run is checked against a wave speed the
// test computes itself: per node, the largest referential speed of a plane
// wave, max over referential normals N of
//   |F_Psi^-T N| (U_X(N_X) + |W . N_X|),  N_X = F_Psi^-T N / |F_Psi^-T N|,
// ((18): a front moving at U_X relative to the material, seen from the
// referential frame that moves at W through it), with the material speed
// U_X(N_X)^2 = lambda_max(Q(N_X)) / rho_X from the acoustic tensor
// Q_ik = A_iJkL N_J N_L of the Mie-Gruneisen energy, A = dP/dF at fixed
// entropy by finite differences of the material's stress at the node's F
// and entropy. CflCondition::time_step promises an upper bound of that
// speed here (at F = I, theta = theta_R its c_p is the exact adiabatic
// speed, and |F_Psi^-T N| <= 1 / sigma_min(F_Psi), |W . N_X| <= |W|), so
// its dt must not exceed alpha_CFL h_min / c_max with that c_max, and, W
// being small next to c_p, not be much below it either. The same speed on
// a total Lagrangian block in uniaxial strain shows the finite-strain
// estimate c_p / sigma_min(F) below the tangent speed, by less than the
// alpha_CFL margin (see stretched_block).
// A muParser motion that is not tangential on the faces is made tangential
// on the boundary particles (Algorithm 1 step 9): their material points stay
// on the faces.
// The solved motion's stress P_hat_W against its potential (45), its pair
// force (50) against the discrete potential (power balance with (47c), the
// pair spring's energy, the spring's sign), and the remap (71)-(74) of a
// smooth eps_p convected through the patch at its observed order (issue
// 21, item 6; each function's comment states its reference).

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <alesph/base/exceptions.h>
#include <alesph/base/tensor_ops.h>
#include <alesph/operators/material_forces.h>
#include <alesph/operators/material_stress.h>
#include <alesph/physics/mie_gruneisen.h>
#include <alesph/physics/neo_hookean.h>
#include <alesph/solver/solver.h>

#include <array>
#include <memory>
#include <random>

#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  struct Result
  {
    unsigned int updates = 0;
    double       error_v = 0, error_theta = 0, error_P = 0;
    bool         broke = false;
    // largest and smallest ratio of the solver's dt to alpha h_min / c_max
    // (c_max from the acoustic tensor, at the checked steps), and the
    // largest ratio of the referential speed c_max to the largest material
    // speed max U_X
    double max_dt_ratio = 0, min_dt_ratio = 1e300, max_referential = 0;
    // energy removed by the upwinding over the run, relative to E(0)
    double dissipated = 0;
    // the Eulerian form: the largest |Psi_a - (chi_a - v0 t)| and
    // |Phi_a - chi_a| over the steps [m], the nodes of the column (not
    // its dummy band)
    double psi_error = 0, moved = 0;
  };

  /**
   * The largest referential wave speed over the nodes, from the acoustic
   * tensor (see the head of this file), and in @p material_speed the
   * largest material speed max U_X; @p h_min gets the smallest referential
   * distance between neighbours.
   */
  double
  acoustic_speed(const Solver &solver, double &material_speed, double &h_min)
  {
    const RunParameters &prm     = solver.parameters();
    const bool           ale     = solver.formulation().ale;
    const bool           thermal = solver.formulation().thermal;
    const NeoHookean     nh =
      NeoHookean::from_young_poisson(prm.density, prm.young, prm.poisson);
    const MieGruneisen mg = MieGruneisen::from_parameters(prm.density,
                                                          prm.young,
                                                          prm.poisson,
                                                          prm.specific_heat,
                                                          prm.expansion,
                                                          prm.theta_R,
                                                          prm.conductivity,
                                                          prm.mg_q);
    const PairGraph   &g  = solver.graph();
    // referential normals: a spiral over the half sphere (the speed is even
    // in N), refined below around the best one
    static std::vector<Tensor<1, 3>> directions;
    if (directions.empty())
      {
        const unsigned int m = 120;
        for (unsigned int k = 0; k < m; ++k)
          {
            const double z   = (k + 0.5) / m;
            const double r   = std::sqrt(1. - z * z);
            const double phi = k * M_PI * (3. - std::sqrt(5.));
            directions.push_back(
              Tensor<1, 3>({r * std::cos(phi), r * std::sin(phi), z}));
          }
      }
    double c_max   = 0;
    material_speed = 0;
    h_min          = 1e300;
    for (unsigned int a = 0; a < g.n_owned; ++a)
      {
        for (unsigned int k = g.row_start[a]; k < g.row_start[a + 1]; ++k)
          {
            double d2 = 0;
            for (unsigned int i = 0; i < 3; ++i)
              d2 += std::pow(g.chi[3 * g.col[k] + i] - g.chi[3 * a + i], 2);
            h_min = std::min(h_min, std::sqrt(d2));
          }
        // A = dP/dF at the node's F and entropy eta_X, central differences
        const double *F = solver.deformation_gradient(a);
        const double  eta =
          thermal ? mg.entropy(tensor::det(F), solver.temperature(a)) : 0.;
        double       A[81]; // A[9 (3 i + J) + 3 k + L] = d P_iJ / d F_kL
        const double h = 1e-6;
        for (unsigned int kl = 0; kl < 9; ++kl)
          {
            double Fp[9], Fm[9], Pp[9], Pm[9], theta;
            for (unsigned int j = 0; j < 9; ++j)
              Fp[j] = Fm[j] = F[j];
            Fp[kl] += h;
            Fm[kl] -= h;
            if (thermal)
              {
                mg.stress(Fp, eta, Pp, theta);
                mg.stress(Fm, eta, Pm, theta);
              }
            else
              {
                nh.stress(Fp, Pp);
                nh.stress(Fm, Pm);
              }
            for (unsigned int iJ = 0; iJ < 9; ++iJ)
              A[9 * iJ + kl] = (Pp[iJ] - Pm[iJ]) / (2 * h);
          }
        // F_Psi^-T and W (identity and zero in the total Lagrangian form)
        Tensor<2, 3> G = unit_symmetric_tensor<3>();
        Tensor<1, 3> W;
        if (ale)
          {
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = 0; j < 3; ++j)
                G[i][j] = solver.material_deformation_gradient(a)[3 * i + j];
            G = transpose(invert(G));
            const Point<3> chi(g.chi[3 * a],
                               g.chi[3 * a + 1],
                               g.chi[3 * a + 2]);
            W = solver.scene().ale_velocity(chi, solver.time());
          }
        const auto speed = [&](const Tensor<1, 3> &N) {
          const Tensor<1, 3>    y   = G * N;
          const double          gN  = y.norm();
          const Tensor<1, 3>    N_X = y / gN;
          SymmetricTensor<2, 3> Q;
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int k = i; k < 3; ++k)
              for (unsigned int J = 0; J < 3; ++J)
                for (unsigned int L = 0; L < 3; ++L)
                  Q[i][k] += A[9 * (3 * i + J) + 3 * k + L] * N_X[J] * N_X[L];
          const double U = std::sqrt(eigenvalues(Q)[0] / prm.density);
          material_speed = std::max(material_speed, U);
          return gN * (U + std::abs(W * N_X));
        };
        Tensor<1, 3> best;
        double       c = 0;
        for (const auto &N : directions)
          if (const double s = speed(N); s > c)
            {
              c    = s;
              best = N;
            }
        // pattern search around the best sampled normal
        for (double step = 0.1; step > 1e-4; step *= 0.5)
          for (unsigned int i = 0; i < 3; ++i)
            for (const double sign : {-1., 1.})
              {
                Tensor<1, 3> N = best;
                N[i] += sign * step;
                N /= N.norm();
                if (const double s = speed(N); s > c)
                  {
                    c    = s;
                    best = N;
                  }
              }
        c_max = std::max(c_max, c);
      }
    material_speed = Utilities::MPI::max(material_speed, MPI_COMM_WORLD);
    h_min          = Utilities::MPI::min(h_min, MPI_COMM_WORLD);
    return Utilities::MPI::max(c_max, MPI_COMM_WORLD);
  }

  Result
  run(const std::string &formulation, const std::string &update = "0")
  {
    std::ostream             quiet(nullptr);
    std::vector<std::string> sets = {"A - Scene/Scene=translation_patch",
                                     "B - Material/Model=mie_gruneisen",
                                     "B - Material/Poisson's ratio=0.3",
                                     "C - Discretisation/Formulation=" +
                                       formulation,
                                     "D - Time/End time=0.5",
                                     "C - Discretisation/Reference update "
                                     "interval=" +
                                       update,
                                     "G - Output/Write VTU=false"};
    // (the velocity-shifting form takes W from its shifting law, Fickian
    // by default, and reads no I - ALE motion)
    // (the updated reference form has W = 0 and reads none either)
    if (formulation == "velocity_shifting")
      // (a strong shift: 100 times the default coefficient)
      sets.push_back("C - Discretisation/Shifting coefficient=1");
    // (the Eulerian form has W = -F^-1 v and v_hat = 0)
    else if (formulation != "updated_reference" && formulation != "eulerian")
      sets.push_back("I - ALE motion/Period=0.5");
    const RunParameters prm = testing::parameters(sets);
    auto solver = std::make_unique<Solver>(prm, MPI_COMM_WORLD, quiet);
    solver->setup();
    Result r;
    try
      {
        const double E0 = solver->compute_monitors().total_energy;
        // the acoustic-tensor check at every 20th step (it costs a few
        // hundred eigenvalue solves per node)
        const bool check_dt = formulation == "ale";
        while (solver->time() < prm.end_time * (1 - 1e-12))
          {
            const bool check      = check_dt && solver->n_steps() % 20 == 0;
            double     c_material = 0, h_min = 0, c_max = 0;
            if (check)
              c_max = acoustic_speed(*solver, c_material, h_min);
            const double dt = solver->step();
            // (the updated reference form's reference update, ours)
            if (solver->reference_update_due())
              {
                solver = continue_on_updated_reference(*solver,
                                                       prm,
                                                       MPI_COMM_WORLD,
                                                       quiet);
                ++r.updates;
              }
            if (check && solver->time() < prm.end_time * (1 - 1e-12))
              {
                const double ratio =
                  dt / (solver->parameters().cfl * h_min / c_max);
                r.max_dt_ratio = std::max(r.max_dt_ratio, ratio);
                r.min_dt_ratio = std::min(r.min_dt_ratio, ratio);
                r.max_referential =
                  std::max(r.max_referential, c_max / c_material);
              }
            const Monitors m = solver->compute_monitors();
            r.error_v        = std::max(r.error_v, m.errors[0]);
            r.error_P        = std::max(r.error_P, m.errors[1]);
            r.error_theta    = std::max(r.error_theta, m.errors[2]);
            r.dissipated     = solver->accumulated_dissipation() / E0;
            if (formulation == "eulerian")
              for (unsigned int a = 0; a < solver->graph().n_owned; ++a)
                if (!solver->is_dummy(a))
                  {
                    const double *chi   = &solver->graph().chi[3 * a];
                    const double *psi   = solver->material_position(a);
                    const double  v0[3] = {3., 4., 0.};
                    for (unsigned int i = 0; i < 3; ++i)
                      {
                        r.psi_error =
                          std::max(r.psi_error,
                                   std::abs(psi[i] -
                                            (chi[i] - v0[i] * solver->time())));
                        r.moved =
                          std::max(r.moved,
                                   std::abs(solver->position(a)[i] - chi[i]));
                      }
                  }
          }
      }
    catch (const InstabilityError &)
      {
        r.broke = true;
      }
    return r;
  }
  // largest normal distance of a boundary node's material point from its
  // faces after 0.05 s of the uniform motion W = (0.5, 1, 0.3) m/s, and the
  // largest material displacement of an interior node (which does move)
  std::pair<double, double>
  non_tangential_motion()
  {
    std::ostream        quiet(nullptr);
    const RunParameters prm =
      testing::parameters({"A - Scene/Scene=translation_patch",
                           "C - Discretisation/Formulation=ale",
                           "I - ALE motion/Motion=expression",
                           "I - ALE motion/Velocity=0.5; 1; 0.3",
                           "D - Time/End time=0.05",
                           "G - Output/Write VTU=false"});
    Solver solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    while (solver.time() < prm.end_time * (1 - 1e-12))
      solver.step();
    const PairGraph &g     = solver.graph();
    const Lattice   &l     = solver.scene().lattice;
    double           off   = 0;
    double           moved = 0;
    for (unsigned int a = 0; a < g.n_owned; ++a)
      {
        const Point<3> chi(g.chi[3 * a], g.chi[3 * a + 1], g.chi[3 * a + 2]);
        Tensor<1, 3>   d;
        for (unsigned int i = 0; i < 3; ++i)
          d[i] = solver.material_position(a)[i] - chi[i];
        if (g.faces[a] == 0)
          moved = std::max(moved, d.norm());
        for (unsigned int f = 0; f < l.n_faces; ++f)
          if (g.faces[a] & (1u << f))
            off = std::max(off, std::abs(d * l.normal(f, chi)));
      }
    return {off, moved};
  }

  /**
   * The solved material motion (41) on the rigid translation (F = I, no
   * deformation): P_W of (45) vanishes exactly (the isochoric stress of the
   * identity, the spring at lambda = 1), so W stays 0 bit for bit and the
   * material points stay at chi up to the round-off of the SSP-RK3
   * combinations (3/4 x + 1/4 x != x). Returns the largest |W| and
   * |Psi - chi| over the run.
   */
  std::pair<double, double>
  solved_motion_without_deformation()
  {
    std::ostream        quiet(nullptr);
    const RunParameters prm =
      testing::parameters({"A - Scene/Scene=translation_patch",
                           "B - Material/Model=mie_gruneisen",
                           "C - Discretisation/Formulation=ale",
                           "I - ALE motion/Motion=solved",
                           "I - ALE motion/Gamma=0.5",
                           "I - ALE motion/F bar=full",
                           "D - Time/End time=0.05",
                           "G - Output/Write VTU=false"});
    Solver solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    double             W_max = 0, moved = 0;
    const unsigned int w = solver.state().layout().material_velocity;
    while (solver.time() < prm.end_time * (1 - 1e-12))
      {
        solver.step();
        for (unsigned int a = 0; a < solver.graph().n_owned; ++a)
          for (unsigned int i = 0; i < 3; ++i)
            {
              W_max = std::max(W_max, std::abs(solver.state().node(a)[w + i]));
              moved = std::max(moved,
                               std::abs(solver.material_position(a)[i] -
                                        solver.graph().chi[3 * a + i]));
            }
      }
    return {W_max, moved};
  }

  /**
   * The discrete GCL under the solved material motion (41) with W != 0:
   * the rigid translation with an initial material velocity
   * W(chi, 0) = 0.5 (sin(pi x) sin(pi y / 6), sin(pi y / 6) sin(pi z),
   * sin(pi z) sin(pi x)) m/s (tangential on every face of the 1 x 6 x 1
   * column), which the solved motion then evolves by its own stresses
   * (42)-(46) and spring (43) and damps by its upwinding (67)-(68)
   * (measured at M1, 0.1 s: |W| <= 0.0105 m/s at the end, material points
   * moved by up to 1.55e-3 m, errors of v, P, theta 8e-15, 1.1e-14,
   * 9e-15). The physical fields must stay the uniform
   * translation to round-off while the referential map moves. Returns the
   * largest relative errors of v, P and theta over the steps, the largest
   * |W| at the end and the largest |Psi - chi|.
   */
  std::array<double, 5>
  solved_motion_gcl()
  {
    std::ostream        quiet(nullptr);
    const RunParameters prm =
      testing::parameters({"A - Scene/Scene=translation_patch",
                           "B - Material/Model=mie_gruneisen",
                           "B - Material/Poisson's ratio=0.3",
                           "C - Discretisation/Formulation=ale",
                           "I - ALE motion/Motion=solved",
                           "I - ALE motion/Gamma=0.5",
                           "I - ALE motion/Velocity=0.5*sin(pi*x)*sin(pi*y/6); "
                           "0.5*sin(pi*y/6)*sin(pi*z); 0.5*sin(pi*z)*sin(pi*x)",
                           "D - Time/End time=0.1",
                           "G - Output/Write VTU=false"});
    Solver solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    std::array<double, 5> r{{0, 0, 0, 0, 0}};
    const unsigned int    w = solver.state().layout().material_velocity;
    while (solver.time() < prm.end_time * (1 - 1e-12))
      {
        solver.step();
        const Monitors m = solver.compute_monitors();
        for (unsigned int k = 0; k < 3; ++k)
          r[k] = std::max(r[k], m.errors[k]);
      }
    for (unsigned int a = 0; a < solver.graph().n_owned; ++a)
      {
        const double *W = solver.state().node(a) + w;
        r[3] =
          std::max(r[3], std::sqrt(W[0] * W[0] + W[1] * W[1] + W[2] * W[2]));
        for (unsigned int i = 0; i < 3; ++i)
          r[4] = std::max(r[4],
                          std::abs(solver.material_position(a)[i] -
                                   solver.graph().chi[3 * a + i]));
      }
    r[3] = Utilities::MPI::max(r[3], MPI_COMM_WORLD);
    r[4] = Utilities::MPI::max(r[4], MPI_COMM_WORLD);
    return r;
  }

  /**
   * Total Lagrangian, neo-Hookean (85): a unit block in uniaxial strain,
   * v = (2 x, 0, 0) m/s prescribed on every face and initially inside, to
   * F_11 = 1.05 (J = 1.05; next to the faces a little more). Returns the
   * largest ratio of the solver's dt to alpha h_min / c_max over the
   * checked steps, c_max from the acoustic tensor at the nodes' F, and in
   * @p ratio_at_I that ratio at t = 0 (F = I, where c_p is exact).
   *
   * Here the solver's estimate c_p / sigma_min(F) is below the true speed:
   * the tangent stiffness across the stretch grows with J (the volumetric
   * term kappa (J - 1) H of (85) contributes kappa H (x) H). The comment of
   * CflCondition::time_step calls it an estimate whose shortfall
   * alpha_CFL = 0.9 covers, so what is asserted is dt <= h_min / c_max
   * (ratio < 1 / 0.9; measured 1.046); a dt 20% too large fails it.
   */
  double
  stretched_block(double &ratio_at_I)
  {
    std::ostream             quiet(nullptr);
    std::vector<std::string> sets = {"A - Scene/Scene=box",
                                     "E - Box/Lower corner=0, 0, 0",
                                     "E - Box/Upper corner=1, 1, 1",
                                     "E - Box/Particles per direction=6, 6, 6",
                                     "E - Box/Initial velocity=2*x; 0; 0",
                                     "D - Time/End time=0.025",
                                     "G - Output/Write VTU=false"};
    for (const char *face : {"x-", "x+", "y-", "y+", "z-", "z+"})
      {
        sets.push_back(std::string("E - Box/Face ") + face +
                       "/Condition=velocity");
        sets.push_back(std::string("E - Box/Face ") + face +
                       "/Velocity=2*x; 0; 0");
      }
    const RunParameters prm = testing::parameters(sets);
    Solver              solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    double max_ratio = 0;
    while (solver.time() < prm.end_time * (1 - 1e-12))
      {
        const bool check      = solver.n_steps() % 5 == 0;
        double     c_material = 0, h_min = 0, c_max = 0;
        if (check)
          c_max = acoustic_speed(solver, c_material, h_min);
        const unsigned int step = solver.n_steps();
        const double       dt   = solver.step();
        if (check && solver.time() < prm.end_time * (1 - 1e-12))
          {
            const double ratio = dt / (prm.cfl * h_min / c_max);
            max_ratio          = std::max(max_ratio, ratio);
            if (step == 0)
              ratio_at_I = ratio;
          }
      }
    return max_ratio;
  }
  /**
   * The solved motion's stress P_hat_W of (45) is the derivative of its
   * potential Pi_hat (42)-(46) at fixed F (44): central finite differences
   * of MaterialMotionStress::potential() in each entry of F_Psi (with
   * J_Psi = det F_Psi, the volumetric term's variable), for every F-bar
   * choice, with and without its stretch limit, alpha in {0, 0.5, 1} and
   * with the volumetric term; F sheared and stretched, F_Psi generic. And
   * the node spring factor of (50), ln(lambda) / lambda, times dlambda /
   * dF_Psi = F_Psi / (3 lambda), is the derivative of (ln lambda)^2 / 2
   * (the spring energy (43) per gamma E / 2).
   */
  void
  check_material_stress()
  {
    const double F[9]     = {1.3, 0.2, -0.1, 0.05, 0.8, 0.15, -0.2, 0.1, 1.6};
    const double F_psi[9] = {
      0.9, 0.12, 0.03, -0.08, 1.1, 0.05, 0.02, -0.04, 0.95};
    double       worst = 0, worst_spring = 0;
    unsigned int cases = 0;
    using FBar         = MaterialMotionStress::FBar;
    for (const FBar kind : {FBar::identity,
                            FBar::axial_x,
                            FBar::axial_y,
                            FBar::axial_z,
                            FBar::full,
                            FBar::stretch_x,
                            FBar::stretch_y,
                            FBar::stretch_z})
      for (const double limit : {0., 1.})
        for (const double alpha : {0., 0.5, 1.})
          for (const double bulk : {0., 2e5})
            {
              const MaterialMotionStress m(alpha, 4e5, bulk, kind, limit);
              double                     P[9];
              m.stress(F, F_psi, tensor::det(F_psi), P);
              double scale = 0;
              for (unsigned int i = 0; i < 9; ++i)
                scale = std::max(scale, std::abs(P[i]));
              for (unsigned int i = 0; i < 9; ++i)
                {
                  const double h = 1e-6;
                  double       Fp[9], Fm[9];
                  std::copy(F_psi, F_psi + 9, Fp);
                  std::copy(F_psi, F_psi + 9, Fm);
                  Fp[i] += h;
                  Fm[i] -= h;
                  const double fd = (m.potential(F, Fp, tensor::det(Fp)) -
                                     m.potential(F, Fm, tensor::det(Fm))) /
                                    (2. * h);
                  worst = std::max(worst, std::abs(P[i] - fd) / scale);
                }
              ++cases;
            }
    {
      double FF = 0;
      for (unsigned int i = 0; i < 9; ++i)
        FF += F_psi[i] * F_psi[i];
      const double lambda = std::sqrt(FF / 3.);
      const auto   energy = [](const double *A) {
        double AA = 0;
        for (unsigned int i = 0; i < 9; ++i)
          AA += A[i] * A[i];
        const double l = std::log(std::sqrt(AA / 3.));
        return 0.5 * l * l;
      };
      for (unsigned int i = 0; i < 9; ++i)
        {
          const double h = 1e-6;
          double       Fp[9], Fm[9];
          std::copy(F_psi, F_psi + 9, Fp);
          std::copy(F_psi, F_psi + 9, Fm);
          Fp[i] += h;
          Fm[i] -= h;
          const double fd = (energy(Fp) - energy(Fm)) / (2. * h);
          const double d  = MaterialMotionStress::spring_factor(F_psi) *
                           F_psi[i] / (3. * lambda);
          worst_spring = std::max(worst_spring, std::abs(d - fd));
        }
    }
    deallog << "material stress (45): P_hat_W = dPi_hat/dF_Psi to 1e-8 (finite "
               "differences) in all "
            << cases << " F-bar / limit / alpha / volumetric choices: "
            << testing::yes_no(worst < 1e-8)
            << "; the node spring factor of (50) is the derivative of the "
               "spring energy (43) to 1e-9: "
            << testing::yes_no(worst_spring < 1e-9) << std::endl;
  }

  /** A deterministic number in [-1, 1) from the generator (the same on
   * every platform, unlike std::uniform_real_distribution). */
  double
  uniform(std::mt19937 &random)
  {
    return 2. * (random() / 4294967296.) - 1.;
  }

  /**
   * The material pair force T_W^ab of (50) (pair_loops::material_forces,
   * without the upwinding: c_p = c_s = 0) against the discrete potential
   * it comes from, on the translation patch's pair graph (M1, the
   * corrected kernel's pairs (49), whose C_ba != -C_ab next to the faces),
   * with a distorted F_Psi (I + 0.15 of a random matrix at each node), a
   * sheared F, random material points X_a = chi_a + 0.05 h r_a and a
   * random W_a (|W_i| <= 1 m/s):
   * - the stress part 1/2 (P_hat_W^a C_ab - P_hat_W^b C_ba) is the power
   *   conjugate of (47c): with F_Psi^a(t) = F_Psi^a + t R^a, R^a =
   *   1/Omega_a sum_b 1/2 (W_b - W_a) (x) C_ab ((47c), written out here
   *   from the graph), sum_a W_a . T_W^a = -d/dt sum_a Omega_a
   *   Pi_hat(F, F_Psi^a(t)) at t = 0 (Pi_hat (42)-(46) at fixed F, (44);
   *   central differences in t). This is the semi-discrete balance of
   *   (41), (47c), (47f): the material motion's kinetic energy plus
   *   sum_a Omega_a Pi_hat does not change without the upwinding. Every
   *   F-bar choice, with the volumetric term.
   * - the pair spring (Spring stretch = pair) is minus the gradient, in
   *   the material points, of the pair energy sum_ab gamma E / 4 ||C_ab||
   *   |chi_b - chi_a| (ln lambda_ab)^2, lambda_ab = |X_b - X_a| / |chi_b -
   *   chi_a|: sum_a W_a . f_a = -d/dt of it with X_a(t) = X_a + t W_a.
   * - the node spring (the paper's lambda_Psi of (43)) equals the pair
   *   spring, to 1e-12, where F_Psi = lambda I is a uniform isotropic
   *   stretch and X = lambda chi (the assumption (50) is derived under: the
   *   stretch along the pair is the node's), at lambda = 1.1 and 0.9;
   * - the sign: one pair alone, stretched (lambda = 1.2), is pulled
   *   together, compressed (0.8) pushed apart, by both springs.
   * Returns {stress power error, pair spring power error, node against
   * pair, sign}, the errors relative to sum_a |W_a . T_W^a|.
   */
  std::array<double, 4>
  check_material_forces()
  {
    std::ostream        quiet(nullptr);
    const RunParameters prm =
      testing::parameters({"A - Scene/Scene=translation_patch",
                           "C - Discretisation/Formulation=ale",
                           "I - ALE motion/Motion=solved",
                           "I - ALE motion/Gamma=0.5",
                           "G - Output/Write VTU=false"});
    Solver solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    const PairGraph   &g = solver.graph();
    const unsigned int n = g.n_total();
    using M              = MaterialLayout;
    pair_loops::MaterialPairGeometry geometry;
    geometry.reinit(g);

    std::mt19937        random(21);
    std::vector<double> F_psi(9 * n), W(3 * n), X(3 * n);
    for (unsigned int a = 0; a < n; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        {
          for (unsigned int j = 0; j < 3; ++j)
            F_psi[9 * a + 3 * i + j] = (i == j) + 0.15 * uniform(random);
          W[3 * a + i] = uniform(random);
          X[3 * a + i] = g.chi[3 * a + i] + 0.05 * g.dx * uniform(random);
        }
    const double F[9] = {1.3, 0.2, -0.1, 0.05, 0.8, 0.15, -0.2, 0.1, 1.6};
    // R^a of (47c)
    std::vector<double> R(9 * n, 0.);
    for (unsigned int a = 0; a < g.n_owned; ++a)
      for (unsigned int k = g.row_start[a]; k < g.row_start[a + 1]; ++k)
        {
          const unsigned int b = g.col[k];
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int j = 0; j < 3; ++j)
              {
                const double dW = W[3 * b + i] - W[3 * a + i];
                R[9 * a + 3 * i + j] += 0.5 * dW * g.c_ab[3 * k + j];
                R[9 * b + 3 * i + j] -= 0.5 * dW * g.c_ba[3 * k + j];
              }
        }
    for (unsigned int a = 0; a < n; ++a)
      for (unsigned int i = 0; i < 9; ++i)
        R[9 * a + i] /= g.volume[a];

    const double E = 17e6, gE = 0.5 * E;
    // the material records of every node and the force loop's power
    std::vector<double> material(M::size * n), force(3 * n);
    const auto power = [&](const MaterialMotionCoefficients &c, double &scale) {
      pair_loops::material_forces(
        g, geometry, material.data(), W.data(), 3, 0, c, force.data());
      double p = 0.;
      scale    = 0.;
      for (unsigned int a = 0; a < g.n_owned; ++a)
        {
          double wf = 0.;
          for (unsigned int i = 0; i < 3; ++i)
            wf += W[3 * a + i] * force[3 * a + i];
          p += wf;
          scale += std::abs(wf);
        }
      return p;
    };
    std::array<double, 4> r{{0., 0., 0., 0.}};

    // the stress part, every F-bar, with the volumetric term
    using FBar = MaterialMotionStress::FBar;
    for (const FBar kind : {FBar::identity,
                            FBar::axial_x,
                            FBar::axial_y,
                            FBar::axial_z,
                            FBar::full,
                            FBar::stretch_x,
                            FBar::stretch_y,
                            FBar::stretch_z})
      {
        const MaterialMotionStress m(1., 0.4 * E, 0.02 * E, kind, 0.);
        for (unsigned int a = 0; a < n; ++a)
          {
            double *rec = &material[M::size * a];
            m.stress(F, &F_psi[9 * a], tensor::det(&F_psi[9 * a]), rec);
            rec[M::spring]  = 0.;
            rec[M::density] = 1100.;
            for (unsigned int i = 0; i < 3; ++i)
              rec[M::position + i] = X[3 * a + i];
          }
        MaterialMotionCoefficients c; // gamma = 0, no upwinding
        double                     scale;
        const double               p  = power(c, scale);
        const auto                 Pi = [&](const double t) {
          double sum = 0.;
          for (unsigned int a = 0; a < g.n_owned; ++a)
            {
              double Ft[9];
              for (unsigned int i = 0; i < 9; ++i)
                Ft[i] = F_psi[9 * a + i] + t * R[9 * a + i];
              sum += g.volume[a] * m.potential(F, Ft, tensor::det(Ft));
            }
          return sum;
        };
        const double tau = 1e-6;
        const double dPi = (Pi(tau) - Pi(-tau)) / (2. * tau);
        r[0]             = std::max(r[0], std::abs(p + dPi) / scale);
      }

    // the pair spring against its pair energy
    {
      for (unsigned int a = 0; a < n; ++a)
        {
          double *rec = &material[M::size * a];
          for (unsigned int i = 0; i < 9; ++i)
            rec[M::stress + i] = 0.;
          rec[M::spring] = 0.;
          for (unsigned int i = 0; i < 3; ++i)
            rec[M::position + i] = X[3 * a + i];
        }
      MaterialMotionCoefficients c;
      c.spring      = gE;
      c.pair_spring = true;
      double       scale;
      const double p      = power(c, scale);
      const auto   energy = [&](const double t) {
        double sum = 0.;
        for (unsigned int a = 0; a < g.n_owned; ++a)
          for (unsigned int k = g.row_start[a]; k < g.row_start[a + 1]; ++k)
            {
              const unsigned int b  = g.col[k];
              double             l2 = 0., d2 = 0.;
              for (unsigned int i = 0; i < 3; ++i)
                {
                  const double d = X[3 * b + i] - X[3 * a + i] +
                                   t * (W[3 * b + i] - W[3 * a + i]);
                  l2 += d * d;
                  d2 += std::pow(g.chi[3 * b + i] - g.chi[3 * a + i], 2);
                }
              const double lambda = std::sqrt(l2 / d2);
              sum += gE / 4. * g.area[k] * std::sqrt(d2) *
                     std::pow(std::log(lambda), 2);
            }
        return sum;
      };
      const double tau = 1e-6;
      const double dE  = (energy(tau) - energy(-tau)) / (2. * tau);
      r[1]             = std::abs(p + dE) / scale;
    }

    // the node spring against the pair spring, F_Psi = lambda I
    for (const double lambda : {1.1, 0.9})
      {
        double Fl[9] = {lambda, 0, 0, 0, lambda, 0, 0, 0, lambda};
        for (unsigned int a = 0; a < n; ++a)
          {
            double *rec    = &material[M::size * a];
            rec[M::spring] = MaterialMotionStress::spring_factor(Fl);
            for (unsigned int i = 0; i < 3; ++i)
              rec[M::position + i] = lambda * g.chi[3 * a + i];
          }
        MaterialMotionCoefficients c;
        c.spring = gE;
        double scale;
        power(c, scale);
        const std::vector<double> node = force;
        c.pair_spring                  = true;
        power(c, scale);
        double diff = 0., size = 0.;
        for (unsigned int i = 0; i < 3 * g.n_owned; ++i)
          {
            diff = std::max(diff, std::abs(node[i] - force[i]));
            size = std::max(size, std::abs(force[i]));
          }
        r[2] = std::max(r[2], diff / size);
      }

    // one pair: f_a . (X_b - X_a) > 0 when stretched, < 0 when compressed
    {
      using S       = pair_loops::internal::MaterialSpring;
      bool   right  = true;
      double N[4]   = {0.6, 0.8, 0., 1. / 0.01}; // |chi_b - chi_a| = 0.01
      double cab[3] = {6e-5, 8e-5, 0.}, cba[3] = {-6e-5, -8e-5, 0.};
      double Wz[3]       = {0., 0., 0.};
      double ma[M::size] = {}, mb[M::size] = {};
      for (const double lambda : {1.2, 0.8})
        {
          double Fl[9]  = {lambda, 0, 0, 0, lambda, 0, 0, 0, lambda};
          ma[M::spring] = mb[M::spring] =
            MaterialMotionStress::spring_factor(Fl);
          for (unsigned int i = 0; i < 3; ++i)
            mb[M::position + i] = lambda * 0.01 * N[i];
          double f_node[3], f_pair[3];
          pair_loops::internal::material_pair<S::node, double>(
            ma, mb, Wz, Wz, cab, cba, N, 1e-4, gE / 2, 0., 0., 0., f_node);
          pair_loops::internal::material_pair<S::pair, double>(
            ma, mb, Wz, Wz, cab, cba, N, 1e-4, gE / 2, 0., 0., 0., f_pair);
          double along_node = 0., along_pair = 0.;
          for (unsigned int i = 0; i < 3; ++i)
            {
              along_node += f_node[i] * mb[M::position + i];
              along_pair += f_pair[i] * mb[M::position + i];
            }
          right = right && (lambda > 1. ? along_node > 0. && along_pair > 0. :
                                          along_node < 0. && along_pair < 0.);
        }
      r[3] = right ? 1. : 0.;
    }
    return r;
  }

  /**
   * The remap (71)-(74) of the plastic state convecting a smooth field:
   * the translation patch (rigid translation, F = I, no stress and so no
   * plastic flow) of a plastic material (Hencky, linear hardening) with
   * the prescribed material velocity W = (0, w(y), 0), w = 4 sin(pi y / 6)
   * m/s, tangential on every face and zero on the ends y = 0, 6 m.
   * Exactly, the material point at the particle chi is Psi = (x, y + w(y)
   * t, z), and eps_p, carried by the material, is f(Psi(chi, t)) at the
   * particle ((51b) with J_Psi d eps_p / dt = grad_chi eps_p . H_Psi^T W);
   * from eps_p = f(chi) = 0.5 + 0.3 sin(2 pi y / 3) at t = 0 (C_p^{-1} = I,
   * which the remap leaves alone), the largest |eps_p - f(Psi)| after
   * 0.15 s (the material moved by up to 0.6 m, F_Psi,yy from 0.69 to 1.31)
   * over the particles none of whose neighbours lies on the faces x, z =
   * +-0.5 m (returned), and over all particles (@p all). In @p change: the
   * largest |f(Psi) - f(chi)|.
   *
   * The order the method gives: the corrected gradient (72) is exact for
   * linear fields, and second order where the particle's stencil is
   * symmetric (the lattice's interior); the remap's time integration is
   * explicit Euler (the gradient of t^n, g of t^n+1), first order in dt,
   * with an error that goes with the material Courant number W dt / h, at
   * most 0.04 here (dt is that of (70), c_p = 145 m/s). Expected: order
   * 2; asserted: >= 1.8 from M2 to M3 and from M3 to M4 (measured 2.36
   * and 1.89; with g = W in place of F_Psi^{-1} W, 0.37 and 0.12).
   * Why not over all particles: next to the side faces the J_Psi of
   * (47d), which g = H_Psi^T W / J_Psi reads, departs from det F_Psi by up
   * to 7.6% at M1, M2 and M3 alike (its pair divergence is not exact for
   * a linear flux where the two nodes' corrections differ, C_ba != -C_ab:
   * 34% off for (0, y, 0) on the faces at M1), so the error there does not
   * converge (over all particles 0.0169 / 0.0131 / 0.0115 at M2 / M3 / M4;
   * with C - Discretisation/Boundary-consistent pairs = true, whose pairs
   * are antisymmetric, 0.0147 / 0.0076 / 0.0035; doc/ale_plasticity.md).
   */
  double
  remap_error(const std::string &resolution, double &all, double &change)
  {
    std::ostream        quiet(nullptr);
    const RunParameters prm =
      testing::parameters({"A - Scene/Scene=translation_patch",
                           "A - Scene/Resolution=" + resolution,
                           "B - Material/Model=hencky_plasticity",
                           "B - Material/Density=1100",
                           "B - Material/Young's modulus=17e6",
                           "B - Material/Poisson's ratio=0.3",
                           "B - Material/Yield stress=1e5",
                           "B - Material/Hardening modulus=1e5",
                           "C - Discretisation/Formulation=ale",
                           "I - ALE motion/Motion=expression",
                           "I - ALE motion/Velocity=0; 4*sin(pi*y/6); 0",
                           "D - Time/End time=0.15",
                           "G - Output/Write VTU=false"});
    Solver solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    const PairGraph &g = solver.graph();
    const auto       f = [](const double y) {
      return 0.5 + 0.3 * std::sin(2. * M_PI * y / 3.);
    };
    for (unsigned int a = 0; a < g.n_owned; ++a)
      solver.plastic_state(a).eps_p = f(g.chi[3 * a + 1]);
    while (solver.time() < prm.end_time * (1 - 1e-12))
      solver.step();
    const auto on_side = [&](const unsigned int b) {
      return std::abs(std::abs(g.chi[3 * b]) - 0.5) < 1e-12 ||
             std::abs(std::abs(g.chi[3 * b + 2]) - 0.5) < 1e-12;
    };
    double error = 0.;
    all = change = 0.;
    for (unsigned int a = 0; a < g.n_owned; ++a)
      {
        const double y     = g.chi[3 * a + 1];
        const double psi   = y + 4. * std::sin(M_PI * y / 6.) * solver.time();
        const double e     = std::abs(solver.plastic_state(a).eps_p - f(psi));
        bool         inner = !on_side(a);
        for (unsigned int k = g.full_row_start[a]; k < g.full_row_start[a + 1];
             ++k)
          inner = inner && !on_side(g.full_col[k]);
        if (inner)
          error = std::max(error, e);
        all    = std::max(all, e);
        change = std::max(change, std::abs(f(psi) - f(y)));
      }
    change = Utilities::MPI::max(change, MPI_COMM_WORLD);
    all    = Utilities::MPI::max(all, MPI_COMM_WORLD);
    return Utilities::MPI::max(error, MPI_COMM_WORLD);
  }
} // namespace

namespace
{
  /**
   * The velocity-shifting form (19) with c = 0 against the total
   * Lagrangian form: run @p steps steps of the twisting column (M1, with
   * the model @p model) with the sets @p a and @p b each, and return the
   * largest difference of the positions, momenta, F and (thermal)
   * entropies, relative to the largest magnitude of each.
   */
  double
  difference_after(
    const std::string              &model,
    const std::vector<std::string> &a,
    const std::vector<std::string> &b,
    const unsigned int              steps,
    const std::vector<std::string> &scene = {"A - Scene/Scene=twisting_column",
                                             "A - Scene/Resolution=M1"})
  {
    std::ostream                     quiet(nullptr);
    std::vector<std::vector<double>> fields[2];
    for (unsigned int k = 0; k < 2; ++k)
      {
        std::vector<std::string> sets = scene;
        sets.push_back("B - Material/Model=" + model);
        sets.push_back("G - Output/Write VTU=false");
        for (const auto &x : k == 0 ? a : b)
          sets.push_back(x);
        const RunParameters prm = testing::parameters(sets);
        auto solver = std::make_unique<Solver>(prm, MPI_COMM_WORLD, quiet);
        solver->setup();
        for (unsigned int i = 0; i < steps; ++i)
          {
            solver->step();
            // (the updated reference form's reference update, ours)
            if (solver->reference_update_due())
              solver = continue_on_updated_reference(*solver,
                                                     prm,
                                                     MPI_COMM_WORLD,
                                                     quiet);
          }
        const State        &st = solver->state();
        const unsigned int  n  = solver->graph().n_owned;
        std::vector<double> x(3 * n);
        for (unsigned int i = 0; i < n; ++i)
          for (unsigned int d = 0; d < 3; ++d)
            x[3 * i + d] = solver->position(i)[d];
        std::vector<double> eps_p;
        if (solver->formulation().plastic)
          for (unsigned int i = 0; i < n; ++i)
            eps_p.push_back(solver->plastic_strain(i));
        fields[k] = {x, st.momentum, st.F, st.entropy, eps_p};
      }
    double diff = 0.;
    for (unsigned int f = 0; f < fields[0].size(); ++f)
      {
        double scale = 0., d = 0.;
        for (unsigned int i = 0; i < fields[0][f].size(); ++i)
          {
            scale = std::max(scale, std::abs(fields[0][f][i]));
            d     = std::max(d, std::abs(fields[0][f][i] - fields[1][f][i]));
          }
        if (d > 0.)
          diff = std::max(diff, d / scale);
      }
    return Utilities::MPI::max(diff, MPI_COMM_WORLD);
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();

  const Result complete = run("ale");
  // the upwinding acts on the jump of the physical velocity, uniform here:
  // it removes no energy (a jump of v_hat = v + F W, or of a velocity the
  // ALE fluxes had disturbed, would dissipate at O(rho c_p |grad W dx|^2))
  deallog << "complete ALE system: velocity, stress and temperature errors "
             "below 1e-10 at every step: "
          << testing::yes_no(!complete.broke && complete.error_v < 1e-10 &&
                             complete.error_P < 1e-10 &&
                             complete.error_theta < 1e-10)
          << ", energy removed by the upwinding below 1e-12 E(0): "
          << testing::yes_no(std::abs(complete.dissipated) < 1e-12)
          << std::endl;
  // fails if dt exceeded alpha h_min / c_max by 1e-6 (a dt 20% too large, a
  // step without the referential factor of (18), which the line after
  // shows to be worth more than 5%, or with the isothermal c_p, 30% below
  // the adiabatic one here); and if the estimate were more than 2%
  // conservative
  deallog << "complete ALE system: dt <= alpha h_min / c_max (c_max the "
             "largest referential speed from the acoustic tensor) to 1e-6: "
          << testing::yes_no(complete.max_dt_ratio > 0. &&
                             complete.max_dt_ratio < 1. + 1e-6)
          << ", and > 0.98 of it: "
          << testing::yes_no(complete.min_dt_ratio > 0.98)
          << ", the referential speed exceeds the material one by more than "
             "5% at some step: "
          << testing::yes_no(complete.max_referential > 1.05) << std::endl;
  {
    double       at_I      = 0;
    const double stretched = stretched_block(at_I);
    deallog << "total Lagrangian block, uniaxial strain to F_11 = 1.05: "
               "at F = I dt = alpha h_min / c_max to 1e-6: "
            << testing::yes_no(std::abs(at_I - 1.) < 1e-6)
            << ", dt <= h_min / c_max at every step (the alpha_CFL = 0.9 "
               "margin CflCondition::time_step names for its estimate): "
            << testing::yes_no(stretched > 0. && stretched < 1. / 0.9)
            << std::endl;
  }

  const Result no_J = run("ale_without_J");
  deallog << "without J_Psi: velocity error above 1e-4: "
          << testing::yes_no(no_J.error_v > 1e-4)
          << ", temperature error above 1e-5: "
          << testing::yes_no(no_J.error_theta > 1e-5) << std::endl;

  const auto [off, moved] = non_tangential_motion();
  deallog << "non-tangential muParser motion: boundary material points stay "
             "on their faces to 1e-14 m: "
          << testing::yes_no(off < 1e-14)
          << ", interior ones move by more than 0.05 m: "
          << testing::yes_no(moved > 0.05) << std::endl;

  {
    const auto [W_max, moved] = solved_motion_without_deformation();
    deallog << "solved material motion (41) without deformation: W = 0 "
               "exactly and Psi = chi to 1e-14 m (the round-off of the RK "
               "combinations): "
            << testing::yes_no(W_max == 0. && moved < 1e-14) << std::endl;
  }
  {
    const auto r = solved_motion_gcl();
    deallog << "solved material motion (41) with an initial W: velocity, "
               "stress and temperature errors below 1e-10 at every step: "
            << testing::yes_no(r[0] < 1e-10 && r[1] < 1e-10 && r[2] < 1e-10)
            << ", |W| still above 0.005 m/s (1% of its initial largest) at "
               "the end: "
            << testing::yes_no(r[3] > 0.005)
            << ", material points moved by more than 5e-4 m: "
            << testing::yes_no(r[4] > 5e-4) << std::endl;
  }
  {
    // The velocity-shifting form (19) (doc/forms.md) with the Fickian law
    // (A = 1): on the rigidly translating lattice its shift
    // c = A h |v| (grad C - F^-T grad C^0) vanishes to round-off (the
    // lattice's own grad C^0, non-zero within 2h of a face, is carried
    // along), so W = -F^-1 c, the mass, momentum and entropy fluxes and
    // F's rate -grad c do too, and the errors stay at round-off. Fails
    // without the grad C^0 term (the faces' particles shift, grad c
    // strains F: errors of 1e-3 and more).
    const Result vs = run("velocity_shifting");
    deallog << "velocity-shifting form (19), Fickian law: velocity, stress "
               "and temperature errors below 1e-10 at every step: "
            << testing::yes_no(!vs.broke && vs.error_v < 1e-10 &&
                               vs.error_P < 1e-10 && vs.error_theta < 1e-10)
            << std::endl;
  }
  {
    // c = 0 (Shifting law = none, or fickian with A = 0) is the total
    // Lagrangian form (§4.1): F_Psi = I exactly (not carried), W = 0,
    // J_Psi = 1, v_hat = v, P_chi = P, and the upwinding's speeds c_p, c_s
    // exactly (referential_speeds<true>). With heat both forms gather
    // their gradients over the full pair list: bit for bit after 40 steps
    // of the twisting column. Isothermal, the total Lagrangian form uses
    // the half list (another summation order), so the two agree to
    // round-off. Fails with the general referential speeds
    // sqrt(n . B n) with B = I (1 only to round-off), or with any W-term
    // not vanishing at c = 0.
    const std::vector<std::string> tl = {
      "C - Discretisation/Formulation=total_lagrangian"};
    const std::vector<std::string> none = {
      "C - Discretisation/Formulation=velocity_shifting",
      "C - Discretisation/Shifting law=none"};
    const std::vector<std::string> zero = {
      "C - Discretisation/Formulation=velocity_shifting",
      "C - Discretisation/Shifting law=fickian",
      "C - Discretisation/Shifting coefficient=0"};
    const double d_none   = difference_after("mie_gruneisen", tl, none, 40);
    const double d_zero   = difference_after("mie_gruneisen", tl, zero, 40);
    const double d_iso    = difference_after("neo_hookean", tl, none, 40);
    const double d_iso_vs = difference_after("neo_hookean", none, zero, 40);
    deallog << "velocity-shifting form (19) with c = 0, twisting column M1, "
               "40 steps: Mie-Gruneisen equal to total Lagrangian bit for "
               "bit (Shifting law = none: "
            << testing::yes_no(d_none == 0.)
            << ", fickian with A = 0: " << testing::yes_no(d_zero == 0.)
            << "); neo-Hookean within 1e-12 relative of total Lagrangian: "
            << testing::yes_no(d_iso < 1e-12)
            << ", and none and A = 0 bit for bit: "
            << testing::yes_no(d_iso_vs == 0.) << std::endl;
  }
  {
    // The updated reference form (20) with F_bar_Psi = I (doc/forms.md):
    // W = 0, J_Psi = det F_bar_Psi = 1, F = F_Phi F_bar_Psi^-1 = F_Phi and
    // P_chi = P H_bar_Psi = P are exact, so the only differences from the
    // total Lagrangian form are round-off: the upwinding's referential
    // stretch sqrt(n . B n) with B = F_bar^-1 F_bar^-T = I (1 to an ulp,
    // the general ALE speeds of (18)) and, isothermal, the summation order
    // (full pair list against the total Lagrangian half list). Measured
    // 2026-12-23 (twisting column M1, 40 steps, with the application's
    // monitors): 2.8e-14 of the largest column magnitude, see
    // doc/forms.md. Checked to fail (both "no") when the form's particles
    // are not moved (moves_particles() false for it).
    const std::vector<std::string> tl = {
      "C - Discretisation/Formulation=total_lagrangian"};
    const std::vector<std::string> ur = {
      "C - Discretisation/Formulation=updated_reference"};
    const double d_thermal = difference_after("mie_gruneisen", tl, ur, 40);
    const double d_iso     = difference_after("neo_hookean", tl, ur, 40);
    deallog << "updated reference form (20) with F_bar_Psi = I, twisting "
               "column M1, 40 steps: within 1e-12 relative of total "
               "Lagrangian (Mie-Gruneisen: "
            << testing::yes_no(d_thermal < 1e-12)
            << ", neo-Hookean: " << testing::yes_no(d_iso < 1e-12) << ")"
            << std::endl;
    // (fourth increment: plastic models, W = 0, the plastic state not
    // remapped; the Taylor bar M1, 150 steps, TL's within 1e-12 relative,
    // eps_p included; measured 2026-12-24: 2.5e-14. Checked to fail
    // ("no": 2.8e-3) against TL with a yield stress 1% higher)
    const std::vector<std::string> bar = {
      "A - Scene/Scene=taylor_bar",
      "A - Scene/Resolution=M1",
      "B - Material/Density=8930",
      "B - Material/Young's modulus=117e9",
      "B - Material/Poisson's ratio=0.35",
      "B - Material/Yield stress=0.4e9",
      "B - Material/Hardening modulus=0.1e9"};
    const double d_plastic =
      difference_after("hencky_plasticity", tl, ur, 150, bar);
    deallog << "updated reference form (20) with F_bar_Psi = I, Hencky "
               "plasticity, Taylor bar M1, 150 steps: within 1e-12 "
               "relative of total Lagrangian: "
            << testing::yes_no(d_plastic < 1e-12) << std::endl;
    const Result ur_patch = run("updated_reference");
    deallog << "updated reference form (20), translation patch: velocity, "
               "stress and temperature errors below 1e-10 at every step: "
            << testing::yes_no(!ur_patch.broke && ur_patch.error_v < 1e-10 &&
                               ur_patch.error_P < 1e-10 &&
                               ur_patch.error_theta < 1e-10)
            << std::endl;
    // The reference update (ours, doc/forms.md): never triggered (an
    // interval beyond the run, a stretch it does not reach), the form is
    // what it was, bit for bit; every 10 steps, the translation patch
    // stays at round-off through the updates (F = I, v uniform: the
    // re-based state and the rebuilt pair graph reproduce it exactly).
    // Checked to fail (doc/forms.md): the first with the update at every
    // step, the second when F_bar_Psi is left unchanged at the update.
    const std::vector<std::string> never_interval = {
      "C - Discretisation/Formulation=updated_reference",
      "C - Discretisation/Reference update interval=1000"};
    const std::vector<std::string> never_stretch = {
      "C - Discretisation/Formulation=updated_reference",
      "C - Discretisation/Reference update stretch=1000"};
    const double d_never_i =
      difference_after("mie_gruneisen", ur, never_interval, 40);
    const double d_never_s =
      difference_after("neo_hookean", ur, never_stretch, 40);
    const Result ur_update = run("updated_reference", "10");
    deallog << "updated reference form (20), reference update never "
               "triggered: bit for bit the form without it (interval 1000: "
            << testing::yes_no(d_never_i == 0.)
            << ", stretch 1000: " << testing::yes_no(d_never_s == 0.)
            << "); every 10 steps, translation patch: 5 or more updates: "
            << testing::yes_no(ur_update.updates >= 5)
            << ", velocity, stress and temperature errors below 1e-10 at "
               "every step: "
            << testing::yes_no(!ur_update.broke && ur_update.error_v < 1e-10 &&
                               ur_update.error_P < 1e-10 &&
                               ur_update.error_theta < 1e-10)
            << std::endl;
  }
  {
    // The Eulerian form (22) with the inflow/outflow state (doc/forms.md,
    // ours): the column is a fixed window of the translating body, a band
    // of dummy particles outside it carries the exact state of the
    // material there (v0, F_Psi = I, J_Psi = 1, theta_R at Psi = x - v0 t),
    // the fluxes sigma - p (x) v = -rho v0 (x) v0, -rho v0 and -eta v0
    // through the column's faces are uniform, and the errors stay at
    // round-off while the material points move 2.5 m through the fixed
    // particles. Fails without the boundary state: with the band's
    // F_Psi, J_Psi and Psi left to their own laws (47c)-(47d), the
    // outer band's one-sided neighbourhoods drive J_Psi to zero and the
    // run stops at step 24 (J_Psi <= 0): "no" (doc/forms.md).
    const Result eu = run("eulerian");
    deallog << "Eulerian form (22), translation patch with inflow/outflow "
               "faces: velocity, stress and temperature errors below 1e-10 "
               "at every step: "
            << testing::yes_no(!eu.broke && eu.error_v < 1e-10 &&
                               eu.error_P < 1e-10 && eu.error_theta < 1e-10)
            << ", material points at chi - v0 t to 1e-10 m: "
            << testing::yes_no(eu.psi_error < 1e-10)
            << ", particles at chi exactly: " << testing::yes_no(eu.moved == 0.)
            << std::endl;
  }
  const Result no_FJ = run("ale_without_F_J");
  deallog << "without F_Psi and J_Psi: the run breaks down: "
          << testing::yes_no(no_FJ.broke) << std::endl;
  check_material_stress();
  {
    const auto r = check_material_forces();
    deallog << "material pair force (50): the stress part's power sum_a W_a "
               ". T_W^a = -d/dt of the discrete potential sum_a Omega_a "
               "Pi_hat(F_Psi^a) under (47c), to 1e-7, for every F-bar: "
            << testing::yes_no(r[0] < 1e-7)
            << "; the pair spring's power = -d/dt of its pair energy to "
               "1e-7: "
            << testing::yes_no(r[1] < 1e-7)
            << "; the node spring equals the pair spring under a uniform "
               "isotropic stretch to 1e-12: "
            << testing::yes_no(r[2] < 1e-12)
            << "; a stretched pair is pulled together, a compressed one "
               "pushed apart (both springs): "
            << testing::yes_no(r[3] == 1.) << std::endl;
  }
  {
    // the remap's observed order on a smooth field (remap_error())
    const double h[3] = {1. / 6., 1. / 8., 1. / 12.};
    double       e[3], all[3], change[3];
    const char  *names[3] = {"M2", "M3", "M4"};
    for (unsigned int k = 0; k < 3; ++k)
      e[k] = remap_error(names[k], all[k], change[k]);
    const double p12 = std::log(e[0] / e[1]) / std::log(h[0] / h[1]);
    const double p23 = std::log(e[1] / e[2]) / std::log(h[1] / h[2]);
    deallog << "remap (71)-(74) of a smooth eps_p in the translating patch "
               "(W = (0, 4 sin(pi y / 6), 0) m/s, 0.15 s): the field moves "
               "by more than 0.2: "
            << testing::yes_no(change[0] > 0.2)
            << ", the largest error away from the side faces falls at order "
               ">= 1.8 from M2 to M3 and from M3 to M4: "
            << testing::yes_no(p12 >= 1.8 && p23 >= 1.8) << std::endl;
  }
}
