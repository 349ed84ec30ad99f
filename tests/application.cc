// The application alesph, run in-process: bad input is refused with a
// message naming the parameter, the value and what is allowed, a non-zero
// exit code and nothing written; an unstable run stops with a message saying
// when and where, exit code 3, and its last good state on disk; the run with
// no argument is the embedded default scene (twisting column, M1).

#include <alesph/solver/application.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests.h"

using namespace alesph;
using namespace dealii;
namespace fs = std::filesystem;

namespace
{
  struct Outcome
  {
    int         code;
    std::string out, err;
  };

  Outcome
  run(const std::vector<std::string> &args)
  {
    std::ostringstream out, err;
    const int          code = run_application(args, MPI_COMM_WORLD, out, err);
    return {code, out.str(), err.str()};
  }

  bool
  contains(const std::string &text, const std::string &what)
  {
    return text.find(what) != std::string::npos;
  }

  /** Some line of @p text contains both @p a and @p b. */
  bool
  line_with(const std::string &text, const std::string &a, const std::string &b)
  {
    std::istringstream in(text);
    std::string        line;
    while (std::getline(in, line))
      if (contains(line, a) && contains(line, b))
        return true;
    return false;
  }

  void
  bad_input(const std::string              &label,
            const std::vector<std::string> &args,
            const std::vector<std::string> &must_name)
  {
    fs::remove_all("bad-output");
    std::vector<std::string> a = args;
    a.push_back("--set");
    a.push_back("G - Output/Directory=bad-output");
    const Outcome r     = run(a);
    bool          named = true;
    for (const auto &w : must_name)
      named = named && contains(r.err, w);
    deallog << label << ": exit code 2: " << testing::yes_no(r.code == 2)
            << ", message names " << must_name.size()
            << " expected items: " << testing::yes_no(named)
            << ", nothing written: "
            << testing::yes_no(!fs::exists("bad-output")) << std::endl;
    if (!named)
      deallog << "  message was: " << r.err << std::endl;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();

  {
    std::ofstream f("unknown.prm");
    f << "subsection B - Material\n  set Yongs modulus = 5\nend\n";
  }
  {
    std::ofstream f("illtyped.prm");
    f << "subsection B - Material\n  set Density = heavy\nend\n";
  }
  bad_input("unknown parameter in a file", {"unknown.prm"}, {"Yongs modulus"});
  bad_input("ill-typed parameter in a file",
            {"illtyped.prm"},
            {"Density", "heavy"});
  bad_input("missing file", {"no-such-file.prm"}, {"no-such-file.prm"});
  bad_input("unknown scene",
            {"--set", "A - Scene/Scene=pancake"},
            {"A - Scene/Scene", "pancake", "twisting_column"});
  bad_input("unknown resolution",
            {"--set", "A - Scene/Resolution=M7"},
            {"Resolution", "M7", "M1 | M2 | M3"});
  bad_input("non-integer monitor interval",
            {"--set", "G - Output/Monitor interval=1e-5"},
            {"Monitor interval", "1e-5", "Integer range 1..."});
  bad_input("a solved material motion in a total Lagrangian run",
            {"--set", "I - ALE motion/Motion=solved"},
            {"I - ALE motion/Motion", "solved", "Formulation = ale"});
  bad_input("plasticity with a reduced ALE system",
            {"--set",
             "B - Material/Model=hencky_plasticity",
             "--set",
             "C - Discretisation/Formulation=ale_without_J"},
            {"C - Discretisation/Formulation", "ale_without_J", "ale or"});
  bad_input("ALE motion parameter out of [0, 1]",
            {"--set", "I - ALE motion/Zeta=1.5"},
            {"I - ALE motion/Zeta", "1.5", "1"});
  bad_input("melting below the transition temperature",
            {"--set",
             "B - Material/Model=hencky_plasticity",
             "--set",
             "B - Material/Melting temperature=200"},
            {"Melting temperature", "200", "Transition temperature"});
  bad_input("gravity with two components",
            {"--set", "A - Scene/Gravity=0, -9.81"},
            {"A - Scene/Gravity", "0, -9.81", "three comma-separated"});
  bad_input("gravity with the angular momentum projection",
            {"--set",
             "A - Scene/Scene=rotating_column",
             "--set",
             "A - Scene/Gravity=0, 0, -9.81",
             "--set",
             "D - Time/Angular momentum projection=true"},
            {"Angular momentum projection", "body force"});
  bad_input("unknown manufactured boundary",
            {"--set", "A - Scene/Manufactured boundary=mirror"},
            {"Manufactured boundary", "mirror", "dummy_particles"});
  bad_input("negative Young's modulus",
            {"--set", "B - Material/Young's modulus=-1"},
            {"Young's modulus", "-1", "> 0"});
  bad_input("zero density",
            {"--set", "B - Material/Density=0"},
            {"Density", "'0'", "> 0"});
  bad_input("Poisson ratio 0.5",
            {"--set", "B - Material/Poisson's ratio=0.5"},
            {"Poisson's ratio", "0.5", "(-1, 0.5)"});
  bad_input("Poisson ratio -1.2",
            {"--set", "B - Material/Poisson's ratio=-1.2"},
            {"Poisson's ratio", "-1.2", "(-1, 0.5)"});
  bad_input("non-positive resolution",
            {"--set",
             "A - Scene/Scene=box",
             "--set",
             "E - Box/Particles per direction=0, 5, 5"},
            {"Particles per direction", "0, 5, 5"});
  bad_input("non-positive h/dx",
            {"--set", "C - Discretisation/h over dx=0"},
            {"h over dx", "> 0"});
  bad_input("unknown parameter in --set",
            {"--set", "B - Material/Stiffness=3"},
            {"B - Material/Stiffness", "3"});
  bad_input("malformed --set",
            {"--set", "CFL"},
            {"CFL", "Subsection/Name=value"});
  bad_input("unknown option", {"--fast"}, {"--fast"});
  bad_input(
    "bad velocity expression",
    {"--set", "A - Scene/Scene=box", "--set", "E - Box/Initial velocity=1; 2"},
    {"Initial velocity", "1; 2"});
  bad_input("projection with a clamped face",
            {"--set", "D - Time/Angular momentum projection=true"},
            {"Angular momentum projection", "clamped"});

  // instability, two ways: the reduced ALE system without F_Psi and J_Psi
  // gains energy (the energy check stops it), and a column twisted at
  // 600 rad/s without upwinding inverts particles (with the energy check
  // switched off)
  for (const std::string tol : {"0.05", "1e30"})
    {
      fs::remove_all("unstable");
      const std::vector<std::string> energy_case = {
        "--set",
        "A - Scene/Scene=translation_patch",
        "--set",
        "B - Material/Model=mie_gruneisen",
        "--set",
        "B - Material/Poisson's ratio=0.3",
        "--set",
        "C - Discretisation/Formulation=ale_without_F_J",
        "--set",
        "I - ALE motion/Period=0.5"};
      const std::vector<std::string> inversion_case = {
        "--set",
        "A - Scene/Angular velocity=600",
        "--set",
        "C - Discretisation/Stabilisation factor=0",
        "--set",
        "D - Time/CFL=1.5"};
      std::vector<std::string> args =
        tol == "0.05" ? energy_case : inversion_case;
      args.insert(args.end(),
                  {std::string("--set"),
                   "H - Stability/Energy growth tolerance=" + tol,
                   std::string("--set"),
                   std::string("G - Output/Directory=unstable")});
      const Outcome r = run(args);
      std::ifstream pvd("unstable/solution.pvd");
      std::string   line, text;
      unsigned int  datasets = 0;
      while (std::getline(pvd, line))
        datasets += contains(line, "DataSet");
      const bool energy = contains(r.err, "total energy");
      const bool where =
        contains(r.err, "particle") && contains(r.err, "referential");
      deallog << "unstable run (energy tolerance " << tol
              << "): exit code 3: " << testing::yes_no(r.code == 3)
              << ", message says when: "
              << testing::yes_no(contains(r.err, "Instability at t = ") &&
                                 contains(r.err, "step"))
              << ", what: "
              << testing::yes_no(tol == "0.05" ?
                                   energy :
                                   (contains(r.err, "J = det F") ||
                                    contains(r.err, "not a number")))
              << ", where: " << testing::yes_no(where)
              << ", last good output written: "
              << testing::yes_no(datasets >= 2 &&
                                 contains(r.err, "last good state"))
              << std::endl;
    }

  // --help and --print-parameters
  {
    const Outcome h = run({"--help"});
    const Outcome p = run({"--print-parameters"});
    deallog << "--help: exit code 0 and usage: "
            << testing::yes_no(h.code == 0 && contains(h.out, "Usage: alesph"))
            << "; --print-parameters documents units and defaults: "
            << testing::yes_no(
                 p.code == 0 &&
                 line_with(p.out, "set Young's modulus", "= 17e6") &&
                 contains(p.out, "Young's modulus E [Pa]") &&
                 contains(p.out, "every value\n# shown is the default"))
            << std::endl;
  }

  // the no-argument default run, in its own directory
  {
    fs::remove_all("default-run");
    fs::create_directories("default-run");
    const auto cwd = fs::current_path();
    fs::current_path("default-run");
    const Outcome r = run({});
    fs::current_path(cwd);
    std::ifstream csv("default-run/alesph-output/monitors.csv");
    std::string   header, line, last;
    std::getline(csv, header);
    unsigned int rows = 0;
    while (std::getline(csv, line))
      {
        ++rows;
        last = line;
      }
    const double t_last = last.empty() ? 0. : std::stod(last);
    deallog << "default run: exit code 0: " << testing::yes_no(r.code == 0)
            << ", says it runs the twisting column: "
            << testing::yes_no(contains(r.out, "twisting column") &&
                               contains(r.out, "alesph FILE.prm"))
            << ", reaches t = 0.1 s: "
            << testing::yes_no(std::abs(t_last - 0.1) < 1e-12)
            << ", one monitor row per step: " << testing::yes_no(rows > 100)
            << std::endl;
    deallog << "default run: monitors.csv header: " << header << std::endl;
    deallog << "default run: writes parameters.prm, a .pvd series and VTU: "
            << testing::yes_no(
                 fs::exists("default-run/alesph-output/parameters.prm") &&
                 fs::exists("default-run/alesph-output/solution.pvd") &&
                 fs::exists("default-run/alesph-output/solution_0000.pvtu") &&
                 fs::exists("default-run/alesph-output/solution_0000.000.vtu"))
            << std::endl;
  }
}
