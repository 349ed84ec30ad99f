// Checkpoint and restart (README, "Checkpoints"), through the command line
// users run: a run that stops part-way (here after a fixed number of steps,
// past its checkpoint, as a killed run would) and is resumed from its newest
// checkpoint leaves monitors.csv and solution.pvd identical, byte for byte,
// to those of an uninterrupted run (nothing duplicated or lost); the
// checkpoints kept are the newest J - Checkpoint/Keep; a resume with other
// physics parameters or without a checkpoint is refused with exit code 2
// and a message saying what differs; on 2 ranks, a checkpoint of 2 ranks
// resumed on 1 and one of 1 rank resumed on 2 end as the uninterrupted
// run to round-off (doc/multirate.md). And the same
// run twice, on the same rank count, gives monitors.csv equal byte for byte
// (determinism).
//
// The checkpoints prove their integrity: a flipped bit, bytes appended or a
// truncated file (in the last rank's file: on 2 ranks rank 0 prints the
// message of rank 1) are refused naming the file and the reason, a format 1
// file too; without a named directory a damaged newest checkpoint is
// skipped for the previous one, and the run still ends as the uninterrupted
// one. monitors.csv is cut back to the checkpoint (rows after it and a torn
// row dropped), and refused when missing or foreign; the physics parameters
// compare as numbers (1100.0 = 1100); an end time or step limit that the
// checkpoint has reached already is refused. Refusals leave the directory
// as it was.

#include <deal.II/base/mpi.h>

#include <alesph/solver/application.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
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
      MPI_Comm                        comm   = MPI_COMM_WORLD,
      std::string                    *output = nullptr)
  {
    std::ostringstream out, err;
    const int          code = run_application(args, comm, out, err);
    message                 = err.str();
    if (output)
      *output = out.str();
    return code;
  }

  bool
  contains(const std::string &text, const std::string &what)
  {
    return text.find(what) != std::string::npos;
  }

  /** Every file under @p directory with its contents. */
  std::map<std::string, std::string>
  snapshot(const std::string &directory)
  {
    std::map<std::string, std::string> files;
    for (const auto &e :
         std::filesystem::recursive_directory_iterator(directory))
      if (e.is_regular_file())
        {
          std::ifstream      in(e.path(), std::ios::binary);
          std::ostringstream content;
          content << in.rdbuf();
          files[e.path().string()] = content.str();
        }
    return files;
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

  /** The checkpoint directories in @p directory, oldest first. */
  std::vector<std::string>
  checkpoints(const std::string &directory)
  {
    std::vector<std::string> found;
    for (const auto &e : std::filesystem::directory_iterator(directory))
      if (e.path().filename().string().rfind("checkpoint_", 0) == 0)
        found.push_back(e.path().string());
    std::sort(found.begin(), found.end());
    return found;
  }

  /** On rank 0: @p copy as a fresh copy of the directory @p original, then
   * @p change applied to it; then all ranks go on. */
  void
  prepare(const std::string           &original,
          const std::string           &copy,
          const std::function<void()> &change = {})
  {
    if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      {
        std::filesystem::remove_all(copy);
        std::filesystem::copy(original,
                              copy,
                              std::filesystem::copy_options::recursive);
        if (change)
          change();
      }
    MPI_Barrier(MPI_COMM_WORLD);
  }

  /** Flip bit 3 of the byte at @p where of @p file. */
  void
  flip_bit(const std::string &file, const std::size_t where)
  {
    std::string d = contents(file);
    d.at(where) ^= 8;
    std::ofstream(file, std::ios::binary) << d;
  }

  /**
   * The largest difference between the monitors.csv files @p a and @p b
   * (the same header and steps), each column relative to its scale: the
   * energies (and their rates, work, balance) to the largest total energy,
   * the numerical dissipation (a rate) and time, step, dt to their largest
   * value, the momenta to the largest component of their kind or the
   * momentum scale sqrt(2 max kinetic energy), the probes to their largest
   * value + 1e-3 (as tests/partition_independence); 1e300 if the files do
   * not compare.
   */
  double
  monitors_difference(const std::string &a, const std::string &b)
  {
    const auto load = [](const std::string                &file,
                         std::vector<std::string>         &header,
                         std::vector<std::vector<double>> &rows) {
      std::istringstream in(contents(file));
      std::string        line, field;
      if (!std::getline(in, line))
        return;
      std::istringstream h(line);
      while (std::getline(h, field, ','))
        header.push_back(field.substr(field.find_first_not_of(' ')));
      while (std::getline(in, line))
        {
          std::istringstream r(line);
          rows.emplace_back();
          while (std::getline(r, field, ','))
            rows.back().push_back(std::stod(field));
        }
    };
    std::vector<std::string>         ha, hb;
    std::vector<std::vector<double>> ra, rb;
    load(a, ha, ra);
    load(b, hb, rb);
    if (ha.empty() || ha != hb || ra.size() != rb.size() || ra.empty())
      return 1e300;
    const auto column_max = [&](const std::string &name) {
      const auto j = std::find(ha.begin(), ha.end(), name) - ha.begin();
      double     m = 0;
      for (const auto &r : ra)
        m = std::max(m, std::abs(r.at(j)));
      return m;
    };
    const double energy = column_max("total_energy");
    double       d      = 0;
    for (std::size_t j = 0; j < ha.size(); ++j)
      {
        const std::string &name = ha[j];
        double             scale;
        if (name.find("momentum") != std::string::npos)
          {
            const std::string kind = name.substr(0, name.size() - 1);
            scale = std::sqrt(2. * column_max("kinetic_energy"));
            for (const char *c : {"x", "y", "z"})
              scale = std::max(scale, column_max(kind + c));
          }
        else if (name.rfind("probe", 0) == 0)
          scale = column_max(name) + 1e-3;
        else if (name == "time" || name == "step" || name == "dt" ||
                 name == "numerical_dissipation")
          scale = column_max(name);
        else
          scale = energy;
        for (std::size_t k = 0; k < ra.size(); ++k)
          {
            if (ra[k].size() != ha.size() || rb[k].size() != ha.size())
              return 1e300;
            d =
              std::max(d,
                       std::abs(ra[k][j] - rb[k][j]) / std::max(scale, 1e-300));
          }
      }
    return d;
  }

  /** @p file cut to its first @p size bytes. */
  void
  cut_to(const std::string &file, const std::size_t size)
  {
    std::filesystem::resize_file(file, size);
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
  // (the interrupted run's directory, for the integrity cases below)
  const std::string base = "base_" + tag;
  prepare(parts, base);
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

  // the ALE Taylor bar with the solved motion (41) and plasticity (its
  // material stress records are derived state outside the nodes: a resume
  // without them gave a first stage without material forces); the total
  // Lagrangian bar with multirate steps (ours; the first stages read the
  // neighbours' grad v: before it was computed at every macro step's
  // start, a resumed run differed from its step after the checkpoint on)
  // (and the ALE bar with multirate steps: its checkpoint at 5 us, step 60,
  // falls where the steps span 2 levels; the levels' first stages read the
  // neighbours' grad v, grad v_hat and grad W of the macro step's start)
  for (const int kind : {0, 1, 2})
    {
      const bool multirate = kind > 0, ale = kind != 1;
      // (multirate: the steps span 2 levels from 4.4 us on, the
      // checkpoint at 5 us among them)
      std::vector<std::string> bar =
        testing::taylor_bar_table5_sets(multirate ? 10e-6 : 6e-6);
      if (multirate)
        bar.insert(bar.end(),
                   {"D - Time/Time stepping=multirate",
                    "J - Checkpoint/Interval=5e-6"});
      if (kind == 2) // (the remap energy multirate covers)
        bar.push_back("I - ALE motion/Plastic remap energy=free");
      else
        bar.push_back("J - Checkpoint/Interval=2e-6");
      if (ale)
        bar.insert(bar.end(),
                   {"C - Discretisation/Formulation=ale",
                    "I - ALE motion/Motion=solved",
                    "I - ALE motion/F bar=axial_z"});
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
      const std::string name =
        kind == 0 ? "ale_" : (kind == 1 ? "multirate_" : "multirate_ale_");
      const std::string bw = name + "whole_" + tag, bp = name + "parts_" + tag;
      if (root)
        for (const auto &d : {bw, bp})
          std::filesystem::remove_all(d);
      MPI_Barrier(MPI_COMM_WORLD);
      const int         ba        = run(bar_args(bw, {}), msg);
      const std::string max_steps = kind == 0 ? "D - Time/Maximum steps=35" :
                                    kind == 1 ? "D - Time/Maximum steps=70" :
                                                "D - Time/Maximum steps=80";
      const int         bb        = run(bar_args(bp, {max_steps}), msg);
      std::vector<std::string> br = bar_args(bp, {});
      br.push_back("--resume");
      const int bc = run(br, msg);
      if (root)
        {
          const std::string m1    = contents(bw + "/monitors.csv"),
                            m2    = contents(bp + "/monitors.csv");
          const unsigned int rows = lines(m1);
          deallog
            << (kind == 0 ?
                  "ALE Taylor bar, solved motion, plastic: runs complete: " :
                kind == 1 ?
                  "Taylor bar, multirate steps, plastic: runs complete: " :
                  "ALE Taylor bar, multirate steps, solved motion, plastic: "
                  "runs complete: ")
            << testing::yes_no(ba == 0 && bb == 0 && bc == 0)
            << ", resumed monitors.csv equals the uninterrupted one, byte "
               "for byte: "
            << testing::yes_no(!m1.empty() && m1 == m2) << " (more than "
            << (multirate ? 20 : 50)
            << " rows: " << testing::yes_no(rows > (multirate ? 20u : 50u))
            << ")" << std::endl;
        }
    }

  // the forms of §4 (doc/forms.md): the Eulerian form (its particles fixed,
  // F_Phi not stored, J_Psi and F_Psi evolved) on the box with rollers, and
  // the updated reference form (F_bar_Psi a history field, J_Psi derived)
  // on the thermal twisting column; each resumed run ends as the
  // uninterrupted one, byte for byte. (Checked to fail for the Eulerian
  // box when J_Psi is left out of the checkpoint.)
  for (const bool eulerian : {true, false})
    {
      std::vector<std::string> sets;
      if (eulerian)
        {
          sets = {"A - Scene/Scene=box",
                  "C - Discretisation/Formulation=eulerian",
                  "B - Material/Density=1100",
                  "B - Material/Young's modulus=17e6",
                  "B - Material/Poisson's ratio=0.45",
                  "E - Box/Lower corner=-0.1, 0, -0.1",
                  "E - Box/Upper corner=0.1, 1, 0.1",
                  "E - Box/Particles per direction=5, 21, 5",
                  "E - Box/Initial velocity=8 * cos(5 * pi * x) * sin(pi * "
                  "y); 20 * sin(pi * y); 0",
                  "D - Time/End time=0.006",
                  "J - Checkpoint/Interval=0.003"};
          for (const char *f : {"x-", "x+", "y-", "y+", "z-", "z+"})
            sets.push_back(std::string("E - Box/Face ") + f +
                           "/Condition=roller");
        }
      else
        sets = {"A - Scene/Scene=twisting_column",
                "A - Scene/Resolution=M1",
                "B - Material/Model=mie_gruneisen",
                "C - Discretisation/Formulation=updated_reference",
                "D - Time/End time=0.03",
                "J - Checkpoint/Interval=0.005"};
      sets.push_back("G - Output/Write VTU=false");
      const auto form_args = [&](const std::string              &dir,
                                 const std::vector<std::string> &more) {
        std::vector<std::string> args;
        for (const auto &x : sets)
          args.insert(args.end(), {"--set", x});
        for (const auto &m : more)
          args.insert(args.end(), {"--set", m});
        args.insert(args.end(), {"--set", "G - Output/Directory=" + dir});
        return args;
      };
      const std::string name = eulerian ? "eulerian_" : "updated_reference_";
      const std::string fw = name + "whole_" + tag, fp = name + "parts_" + tag;
      if (root)
        for (const auto &d : {fw, fp})
          std::filesystem::remove_all(d);
      MPI_Barrier(MPI_COMM_WORLD);
      const int                fa = run(form_args(fw, {}), msg);
      const int                fb = run(form_args(fp,
                                   {eulerian ? "D - Time/Maximum steps=20" :
                                                              "D - Time/Maximum steps=30"}),
                         msg);
      std::vector<std::string> fr = form_args(fp, {});
      fr.push_back("--resume");
      const int fc = run(fr, msg);
      if (root)
        {
          const std::string m1 = contents(fw + "/monitors.csv"),
                            m2 = contents(fp + "/monitors.csv");
          deallog << (eulerian ? "Eulerian box" :
                                 "updated reference twisting column")
                  << ": runs complete: "
                  << testing::yes_no(fa == 0 && fb == 0 && fc == 0)
                  << ", resumed monitors.csv equals the uninterrupted one, "
                     "byte for byte: "
                  << testing::yes_no(!m1.empty() && m1 == m2) << " (more than "
                  << (eulerian ? 30 : 90) << " rows: "
                  << testing::yes_no(lines(m1) > (eulerian ? 30u : 90u)) << ")"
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

  // integrity: each case on a fresh copy of the interrupted run's directory
  // (checkpoints of steps 14 and 19, monitor rows to step 20)
  {
    const std::vector<std::string> kept = checkpoints(base);
    const std::string newest = kept.back(), previous = kept.at(kept.size() - 2);
    const std::string newest_name =
      std::filesystem::path(newest).filename().string();
    const unsigned int newest_step =
      std::stoul(newest_name.substr(std::string("checkpoint_").size()));
    const std::string rank_name =
      "rank_" + Utilities::int_to_string(ranks - 1, 4) + ".bin";
    const std::string whole_monitors = contents(whole + "/monitors.csv");
    const std::size_t file_size =
      std::filesystem::file_size(newest + "/" + rank_name);
    const auto resume_in = [&](const std::string              &dir,
                               const std::vector<std::string> &sets,
                               const std::string              &checkpoint) {
      std::vector<std::string> args = scene(dir, sets);
      args.push_back("--resume");
      if (!checkpoint.empty())
        args.push_back(checkpoint);
      return args;
    };
    // a refusal: exit code 2, the directory as it was; the message in msg
    const auto refused = [&](const std::string              &dir,
                             const std::vector<std::string> &sets,
                             const std::string              &checkpoint) {
      std::map<std::string, std::string> before;
      if (root)
        before = snapshot(dir);
      const int code = run(resume_in(dir, sets, checkpoint), msg);
      return code == 2 && (!root || snapshot(dir) == before);
    };
    const auto in_dir = [&](const std::string &dir) {
      return dir + "/" + newest_name + "/" + rank_name;
    };

    const std::string flipped = "flipped_" + tag;
    prepare(base, flipped, [&] { flip_bit(in_dir(flipped), file_size / 2); });
    bool ok = refused(flipped, {}, flipped + "/" + newest_name);
    deallog << "a flipped bit in " << rank_name
            << ": refused (exit code 2, nothing changed): "
            << testing::yes_no(ok) << ", names the file and 'checksum': "
            << testing::yes_no(!root || (contains(msg, in_dir(flipped)) &&
                                         contains(msg, "checksum")))
            << std::endl;

    const std::string appended = "appended_" + tag;
    prepare(base, appended, [&] {
      std::ofstream(in_dir(appended), std::ios::binary | std::ios::app)
        << "extra";
    });
    ok = refused(appended, {}, appended + "/" + newest_name);
    deallog << "5 bytes appended: refused: " << testing::yes_no(ok)
            << ", names the file and its size: "
            << testing::yes_no(!root || (contains(msg, in_dir(appended)) &&
                                         contains(msg, "size")))
            << std::endl;

    // cut in its trailer (the records all there) and in half
    const std::string cut = "truncated_" + tag, half = "half_" + tag;
    prepare(base, cut, [&] { cut_to(in_dir(cut), file_size - 4); });
    prepare(base, half, [&] { cut_to(in_dir(half), file_size / 2); });
    ok = refused(cut, {}, cut + "/" + newest_name);
    const bool cut_named =
      !root || (contains(msg, in_dir(cut)) && contains(msg, "size"));
    ok = refused(half, {}, half + "/" + newest_name) && ok;
    deallog << "a truncated file (by 4 bytes, by half): refused: "
            << testing::yes_no(ok) << ", names the file and its size: "
            << testing::yes_no(cut_named &&
                               (!root || (contains(msg, in_dir(half)) &&
                                          contains(msg, "size"))))
            << std::endl;

    const std::string older = "format1_" + tag;
    prepare(base, older, [&] {
      // the format version, after the mark's size and text
      std::string         d = contents(in_dir(older));
      const std::uint64_t v = 1;
      d.replace(8 + 17, 8, reinterpret_cast<const char *>(&v), 8);
      std::ofstream(in_dir(older), std::ios::binary) << d;
    });
    ok = refused(older, {}, "");
    deallog << "a format 1 checkpoint: refused: " << testing::yes_no(ok)
            << ", says it is from an older alesph: "
            << testing::yes_no(!root || contains(msg, "older alesph"))
            << std::endl;

    // the newest damaged: without a directory, the previous one
    const std::string fallback = "fallback_" + tag;
    prepare(base, fallback, [&] { flip_bit(in_dir(fallback), file_size / 2); });
    std::string out;
    int code = run(resume_in(fallback, {}, ""), msg, MPI_COMM_WORLD, &out);
    deallog
      << "the newest checkpoint damaged, --resume without a directory: "
         "resumed from the previous one: "
      << testing::yes_no(code == 0) << ", says so: "
      << testing::yes_no(
           !root ||
           (contains(out,
                     "alesph: checkpoint " + fallback + "/" + newest_name +
                       " is damaged (" + rank_name) &&
            contains(out,
                     "; resuming from the previous one, " + fallback + "/" +
                       std::filesystem::path(previous).filename().string())))
      << ", monitors.csv equals the uninterrupted one: "
      << testing::yes_no(!root ||
                         contents(fallback + "/monitors.csv") == whole_monitors)
      << std::endl;

    // both damaged: refused, naming the newest
    const std::string both = "both_" + tag;
    prepare(base, both, [&] {
      flip_bit(in_dir(both), file_size / 2);
      cut_to(both + "/" + std::filesystem::path(previous).filename().string() +
               "/" + rank_name,
             file_size / 2);
    });
    ok = refused(both, {}, "");
    deallog << "both checkpoints damaged: refused: " << testing::yes_no(ok)
            << ", names the newest and says the older one is damaged too: "
            << testing::yes_no(!root ||
                               (contains(msg, "'" + in_dir(both) + "'") &&
                                contains(msg, "older one is damaged too")))
            << std::endl;

    // monitors.csv with rows after the checkpoint and a torn last row
    const std::string torn = "torn_" + tag;
    prepare(base, torn, [&] {
      std::istringstream in(whole_monitors);
      std::string        line, text;
      for (unsigned int i = 0; std::getline(in, line); ++i)
        if (i <= newest_step + 3) // the header and the rows to S + 2
          text += line + "\n";
        else
          {
            // cut mid-row, in its step field: 22 reads 2, a step before
            // the checkpoint's, with fewer fields than the header
            text += line.substr(0, line.find(',') + 3);
            break;
          }
      std::ofstream(torn + "/monitors.csv") << text;
    });
    code = run(resume_in(torn, {}, ""), msg, MPI_COMM_WORLD, &out);
    deallog << "monitors.csv with 2 rows after the checkpoint and a torn "
               "row: resumed: "
            << testing::yes_no(code == 0) << ", reports the cut: "
            << testing::yes_no(
                 !root || contains(out,
                                   "alesph: monitors.csv cut back to step " +
                                     std::to_string(newest_step) +
                                     " (2 rows after the checkpoint dropped, "
                                     "one torn row dropped)"))
            << ", monitors.csv equals the uninterrupted one: "
            << testing::yes_no(!root || contents(torn + "/monitors.csv") ==
                                          whole_monitors)
            << std::endl;

    const std::string missing = "missing_" + tag, foreign = "foreign_" + tag;
    prepare(base, missing, [&] {
      std::filesystem::remove(missing + "/monitors.csv");
    });
    ok = refused(missing, {}, "");
    deallog << "monitors.csv missing: refused: " << testing::yes_no(ok)
            << ", names it: "
            << testing::yes_no(!root ||
                               contains(msg, "'" + missing + "/monitors.csv'"))
            << std::endl;
    prepare(base, foreign, [&] {
      std::string d = contents(foreign + "/monitors.csv");
      d.replace(0, 4, "Time");
      std::ofstream(foreign + "/monitors.csv") << d;
    });
    ok = refused(foreign, {}, "");
    deallog << "monitors.csv of another header: refused: "
            << testing::yes_no(ok) << ", names it and the column: "
            << testing::yes_no(
                 !root || (contains(msg, "'" + foreign + "/monitors.csv'") &&
                           contains(msg, "'Time'")))
            << std::endl;

    // equal numbers written otherwise (the default 1100, 17e6, 0, 0, 0)
    const std::string numbers = "numbers_" + tag;
    prepare(base, numbers);
    code = run(resume_in(numbers,
                         {"B - Material/Density=1100.0",
                          "B - Material/Young's modulus=1.7e7",
                          "A - Scene/Gravity=0.0,0, 0e0"},
                         ""),
               msg);
    deallog << "Density 1100.0, Young's modulus 1.7e7, Gravity 0.0,0, 0e0 "
               "(the checkpoint's 1100, 17e6, 0, 0, 0): resumed: "
            << testing::yes_no(code == 0) << ", monitors.csv equals the "
            << "uninterrupted one: "
            << testing::yes_no(!root || contents(numbers + "/monitors.csv") ==
                                          whole_monitors)
            << std::endl;

    const std::string early = "early_" + tag;
    prepare(base, early);
    ok = refused(early, {"D - Time/End time=0.01"}, "");
    deallog << "an end time before the checkpoint's: refused: "
            << testing::yes_no(ok) << ", names it: "
            << testing::yes_no(!root ||
                               contains(msg,
                                        "'D - Time/End time' has value "
                                        "'0.01'"))
            << std::endl;
    ok = refused(early,
                 {"D - Time/Maximum steps=" + std::to_string(newest_step)},
                 "");
    deallog << "a step limit at the checkpoint's step: refused: "
            << testing::yes_no(ok) << ", names it: "
            << testing::yes_no(!root ||
                               contains(msg, "'D - Time/Maximum steps'"))
            << std::endl;
  }

  if (ranks > 1)
    {
      // another rank count (doc/multirate.md, "Checkpoints and --resume"):
      // a checkpoint of 2 ranks resumed on 1 and one of 1 rank resumed on
      // 2 end as the uninterrupted 2-rank run to round-off (the sums'
      // order changes with the partition): 1e-10 relative, as the 1- and
      // 2-rank runs of tests/partition_independence (measured: about
      // 1e-14). The twisting column (its probes' twist moves with their
      // particles), and the ALE Taylor bar with multirate steps (Multirate
      // partition = levels; resumed on 2 ranks it moves to the partition
      // of its levels at step 64). Checked to fail (2026-12-24) with the
      // probes' twist not carried over and with one file's ids reversed.
      const auto resumed_on = [&](const std::vector<std::string> &args,
                                  const std::string              &dir,
                                  const MPI_Comm                  on) {
        std::vector<std::string> r = args;
        r.push_back("--resume");
        if (!dir.empty())
          r.push_back(dir);
        std::string m, out;
        int         code = 0;
        if (on == MPI_COMM_SELF)
          {
            if (root)
              code = run(r, m, MPI_COMM_SELF, &out);
            code = Utilities::MPI::max(code, MPI_COMM_WORLD);
          }
        else
          code = run(r, m, on, &out);
        return code == 0 &&
               (!root || contains(out, "particles read by lattice id onto"));
      };
      const auto report = [&](const std::string &what,
                              const bool         ok,
                              const std::string &file,
                              const std::string &reference) {
        if (!root)
          return;
        const double d = monitors_difference(reference, file);
        deallog << what << ": resumed: " << testing::yes_no(ok)
                << ", monitors.csv as the uninterrupted 2-rank run's to 1e-10 "
                   "relative: "
                << testing::yes_no(d <= 1e-10) << std::endl;
        std::cout << what << ": largest relative difference " << d << std::endl;
      };

      // 2 -> 1: the interrupted run's checkpoint of step 19
      const std::string two_one = "two_to_one_" + tag;
      prepare(base, two_one);
      bool ok = resumed_on(scene(two_one, {}), "", MPI_COMM_SELF);
      report("a 2-rank checkpoint resumed on 1 rank",
             ok,
             two_one + "/monitors.csv",
             whole + "/monitors.csv");

      // 2 -> 1, the newest checkpoint lacking rank_0001.bin: damaged, the
      // previous one resumed
      const std::string lacking = "lacking_" + tag;
      prepare(base, lacking, [&] {
        std::filesystem::remove(checkpoints(lacking).back() + "/rank_0001.bin");
      });
      std::string said;
      if (root)
        {
          std::string              m;
          std::vector<std::string> args = scene(lacking, {});
          args.push_back("--resume");
          ok = run(args, m, MPI_COMM_SELF, &said) == 0;
        }
      report("a 2-rank checkpoint lacking rank_0001.bin, on 1 rank: the "
             "previous one",
             ok && (!root || contains(said,
                                      "(rank_0000.bin: it was written by 2 "
                                      "ranks, and rank_0001.bin is missing); "
                                      "resuming from the previous one")),
             lacking + "/monitors.csv",
             whole + "/monitors.csv");

      // 1 -> 2
      const std::string single = "single_" + tag;
      if (root)
        {
          std::filesystem::remove_all(single);
          std::string m;
          run(scene(single, {"D - Time/Maximum steps=8"}), m, MPI_COMM_SELF);
        }
      MPI_Barrier(MPI_COMM_WORLD);
      ok = resumed_on(scene(single, {}), "", MPI_COMM_WORLD);
      report("a 1-rank checkpoint resumed on 2 ranks",
             ok,
             single + "/monitors.csv",
             whole + "/monitors.csv");

      // the multirate ALE bar (its checkpoint at 5 us, step 60)
      std::vector<std::string> bar;
      for (const auto &b : testing::taylor_bar_table5_sets(10e-6))
        bar.insert(bar.end(), {"--set", b});
      for (const char *b : {"D - Time/Time stepping=multirate",
                            "J - Checkpoint/Interval=5e-6",
                            "I - ALE motion/Plastic remap energy=free",
                            "C - Discretisation/Formulation=ale",
                            "I - ALE motion/Motion=solved",
                            "I - ALE motion/F bar=axial_z"})
        bar.insert(bar.end(), {"--set", b});
      const auto bar_in = [&](const std::string &dir, const std::string &more) {
        std::vector<std::string> args = bar;
        args.insert(args.end(), {"--set", "G - Output/Directory=" + dir});
        if (!more.empty())
          args.insert(args.end(), {"--set", more});
        return args;
      };
      const std::string bar_whole = "multirate_ale_whole_" + tag,
                        bar_two   = "multirate_ale_two_to_one_" + tag,
                        bar_one   = "multirate_ale_one_to_two_" + tag;
      prepare("multirate_ale_parts_" + tag, bar_two);
      ok = resumed_on(bar_in(bar_two, ""),
                      bar_two + "/checkpoint_00000060",
                      MPI_COMM_SELF);
      report("the multirate ALE bar's 2-rank checkpoint (step 60) resumed on "
             "1 rank",
             ok,
             bar_two + "/monitors.csv",
             bar_whole + "/monitors.csv");
      if (root)
        {
          std::filesystem::remove_all(bar_one);
          std::string m;
          run(bar_in(bar_one, "D - Time/Maximum steps=80"), m, MPI_COMM_SELF);
        }
      MPI_Barrier(MPI_COMM_WORLD);
      ok = resumed_on(bar_in(bar_one, ""),
                      bar_one + "/checkpoint_00000060",
                      MPI_COMM_WORLD);
      report("the multirate ALE bar's 1-rank checkpoint (step 60) resumed on "
             "2 ranks",
             ok,
             bar_one + "/monitors.csv",
             bar_whole + "/monitors.csv");
    }
}
