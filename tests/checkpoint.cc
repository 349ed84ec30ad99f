// Checkpoint and restart (README, "Checkpoints"), through the command line
// users run: a run that stops part-way (here after a fixed number of steps,
// past its checkpoint, as a killed run would) and is resumed from its newest
// checkpoint leaves monitors.csv and solution.pvd identical, byte for byte,
// to those of an uninterrupted run (nothing duplicated or lost); the
// checkpoints kept are the newest J - Checkpoint/Keep; a resume with other
// physics parameters, on another rank count, or without a checkpoint is
// refused with exit code 2 and a message saying what differs. And the same
// run twice, on the same rank count, gives monitors.csv equal byte for byte
// (determinism).

#include <deal.II/base/mpi.h>

#include <alesph/solver/application.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "taylor_bar_parameters.h"
#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  int
  run(const std::vector<std::string> &args,
      std::string                    &message,
      MPI_Comm                        comm = MPI_COMM_WORLD)
  {
    std::ostringstream out, err;
    const int          code = run_application(args, comm, out, err);
    message                 = err.str();
    return code;
  }

  std::string
  contents(const std::string &file)
  {
    std::ifstream      in(file);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  /** The number of lines of @p text. */
  unsigned int
  lines(const std::string &text)
  {
    return std::count(text.begin(), text.end(), '\n');
  }

  /** The file without deal.II's "generated on <date>" comment lines. */
  std::string
  without_comments(const std::string &file)
  {
    std::istringstream in(contents(file));
    std::string        line, out;
    while (std::getline(in, line))
      if (line.empty() || line[0] != '#')
        out += line + "\n";
    return out;
  }

  std::vector<std::string>
  scene(const std::string &directory, const std::vector<std::string> &more)
  {
    std::vector<std::string> args = {"--set",
                                     "A - Scene/Scene=twisting_column",
                                     "--set",
                                     "D - Time/End time=0.02",
                                     "--set",
                                     "G - Output/Output interval=0.005",
                                     "--set",
                                     "J - Checkpoint/Interval=0.004",
                                     "--set",
                                     "G - Output/Directory=" + directory};
    for (const auto &m : more)
      {
        args.push_back("--set");
        args.push_back(m);
      }
    return args;
  }

  unsigned int
  count_checkpoints(const std::string &directory)
  {
    unsigned int n = 0;
    for (const auto &e : std::filesystem::directory_iterator(directory))
      if (e.path().filename().string().rfind("checkpoint_", 0) == 0)
        ++n;
    return n;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();
  const unsigned int ranks = Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const bool root       = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  const std::string tag = std::to_string(ranks);
  const std::string whole = "whole_" + tag, parts = "parts_" + tag,
                    again = "again_" + tag;
  if (root)
    for (const auto &d : {whole, parts, again})
      std::filesystem::remove_all(d);
  MPI_Barrier(MPI_COMM_WORLD);

  std::string msg;
  const int   a = run(scene(whole, {}), msg);
  // the interrupted run stops at step 20 of 24, past its newest
  // checkpoint (every 0.004 s, about 5 steps), as a killed run would, and
  // has written monitor rows and output after it; then it continues
  const int b = run(scene(parts, {"D - Time/Maximum steps=20"}), msg);
  std::vector<std::string> resume = scene(parts, {});
  resume.push_back("--resume");
  const int c = run(resume, msg);
  // determinism: the same prm on the same rank count, run again
  const int g = run(scene(again, {}), msg);
  deallog << ranks << " rank(s): runs complete: "
          << testing::yes_no(a == 0 && b == 0 && c == 0 && g == 0) << std::endl;
  if (root)
    {
      const std::string m1 = contents(whole + "/monitors.csv"),
                        m2 = contents(again + "/monitors.csv");
      deallog << "the same run twice on " << ranks
              << " rank(s): monitors.csv equal byte for byte: "
              << testing::yes_no(!m1.empty() && m1 == m2) << std::endl;
    }
  if (root)
    {
      const std::string m1    = contents(whole + "/monitors.csv"),
                        m2    = contents(parts + "/monitors.csv");
      const unsigned int rows = lines(m1);
      deallog << "resumed monitors.csv equals the uninterrupted one, byte "
                 "for byte: "
              << testing::yes_no(!m1.empty() && m1 == m2)
              << " (more than 20 rows: " << testing::yes_no(rows > 20) << ")"
              << std::endl;
      deallog << "resumed solution.pvd equals the uninterrupted one (but "
                 "for its date): "
              << testing::yes_no(without_comments(whole + "/solution.pvd") ==
                                 without_comments(parts + "/solution.pvd"))
              << std::endl;
      deallog << "the newest 2 checkpoints are kept: "
              << testing::yes_no(count_checkpoints(whole) == 2) << std::endl;
    }

  {
    // the ALE Taylor bar with the solved motion (41) and plasticity (its
    // material stress records are derived state outside the nodes: a
    // resume without them gave a first stage without material forces)
    std::vector<std::string> bar = testing::taylor_bar_table5_sets(6e-6);
    bar.insert(bar.end(),
               {"C - Discretisation/Formulation=ale",
                "I - ALE motion/Motion=solved",
                "I - ALE motion/F bar=axial_z",
                "J - Checkpoint/Interval=2e-6"});
    const auto bar_args = [&](const std::string              &dir,
                              const std::vector<std::string> &more) {
      std::vector<std::string> args;
      for (const auto &b : bar)
        args.insert(args.end(), {"--set", b});
      for (const auto &m : more)
        args.insert(args.end(), {"--set", m});
      args.insert(args.end(), {"--set", "G - Output/Directory=" + dir});
      return args;
    };
    const std::string bw = "ale_whole_" + tag, bp = "ale_parts_" + tag;
    if (root)
      for (const auto &d : {bw, bp})
        std::filesystem::remove_all(d);
    MPI_Barrier(MPI_COMM_WORLD);
    const int ba = run(bar_args(bw, {}), msg);
    const int bb = run(bar_args(bp, {"D - Time/Maximum steps=35"}), msg);
    std::vector<std::string> br = bar_args(bp, {});
    br.push_back("--resume");
    const int bc = run(br, msg);
    if (root)
      {
        const std::string m1    = contents(bw + "/monitors.csv"),
                          m2    = contents(bp + "/monitors.csv");
        const unsigned int rows = lines(m1);
        deallog << "ALE Taylor bar, solved motion, plastic: runs complete: "
                << testing::yes_no(ba == 0 && bb == 0 && bc == 0)
                << ", resumed monitors.csv equals the uninterrupted one, byte "
                   "for byte: "
                << testing::yes_no(!m1.empty() && m1 == m2)
                << " (more than 50 rows: " << testing::yes_no(rows > 50) << ")"
                << std::endl;
      }
  }

  // refusals
  std::vector<std::string> other = scene(parts, {"B - Material/Density=1200"});
  other.push_back("--resume");
  const int d = run(other, msg);
  deallog << "other physics: exit code 2: " << testing::yes_no(d == 2)
          << ", names the parameter and both values: "
          << testing::yes_no(
               !root ||
               (msg.find("B - Material/Density = 1100") != std::string::npos &&
                msg.find("B - Material/Density = 1200") != std::string::npos))
          << std::endl;
  std::vector<std::string> none = scene(parts + "_none", {});
  none.push_back("--resume");
  const int e = run(none, msg);
  deallog << "no checkpoint: exit code 2: " << testing::yes_no(e == 2)
          << ", says so: "
          << testing::yes_no(!root ||
                             msg.find("checkpoint") != std::string::npos)
          << std::endl;

  if (ranks > 1)
    {
      // a checkpoint of a 1-rank run, resumed on this rank count
      const std::string single = "single_" + tag;
      if (root)
        {
          std::filesystem::remove_all(single);
          std::string m;
          run(scene(single, {"D - Time/Maximum steps=8"}), m, MPI_COMM_SELF);
        }
      MPI_Barrier(MPI_COMM_WORLD);
      std::vector<std::string> again = scene(single, {});
      again.push_back("--resume");
      const int f = run(again, msg);
      deallog << "a 1-rank checkpoint on " << ranks
              << " ranks: exit code 2: " << testing::yes_no(f == 2)
              << ", says why: "
              << testing::yes_no(!root ||
                                 msg.find("rank count") != std::string::npos)
              << std::endl;
    }
}
