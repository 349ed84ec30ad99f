// The application alesph, run in-process: bad input is refused with a
// message naming the parameter, the value and what is allowed, a non-zero
// exit code and nothing written; an unstable run stops with a message saying
// when and where, exit code 3, and its last good state on disk; the run with
// no argument is the embedded default scene (twisting column, M1).

#include <alesph/solver/application.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>

#include "taylor_bar_parameters.h"
#include "tests.h"
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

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

  /** Run alesph in-process; what the library prints to std::cerr
   * directly (deal.II's notices) is appended to the error stream. */
  Outcome
  run(const std::vector<std::string> &args)
  {
    std::ostringstream out, err, direct;
    std::streambuf    *cerr_buffer = std::cerr.rdbuf(direct.rdbuf());
    const int          code = run_application(args, MPI_COMM_WORLD, out, err);
    std::cerr.rdbuf(cerr_buffer);
    return {code, out.str(), err.str() + direct.str()};
  }

  /** The bad-input cases run so far. */
  unsigned int n_cases = 0;

  bool
  contains(const std::string &text, const std::string &what)
  {
    return text.find(what) != std::string::npos;
  }

  /** The ratio a clumping message names: "..., 0.9xx of their
   * referential distance ..." (0 if there is none). */
  double
  clumping_ratio(const std::string &err)
  {
    const std::string key = " of their referential distance";
    const auto        end = err.find(key);
    const auto begin = end == std::string::npos ? end : err.rfind(' ', end - 1);
    return begin == std::string::npos ?
             0. :
             std::stod(err.substr(begin + 1, end - begin - 1));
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

  /** Every file under @p directory with its contents (none if absent). */
  std::map<std::string, std::string>
  snapshot(const std::string &directory)
  {
    std::map<std::string, std::string> files;
    if (fs::exists(directory))
      for (const auto &e : fs::recursive_directory_iterator(directory))
        if (e.is_regular_file())
          {
            std::ifstream      in(e.path(), std::ios::binary);
            std::ostringstream content;
            content << in.rdbuf();
            files[e.path().string()] = content.str();
          }
    return files;
  }

  /**
   * Run alesph with @p args (output directory bad-output, emptied first and
   * then filled by @p prepare if given) and check that it refuses them:
   * exit code 2; one message, "Error: Invalid input: parameter 'P' has
   * value 'V'; allowed: A" on one line, that names each of @p must_name;
   * and nothing written (bad-output absent, or as @p prepare left it).
   */
  void
  bad_input(const std::string              &label,
            const std::vector<std::string> &args,
            const std::vector<std::string> &must_name,
            const std::function<void()>    &prepare = {})
  {
    fs::remove_all("bad-output");
    if (prepare)
      prepare();
    const bool               existed = fs::exists("bad-output");
    const auto               before  = snapshot("bad-output");
    std::vector<std::string> a       = args;
    a.push_back("--set");
    a.push_back("G - Output/Directory=bad-output");
    const Outcome r     = run(a);
    bool          named = true;
    for (const auto &w : must_name)
      named = named && contains(r.err, w);
    const std::string head = "Error: Invalid input: parameter '";
    const bool        one_message =
      r.err.rfind(head, 0) == 0 && !r.err.empty() &&
      r.err.find('\n') == r.err.size() - 1 &&
      r.err.find("' has value '", head.size()) != std::string::npos &&
      r.err.find("'; allowed: ", head.size()) != std::string::npos;
    const bool untouched =
      existed ? (snapshot("bad-output") == before) : !fs::exists("bad-output");
    deallog << label << ": exit code 2: " << testing::yes_no(r.code == 2)
            << ", one message (parameter, value, allowed): "
            << testing::yes_no(one_message) << ", names " << must_name.size()
            << " expected items: " << testing::yes_no(named)
            << ", nothing written: " << testing::yes_no(untouched) << std::endl;
    if (!named || !one_message)
      deallog << "  message was: " << r.err << std::endl;
    ++n_cases;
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
            {"Resolution", "M7", "M1 | M2 | M3 | M4 | M5"});
  bad_input(
    "a column-only resolution for the coining scene",
    {"--set", "A - Scene/Scene=coining", "--set", "A - Scene/Resolution=M4"},
    {"A - Scene/Resolution", "M4", "M1 | M2 | M3 for the coining scene"});
  bad_input("non-integer monitor interval",
            {"--set", "G - Output/Monitor interval=1e-5"},
            {"Monitor interval", "1e-5", "an integer >= 1"});
  bad_input("a solved material motion in a total Lagrangian run",
            {"--set", "I - ALE motion/Motion=solved"},
            {"I - ALE motion/Motion", "solved", "Formulation = ale"});
  bad_input("an F-bar stretch limit below 1",
            {"--set",
             "C - Discretisation/Formulation=ale",
             "--set",
             "I - ALE motion/Motion=solved",
             "--set",
             "I - ALE motion/F bar=stretch_y",
             "--set",
             "I - ALE motion/F bar stretch limit=0.5"},
            {"I - ALE motion/F bar stretch limit", "0.5", ">= 1"});
  bad_input("an F-bar stretch limit without a selective F-bar",
            {"--set",
             "C - Discretisation/Formulation=ale",
             "--set",
             "I - ALE motion/Motion=solved",
             "--set",
             "I - ALE motion/F bar stretch limit=2"},
            {"I - ALE motion/F bar stretch limit", "2", "F bar = identity"});
  bad_input("plasticity with a reduced ALE system",
            {"--set",
             "B - Material/Model=hencky_plasticity",
             "--set",
             "C - Discretisation/Formulation=ale_without_J"},
            {"C - Discretisation/Formulation", "ale_without_J", "ale or"});
  bad_input("a plastic model at or above its melting temperature",
            {"--set",
             "B - Material/Model=thermo_plasticity",
             "--set",
             "B - Material/Reference temperature=1400"},
            {"B - Material/Reference temperature", "1400", "below"});
  bad_input("thermo-plasticity with a reduced ALE system",
            {"--set",
             "B - Material/Model=thermo_plasticity",
             "--set",
             "C - Discretisation/Formulation=ale_without_F_J"},
            {"C - Discretisation/Formulation", "ale_without_F_J", "ale or"});
  bad_input("the energy-consistent remap with the remap in the stages",
            {"--set",
             "B - Material/Model=hencky_plasticity",
             "--set",
             "C - Discretisation/Formulation=ale",
             "--set",
             "I - ALE motion/Plastic remap split=stages",
             "--set",
             "I - ALE motion/Plastic remap energy=consistent"},
            {"I - ALE motion/Plastic remap energy",
             "consistent",
             "split = stages"});
  bad_input("an unknown plastic remap energy",
            {"--set",
             "B - Material/Model=hencky_plasticity",
             "--set",
             "C - Discretisation/Formulation=ale",
             "--set",
             "I - ALE motion/Plastic remap energy=conserving"},
            {"I - ALE motion/Plastic remap energy",
             "conserving",
             "free | consistent"});
  bad_input("the volumetric correction without the deviatoric one",
            {"--set",
             "B - Material/Model=hencky_plasticity",
             "--set",
             "C - Discretisation/Formulation=ale",
             "--set",
             "I - ALE motion/Plastic remap energy=free",
             "--set",
             "I - ALE motion/Volumetric convection energy=consistent"},
            {"I - ALE motion/Volumetric convection energy",
             "consistent",
             "Plastic remap energy = free"});
  bad_input("the volumetric correction with thermo-plasticity",
            {"--set",
             "B - Material/Model=thermo_plasticity",
             "--set",
             "C - Discretisation/Formulation=ale",
             "--set",
             "I - ALE motion/Plastic remap energy=consistent",
             "--set",
             "I - ALE motion/Volumetric convection energy=consistent"},
            {"I - ALE motion/Volumetric convection energy",
             "consistent",
             "hencky_plasticity"});
  bad_input("a traction face on a geometry that lacks it",
            {"--set",
             "A - Scene/Scene=cylinder",
             "--set",
             "F - Cylinder/Quarter=false",
             "--set",
             "F - Cylinder/Face symmetry x/Condition=traction"},
            {"F - Cylinder/Face symmetry x/Condition", "traction", "default"});
  bad_input("a heat-flux face with an isothermal material",
            {"--set",
             "A - Scene/Scene=box",
             "--set",
             "E - Box/Face x+/Thermal condition=heat_flux"},
            {"E - Box/Face x+/Thermal condition", "heat_flux", "insulated"});
  bad_input("a traction that does not parse",
            {"--set",
             "A - Scene/Scene=box",
             "--set",
             "E - Box/Face x+/Condition=traction",
             "--set",
             "E - Box/Face x+/Traction=1e4; sin(; 0"},
            {"E - Box/Face x+/Traction", "1e4; sin(; 0", "muParser"});
  bad_input("ALE motion parameter out of [0, 1]",
            {"--set", "I - ALE motion/Zeta=1.5"},
            {"I - ALE motion/Zeta", "1.5", "1"});
  bad_input("ALE volumetric weight out of [0, 1]",
            {"--set", "I - ALE motion/Volumetric weight=-0.1"},
            {"I - ALE motion/Volumetric weight", "-0.1", "1"});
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
  // (multirate ALE covers the solved motion, with the paper's
  // remap (74), its energy and the volumetric convection's free or
  // consistent; the prescribed motions and the other remaps are refused)
  bad_input("multirate with a prescribed ALE motion",
            {"--set",
             "C - Discretisation/Formulation=ale",
             "--set",
             "D - Time/Time stepping=multirate"},
            {"D - Time/Time stepping", "multirate", "Motion = solved"});
  bad_input("multirate with the remap in the stages",
            {"--set",
             "C - Discretisation/Formulation=ale",
             "--set",
             "I - ALE motion/Motion=solved",
             "--set",
             "B - Material/Model=hencky_plasticity",
             "--set",
             "I - ALE motion/Plastic remap energy=free",
             "--set",
             "I - ALE motion/Plastic remap split=stages",
             "--set",
             "D - Time/Time stepping=multirate"},
            {"D - Time/Time stepping",
             "multirate",
             "Plastic remap split = stages"});
  // (heat, heat flux faces, entropy sources, body forces and tractions are
  // covered since 2026-12-24; the projection is not)
  bad_input("multirate with the angular momentum projection",
            {"--set",
             "A - Scene/Scene=rotating_column",
             "--set",
             "D - Time/Angular momentum projection=true",
             "--set",
             "D - Time/Time stepping=multirate"},
            {"D - Time/Time stepping",
             "multirate",
             "Angular momentum projection = true"});
  bad_input("multirate with FV",
            {"--set",
             "C - Discretisation/Method=fv",
             "--set",
             "D - Time/Time stepping=multirate"},
            {"D - Time/Time stepping", "multirate", "Method = fv"});
  bad_input("unknown multirate partition",
            {"--set", "D - Time/Multirate partition=metis"},
            {"Multirate partition", "metis", "levels | count"});
  bad_input("unknown time stepping",
            {"--set", "D - Time/Time stepping=adaptive"},
            {"Time stepping", "adaptive", "global | multirate"});

  // unknown subsections, wrong types
  {
    std::ofstream f("unknown-section.prm");
    f << "subsection Z - Nothing\n  set Density = 3\nend\n";
  }
  bad_input("unknown subsection in a file",
            {"unknown-section.prm"},
            {"unknown-section.prm", "Z - Nothing"});
  bad_input("unknown subsection in --set",
            {"--set", "Z - Nothing/Density=3"},
            {"Z - Nothing/Density", "there is no subsection Z - Nothing"});
  bad_input("a word for a Boolean",
            {"--set", "G - Output/Write VTU=maybe"},
            {"G - Output/Write VTU", "maybe", "true | false"});
  bad_input("a word for an integer",
            {"--set", "D - Time/Maximum steps=many"},
            {"D - Time/Maximum steps", "many", "an integer >= 0"});
  bad_input("unknown kernel",
            {"--set", "C - Discretisation/Kernel=gaussian"},
            {"C - Discretisation/Kernel", "gaussian", "wendland_c2"});

  // physical values out of range
  bad_input("zero yield stress",
            {"--set", "B - Material/Yield stress=0"},
            {"B - Material/Yield stress", "'0'", "> 0"});
  bad_input("negative hardening modulus",
            {"--set", "B - Material/Hardening modulus=-1e8"},
            {"B - Material/Hardening modulus", "-1e8", ">= 0"});
  bad_input("negative reference temperature",
            {"--set", "B - Material/Reference temperature=-10"},
            {"B - Material/Reference temperature", "-10", "> 0"});
  bad_input("zero transition temperature",
            {"--set", "B - Material/Transition temperature=0"},
            {"B - Material/Transition temperature", "'0'", "> 0"});
  bad_input("zero specific heat",
            {"--set", "B - Material/Specific heat=0"},
            {"B - Material/Specific heat", "'0'", "> 0"});
  bad_input(
    "negative face temperature",
    {"--set", "A - Scene/Scene=box", "--set", "E - Box/Face x-/Temperature=-1"},
    {"E - Box/Face x-/Temperature", "-1", "> 0"});
  bad_input("zero impact velocity",
            {"--set",
             "A - Scene/Scene=taylor_bar",
             "--set",
             "A - Scene/Impact velocity=0"},
            {"A - Scene/Impact velocity", "'0'", "> 0"});
  bad_input("CFL 2",
            {"--set", "D - Time/CFL=2"},
            {"D - Time/CFL", "'2'", "(0, 1.5]"});
  bad_input("negative stabilisation factor",
            {"--set", "C - Discretisation/Stabilisation factor=-1"},
            {"C - Discretisation/Stabilisation factor", "-1", ">= 0"});
  bad_input("zero end time",
            {"--set", "D - Time/End time=0"},
            {"D - Time/End time", "'0'", "> 0"});
  bad_input("negative output interval",
            {"--set", "G - Output/Output interval=-0.01"},
            {"G - Output/Output interval", "-0.01", "> 0"});
  bad_input("negative progress interval",
            {"--set", "G - Output/Progress interval=-1"},
            {"G - Output/Progress interval", "-1", ">= 0"});
  bad_input("negative checkpoint interval",
            {"--set", "J - Checkpoint/Interval=-1e-3"},
            {"J - Checkpoint/Interval", "-1e-3", ">= 0"});
  bad_input("keep no checkpoint",
            {"--set", "J - Checkpoint/Keep=0"},
            {"J - Checkpoint/Keep", "'0'", "an integer >= 1"});
  bad_input("zero energy growth tolerance",
            {"--set", "H - Stability/Energy growth tolerance=0"},
            {"H - Stability/Energy growth tolerance", "'0'", "> 0"});
  bad_input("time step collapse fraction 1",
            {"--set", "H - Stability/Time step collapse fraction=1"},
            {"H - Stability/Time step collapse fraction", "'1'", "(0, 1)"});
  bad_input("clumping fraction 1",
            {"--set", "H - Stability/Clumping fraction=1"},
            {"H - Stability/Clumping fraction", "'1'", "[0, 1)"});
  bad_input("zero ALE period",
            {"--set",
             "C - Discretisation/Formulation=ale",
             "--set",
             "I - ALE motion/Period=0"},
            {"I - ALE motion/Period", "'0'", "> 0"});
  bad_input("upper corner below the lower",
            {"--set",
             "A - Scene/Scene=box",
             "--set",
             "E - Box/Upper corner=-1, 6, 0.5"},
            {"E - Box/Upper corner", "-1", "lower corner"});

  // inconsistent combinations
  bad_input("a prescribed temperature with an isothermal model",
            {"--set",
             "A - Scene/Scene=box",
             "--set",
             "E - Box/Face x-/Thermal condition=temperature"},
            {"E - Box/Face x-/Thermal condition",
             "'temperature'",
             "isothermal",
             "mie_gruneisen"});
  bad_input("ALE motion parameters in a total Lagrangian run",
            {"--set", "I - ALE motion/Amplitude=0.01"},
            {"I - ALE motion/Amplitude", "'0.01'", "total_lagrangian"});
  bad_input("a probe outside the body",
            {"--set", "A - Scene/Probes=far: 5, 3, 0"},
            {"A - Scene/Probes", "far: 5, 3, 0", "points in the body"});
  bad_input("a malformed probe",
            {"--set", "A - Scene/Probes=tip 0, 6, 0"},
            {"A - Scene/Probes", "tip 0, 6, 0", "NAME: x, y, z"});
  bad_input("a face the geometry lacks",
            {"--set",
             "A - Scene/Scene=cylinder",
             "--set",
             "F - Cylinder/Quarter=false",
             "--set",
             "F - Cylinder/Face symmetry x/Condition=roller"},
            {"F - Cylinder/Face symmetry x/Condition",
             "'roller'",
             "Quarter = false"});

  // the classical displacement-based form (doc/ctlf.md) and what it lacks
  const std::string ctlf =
    "C - Discretisation/Formulation=classical_total_lagrangian";
  bad_input("the classical form with a thermal model",
            {"--set", ctlf, "--set", "B - Material/Model=mie_gruneisen"},
            {"B - Material/Model",
             "mie_gruneisen",
             "neo_hookean or hencky_plasticity",
             "isothermal"});
  bad_input("the classical form with thermo-plasticity",
            {"--set", ctlf, "--set", "B - Material/Model=thermo_plasticity"},
            {"B - Material/Model", "thermo_plasticity", "isothermal"});
  bad_input("the classical form with the FV method",
            {"--set", ctlf, "--set", "C - Discretisation/Method=fv"},
            {"C - Discretisation/Formulation",
             "classical_total_lagrangian",
             "Method = fv",
             "SPH comparison method"});
  bad_input(
    "the classical form with upwinding",
    {"--set", ctlf, "--set", "C - Discretisation/Stabilisation factor=0.5"},
    {"C - Discretisation/Stabilisation factor", "0.5", "no upwinding"});
  bad_input(
    "the classical form with a reconstruction",
    {"--set", ctlf, "--set", "C - Discretisation/Reconstruction=constant"},
    {"C - Discretisation/Reconstruction", "constant", "no upwinding"});
  bad_input("the classical form with ALE motion parameters",
            {"--set", ctlf, "--set", "I - ALE motion/Amplitude=0.01"},
            {"I - ALE motion/Amplitude",
             "0.01",
             "classical_total_lagrangian",
             "ale formulations only"});
  bad_input("the classical form with a solved material motion",
            {"--set", ctlf, "--set", "I - ALE motion/Motion=solved"},
            {"I - ALE motion/Motion", "solved", "Formulation = ale"});
  bad_input("an inverted initial deformation of the box",
            {"--set",
             "A - Scene/Scene=box",
             "--set",
             "E - Box/Initial deformation=1, 0, 0, 0, 1, 0, 0, 0, -1"},
            {"E - Box/Initial deformation", "-1", "det F_0 > 0"});
  bad_input("an initial deformation of eight numbers",
            {"--set",
             "A - Scene/Scene=box",
             "--set",
             "E - Box/Initial deformation=1, 0, 0, 0, 1, 0, 0, 0"},
            {"E - Box/Initial deformation", "nine comma-separated"});

  // expressions
  bad_input("a malformed expression",
            {"--set",
             "A - Scene/Scene=box",
             "--set",
             "E - Box/Initial velocity=sin(x; 0; 0"},
            {"E - Box/Initial velocity", "sin(x; 0; 0", "muParser"});
  bad_input("an expression that is infinite",
            {"--set",
             "A - Scene/Scene=box",
             "--set",
             "E - Box/Initial velocity=1/0; 0; 0"},
            {"E - Box/Initial velocity", "1/0; 0; 0", "finite", "inf"});
  bad_input("a face velocity that is not a number",
            {"--set",
             "A - Scene/Scene=box",
             "--set",
             "E - Box/Face y+/Condition=velocity",
             "--set",
             "E - Box/Face y+/Velocity=0; sqrt(-1); 0"},
            {"E - Box/Face y+/Velocity", "sqrt(-1)", "finite"});

  // files and command line
  fs::create_directories("a-directory.prm");
  bad_input("an unreadable parameter file (a directory)",
            {"a-directory.prm"},
            {"FILE.prm", "a-directory.prm", "regular file"});
  bad_input("two parameter files",
            {"unknown.prm", "illtyped.prm"},
            {"command line", "unknown.prm illtyped.prm"});

  // checkpoints that do not match: another density, none at all, and a
  // directory that is not one
  const auto checkpointed = [] {
    run({"--set",
         "D - Time/Maximum steps=6",
         "--set",
         "J - Checkpoint/Interval=0.002",
         "--set",
         "G - Output/Write VTU=false",
         "--set",
         "G - Output/Directory=bad-output"});
  };
  bad_input("a checkpoint of other physics",
            {"--set",
             "B - Material/Density=1200",
             "--set",
             "G - Output/Write VTU=false",
             "--resume"},
            {"--resume",
             "B - Material/Density = 1100",
             "B - Material/Density = 1200"},
            checkpointed);
  bad_input("resume without a checkpoint",
            {"--resume"},
            {"--resume", "bad-output", "checkpoint_"});
  fs::create_directories("not-a-checkpoint");
  bad_input("resume from a directory that is not a checkpoint",
            {"--resume", "not-a-checkpoint"},
            {"--resume", "not-a-checkpoint", "cannot be read"});
  bad_input("fv on a cylinder of one ring",
            {"--set",
             "A - Scene/Scene=cylinder",
             "--set",
             "F - Cylinder/Radial particles=1",
             "--set",
             "C - Discretisation/Method=fv"},
            {"F - Cylinder/Radial particles", "1", ">= 2"});
  // time that cannot advance (issue 24): intervals and end times below
  // what a step resolves (1e-6 of the first), refused before any work
  bad_input("a checkpoint interval of 1e-300 s",
            {"--set", "J - Checkpoint/Interval=1e-300"},
            {"J - Checkpoint/Interval", "1e-300", "1e-6 of the first time"});
  bad_input("an output interval of 1e-300 s",
            {"--set", "G - Output/Output interval=1e-300"},
            {"G - Output/Output interval", "1e-300", "1e-6 of the first"});
  bad_input("an end time of 1e-20 s",
            {"--set", "D - Time/End time=1e-20"},
            {"D - Time/End time", "1e-20", "1e-6 of the first time"});
  bad_input("a density that is not a number",
            {"--set", "B - Material/Density=nan"},
            {"B - Material/Density", "nan", "a finite number > 0"});
  bad_input("an initial kinetic energy beyond a double",
            {"--set",
             "A - Scene/Scene=taylor_bar",
             "--set",
             "A - Scene/Impact velocity=1e300"},
            {"the initial state", "kinetic energy = inf", "finite"});
  // sizes: refused before the lattice is allocated
  bad_input("a box of 1e12 particles",
            {"--set",
             "A - Scene/Scene=box",
             "--set",
             "E - Box/Particles per direction=10000, 10000, 10000"},
            {"E - Box/Particles per direction",
             "10000, 10000, 10000",
             "fits in memory",
             "available (MemAvailable)"});
  bad_input("a cylinder of 1e5 rings and 1e5 layers",
            {"--set",
             "A - Scene/Scene=cylinder",
             "--set",
             "F - Cylinder/Radial particles=100000",
             "--set",
             "F - Cylinder/Axial particles=100000"},
            {"F - Cylinder/Radial particles", "100000", "fits in memory"});
  bad_input("h over dx 0.01 (no neighbours)",
            {"--set",
             "A - Scene/Scene=box",
             "--set",
             "C - Discretisation/h over dx=0.01"},
            {"C - Discretisation/h over dx", "0.01", "neighbours"});
  // the forms of §4 (doc/forms.md): the Eulerian form refuses a scene
  // the material could leave (a free or velocity face, or a scene with
  // free faces of its own), and its plastic and projection cases; the
  // updated reference form reads no ALE motion and has no plasticity
  const std::vector<std::string> rollers = {
    "--set",
    "A - Scene/Scene=box",
    "--set",
    "C - Discretisation/Formulation=eulerian",
    "--set",
    "E - Box/Face x-/Condition=roller",
    "--set",
    "E - Box/Face x+/Condition=roller",
    "--set",
    "E - Box/Face y-/Condition=clamped",
    "--set",
    "E - Box/Face z-/Condition=roller",
    "--set",
    "E - Box/Face z+/Condition=roller"};
  {
    std::vector<std::string> a = rollers;
    a.insert(a.end(), {"--set", "E - Box/Face y+/Condition=free"});
    bad_input("eulerian, a box with a free face",
              a,
              {"E - Box/Face y+/Condition", "free", "clamped or roller"});
    a = rollers;
    a.insert(a.end(),
             {"--set",
              "E - Box/Face y+/Condition=velocity",
              "--set",
              "E - Box/Face y+/Velocity=0; -1; 0"});
    bad_input("eulerian, a box with a velocity (inflow) face",
              a,
              {"E - Box/Face y+/Condition", "velocity", "not carried"});
  }
  bad_input("eulerian, the twisting column (free faces)",
            {"--set", "C - Discretisation/Formulation=eulerian"},
            {"A - Scene/Scene",
             "twisting_column",
             "face 0",
             "free",
             "leave the fixed particle set"});
  bad_input("eulerian with plasticity",
            {"--set",
             "C - Discretisation/Formulation=eulerian",
             "--set",
             "B - Material/Model=hencky_plasticity"},
            {"C - Discretisation/Formulation", "eulerian", "not built"});
  bad_input("eulerian with the angular momentum projection",
            {"--set",
             "C - Discretisation/Formulation=eulerian",
             "--set",
             "D - Time/Angular momentum projection=true"},
            {"D - Time/Angular momentum projection", "true", "do not move"});
  bad_input("updated_reference with an ALE motion entry",
            {"--set",
             "C - Discretisation/Formulation=updated_reference",
             "--set",
             "I - ALE motion/Period=0.5"},
            {"I - ALE motion/Period", "0.5", "updated_reference has W = 0"});
  // the reference update of (20) (ours, doc/forms.md)
  bad_input("a reference update with total_lagrangian",
            {"--set", "C - Discretisation/Reference update interval=10"},
            {"C - Discretisation/Reference update interval",
             "10",
             "Formulation = updated_reference"});
  bad_input("a reference update with checkpoints",
            {"--set",
             "C - Discretisation/Formulation=updated_reference",
             "--set",
             "C - Discretisation/Reference update stretch=0.1",
             "--set",
             "J - Checkpoint/Interval=0.01"},
            {"C - Discretisation/Reference update stretch",
             "0.1",
             "checkpoint does not hold"});
  bad_input("a reference update with FV",
            {"--set",
             "C - Discretisation/Formulation=updated_reference",
             "--set",
             "C - Discretisation/Reference update interval=10",
             "--set",
             "C - Discretisation/Method=fv"},
            {"C - Discretisation/Reference update interval",
             "10",
             "FV dual mesh is not rebuilt"});
  bad_input("a reference update with a traction face",
            {"--set",
             "A - Scene/Scene=box",
             "--set",
             "E - Box/Face x+/Condition=traction",
             "--set",
             "C - Discretisation/Formulation=updated_reference",
             "--set",
             "C - Discretisation/Reference update interval=10"},
            {"C - Discretisation/Reference update interval",
             "10",
             "traction or heat flux face"});
  // a parameter given twice in one file, and a bad --set with
  // --print-parameters
  {
    std::ofstream twice("twice.prm");
    twice << "subsection D - Time\n  set End time = 0.05\n  set CFL = "
             "0.5\nend\n# again\nsubsection D - Time\n  set End time = "
             "0.06\nend\n";
  }
  bad_input("a parameter set twice in one file",
            {"twice.prm"},
            {"D - Time/End time", "0.06", "line 2", "line 7"});
  bad_input("--print-parameters with a bad --set",
            {"--print-parameters", "--set", "D - Time/CFL=7"},
            {"D - Time/CFL", "7", "(0, 1.5]"});
  // a second run into a directory another run holds (here the lock is
  // taken by this process, as a running alesph holds it)
  {
    int lock_fd = -1;
    bad_input("an output directory another run writes to",
              {"--set", "D - Time/Maximum steps=1"},
              {"G - Output/Directory", "bad-output", "no other alesph run"},
              [&lock_fd] {
                fs::create_directories("bad-output");
                lock_fd = ::open("bad-output", O_RDONLY | O_DIRECTORY);
                ::flock(lock_fd, LOCK_EX | LOCK_NB);
              });
    ::close(lock_fd);
  }
  deallog << "distinct bad-input cases: " << n_cases << std::endl;

  // a step that is exactly 0 (an ALE motion of 1e300 m/s): stopped before
  // it is taken, exit code 3, naming the particle
  {
    fs::remove_all("zero-step");
    const Outcome r = run({"--set",
                           "A - Scene/Scene=box",
                           "--set",
                           "C - Discretisation/Formulation=ale",
                           "--set",
                           "I - ALE motion/Motion=expression",
                           "--set",
                           "I - ALE motion/Velocity=0; 1e300*y; 0",
                           "--set",
                           "G - Output/Directory=zero-step"});
    deallog << "a zero time step: exit code 3: " << testing::yes_no(r.code == 3)
            << ", says time would not "
            << "advance, where and why: "
            << testing::yes_no(
                 contains(r.err, "Instability at t = 0 s, step 0") &&
                 contains(r.err, "time step collapse") &&
                 contains(r.err, "not positive") &&
                 contains(r.err, "time would not advance") &&
                 contains(r.err, "particle ") &&
                 contains(r.err, "largest wave speed"))
            << ", nothing written: "
            << testing::yes_no(!fs::exists("zero-step")) << std::endl;
    if (r.code != 3)
      deallog << "  message was: " << r.err << std::endl;
  }

  // parameters that the run does not read: one warning line each at start;
  // none for a run whose entries are all read
  {
    fs::remove_all("unused");
    const Outcome      r        = run({"--set",
                                       "A - Scene/Scene=box",
                                       "--set",
                                       "A - Scene/Wall=contact",
                                       "--set",
                                       "C - Discretisation/Formulation=ale",
                                       "--set",
                                       "I - ALE motion/Zeta=0.1",
                                       "--set",
                                       "I - ALE motion/Plastic remap=logarithmic",
                                       "--set",
                                       "B - Material/Yield stress=4e8",
                                       "--set",
                                       "E - Box/Face y+/Velocity=0; 1; 0",
                                       "--set",
                                       "D - Time/Maximum steps=1",
                                       "--set",
                                       "G - Output/Directory=unused"});
    unsigned int       warnings = 0;
    std::istringstream lines(r.out);
    std::string        line;
    while (std::getline(lines, line))
      warnings += line.rfind("alesph: warning: parameter '", 0) == 0;
    fs::remove_all("unused");
    const Outcome clean = run({"--set",
                               "A - Scene/Scene=box",
                               "--set",
                               "D - Time/Maximum steps=1",
                               "--set",
                               "G - Output/Directory=unused"});
    deallog << "unused parameters: the run goes on: "
            << testing::yes_no(r.code == 0) << ", one warning each ("
            << warnings << " of 5): "
            << testing::yes_no(
                 warnings == 5 &&
                 line_with(r.out, "'A - Scene/Wall'", "scene taylor_bar") &&
                 line_with(r.out, "'I - ALE motion/Zeta'", "Motion = solved") &&
                 line_with(r.out,
                           "'I - ALE motion/Plastic remap'",
                           "plastic models") &&
                 line_with(r.out, "'B - Material/Yield stress'", "plastic") &&
                 line_with(r.out,
                           "'E - Box/Face y+/Velocity'",
                           "Condition = velocity"))
            << ", none without them: "
            << testing::yes_no(clean.code == 0 &&
                               !contains(clean.out, "warning"))
            << std::endl;
  }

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

  // particle clumping: a box squeezed between a clamped face y- and a face
  // y+ pushed in at 10 m/s; stopped at the first step where a pair of
  // neighbours is closer than 0.95 of its referential distance
  {
    fs::remove_all("clumped");
    const Outcome r     = run({"--set",
                               "A - Scene/Scene=box",
                               "--set",
                               "E - Box/Face y-/Condition=clamped",
                               "--set",
                               "E - Box/Face y+/Condition=velocity",
                               "--set",
                               "E - Box/Face y+/Velocity=0; -10; 0",
                               "--set",
                               "H - Stability/Clumping fraction=0.95",
                               "--set",
                               "G - Output/Directory=clumped"});
    const double  ratio = clumping_ratio(r.err);
    std::ifstream pvd("clumped/solution.pvd");
    std::string   line;
    unsigned int  datasets = 0;
    while (std::getline(pvd, line))
      datasets += contains(line, "DataSet");
    deallog << "clumping: exit code 3: " << testing::yes_no(r.code == 3)
            << ", message says when: "
            << testing::yes_no(contains(r.err, "Instability at t = ") &&
                               contains(r.err, ", step "))
            << ", what: "
            << testing::yes_no(contains(r.err, "particle clumping") &&
                               contains(r.err, "Clumping fraction = 0.95"))
            << ", which particles and where: "
            << testing::yes_no(contains(r.err, "particle ") &&
                               contains(r.err, "(referential [") &&
                               contains(r.err, ", current [") &&
                               contains(r.err, "and its neighbour particle"))
            << ", the ratio just below 0.95: "
            << testing::yes_no(ratio < 0.95 && ratio > 0.9)
            << ", the state written: "
            << testing::yes_no(datasets >= 2 &&
                               contains(r.err, "was written to clumped"))
            << std::endl;
    if (r.code != 3)
      deallog << "  message was: " << r.err << std::endl;
  }

  // multirate: the finest level's pairs are checked at the end of each of
  // its steps, so the Taylor bar's wall corner, crushed in the fine steps,
  // stops the run as clumping there (just below the fraction), not at the
  // next macro step
  {
    std::vector<std::string> args;
    for (const std::string &s : testing::taylor_bar_table5_sets(2e-5))
      {
        args.push_back("--set");
        args.push_back(s);
      }
    for (const std::string s : {"D - Time/Time stepping=multirate",
                                "H - Stability/Clumping fraction=0.5",
                                "G - Output/Directory=clumped_multirate"})
      {
        args.push_back("--set");
        args.push_back(s);
      }
    const Outcome r     = run(args);
    const double  ratio = clumping_ratio(r.err);
    deallog << "clumping under multirate: exit code 3: "
            << testing::yes_no(r.code == 3) << ", caught in a step of the "
            << "finest level: "
            << testing::yes_no(contains(
                 r.err,
                 "particle clumping (at the end of a step of the finest "
                 "multirate level)"))
            << ", the ratio just below 0.5: "
            << testing::yes_no(ratio < 0.5 && ratio > 0.49) << std::endl;
    if (r.code != 3)
      deallog << "  message was: " << r.err << std::endl;
  }

  // the time step collapse fraction: the twisting column's step (70)
  // shrinks as F stretches, below 0.999 of the first within 0.1 s
  {
    fs::remove_all("collapsed");
    const Outcome r = run({"--set",
                           "H - Stability/Time step collapse fraction=0.999",
                           "--set",
                           "G - Output/Directory=collapsed"});
    deallog << "time step collapse fraction 0.999: exit code 3: "
            << testing::yes_no(r.code == 3) << ", message says when, what "
            << "and where: "
            << testing::yes_no(
                 contains(r.err, "Instability at t = ") &&
                 contains(r.err, "the time step (70) fell to") &&
                 contains(r.err, "Time step collapse fraction = 0.999") &&
                 contains(r.err, "particle ") &&
                 contains(r.err, "sigma_min(F)"))
            << std::endl;
    if (r.code != 3)
      deallog << "  message was: " << r.err << std::endl;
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

  // a probe of A - Scene/Probes at the point of the scene's probe A: its
  // four columns join monitors.csv and equal A's in every row (the same
  // particle, the same twist axis)
  {
    fs::remove_all("probed");
    const Outcome r = run({"--set",
                           "A - Scene/Probes=again: 0.5, 6, 0.5",
                           "--set",
                           "D - Time/Maximum steps=20",
                           "--set",
                           "G - Output/Write VTU=false",
                           "--set",
                           "G - Output/Directory=probed"});
    std::ifstream csv("probed/monitors.csv");
    std::string   header, line;
    std::getline(csv, header);
    const auto split = [](const std::string &text) {
      std::vector<std::string> items;
      std::istringstream       in(text);
      std::string              item;
      while (std::getline(in, item, ','))
        items.push_back(item.substr(item.find_first_not_of(' ')));
      return items;
    };
    const std::vector<std::string> names  = split(header);
    const auto                     column = [&](const std::string &name) {
      return std::find(names.begin(), names.end(), name) - names.begin();
    };
    bool         equal = column("probe_again_ux") < long(names.size());
    unsigned int rows  = 0;
    while (std::getline(csv, line))
      {
        const std::vector<std::string> v = split(line);
        for (const std::string c : {"_ux", "_uy", "_uz", "_twist"})
          equal = equal && v.size() == names.size() &&
                  v[column("probe_A" + c)] == v[column("probe_again" + c)];
        ++rows;
      }
    deallog << "a probe given in A - Scene/Probes: exit code 0: "
            << testing::yes_no(r.code == 0)
            << ", its columns equal those of the scene's probe at the same "
               "point in all 21 rows: "
            << testing::yes_no(equal && rows == 21) << std::endl;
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
            << ", reports its smallest neighbour distance ratio: "
            << testing::yes_no(
                 contains(r.out,
                          "smallest neighbour distance |x_b - x_a| / "
                          "|chi_b - chi_a| = 0."))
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
