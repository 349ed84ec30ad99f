// The vertex-centred finite volume pair graph (build_fv_graph, doc/fv.md):
// on an anisotropic box mesh every median-dual cell closes (its dual faces
// and boundary facets sum to zero), the dual volumes sum to the mesh volume
// and equal the lattice's trapezoidal volumes, the nodes are the SPH
// lattice's, the difference-form gradient is exact for linear fields at
// interior, face, edge-line and corner nodes, the pair forces sum to zero
// with the semi-discrete power balance; through the solver, the FV rigid
// translation (total Lagrangian, and the complete ALE system with heat)
// stays at round-off; scenes and options the FV path does not support are
// refused; the FV manufactured solution converges (v at second order, P
// and theta at >= 1.6 at these sizes, 1 rank); on 2 ranks, the FV box
// scene gives the monitors of 1 rank.
// On the cylinder meshes (Lattice::cylinder_mesh: the Taylor bar's quarter
// at M1, a full cylinder): the plain median dual is not linearly exact,
// the corrected pair vectors are (interior, face, edge-line and corner
// nodes), antisymmetric, with every interior dual cell closed and the
// discrete divergence theorem sum_a chi_a (x) B_a = V I; the dual volumes
// sum to the mesh volume; rigid translation (total Lagrangian, and ALE
// with the solved motion on rollers) leaves v and F unchanged; on 2 ranks
// the FV Taylor bar (total Lagrangian and ALE) gives the monitors of 1.
// Measured numbers go to stdout (not compared).

#include <alesph/base/exceptions.h>
#include <alesph/base/tensor_ops.h>
#include <alesph/discretisation/fv_graph_builder.h>
#include <alesph/operators/gradient.h>
#include <alesph/operators/internal_forces.h>
#include <alesph/physics/neo_hookean.h>
#include <alesph/solver/solver.h>

#include <bitset>
#include <iostream>
#include <memory>
#include <random>

#include "linear_field.h"
#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  /** Largest gradient error of a linear field per node kind (number of
   * faces the node lies on: 0, 1, 2, >= 3), relative to max |A|. */
  std::array<double, 4>
  linear_gradient_errors(const PairGraph &g, MPI_Comm comm)
  {
    const std::vector<double> e   = testing::linear_field_gradient_errors(g);
    std::array<double, 4>     err = {{0, 0, 0, 0}};
    for (unsigned int a = 0; a < g.n_owned; ++a)
      {
        const unsigned int kind =
          std::min<std::size_t>(3, std::bitset<32>(g.faces[a]).count());
        err[kind] = std::max(err[kind], e[a]);
      }
    for (auto &x : err)
      x = Utilities::MPI::max(x, comm);
    return err;
  }

  double
  norm(const double *v)
  {
    return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  }

  void
  check_forces(const PairGraph &g, const std::string &name, MPI_Comm comm);

  void
  check_geometry(const Lattice &lattice, const std::string &name, MPI_Comm comm)
  {
    FvGraphDiagnostics diag;
    const PairGraph    g    = build_fv_graph(lattice, comm, &diag);
    const double       d[3] = {
            lattice.position.back()[0] - lattice.position.front()[0],
            lattice.position.back()[1] - lattice.position.front()[1],
            lattice.position.back()[2] - lattice.position.front()[2]};
    const double box_volume = d[0] * d[1] * d[2];
    const double area_scale = box_volume /
                              std::pow(double(g.n_global), 1. / 3.) /
                              std::pow(double(g.n_global), 1. / 3.) /
                              lattice.dx; // ~ one face of a dual cell

    // closure: sum_b S_ab + B_a = 0 (full directed list); the graph's
    // boundary area equals the geometric one; C_ba = -C_ab for every pair
    double closure = 0, boundary_match = 0, antisymmetry = 0;
    for (unsigned int a = 0; a < g.n_owned; ++a)
      {
        double s[3];
        for (unsigned int i = 0; i < 3; ++i)
          s[i] = diag.dual_boundary_area[3 * a + i];
        for (unsigned int k = g.full_row_start[a]; k < g.full_row_start[a + 1];
             ++k)
          for (unsigned int i = 0; i < 3; ++i)
            s[i] += g.full_c[3 * k + i];
        closure = std::max(closure, norm(s) / area_scale);
        double e[3];
        for (unsigned int i = 0; i < 3; ++i)
          e[i] =
            g.boundary_area[3 * a + i] - diag.dual_boundary_area[3 * a + i];
        boundary_match = std::max(boundary_match, norm(e) / area_scale);
      }
    for (std::size_t k = 0; k < g.n_pairs(); ++k)
      for (unsigned int i = 0; i < 3; ++i)
        antisymmetry =
          std::max(antisymmetry,
                   std::abs(g.c_ab[3 * k + i] + g.c_ba[3 * k + i]));
    closure        = Utilities::MPI::max(closure, comm);
    boundary_match = Utilities::MPI::max(boundary_match, comm);
    antisymmetry   = Utilities::MPI::max(antisymmetry, comm);

    // the boundary facets of each face sum to its area
    double outward[3] = {0, 0, 0}, inward[3] = {0, 0, 0};
    for (unsigned int a = 0; a < g.n_owned; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        {
          const double b = diag.dual_boundary_area[3 * a + i];
          (b > 0 ? outward : inward)[i] += b;
        }
    double face_area_error = 0;
    for (unsigned int i = 0; i < 3; ++i)
      {
        const double A = d[(i + 1) % 3] * d[(i + 2) % 3];
        face_area_error =
          std::max({face_area_error,
                    std::abs(Utilities::MPI::sum(outward[i], comm) - A) / A,
                    std::abs(Utilities::MPI::sum(inward[i], comm) + A) / A});
      }

    // volumes: sum = mesh volume = box volume; each equals the lattice's
    // trapezoidal volume; the nodes are the lattice's, bit for bit
    double sum = 0, per_node = 0;
    bool   same_nodes = true;
    for (unsigned int a = 0; a < g.n_total(); ++a)
      {
        const auto id = g.lattice_id[a];
        for (unsigned int i = 0; i < 3; ++i)
          same_nodes &= g.chi[3 * a + i] == lattice.position[id][i];
        same_nodes &= g.faces[a] == lattice.faces[id];
        per_node = std::max(per_node,
                            std::abs(g.volume[a] - lattice.volume[id]) /
                              lattice.volume[id]);
        if (a < g.n_owned)
          sum += g.volume[a];
      }
    sum                       = Utilities::MPI::sum(sum, comm);
    per_node                  = Utilities::MPI::max(per_node, comm);
    same_nodes                = Utilities::MPI::min(int(same_nodes), comm);
    const double volume_error = std::abs(sum - diag.mesh_volume) / box_volume;
    const double mesh_error =
      std::abs(diag.mesh_volume - box_volume) / box_volume;

    // gradient of f = A chi + c, by node kind (number of faces it lies on)
    const auto err = linear_gradient_errors(g, comm);

    const unsigned int n_pairs = Utilities::MPI::sum(g.n_pairs(), comm);
    deallog << name << ": " << g.n_global << " nodes, "
            << diag.cells[0] * diag.cells[1] * diag.cells[2]
            << " cells, every dual cell closes to 1e-13: "
            << testing::yes_no(closure < 1e-13)
            << ", graph boundary area = boundary facets to 1e-13: "
            << testing::yes_no(boundary_match < 1e-13)
            << ", C_ba = -C_ab for every pair: "
            << testing::yes_no(antisymmetry == 0.)
            << ", boundary facets sum to each face's area to 1e-13: "
            << testing::yes_no(face_area_error < 1e-13) << std::endl;
    deallog << name << ": dual volumes sum to the mesh volume to 1e-13: "
            << testing::yes_no(volume_error < 1e-13 && mesh_error < 1e-13)
            << ", each equals the lattice volume to 1e-13: "
            << testing::yes_no(per_node < 1e-13)
            << ", nodes and face bits are the lattice's: "
            << testing::yes_no(same_nodes) << std::endl;
    deallog << name
            << ": gradient of a linear field exact to 1e-12 at interior "
               "nodes: "
            << testing::yes_no(err[0] < 1e-12)
            << ", face nodes: " << testing::yes_no(err[1] < 1e-12)
            << ", edge-line nodes: " << testing::yes_no(err[2] < 1e-12)
            << ", corners: " << testing::yes_no(err[3] < 1e-12) << std::endl;
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      std::cout << name << ": pairs " << n_pairs << ", closure residual "
                << closure << ", boundary area mismatch " << boundary_match
                << ", face area error " << face_area_error << ", volume error "
                << volume_error << " (mesh " << mesh_error << ", per node "
                << per_node << "), gradient error interior " << err[0]
                << " face " << err[1] << " edge " << err[2] << " corner "
                << err[3] << std::endl;

    check_forces(g, name, comm);
  }

  /** Pair forces of a random stress and velocity field on @p g: they sum to
   * zero, and sum v.T + sum Omega P : grad v = -D (the power balance). */
  void
  check_forces(const PairGraph &g, const std::string &name, MPI_Comm comm)
  {
    // pair forces of a random stress and velocity field: sum zero, and
    // sum v.T + sum Omega P : grad v = -D (the power balance)
    const NeoHookean m = NeoHookean::from_young_poisson(1100., 17e6, 0.45);
    LinearAlgebra::distributed::Vector<double> vp;
    g.reinit_vector(vp, 12);
    std::mt19937 gen(11 + Utilities::MPI::this_mpi_process(comm));
    std::uniform_real_distribution<double> u(-1., 1.);
    for (unsigned int a = 0; a < g.n_owned; ++a)
      {
        const double *X = &g.chi[3 * a];
        double        F[9];
        for (unsigned int i = 0; i < 9; ++i)
          F[i] = (i % 4 == 0 ? 1. : 0.) + 0.1 * std::sin(X[i % 3] + i) +
                 0.02 * u(gen);
        for (unsigned int i = 0; i < 3; ++i)
          vp.local_element(12 * a + i) = std::cos(2 * X[i]) + 0.3 * u(gen);
        m.stress(F, vp.begin() + 12 * a + 3);
      }
    vp.update_ghost_values();
    LinearAlgebra::distributed::Vector<double> gv;
    g.reinit_vector(gv, 9);
    pair_loops::velocity_gradient(g, vp.begin(), 12, gv.begin(), 9);
    gv.update_ghost_values();
    Stabilisation stab;
    stab.reconstruction = Stabilisation::Reconstruction::linear;
    stab.rho            = m.rho;
    stab.c_p            = m.pressure_wave_speed();
    stab.c_s            = m.shear_wave_speed();
    stab.factor         = 1.;
    std::vector<double> force(3 * g.n_owned, 0.);
    const double        diss = Utilities::MPI::sum(
      pair_loops::internal_forces(
        g, vp.begin(), 12, gv.begin(), 9, stab, force.data()),
      comm);
    double fsum[3] = {0, 0, 0}, abs_sum = 0, power = 0, stress_power = 0;
    for (unsigned int a = 0; a < g.n_owned; ++a)
      {
        const double *v = vp.begin() + 12 * a;
        for (unsigned int i = 0; i < 3; ++i)
          {
            fsum[i] += force[3 * a + i];
            abs_sum += std::abs(force[3 * a + i]);
            power += v[i] * force[3 * a + i];
          }
        stress_power += g.volume[a] * tensor::ddot(vp.begin() + 12 * a + 3,
                                                   gv.begin() + 9 * a);
      }
    for (auto &s : fsum)
      s = Utilities::MPI::sum(s, comm);
    abs_sum                = Utilities::MPI::sum(abs_sum, comm);
    power                  = Utilities::MPI::sum(power, comm);
    stress_power           = Utilities::MPI::sum(stress_power, comm);
    const double force_sum = norm(fsum) / abs_sum;
    const double imbalance =
      std::abs(power + stress_power + diss) / std::abs(stress_power);
    deallog << name << ": pair forces sum to zero to 1e-13 (relative): "
            << testing::yes_no(force_sum < 1e-13)
            << ", power balance to 1e-12: "
            << testing::yes_no(imbalance < 1e-12)
            << ", upwinding dissipates: " << testing::yes_no(diss > 0)
            << std::endl;
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      std::cout << name << ": force sum " << force_sum << ", power imbalance "
                << imbalance << std::endl;
  }

  /** The FV graph of a lattice with its own cells (Lattice::cylinder_mesh):
   * closure, volumes, the discrete divergence theorem the correction needs,
   * the defect of the plain median dual and the corrected gradient. */
  void
  check_mesh(const Lattice &lattice, const std::string &name, MPI_Comm comm)
  {
    FvGraphDiagnostics diag;
    const PairGraph    g = build_fv_graph(lattice, comm, &diag);
    double             V = 0;
    for (unsigned int a = 0; a < g.n_owned; ++a)
      V += g.volume[a];
    V                       = Utilities::MPI::sum(V, comm);
    const double area_scale = std::pow(V / g.n_global, 2. / 3.);

    // closure: sum_b C_ab = 0 at interior nodes, and the graph's B_a =
    // -sum_b C_ab against the geometric boundary facets; the divergence
    // theorem at the nodes, sum_a B_a = 0 and sum_a chi_a (x) B_a = V I,
    // with the geometric B_a (which the builder's closure relies on) and
    // with the graph's (which linear exactness and antisymmetry imply)
    double closure = 0, boundary_change = 0, boundary_scale = 0,
           antisymmetry = 0;
    double gauss[2][12] = {};
    for (unsigned int a = 0; a < g.n_owned; ++a)
      {
        const double *B[2] = {&diag.dual_boundary_area[3 * a],
                              &g.boundary_area[3 * a]};
        double        s[3] = {0, 0, 0}, e[3];
        for (unsigned int i = 0; i < 3; ++i)
          {
            e[i] = B[1][i] - B[0][i];
            for (unsigned int m = 0; m < 2; ++m)
              {
                gauss[m][9 + i] += B[m][i];
                for (unsigned int j = 0; j < 3; ++j)
                  gauss[m][3 * i + j] += g.chi[3 * a + i] * B[m][j];
              }
          }
        for (unsigned int k = g.full_row_start[a]; k < g.full_row_start[a + 1];
             ++k)
          for (unsigned int i = 0; i < 3; ++i)
            s[i] += g.full_c[3 * k + i];
        if (g.faces[a] == 0)
          closure = std::max(closure, norm(s) / area_scale);
        else
          {
            boundary_change = std::max(boundary_change, norm(e));
            boundary_scale  = std::max(boundary_scale, norm(B[0]));
          }
      }
    for (std::size_t k = 0; k < g.n_pairs(); ++k)
      for (unsigned int i = 0; i < 3; ++i)
        antisymmetry =
          std::max(antisymmetry,
                   std::abs(g.c_ab[3 * k + i] + g.c_ba[3 * k + i]));
    closure         = Utilities::MPI::max(closure, comm);
    boundary_change = Utilities::MPI::max(boundary_change, comm) /
                      Utilities::MPI::max(boundary_scale, comm);
    antisymmetry          = Utilities::MPI::max(antisymmetry, comm);
    double gauss_error[2] = {0, 0};
    for (unsigned int m = 0; m < 2; ++m)
      {
        Utilities::MPI::sum(gauss[m], comm, gauss[m]);
        for (unsigned int i = 0; i < 12; ++i)
          gauss_error[m] = std::max(
            gauss_error[m],
            std::abs(gauss[m][i] - (i < 9 && i % 4 == 0 ? V : 0.)) /
              (i < 9 ? V : area_scale * std::pow(double(g.n_global), 2. / 3.)));
      }

    // volumes: sum = mesh volume = the lattice's (right prisms, exact)
    double lattice_volume = 0;
    for (const double v : lattice.volume)
      lattice_volume += v;
    bool same_nodes = true;
    for (unsigned int a = 0; a < g.n_total(); ++a)
      {
        const auto id = g.lattice_id[a];
        for (unsigned int i = 0; i < 3; ++i)
          same_nodes &= g.chi[3 * a + i] == lattice.position[id][i];
        same_nodes &= g.faces[a] == lattice.faces[id];
      }
    same_nodes                = Utilities::MPI::min(int(same_nodes), comm);
    const double volume_error = std::abs(V - diag.mesh_volume) / V;
    const double mesh_error =
      std::abs(diag.mesh_volume - lattice_volume) / lattice_volume;

    // the plain median dual's defect: max_a |sum_b 1/2 d_ab (x) S_ab -
    // Omega_a I| / Omega_a, with S the geometric dual faces
    std::vector<double> M(9 * g.n_owned, 0.);
    for (unsigned int a = 0; a < g.n_owned; ++a)
      for (unsigned int k = g.row_start[a]; k < g.row_start[a + 1]; ++k)
        {
          const unsigned int b = g.col[k];
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int j = 0; j < 3; ++j)
              {
                const double m = 0.5 * (g.chi[3 * b + i] - g.chi[3 * a + i]) *
                                 diag.dual_face[3 * k + j];
                M[9 * a + 3 * i + j] += m;
                if (b < g.n_owned)
                  M[9 * b + 3 * i + j] += m;
              }
        }
    double defect = 0;
    for (unsigned int a = 0; a < g.n_owned; ++a)
      for (unsigned int i = 0; i < 9; ++i)
        defect =
          std::max(defect,
                   std::abs(M[9 * a + i] - (i % 4 == 0 ? g.volume[a] : 0.)) /
                     g.volume[a]);
    defect = Utilities::MPI::max(defect, comm);

    const auto         err     = linear_gradient_errors(g, comm);
    const unsigned int n_pairs = Utilities::MPI::sum(g.n_pairs(), comm);
    deallog << name << ": " << g.n_global << " nodes, " << diag.cells[0]
            << " cells, every interior dual cell closes to 1e-12: "
            << testing::yes_no(closure < 1e-12)
            << ", C_ba = -C_ab for every pair: "
            << testing::yes_no(antisymmetry == 0.)
            << ", sum B_a = 0 and sum chi_a (x) B_a = V I to 1e-12 with the "
               "boundary facets: "
            << testing::yes_no(gauss_error[0] < 1e-12)
            << ", with the graph's boundary area: "
            << testing::yes_no(gauss_error[1] < 1e-12) << std::endl;
    deallog << name << ": dual volumes sum to the mesh volume to 1e-13: "
            << testing::yes_no(volume_error < 1e-13)
            << ", mesh volume = the lattice's to 1e-13: "
            << testing::yes_no(mesh_error < 1e-13)
            << ", nodes and face bits are the lattice's: "
            << testing::yes_no(same_nodes) << std::endl;
    deallog << name
            << ": plain median dual not linearly exact (defect > 1e-2): "
            << testing::yes_no(defect > 1e-2) << ", correction converged: "
            << testing::yes_no(diag.consistency.final_residual < 1e-12)
            << ", corrected gradient of a linear field exact to 1e-12 at "
               "interior nodes: "
            << testing::yes_no(err[0] < 1e-12)
            << ", face nodes: " << testing::yes_no(err[1] < 1e-12)
            << ", edge-line nodes: " << testing::yes_no(err[2] < 1e-12)
            << ", corners: " << testing::yes_no(err[3] < 1e-12) << std::endl;
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      std::cout << name << ": pairs " << n_pairs << ", CG "
                << diag.consistency.iterations << " iterations, residual "
                << diag.consistency.final_residual << ", interior closure "
                << closure << ", graph B_a - facets B_a (relative to max "
                << "|B_a|) " << boundary_change << ", Gauss facets "
                << gauss_error[0] << " graph " << gauss_error[1]
                << ", volume error " << volume_error << " (mesh " << mesh_error
                << "), plain-dual defect " << defect
                << ", gradient error interior " << err[0] << " face " << err[1]
                << " edge " << err[2] << " corner " << err[3] << std::endl;
    check_forces(g, name, comm);
  }

  /** Largest |v - v0| / |v0| and |F - I| over the nodes after a rigid
   * translation of the FV cylinder scene to 20 us. */
  std::array<double, 2>
  cylinder_translation(const std::vector<std::string> &extra, MPI_Comm comm)
  {
    std::ostream             quiet(nullptr);
    std::vector<std::string> sets = {"A - Scene/Scene=cylinder",
                                     "C - Discretisation/Method=fv",
                                     "D - Time/End time=2e-5",
                                     "G - Output/Write VTU=false"};
    sets.insert(sets.end(), extra.begin(), extra.end());
    const RunParameters prm = testing::parameters(sets);
    Solver              solver(prm, comm, quiet);
    solver.setup();
    std::vector<double> v0(3 * solver.graph().n_owned);
    for (unsigned int a = 0; a < solver.graph().n_owned; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        v0[3 * a + i] = solver.velocity(a)[i];
    while (solver.time() < prm.end_time * (1 - 1e-12))
      solver.step();
    std::array<double, 2> e = {{0, 0}};
    for (unsigned int a = 0; a < solver.graph().n_owned; ++a)
      {
        double dv[3];
        for (unsigned int i = 0; i < 3; ++i)
          dv[i] = solver.velocity(a)[i] - v0[3 * a + i];
        e[0]            = std::max(e[0], norm(dv) / norm(&v0[3 * a]));
        const double *F = solver.deformation_gradient(a);
        for (unsigned int i = 0; i < 9; ++i)
          e[1] = std::max(e[1], std::abs(F[i] - (i % 4 == 0 ? 1. : 0.)));
      }
    e[0] = Utilities::MPI::max(e[0], comm);
    e[1] = Utilities::MPI::max(e[1], comm);
    return e;
  }

  /** Largest relative L2 errors of v, P, theta over a translation run. */
  std::array<double, 3>
  translation(const std::string &formulation, MPI_Comm comm)
  {
    std::ostream             quiet(nullptr);
    std::vector<std::string> sets = {"A - Scene/Scene=translation_patch",
                                     "C - Discretisation/Method=fv",
                                     "C - Discretisation/Formulation=" +
                                       formulation,
                                     "D - Time/End time=0.25",
                                     "G - Output/Write VTU=false"};
    if (formulation == "ale")
      for (const char *s : {"B - Material/Model=mie_gruneisen",
                            "B - Material/Poisson's ratio=0.3",
                            "I - ALE motion/Motion=sinusoidal",
                            "I - ALE motion/Amplitude=0.02",
                            "I - ALE motion/Period=0.5"})
        sets.push_back(s);
    const RunParameters prm = testing::parameters(sets);
    Solver              solver(prm, comm, quiet);
    solver.setup();
    std::array<double, 3> e = {{0, 0, 0}};
    while (solver.time() < prm.end_time * (1 - 1e-12))
      {
        solver.step();
        const Monitors m = solver.compute_monitors();
        for (unsigned int i = 0; i < 3; ++i)
          e[i] = std::max(e[i], m.errors[i]);
      }
    return e;
  }

  std::string
  refusal(const std::vector<std::string> &sets)
  {
    // the solver outlives the try block: its TimerOutput must not be
    // destroyed while the exception is in flight
    std::ostream            quiet(nullptr);
    std::unique_ptr<Solver> solver;
    try
      {
        solver = std::make_unique<Solver>(testing::parameters(sets),
                                          MPI_COMM_WORLD,
                                          quiet);
        solver->setup();
      }
    catch (const InputError &e)
      {
        return e.parameter + " = " + e.value;
      }
    return "accepted";
  }

  /** Relative L2 errors of v, P, theta of the FV manufactured solution
   * (total Lagrangian, dummy particles) at t = 1e-3 s on n^3 nodes. */
  std::vector<double>
  manufactured(const unsigned int n, MPI_Comm comm)
  {
    std::ostream        quiet(nullptr);
    const std::string   nn  = std::to_string(n);
    const RunParameters prm = testing::parameters(
      {"A - Scene/Scene=manufactured",
       "B - Material/Model=mie_gruneisen",
       "B - Material/Poisson's ratio=0.3",
       "C - Discretisation/Method=fv",
       "E - Box/Particles per direction=" + nn + ", " + nn + ", " + nn,
       "D - Time/End time=1e-3",
       "G - Output/Write VTU=false"});
    Solver solver(prm, comm, quiet);
    solver.setup();
    while (solver.time() < prm.end_time * (1 - 1e-12))
      solver.step();
    return solver.compute_monitors().errors;
  }

  std::vector<Monitors>
  run(const std::vector<std::string> &sets, MPI_Comm comm)
  {
    std::ostream        quiet(nullptr);
    const RunParameters prm = testing::parameters(sets);
    Solver              solver(prm, comm, quiet);
    solver.setup();
    std::vector<Monitors> history{solver.compute_monitors()};
    while (solver.time() < prm.end_time * (1 - 1e-12))
      {
        solver.step();
        history.push_back(solver.compute_monitors());
      }
    return history;
  }

  /** Largest relative difference of two monitor histories. */
  double
  difference(const std::vector<Monitors> &a, const std::vector<Monitors> &b)
  {
    double diff = a.size() == b.size() ? 0 : 1e300;
    for (unsigned int k = 0; k < std::min(a.size(), b.size()); ++k)
      {
        const auto  &x = a[k], &y = b[k];
        const double E = std::abs(x.total_energy);
        diff           = std::max(
          {diff,
                     std::abs(x.time - y.time) / (x.time + 1e-300),
                     std::abs(x.kinetic_energy - y.kinetic_energy) / E,
                     std::abs(x.internal_energy - y.internal_energy) / E,
                     std::abs(x.numerical_dissipation - y.numerical_dissipation) /
                       (std::abs(x.numerical_dissipation) + 1e-300)});
        for (unsigned int i = 0; i < x.probes.size(); ++i)
          diff = std::max(diff,
                          std::abs(x.probes[i] - y.probes[i]) /
                            (std::abs(x.probes[i]) + 1e-3));
      }
    return diff;
  }

  std::vector<Monitors>
  run_box(MPI_Comm comm)
  {
    std::ostream        quiet(nullptr);
    const RunParameters prm =
      testing::parameters({"A - Scene/Scene=box",
                           "C - Discretisation/Method=fv",
                           "E - Box/Lower corner=-0.1, 0, -0.1",
                           "E - Box/Upper corner=0.1, 1, 0.1",
                           "E - Box/Particles per direction=5, 21, 5",
                           "E - Box/Initial velocity=10 * y; 0; 0",
                           "E - Box/Face y-/Condition=clamped",
                           "D - Time/End time=0.005",
                           "G - Output/Write VTU=false"});
    Solver solver(prm, comm, quiet);
    solver.setup();
    std::vector<Monitors> history{solver.compute_monitors()};
    while (solver.time() < prm.end_time * (1 - 1e-12))
      {
        solver.step();
        history.push_back(solver.compute_monitors());
      }
    return history;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();
  const MPI_Comm     comm   = MPI_COMM_WORLD;
  const bool         root   = Utilities::MPI::this_mpi_process(comm) == 0;
  const unsigned int n_proc = Utilities::MPI::n_mpi_processes(comm);

  // anisotropic spacings 0.2, 0.25, 1/6, and a column off the origin
  const unsigned int n[3] = {16, 13, 19};
  check_geometry(Lattice::box(Point<3>(0, 0, 0), Point<3>(3, 3, 3), n),
                 "box 16x13x19",
                 comm);
  const unsigned int m[3] = {5, 25, 5};
  check_geometry(Lattice::box(Point<3>(-0.5, -3, -0.5),
                              Point<3>(0.5, 3, 0.5),
                              m),
                 "column 5x25x5",
                 comm);

  // the cylinder meshes: the copper bar's quarter at M1, a full cylinder
  check_mesh(Lattice::cylinder_mesh(0.0032, 0.0324, 5, 51, true),
             "quarter cylinder M1",
             comm);
  check_mesh(Lattice::cylinder_mesh(1., 2., 4, 9, false),
             "full cylinder 4 rings x 9 layers",
             comm);

  // rigid translation on the cylinder meshes: a free full cylinder (total
  // Lagrangian), the quarter with rollers on its symmetry planes moving
  // along its axis (ALE with the solved motion)
  {
    const auto tl =
      cylinder_translation({"F - Cylinder/Quarter=false",
                            "F - Cylinder/Initial velocity=1; 2; -3"},
                           comm);
    const auto ale =
      cylinder_translation({"F - Cylinder/Face symmetry x/Condition=roller",
                            "F - Cylinder/Face symmetry y/Condition=roller",
                            "F - Cylinder/Initial velocity=0; 0; 5",
                            "C - Discretisation/Formulation=ale",
                            "I - ALE motion/Motion=solved"},
                           comm);
    deallog << "FV rigid translation of a cylinder, total Lagrangian: v and "
               "F at round-off (1e-12): "
            << testing::yes_no(tl[0] < 1e-12 && tl[1] < 1e-12)
            << "; quarter on rollers, ALE with the solved motion: "
            << testing::yes_no(ale[0] < 1e-12 && ale[1] < 1e-12) << std::endl;
    if (root)
      std::cout << "cylinder translation: tl " << tl[0] << " " << tl[1]
                << ", ale " << ale[0] << " " << ale[1] << std::endl;
  }

  for (const std::string formulation : {"total_lagrangian", "ale"})
    {
      const auto e = translation(formulation, comm);
      deallog << "FV translation patch, " << formulation
              << ": velocity, stress and temperature errors below 1e-11 at "
                 "every step: "
              << testing::yes_no(e[0] < 1e-11 && e[1] < 1e-11 && e[2] < 1e-11)
              << std::endl;
      if (root)
        std::cout << "translation " << formulation << ": " << e[0] << " "
                  << e[1] << " " << e[2] << std::endl;
    }

  // FV manufactured solution (1 rank only: the 33^3 run takes ~10 s); the
  // stress and temperature orders reach 1.9 only from 33^3 to 65^3
  // (benchmarks/manufactured.sh with METHOD=fv, doc/fv.md)
  if (n_proc == 1)
    {
      const auto e9  = manufactured(9, comm);
      const auto e17 = manufactured(17, comm);
      const auto e33 = manufactured(33, comm);
      const auto p   = [](const std::vector<double> &c,
                        const std::vector<double> &f,
                        const unsigned int         i) {
        return std::log(c[i] / f[i]) / std::log(2.);
      };
      const char *names[3] = {"velocity", "stress", "temperature"};
      for (unsigned int i = 0; i < 3; ++i)
        {
          const double bound = i == 0 ? 1.8 : 1.6;
          deallog << "FV manufactured solution, total Lagrangian: " << names[i]
                  << " order >= " << testing::rounded(bound, 2)
                  << " from 9^3 to 17^3 and from 17^3 to 33^3: "
                  << testing::yes_no(p(e9, e17, i) >= bound &&
                                     p(e17, e33, i) >= bound)
                  << std::endl;
          std::cout << "manufactured " << names[i] << ": errors " << e9[i]
                    << " " << e17[i] << " " << e33[i] << ", orders "
                    << p(e9, e17, i) << " " << p(e17, e33, i) << std::endl;
        }
    }

  deallog << "refused: fv on a cylinder of one ring: "
          << refusal({"A - Scene/Scene=cylinder",
                      "F - Cylinder/Radial particles=1",
                      "C - Discretisation/Method=fv"})
          << std::endl;
  {
    // the SPH option asks for what the median-dual pairs are already: an
    // FV run accepts it and says that it is not read
    const RunParameters p = testing::parameters(
      {"C - Discretisation/Method=fv",
       "C - Discretisation/Boundary-consistent pairs=true"});
    bool said = false;
    for (const std::string &w : p.warnings)
      said |= w.find("'C - Discretisation/Boundary-consistent pairs'") !=
                std::string::npos &&
              w.find("is not read") != std::string::npos;
    deallog << "fv with boundary-consistent pairs: accepted, not read: "
            << testing::yes_no(said) << std::endl;
  }

  // the FV box scene (clamped, bending): energy decays; with 2 ranks, the
  // monitors of 1 rank to 1e-10 relative at every step
  const std::vector<Monitors> box    = run_box(comm);
  bool                        decays = true;
  for (unsigned int k = 1; k < box.size(); ++k)
    decays &= box[k].total_energy <= box[k - 1].total_energy * (1 + 1e-12);
  deallog << "FV box scene to 5 ms: total energy does not grow: "
          << testing::yes_no(decays) << ", some is dissipated: "
          << testing::yes_no(box.back().total_energy <
                             box.front().total_energy * (1 - 1e-6))
          << std::endl;
  if (n_proc > 1)
    {
      const std::vector<Monitors> single = run_box(MPI_COMM_SELF);
      const double                diff   = difference(box, single);
      std::vector<std::string>    bar    = {"A - Scene/Scene=taylor_bar",
                                            "A - Scene/Resolution=M1",
                                            "C - Discretisation/Method=fv",
                                            "B - Material/Model=hencky_plasticity",
                                            "B - Material/Density=8930",
                                            "B - Material/Young's modulus=117e9",
                                            "B - Material/Poisson's ratio=0.35",
                                            "B - Material/Yield stress=0.4e9",
                                            "B - Material/Hardening modulus=0.1e9",
                                            "D - Time/End time=2e-6",
                                            "G - Output/Write VTU=false"};
      const double bar_tl = difference(run(bar, comm), run(bar, MPI_COMM_SELF));
      for (const char *a : {"C - Discretisation/Formulation=ale",
                            "I - ALE motion/Motion=solved",
                            "I - ALE motion/F bar=axial_z"})
        bar.push_back(a);
      const double bar_ale =
        difference(run(bar, comm), run(bar, MPI_COMM_SELF));
      deallog << "FV Taylor bar M1 to 2 us, total Lagrangian and ALE: "
              << n_proc << " ranks equal 1 rank to 1e-10 relative at every "
              << "step: " << testing::yes_no(bar_tl < 1e-10 && bar_ale < 1e-10)
              << std::endl;
      if (root)
        std::cout << "Taylor bar np" << n_proc << " - np1: tl " << bar_tl
                  << " ale " << bar_ale << std::endl;
      deallog << "FV box scene: " << n_proc
              << " ranks equal 1 rank to 1e-10 relative at every step: "
              << testing::yes_no(diff < 1e-10) << std::endl;
      if (root)
        std::cout << "np" << n_proc << " - np1: " << diff << std::endl;
    }
}
