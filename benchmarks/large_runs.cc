// Large runs (issue 12): set-up time per phase, memory per particle and the
// ghost traffic of a box of N^3 particles, then STEPS time steps.
//
//   mpirun -np R alesph_large_runs N STEPS [FORMULATION]
//
// FORMULATION: tl (default: total Lagrangian, neo-Hookean), tl-thermal
// (Mie-Gruneisen), ale (prescribed motion (79)), ale-thermal.
// The box is the unit cube with sin-shaped initial velocities, free faces
// (the scene of benchmarks/throughput.cc). Prints "key=value" lines on rank
// 0, read by benchmarks/large_runs.sh:
// - phase.NAME: the builder's phases (PairGraph::setup_profile), largest
//   time over the ranks [s];
// - phase_cpu.NAME: the same phases' CPU time (user + system, page
//   zeroing included), largest over the ranks [s];
// - setup_s: Solver::setup() as a whole (scene, graph, state), largest
//   over the ranks; setup_cpu_s its CPU time (user + system), largest
//   over the ranks (on an idle machine about setup_s; on a shared one,
//   what the set-up costs without the waiting);
// - rss_base: VmRSS before the set-up (MPI and libraries), largest over
//   the ranks; peak_setup, peak_run: VmHWM after the set-up and after the
//   steps, largest over the ranks;
// - bytes_per_particle: sum over the ranks of (peak_run - rss_base) over
//   the number of particles;
// - graph.NAME, state.NAME: bytes held by the PairGraph and the State
//   after the set-up (capacities), summed over the ranks, per particle;
// - ghosts_max, ghosts_mean: ghost nodes per rank; messages_per_update:
//   point-to-point messages of one ghost update, summed over the ranks;
//   bytes_per_stage: bytes sent per RK stage (the node and gradient
//   updates), summed over the ranks;
// - step_s: wall time per step (after one warm-up step).

#include <deal.II/base/mpi.h>

#include <alesph/io/parameters.h>
#include <alesph/solver/solver.h>
#include <alesph/state/state.h>

#include <chrono>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

using namespace alesph;
using namespace dealii;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                   comm  = MPI_COMM_WORLD;
  const std::string                size  = argc > 1 ? argv[1] : "47";
  const unsigned                   steps = argc > 2 ? std::stoi(argv[2]) : 10;
  const std::string                form  = argc > 3 ? argv[3] : "tl";
  const bool root = Utilities::MPI::this_mpi_process(comm) == 0;

  std::vector<std::string> sets = {
    "G - Output/Write VTU=false",
    // an end time the steps do not reach, within 1e12 steps of the box's
    // dt (a smaller step is a time step collapse, issue 24)
    "D - Time/End time=1e3",
    "A - Scene/Scene=box",
    "E - Box/Lower corner=0, 0, 0",
    "E - Box/Upper corner=1, 1, 1",
    "E - Box/Particles per direction=" + size + ", " + size + ", " + size,
    "E - Box/Initial velocity=sin(pi*y); sin(pi*z); sin(pi*x)"};
  if (form.compare(0, 3, "ale") == 0)
    sets.insert(sets.end(),
                {"C - Discretisation/Formulation=ale",
                 "I - ALE motion/Amplitude=0.02",
                 "I - ALE motion/Period=0.1"});
  if (form.find("thermal") != std::string::npos)
    sets.push_back("B - Material/Model=mie_gruneisen");
  const RunParameters prm = parse_parameters("", sets);

  const auto max_over = [&](const double x) {
    return Utilities::MPI::max(x, comm);
  };
  const auto sum_over = [&](const double x) {
    return Utilities::MPI::sum(x, comm);
  };

  MPI_Barrier(comm);
  const double rss_base = memory::resident_bytes();
  std::ostream quiet(nullptr);
  Solver       solver(prm, comm, quiet);
  const auto   t0   = std::chrono::steady_clock::now();
  const double cpu0 = SetupProfile::process_cpu_seconds();
  solver.setup();
  const double setup =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
      .count();
  const double setup_cpu  = SetupProfile::process_cpu_seconds() - cpu0;
  const double peak_setup = memory::peak_resident_bytes();

  const PairGraph &g     = solver.graph();
  const double     np    = g.n_global;
  const auto      &state = solver.state();

  // what the graph and the state hold, summed over the ranks
  const auto graph_bytes = g.memory_breakdown();
  const auto state_bytes = state.memory_breakdown();

  // ghost traffic of one update of a vector with n components
  const auto        &part      = *g.partitioner;
  const double       messages  = sum_over(part.import_targets().size());
  const double       imported  = sum_over(part.n_import_indices());
  const unsigned int node_size = state.layout().node_size;
  const unsigned int grad_size = state.layout().gradient_size;

  solver.step(); // warm-up
  MPI_Barrier(comm);
  const auto t1 = std::chrono::steady_clock::now();
  for (unsigned int s = 1; s < steps; ++s)
    solver.step();
  MPI_Barrier(comm);
  const double run =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t1)
      .count();
  const double peak_run = memory::peak_resident_bytes();

  std::vector<std::pair<std::string, double>> out;
  out.emplace_back("formulation", 0);
  out.emplace_back("ranks", Utilities::MPI::n_mpi_processes(comm));
  out.emplace_back("particles", np);
  out.emplace_back("half_pairs", sum_over(g.n_pairs()));
  {
    double directed = 0; // owned-owned pairs twice, owned-ghost once
    for (const unsigned int b : g.col)
      directed += b < g.n_owned ? 2 : 1;
    out.emplace_back("directed_pairs", sum_over(directed));
  }
  for (const auto &p : g.setup_profile.phases)
    out.emplace_back("phase." + p.name, max_over(p.seconds));
  for (const auto &p : g.setup_profile.phases)
    out.emplace_back("phase_cpu." + p.name, max_over(p.cpu_seconds));
  for (const auto &p : g.setup_profile.phases)
    out.emplace_back("phase_peak." + p.name, max_over(p.peak_resident));
  out.emplace_back("setup_s", max_over(setup));
  out.emplace_back("setup_us_per_particle", 1e6 * max_over(setup) / np);
  out.emplace_back("setup_cpu_s", max_over(setup_cpu));
  out.emplace_back("setup_cpu_us_per_particle", 1e6 * max_over(setup_cpu) / np);
  out.emplace_back("rss_base", max_over(rss_base));
  out.emplace_back("peak_setup", max_over(peak_setup));
  out.emplace_back("peak_run", max_over(peak_run));
  out.emplace_back("bytes_per_particle", sum_over(peak_run - rss_base) / np);
  out.emplace_back("setup_bytes_per_particle",
                   sum_over(peak_setup - rss_base) / np);
  double graph_total = 0, state_total = 0;
  for (const auto &b : graph_bytes)
    {
      const double x = sum_over(b.second) / np;
      graph_total += x;
      out.emplace_back("graph." + b.first, x);
    }
  for (const auto &b : state_bytes)
    {
      const double x = sum_over(b.second) / np;
      state_total += x;
      out.emplace_back("state." + b.first, x);
    }
  out.emplace_back("graph_bytes_per_particle", graph_total);
  out.emplace_back("state_bytes_per_particle", state_total);
  out.emplace_back("ghosts_max", max_over(g.n_ghost));
  out.emplace_back("ghosts_mean",
                   sum_over(g.n_ghost) / Utilities::MPI::n_mpi_processes(comm));
  out.emplace_back("owned_max", max_over(g.n_owned));
  out.emplace_back("messages_per_update", messages);
  out.emplace_back("bytes_per_stage",
                   imported * (node_size + grad_size) * sizeof(double));
  out.emplace_back("node_doubles", node_size);
  out.emplace_back("gradient_doubles", grad_size);
  out.emplace_back("steps", steps);
  out.emplace_back("step_s", steps > 1 ? run / (steps - 1) : 0.);
  if (root)
    {
      std::cout << std::setprecision(6);
      for (const auto &kv : out)
        if (kv.first == "formulation")
          std::cout << "formulation=" << form << "\n";
        else
          std::cout << kv.first << "=" << kv.second << "\n";
      std::cout << std::flush;
    }
}
