// Output that survives a kill (issue 11): the application alesph, run as a
// separate process, is killed with SIGKILL while it writes VTU output at
// every step; every file left under a final name is complete (each .vtu and
// .pvtu ends its XML and holds as many points as its header says, the .pvd
// names only files that exist, monitors.csv has only whole rows). A write
// that fails (file size limit, as a full disk) stops the run with a message
// naming the file and the reason and leaves no torn file; an output
// directory that cannot be written to is refused before any work, naming the
// parameter. write_file_atomically() replaces a file whole or not at all.

#include <deal.II/base/mpi.h>

#include <alesph/base/exceptions.h>
#include <alesph/io/atomic_file.h>
#include <alesph/solver/solver.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "tests.h"
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

using namespace alesph;
using namespace dealii;
namespace fs = std::filesystem;

namespace
{
  using testing::yes_no;

  bool
  contains(const std::string &text, const std::string &what)
  {
    return text.find(what) != std::string::npos;
  }

  std::string
  read(const fs::path &file)
  {
    std::ifstream      in(file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  /** The application, built next to the tests (build/alesph). */
  fs::path
  alesph_binary()
  {
    return fs::canonical("/proc/self/exe").parent_path() / ".." / ".." /
           "alesph";
  }

  /**
   * Start alesph with @p args, its output and errors to @p log, with the
   * file size limited to @p max_file_size bytes if non-zero (SIGXFSZ
   * ignored, so that a write beyond it fails with EFBIG as on a full disk).
   */
  pid_t
  start(const std::vector<std::string> &args,
        const std::string              &log,
        const rlim_t                    max_file_size = 0)
  {
    const std::string        binary       = alesph_binary().string();
    std::vector<std::string> argv_strings = {binary};
    argv_strings.insert(argv_strings.end(), args.begin(), args.end());
    std::vector<char *> argv;
    for (auto &a : argv_strings)
      argv.push_back(a.data());
    argv.push_back(nullptr);

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(
      &actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);

    // the child inherits the limit and the ignored signal; the parent
    // writes nothing while they are in force
    rlimit old_limit;
    getrlimit(RLIMIT_FSIZE, &old_limit);
    struct sigaction old_action, ignore;
    ignore            = {};
    ignore.sa_handler = SIG_IGN;
    if (max_file_size > 0)
      {
        rlimit limit = {max_file_size, old_limit.rlim_max};
        setrlimit(RLIMIT_FSIZE, &limit);
        sigaction(SIGXFSZ, &ignore, &old_action);
      }
    // Open MPI's helper for a singleton run keeps its data in shared memory
    // files, which the limit would break: have it use neither
    std::vector<std::string> env_strings;
    for (char **e = environ; *e != nullptr; ++e)
      env_strings.emplace_back(*e);
    if (max_file_size > 0)
      {
        env_strings.emplace_back("PMIX_MCA_gds=hash");
        env_strings.emplace_back("OMPI_MCA_btl=self");
      }
    std::vector<char *> env;
    for (auto &e : env_strings)
      env.push_back(e.data());
    env.push_back(nullptr);
    pid_t     pid = -1;
    const int rc  = posix_spawn(
      &pid, binary.c_str(), &actions, nullptr, argv.data(), env.data());
    if (max_file_size > 0)
      {
        setrlimit(RLIMIT_FSIZE, &old_limit);
        sigaction(SIGXFSZ, &old_action, nullptr);
      }
    posix_spawn_file_actions_destroy(&actions);
    AssertThrow(rc == 0,
                ExcMessage("cannot start " + binary + ": " +
                           std::strerror(rc)));
    return pid;
  }

  /**
   * Wait for @p pid until it exits or @p done() holds, polling every
   * millisecond, at most @p timeout seconds; true if it has exited, with its @p
   * status.
   */
  template <typename Done>
  bool
  wait_for(const pid_t pid, int &status, const double timeout, Done done)
  {
    const auto start = std::chrono::steady_clock::now();
    while (true)
      {
        if (waitpid(pid, &status, WNOHANG) == pid)
          return true;
        if (done() || std::chrono::duration<double>(
                        std::chrono::steady_clock::now() - start)
                          .count() > timeout)
          return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
  }

  int
  exit_code(const int status)
  {
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  /** Files in @p directory whose names match @p pattern. */
  std::vector<fs::path>
  files_matching(const fs::path &directory, const std::string &pattern)
  {
    const std::regex      re(pattern);
    std::vector<fs::path> found;
    std::error_code       ec;
    for (const auto &entry : fs::directory_iterator(directory, ec))
      if (std::regex_match(entry.path().filename().string(), re))
        found.push_back(entry.path());
    std::sort(found.begin(), found.end());
    return found;
  }

  /** The value of the first attribute @p name="..." in @p text. */
  std::string
  attribute(const std::string &text, const std::string &name)
  {
    const std::string key   = name + "=\"";
    const auto        begin = text.find(key);
    if (begin == std::string::npos)
      return "";
    const auto end = text.find('"', begin + key.size());
    return text.substr(begin + key.size(), end - begin - key.size());
  }

  /** Every value of the attribute @p name="..." in @p text. */
  std::vector<std::string>
  attributes(const std::string &text, const std::string &name)
  {
    const std::regex         re(name + "=\"([^\"]*)\"");
    std::vector<std::string> values;
    for (std::sregex_iterator i(text.begin(), text.end(), re), end; i != end;
         ++i)
      values.push_back((*i)[1]);
    return values;
  }

  bool
  ends_with_vtkfile(const std::string &text)
  {
    const auto        last  = text.find_last_not_of(" \n\r\t");
    const std::string close = "</VTKFile>";
    return last != std::string::npos && last + 1 >= close.size() &&
           text.compare(last + 1 - close.size(), close.size(), close) == 0;
  }

  /** Decode base64 @p text (stops at the first character outside it). */
  std::vector<unsigned char>
  decode_base64(const std::string &text)
  {
    const std::string alphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::vector<unsigned char> bytes;
    unsigned int               bits = 0, n_bits = 0;
    for (const char c : text)
      {
        const auto v = alphabet.find(c);
        if (v == std::string::npos)
          break;
        bits = (bits << 6) | static_cast<unsigned int>(v);
        n_bits += 6;
        if (n_bits >= 8)
          {
            n_bits -= 8;
            bytes.push_back(static_cast<unsigned char>((bits >> n_bits) & 255));
          }
      }
    return bytes;
  }

  /**
   * A .vtu is complete: its XML ends with </VTKFile> and its point
   * coordinates hold NumberOfPoints x 3 values. deal.II writes them either
   * as text or as a zlib block: a base64 header {1 block, raw size, raw
   * size of the last block, compressed size}, then the compressed bytes in
   * base64; both sizes are checked against what is there.
   */
  bool
  vtu_complete(const fs::path &file)
  {
    const std::string text = read(file);
    if (!ends_with_vtkfile(text))
      return false;
    const std::string points_count = attribute(text, "NumberOfPoints");
    const auto        points       = text.find("<Points>");
    if (points_count.empty() || points == std::string::npos)
      return false;
    const std::uint64_t n = std::stoull(points_count);
    const auto tag_end    = text.find('>', text.find("<DataArray", points));
    const auto data_end   = text.find("</DataArray>", tag_end);
    if (tag_end == std::string::npos || data_end == std::string::npos)
      return false;
    const std::string tag  = text.substr(points, tag_end - points);
    const std::string data = text.substr(tag_end + 1, data_end - tag_end - 1);
    if (attribute(tag, "format") == "ascii")
      {
        std::istringstream in(data);
        std::uint64_t      count = 0;
        double             x;
        while (in >> x)
          ++count;
        return count == 3 * n;
      }
    const std::uint64_t value_size = contains(tag, "Float64") ? 8 : 4;
    const auto          start      = data.find_first_not_of(" \n\r\t");
    if (start == std::string::npos || data.size() < start + 24)
      return false;
    const auto header = decode_base64(data.substr(start, 24));
    if (header.size() != 16)
      return false;
    std::uint32_t h[4];
    std::memcpy(h, header.data(), 16);
    const auto payload = decode_base64(data.substr(start + 24));
    return h[0] == 1 && h[1] == 3 * n * value_size && h[2] == h[1] &&
           payload.size() == h[3];
  }

  /** A .pvtu is complete and every piece it names exists. */
  bool
  pvtu_complete(const fs::path &file)
  {
    const std::string text   = read(file);
    const auto        pieces = attributes(text, "Source");
    bool              ok     = ends_with_vtkfile(text) && !pieces.empty();
    for (const auto &p : pieces)
      ok = ok && fs::exists(file.parent_path() / p);
    return ok;
  }

  /** Every line of a CSV file ends with a newline and has as many fields as
   * the header. */
  bool
  csv_rows_complete(const fs::path &file, unsigned int &n_rows)
  {
    const std::string text = read(file);
    n_rows                 = 0;
    if (text.empty() || text.back() != '\n')
      return false;
    std::istringstream in(text);
    std::string        line;
    long               columns = -1;
    while (std::getline(in, line))
      {
        const long c = std::count(line.begin(), line.end(), ',');
        if (columns < 0)
          columns = c;
        else if (c != columns)
          return false;
        ++n_rows;
      }
    return n_rows >= 2;
  }

  /**
   * Kill a run that writes VTU output at every step once a few outputs are
   * there, then check every file under a final name.
   */
  void
  check_kill()
  {
    const fs::path directory = "kill-output";
    fs::remove_all(directory);
    const pid_t        pid    = start({"--set",
                                       "A - Scene/Resolution=M2",
                                       "--set",
                                       "D - Time/End time=100",
                                       "--set",
                                       "G - Output/Output interval=1e-6",
                                       "--set",
                                       "G - Output/Directory=" + directory.string()},
                            "kill-run.log");
    const unsigned int wanted = 6;
    int                status = 0;
    const bool         exited = wait_for(pid, status, 120, [&]() {
      return files_matching(directory, R"(solution_\d+\.\d+\.vtu)").size() >=
             wanted;
    });
    if (!exited)
      {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
      }
    const bool killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
    deallog << "kill: the run was killed by SIGKILL mid-way: "
            << yes_no(!exited && killed) << std::endl;
    if (exited)
      deallog << "  it exited by itself; its log:\n"
              << read("kill-run.log") << std::endl;

    const auto pvtus = files_matching(directory, R"(solution_\d+\.pvtu)");
    const auto vtus  = files_matching(directory, R"(solution_\d+\.\d+\.vtu)");
    deallog << "kill: at least " << wanted
            << " .vtu files present: " << yes_no(vtus.size() >= wanted)
            << std::endl;

    bool all_vtu = !vtus.empty();
    for (const auto &f : vtus)
      all_vtu = all_vtu && vtu_complete(f);
    deallog << "kill: every .vtu is complete XML with its points: "
            << yes_no(all_vtu) << std::endl;

    bool all_pvtu = !pvtus.empty();
    for (const auto &f : pvtus)
      all_pvtu = all_pvtu && pvtu_complete(f);
    deallog << "kill: every .pvtu is complete and its pieces exist: "
            << yes_no(all_pvtu) << std::endl;

    // the .pvd is written after the PVTU it adds: it lists every PVTU
    // present, except perhaps the newest, and nothing else
    const std::string pvd      = read(directory / "solution.pvd");
    const auto        listed   = attributes(pvd, "file");
    bool              pvd_good = ends_with_vtkfile(pvd) && !listed.empty() &&
                    listed.size() + 1 >= pvtus.size() &&
                    listed.size() <= pvtus.size();
    for (const auto &f : listed)
      pvd_good = pvd_good && fs::exists(directory / f);
    deallog << "kill: solution.pvd is complete, lists only files that "
               "exist and all but at most the newest: "
            << yes_no(pvd_good) << std::endl;

    unsigned int n_rows = 0;
    const bool rows_ok  = csv_rows_complete(directory / "monitors.csv", n_rows);
    deallog << "kill: monitors.csv has only complete rows: " << yes_no(rows_ok)
            << std::endl;

    // nothing else under a final name; temporaries (NAME.tmp.RANK) may be
    // left by the kill
    const auto others = files_matching(
      directory,
      R"((?!parameters\.prm$|monitors\.csv$|solution\.pvd$|solution_\d+\.pvtu$|solution_\d+\.\d+\.vtu$|.*\.tmp\.\d+$).*)");
    deallog << "kill: no other files (only temporaries NAME.tmp.RANK): "
            << yes_no(others.empty()) << std::endl;
  }

  /**
   * SIGTERM mid-run (issue 11): the run writes a checkpoint and stops with
   * exit code 4 and a message saying where; resumed from it, monitors.csv
   * equals that of an uninterrupted run byte for byte.
   */
  void
  check_sigterm()
  {
    const std::vector<std::string> common = {"--set",
                                             "A - Scene/Resolution=M2",
                                             "--set",
                                             "D - Time/End time=0.1",
                                             "--set",
                                             "G - Output/Write VTU=false"};
    const auto                     with   = [&](const std::string &directory) {
      std::vector<std::string> a = common;
      a.push_back("--set");
      a.push_back("G - Output/Directory=" + directory);
      return a;
    };
    for (const auto *d : {"term-output", "term-whole"})
      fs::remove_all(d);
    int        status = 0;
    const auto rows   = [](const fs::path &file) {
      const std::string text = read(file);
      return std::count(text.begin(), text.end(), '\n');
    };
    const pid_t pid    = start(with("term-output"), "term-run.log");
    bool        exited = wait_for(pid, status, 120, [&]() {
      return rows("term-output/monitors.csv") >= 10;
    });
    if (!exited)
      {
        kill(pid, SIGTERM);
        exited = wait_for(pid, status, 120, []() { return false; });
      }
    const std::string log     = read("term-run.log");
    const bool        stopped = exited && exit_code(status) == 4 &&
                         contains(log, "checkpoint written to") &&
                         contains(log, "--resume");
    std::vector<std::string> resume = with("term-output");
    resume.push_back("--resume");
    int status_resume = 0, status_whole = 0;
    wait_for(start(resume, "term-resume.log"), status_resume, 120, []() {
      return false;
    });
    wait_for(start(with("term-whole"), "term-whole.log"),
             status_whole,
             120,
             []() { return false; });
    const std::string m1 = read("term-whole/monitors.csv"),
                      m2 = read("term-output/monitors.csv");
    deallog << "SIGTERM: exit code 4 with a checkpoint and how to continue: "
            << yes_no(stopped) << "; resumed to the end: "
            << yes_no(exit_code(status_resume) == 0 &&
                      exit_code(status_whole) == 0)
            << ", monitors.csv equals the uninterrupted run's: "
            << yes_no(!m1.empty() && m1 == m2) << std::endl;
  }

  /**
   * Signals in the other phases (issue 24): SIGTERM during the set-up (a
   * box of 512 000 particles, about 4 s of set-up here) ends the process
   * within a second with exit code 2, one line and nothing written;
   * SIGUSR1 (what mpirun forwards) in the run phase stops it like SIGTERM,
   * with a checkpoint and exit code 4.
   */
  void
  check_other_signals()
  {
    fs::remove_all("setup-term-output");
    const pid_t pid = start({"--set",
                             "A - Scene/Scene=box",
                             "--set",
                             "E - Box/Particles per direction=80, 80, 80",
                             "--set",
                             "E - Box/Lower corner=0, 0, 0",
                             "--set",
                             "E - Box/Upper corner=1, 1, 1",
                             "--set",
                             "G - Output/Directory=setup-term-output"},
                            "setup-term.log");
    // the signals are caught from the start of the application on; its
    // first lines (flushed before the set-up) say it has started, and the
    // set-up of this box takes seconds after them
    int  status  = 0;
    bool started = false;
    bool exited  = wait_for(pid, status, 60, [&started]() {
      return started = contains(read("setup-term.log"), "running scene box");
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    kill(pid, SIGTERM);
    const auto sent = std::chrono::steady_clock::now();
    if (!exited)
      exited = wait_for(pid, status, 1.0, []() { return false; });
    const double delay =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sent)
        .count();
    if (!exited)
      {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
      }
    const std::string log = read("setup-term.log");
    deallog << "SIGTERM during set-up: ends within a second: "
            << yes_no(started && exited && delay < 1.0)
            << ", exit code 2: " << yes_no(exit_code(status) == 2)
            << ", says so: "
            << yes_no(contains(log,
                               "stopped by SIGTERM during set-up, before the "
                               "first step; nothing was written"))
            << ", nothing written: " << yes_no(!fs::exists("setup-term-output"))
            << std::endl;
    if (exit_code(status) != 2)
      deallog << "  log was: " << log << std::endl;

    fs::remove_all("usr1-output");
    const pid_t run  = start({"--set",
                              "A - Scene/Resolution=M2",
                              "--set",
                              "G - Output/Write VTU=false",
                              "--set",
                              "G - Output/Directory=usr1-output"},
                            "usr1.log");
    const auto  rows = []() {
      const std::string text = read("usr1-output/monitors.csv");
      return std::count(text.begin(), text.end(), '\n');
    };
    exited = wait_for(run, status, 120, [&]() { return rows() >= 5; });
    if (!exited)
      {
        kill(run, SIGUSR1);
        exited = wait_for(run, status, 120, []() { return false; });
      }
    const std::string log1 = read("usr1.log");
    deallog << "SIGUSR1 in the run: exit code 4: "
            << yes_no(exited && exit_code(status) == 4)
            << ", a checkpoint and how to continue: "
            << yes_no(contains(log1, "stopped by SIGUSR1 at t = ") &&
                      contains(log1, "checkpoint written to") &&
                      contains(log1, "--resume") &&
                      !files_matching("usr1-output", "checkpoint_.*").empty())
            << std::endl;
  }

  /**
   * The size of the parameters.prm a run writes (its --print-parameters
   * text, 40 kB in session 16, growing with the declared parameters): the
   * file size limits below are set above it, so that the limit is reached
   * by the file each check is about and not by parameters.prm.
   */
  rlim_t
  parameters_size()
  {
    int        status = 0;
    const bool exited =
      wait_for(start({"--print-parameters"}, "print-parameters.log"),
               status,
               60,
               []() { return false; });
    AssertThrow(exited && exit_code(status) == 0,
                ExcMessage("alesph --print-parameters failed"));
    return fs::file_size("print-parameters.log");
  }

  /**
   * A write that fails, as on a full disk: with a file size limit at M2
   * above parameters.prm (and at least 50 kB), parameters.prm and the first
   * VTU file (23 kB) fit, a later one (73 kB) does not.
   */
  void
  check_failing_write()
  {
    const rlim_t   limit = std::max<rlim_t>(50000, parameters_size() + 4096);
    const fs::path directory = "full-output";
    fs::remove_all(directory);
    const pid_t pid    = start({"--set",
                                "G - Output/Directory=" + directory.string(),
                                "--set",
                                "A - Scene/Resolution=M2"},
                            "full-run.log",
                            limit);
    int         status = 0;
    const bool  exited = wait_for(pid, status, 120, []() { return false; });
    if (!exited)
      {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
      }
    const std::string log = read("full-run.log");
    deallog << "full: exit code 5, not a signal: "
            << yes_no(exited && exit_code(status) == 5) << std::endl;
    const std::regex failed(
      "Error: cannot write output file "
      "'/[^']*/full-output/(solution_\\d+\\.000\\.vtu)': ([^\\n]*)");
    std::smatch m;
    const bool  named = std::regex_search(log, m, failed) &&
                       m[2] == std::string(std::strerror(EFBIG));
    deallog << "full: message names the file and the reason: " << yes_no(named)
            << std::endl;
    if (!named)
      deallog << "  log was: " << log << std::endl;

    const auto vtus   = files_matching(directory, R"(solution_\d+\.\d+\.vtu)");
    bool       intact = named && !fs::exists(directory / m[1].str()) &&
                  !vtus.empty() &&
                  files_matching(directory, R"(.*\.tmp\..*)").empty();
    for (const auto &f : vtus)
      intact = intact && vtu_complete(f);
    for (const auto &f : attributes(read(directory / "solution.pvd"), "file"))
      intact = intact && pvtu_complete(directory / f);
    deallog << "full: the failed file is absent, the earlier ones complete, "
               "no temporary left: "
            << yes_no(intact) << std::endl;

    // monitors.csv itself reaching the limit (no VTU): the row that does
    // not fit is not left torn (the file is cut back to its last row)
    const fs::path csv_directory = "full-csv-output";
    fs::remove_all(csv_directory);
    const pid_t csv_pid =
      start({"--set",
             "G - Output/Directory=" + csv_directory.string(),
             "--set",
             "G - Output/Write VTU=false",
             "--set",
             "D - Time/End time=1"},
            "full-csv-run.log",
            std::max<rlim_t>(60000, parameters_size() + 20000));
    int        csv_status = 0;
    const bool csv_exited =
      wait_for(csv_pid, csv_status, 120, []() { return false; });
    if (!csv_exited)
      {
        kill(csv_pid, SIGKILL);
        waitpid(csv_pid, &csv_status, 0);
      }
    const std::string csv_log = read("full-csv-run.log");
    unsigned int      n_rows  = 0;
    const bool        whole =
      csv_rows_complete(csv_directory / "monitors.csv", n_rows);
    const std::string text = read(csv_directory / "monitors.csv");
    deallog << "full monitors.csv: exit code 5: "
            << yes_no(csv_exited && exit_code(csv_status) == 5)
            << ", names it: "
            << yes_no(contains(csv_log, "monitors.csv': ") &&
                      contains(csv_log, std::strerror(EFBIG)))
            << ", only whole rows left (more than 10, ending with a "
               "newline): "
            << yes_no(whole && n_rows > 10 && !text.empty() &&
                      text.back() == '\n')
            << std::endl;
  }

  /** An existing directory where even root cannot create a file. */
  void
  check_unwritable_directory()
  {
    const pid_t pid =
      start({"--set", "G - Output/Directory=/proc"}, "unwritable-run.log");
    int        status = 0;
    const bool exited = wait_for(pid, status, 120, []() { return false; });
    if (!exited)
      {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
      }
    const std::string log   = read("unwritable-run.log");
    const bool        named = contains(log, "'G - Output/Directory'") &&
                       contains(log, "'/proc'") &&
                       contains(log, "a writable directory");
    deallog << "unwritable /proc: exit code 2: "
            << yes_no(exited && exit_code(status) == 2)
            << ", message names the parameter, the value and what is "
               "allowed: "
            << yes_no(named) << std::endl;
    if (!named)
      deallog << "  log was: " << log << std::endl;
  }

  /** Solver::run() refuses a directory under a regular file at once. */
  void
  check_directory_under_file()
  {
    std::ofstream("a-regular-file") << "not a directory\n";
    const std::string  value = "a-regular-file/output";
    std::ostringstream quiet;
    Solver solver(testing::parameters({"G - Output/Directory=" + value}),
                  MPI_COMM_WORLD,
                  quiet);
    solver.setup();
    std::string message;
    try
      {
        solver.run();
      }
    catch (const InputError &e)
      {
        message = e.what();
      }
    deallog << "under a file: Solver::run() throws InputError naming the "
               "parameter, the value, what is allowed and why: "
            << yes_no(contains(message, "'G - Output/Directory'") &&
                      contains(message, "'" + value + "'") &&
                      contains(message, "a writable directory") &&
                      contains(message, std::strerror(ENOTDIR)))
            << std::endl;
    deallog << "under a file: before any work (no step taken): "
            << yes_no(solver.n_steps() == 0) << std::endl;
  }

  /** write_file_atomically() replaces a file whole or not at all. */
  void
  check_atomic_file()
  {
    const fs::path directory = "atomic";
    fs::remove_all(directory);
    fs::create_directories(directory);
    const std::string file = (directory / "f.txt").string();
    write_file_atomically(file, "0", [](std::ostream &out) { out << "old\n"; });
    write_file_atomically(file, "0", [](std::ostream &out) { out << "new\n"; });
    deallog << "atomic: the file is replaced whole, no temporary left: "
            << yes_no(read(file) == "new\n" &&
                      files_matching(directory, ".*tmp.*").empty())
            << std::endl;

    std::string message;
    try
      {
        write_file_atomically(file, "0", [](std::ostream &out) {
          out << "half";
          throw std::runtime_error("writer failed");
        });
      }
    catch (const OutputError &e)
      {
        message = e.what();
      }
    deallog << "atomic: a failed writer leaves the old file, no temporary, "
               "and an OutputError naming the file: "
            << yes_no(read(file) == "new\n" &&
                      files_matching(directory, ".*tmp.*").empty() &&
                      contains(message, file) &&
                      contains(message, "writer failed"))
            << std::endl;

    message.clear();
    const std::string missing = (directory / "missing" / "f.txt").string();
    try
      {
        write_file_atomically(missing, "0", [](std::ostream &out) {
          out << "x";
        });
      }
    catch (const OutputError &e)
      {
        message = e.what();
      }
    deallog << "atomic: a missing directory gives an OutputError naming the "
               "file and the reason: "
            << yes_no(contains(message, missing) &&
                      contains(message, std::strerror(ENOENT)))
            << std::endl;
  }
} // namespace

int
main(int argc, char **argv)
{
  // the runs of the application are separate processes, started before
  // this one initialises MPI (so that they inherit nothing of it); hence
  // the log is opened by hand rather than by testing::initlog()
  testing::logfile.open("output");
  deallog.attach(testing::logfile);
  deallog.depth_console(0);
  check_kill();
  check_sigterm();
  check_other_signals();
  check_failing_write();
  check_unwritable_directory();

  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  check_directory_under_file();
  check_atomic_file();
}
