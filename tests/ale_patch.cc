// Translation with heat (§11.1), M1, one period of the ALE motion
// (t = 0.5 s): with the complete ALE system the velocity and temperature
// errors stay at round-off (the discrete geometric conservation laws); the
// reduced systems of Fig. 3 do not: without J_Psi the errors are
// discretisation-sized, without F_Psi and J_Psi the run breaks down.
// The time step of every step of the complete run is the CFL bound (70)
// with the referential wave speeds of (18), recomputed here from the state:
// alpha h_chi min_a sigma_min(F_Psi) / (c_p / sigma_min(F) + |W|).
// A muParser motion that is not tangential on the faces is made tangential
// on the boundary particles (Algorithm 1 step 9): their material points stay
// on the faces.

#include <alesph/base/exceptions.h>
#include <alesph/solver/solver.h>

#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  struct Result
  {
    double error_v = 0, error_theta = 0, error_P = 0, min_rate = 1e300;
    bool   broke = false;
    // largest relative deviation of dt from the recomputed CFL bound, and
    // the smallest ratio of the solver's dt to alpha h_chi / c_p
    double dt_deviation = 0, min_referential_ratio = 1;
  };

  // alpha h_chi / max_a c_a of (70) with (18), c_a = (c_p / sigma_min(F_a)
  // + |W_a|) / sigma_min(F_Psi,a), from the solver's state; @p h_chi gets
  // the smallest referential distance between neighbours
  double
  cfl_bound(const Solver &solver, const double c_p, double &h_chi)
  {
    const PairGraph &g     = solver.graph();
    const double     alpha = solver.parameters().cfl;
    const auto       sigma_min = [](const double *A) {
      Tensor<2, 3> T;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          T[i][j] = A[3 * i + j];
      return std::sqrt(
        eigenvalues(SymmetricTensor<2, 3>(transpose(T) * T))[2]);
    };
    double c_max = c_p;
    h_chi        = 1e300;
    for (unsigned int a = 0; a < g.n_owned; ++a)
      {
        for (unsigned int k = g.row_start[a]; k < g.row_start[a + 1]; ++k)
          {
            const unsigned int b  = g.col[k];
            double             d2 = 0;
            for (unsigned int i = 0; i < 3; ++i)
              d2 += std::pow(g.chi[3 * b + i] - g.chi[3 * a + i], 2);
            h_chi = std::min(h_chi, std::sqrt(d2));
          }
        const Point<3> chi(g.chi[3 * a], g.chi[3 * a + 1], g.chi[3 * a + 2]);
        const Tensor<1, 3> W = solver.scene().ale_velocity(chi, solver.time());
        const double c = (c_p / sigma_min(solver.deformation_gradient(a)) +
                          W.norm()) /
                         sigma_min(solver.material_deformation_gradient(a));
        c_max = std::max(c_max, c);
      }
    return alpha * h_chi / c_max;
  }

  Result
  run(const std::string &formulation)
  {
    std::ostream        quiet(nullptr);
    const RunParameters prm =
      testing::parameters({"A - Scene/Scene=translation_patch",
                           "B - Material/Model=mie_gruneisen",
                           "B - Material/Poisson's ratio=0.3",
                           "C - Discretisation/Formulation=" + formulation,
                           "I - ALE motion/Period=0.5",
                           "D - Time/End time=0.5",
                           "G - Output/Write VTU=false"});
    Solver solver(prm, MPI_COMM_WORLD, quiet);
    solver.setup();
    Result r;
    try
      {
        double c_p = 0;
        while (solver.time() < prm.end_time * (1 - 1e-12))
          {
            // at t = 0 (F = F_Psi = I, W = 0) the bound with c_p = 1 is
            // alpha h, and dt = alpha h / c_p gives the solver's wave speed
            double       h_chi = 0;
            const double bound = cfl_bound(solver, c_p > 0 ? c_p : 1., h_chi);
            const double dt = solver.step();
            if (c_p == 0)
              c_p = bound / dt;
            else if (solver.time() < prm.end_time * (1 - 1e-12))
              {
                r.dt_deviation =
                  std::max(r.dt_deviation, std::abs(dt - bound) / bound);
                r.min_referential_ratio =
                  std::min(r.min_referential_ratio,
                           dt * c_p / (solver.parameters().cfl * h_chi));
              }
            const Monitors m = solver.compute_monitors();
            r.error_v        = std::max(r.error_v, m.errors[0]);
            r.error_P        = std::max(r.error_P, m.errors[1]);
            r.error_theta    = std::max(r.error_theta, m.errors[2]);
            r.min_rate = std::min(r.min_rate, solver.last_dissipation_rate());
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
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();

  const Result complete = run("ale");
  deallog << "complete ALE system: velocity, stress and temperature errors "
             "below 1e-10 at every step: "
          << testing::yes_no(!complete.broke && complete.error_v < 1e-10 &&
                             complete.error_P < 1e-10 &&
                             complete.error_theta < 1e-10)
          << ", numerical dissipation >= 0: "
          << testing::yes_no(complete.min_rate >= 0.) << std::endl;
  deallog << "complete ALE system: dt = the CFL bound of (70) with (18) at "
             "every step to 1e-12: "
          << testing::yes_no(complete.dt_deviation < 1e-12)
          << ", the referential speeds of (18) make it more than 5% shorter "
             "than alpha h / c_p: "
          << testing::yes_no(complete.min_referential_ratio < 0.95)
          << std::endl;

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

  const Result no_FJ = run("ale_without_F_J");
  deallog << "without F_Psi and J_Psi: the run breaks down: "
          << testing::yes_no(no_FJ.broke) << std::endl;
}
