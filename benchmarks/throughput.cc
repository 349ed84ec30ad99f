// Throughput of the Total Lagrangian SPH time loop: particle-stage updates
// per second (particles x RK stages / wall time of the stepping only).
//
//   mpirun -np R alesph_throughput box N STEPS [FORMULATION]  # N^3 box
//   mpirun -np R alesph_throughput twisting M3 STEPS [FORMULATION]
//
// FORMULATION: tl (default), ale (prescribed motion (79), beta = 0.02 m),
// ale-thermal (the same with Mie-Gruneisen thermo-elasticity), and with the
// Taylor bar's copper (Table 5) and a box velocity of 200 sin(pi y),
// 200 sin(pi z), 200 sin(pi x) m/s that drives most particles plastic within
// a few steps: tl-copper (neo-Hookean, the elastic reference of the plastic
// stage), tl-plastic (Hencky von Mises, linear hardening), ale-plastic (the
// same with the prescribed motion (79) and the plastic remap (74)).
// Prints one CSV line: scene,ranks,particles,pairs,steps,wall_s,updates_per_s
// then setup_s and, for the plastic forms, the share of particles that
// flowed in the last step.

#include <deal.II/base/mpi.h>

#include <alesph/io/parameters.h>
#include <alesph/solver/solver.h>

#include <chrono>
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
  const std::string                what  = argc > 1 ? argv[1] : "box";
  const std::string                size  = argc > 2 ? argv[2] : "47";
  const unsigned                   steps = argc > 3 ? std::stoi(argv[3]) : 20;
  const std::string                form  = argc > 4 ? argv[4] : "tl";

  std::vector<std::string> sets = {
    "G - Output/Write VTU=false",
    // an end time the steps do not reach, within 1e12 steps of the
    // box's dt (a smaller step is a time step collapse)
    "D - Time/End time=1e3"};
  const bool copper =
    form == "tl-copper" || form == "tl-plastic" || form == "ale-plastic";
  const bool plastic = form == "tl-plastic" || form == "ale-plastic";
  if (what == "box")
    sets.insert(sets.end(),
                {"A - Scene/Scene=box",
                 "E - Box/Lower corner=0, 0, 0",
                 "E - Box/Upper corner=1, 1, 1",
                 "E - Box/Particles per direction=" + size + ", " + size +
                   ", " + size,
                 copper ? "E - Box/Initial velocity=200*sin(pi*y); "
                          "200*sin(pi*z); 200*sin(pi*x)" :
                          "E - Box/Initial velocity=sin(pi*y); sin(pi*z); "
                          "sin(pi*x)"});
  else
    sets.insert(sets.end(),
                {"A - Scene/Scene=twisting_column",
                 "A - Scene/Resolution=" + size});
  if (copper)
    sets.insert(sets.end(),
                {"B - Material/Density=8930",
                 "B - Material/Young's modulus=117e9",
                 "B - Material/Poisson's ratio=0.35",
                 "B - Material/Yield stress=0.4e9",
                 "B - Material/Hardening modulus=0.1e9"});
  if (plastic)
    sets.push_back("B - Material/Model=hencky_plasticity");
  if (form.substr(0, 3) == "ale")
    sets.insert(sets.end(),
                {"C - Discretisation/Formulation=ale",
                 "I - ALE motion/Amplitude=0.02",
                 "I - ALE motion/Period=0.1"});
  if (form == "ale-thermal")
    sets.push_back("B - Material/Model=mie_gruneisen");
  const RunParameters prm = parse_parameters("", sets);
  std::ostream        quiet(nullptr);
  Solver              solver(prm, comm, quiet);
  const auto          t0 = std::chrono::steady_clock::now();
  solver.setup();
  const auto t1 = std::chrono::steady_clock::now();
  solver.step(); // warm-up
  MPI_Barrier(comm);
  const auto t2 = std::chrono::steady_clock::now();
  for (unsigned int s = 0; s < steps; ++s)
    solver.step();
  MPI_Barrier(comm);
  const auto   t3    = std::chrono::steady_clock::now();
  const double wall  = std::chrono::duration<double>(t3 - t2).count();
  const double setup = std::chrono::duration<double>(t1 - t0).count();
  const auto   np    = solver.graph().n_global;
  const auto   pairs = Utilities::MPI::sum(solver.graph().n_pairs(), comm);
  // share of the particles that flowed in the last step
  const auto  &dissipation = solver.state().plastic_step_dissipation;
  unsigned int flowed      = 0;
  for (unsigned int a = 0; a < solver.graph().n_owned && plastic; ++a)
    flowed += a < dissipation.size() && dissipation[a] > 0.;
  const double share = double(Utilities::MPI::sum(flowed, comm)) / np;
  if (Utilities::MPI::this_mpi_process(comm) == 0)
    std::cout << what << " " << size << " " << form << ","
              << Utilities::MPI::n_mpi_processes(comm) << "," << np << ","
              << pairs << "," << steps << "," << wall << ","
              << 3. * np * steps / wall << ",setup_s=" << setup
              << ",plastic_share=" << share << std::endl;
}
