#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <alesph/base/exceptions.h>
#include <alesph/base/stop_signal.h>
#include <alesph/io/atomic_file.h>
#include <alesph/io/parameters.h>
#include <alesph/solver/application.h>
#include <alesph/solver/solver.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <new>
#include <sstream>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    const char *usage =
      "Usage: alesph [FILE.prm] [--set \"Subsection/Name=value\"]... "
      "[--resume [CHECKPOINT]]\n"
      "       alesph --print-parameters | --help\n"
      "\n"
      "Runs the scene described by FILE.prm (deal.II parameter file format).\n"
      "Without FILE.prm the embedded default scene runs: the twisting column\n"
      "of the paper's §11.4 at its coarsest resolution (M1, 625 particles).\n"
      "Scene files for the paper's benchmarks are in prm/, for example\n"
      "  alesph prm/twisting_column.prm\n"
      "  alesph prm/rotating_column.prm --set \"A - Scene/Resolution=M3\"\n"
      "\n"
      "Options:\n"
      "  --set \"Sub/Name=value\"  override one parameter (repeatable; "
      "applied\n"
      "                          after FILE.prm)\n"
      "  --resume [CHECKPOINT]   continue from a checkpoint directory "
      "(default:\n"
      "                          the newest in the output directory); "
      "monitors.csv\n"
      "                          and the .pvd or .xdmf series continue\n"
      "  --print-parameters      print every parameter with its "
      "documentation,\n"
      "                          unit and default, then exit\n"
      "  --help                  this text\n"
      "\n"
      "Exit codes: 0 done, 2 bad input (nothing written), 4 stopped by "
      "SIGTERM/SIGINT\n(a checkpoint was written), 5 an output file could "
      "not be written,\n3 unstable run (the\n"
      "last good state is written to the output directory).\n";

  } // namespace

  int
  run_application(const std::vector<std::string> &args,
                  MPI_Comm                        comm,
                  std::ostream                   &out,
                  std::ostream                   &err)
  {
    const bool root = Utilities::MPI::this_mpi_process(comm) == 0;
    // SIGTERM / SIGINT / SIGUSR1: before the run phase they end the process
    // at once (exit code 2, nothing written), then they stop it after a
    // step with a checkpoint (exit code 4)
    StopSignalScope          signals(root);
    std::string              file;
    std::vector<std::string> sets;
    bool                     resume = false;
    std::string              checkpoint;
    bool                     print_parameters = false;
    /** The first argument that is not understood (an InputError below). */
    std::string command_line_error;
    for (unsigned int i = 0; i < args.size(); ++i)
      {
        const std::string &a = args[i];
        if (a == "--help" || a == "-h")
          {
            if (root)
              out << usage;
            return 0;
          }
        else if (a == "--print-parameters")
          print_parameters = true;
        else if (a == "--resume")
          {
            resume = true;
            // an optional checkpoint directory (not an option, not a prm)
            if (i + 1 < args.size() && !args[i + 1].empty() &&
                args[i + 1][0] != '-' && args[i + 1].size() > 0 &&
                (args[i + 1].size() < 4 ||
                 args[i + 1].substr(args[i + 1].size() - 4) != ".prm"))
              checkpoint = args[++i];
          }
        else if (a == "--set")
          {
            if (i + 1 >= args.size())
              command_line_error = "--set without \"Subsection/Name=value\"";
            else
              sets.push_back(args[++i]);
          }
        else if (a.rfind("--set=", 0) == 0)
          sets.push_back(a.substr(6));
        else if (!a.empty() && a[0] == '-')
          command_line_error = a;
        else if (file.empty())
          file = a;
        else
          command_line_error = file + " " + a;
        if (!command_line_error.empty())
          break;
      }

    if (print_parameters && command_line_error.empty() && file.empty() &&
        sets.empty())
      {
        if (root)
          out << "# alesph parameters: each entry with its documentation "
                 "and unit; every value\n# shown is the default. A file "
                 "with any subset of these entries is a valid\n# scene "
                 "file (alesph FILE.prm).\n"
              << default_parameters();
        return 0;
      }

    RunParameters parameters;
    try
      {
        if (!command_line_error.empty())
          throw InputError("command line",
                           command_line_error,
                           "FILE.prm (at most one), --set "
                           "\"Subsection/Name=value\", --resume "
                           "[CHECKPOINT], --print-parameters, --help");
        std::string text;
        if (!file.empty())
          {
            std::error_code ec;
            if (!std::filesystem::exists(file, ec))
              throw InputError("FILE.prm", file, "an existing parameter file");
            // a directory opens as a stream on Linux and reads as nothing:
            // it must not run the defaults
            if (!std::filesystem::is_regular_file(file, ec))
              throw InputError("FILE.prm",
                               file,
                               "a readable regular file (this is not a "
                               "regular file)");
            std::ifstream      in(file);
            std::ostringstream content;
            if (in)
              content << in.rdbuf();
            if (!in || in.bad())
              throw InputError(
                "FILE.prm",
                file,
                "a readable parameter file (it cannot be read: " +
                  std::string(std::strerror(errno)) + ")");
            text = content.str();
          }
        parameters =
          parse_parameters(text, sets, file.empty() ? "--set" : file);
      }
    catch (const InputError &e)
      {
        if (root)
          err << "Error: " << e.what() << "\n";
        return 2;
      }

    // --print-parameters with a file or --set: the values they give, once
    // they have passed the checks
    if (print_parameters)
      {
        if (root)
          out << "# alesph parameters as FILE.prm and --set give them: each "
                 "entry with its\n# documentation and unit.\n"
              << parameters.used_parameters;
        return 0;
      }
    if (root)
      for (const auto &w : parameters.warnings)
        out << "alesph: warning: " << w << "\n";
    if (file.empty() && root)
      {
        if (sets.empty())
          out << "alesph: no parameter file given, running the embedded "
                 "default scene (twisting column, paper §11.4, "
              << parameters.resolution << ").\n";
        else
          out << "alesph: no parameter file given, running scene "
              << parameters.scene << " from the built-in defaults and --set.\n";
        out << "        Run another scene with: alesph FILE.prm (see prm/ and "
               "alesph --help).\n";
      }
    out.flush(); // the start is on the log before the set-up's minutes

    // outside the try block: destroyed after the handler below, not while
    // the exception unwinds (its TimerOutput would print a notice then)
    std::unique_ptr<Solver>        solver_object;
    std::unique_ptr<DirectoryLock> output_lock;
    try
      {
        solver_object = std::make_unique<Solver>(parameters, comm, out);
        // (multirate on several ranks: run() returns to be continued on a
        // partition of the current levels, doc/multirate.md)
        solver_object->allow_repartition(true);
        solver_object->setup(); // validates what depends on the scene
        if (resume)
          {
            solver_object->resume(checkpoint);
            if (solver_object->resume_needs_partition())
              {
                // written on a multirate partition: made again, then read
                const auto        levels = solver_object->partition_to_resume();
                const std::string dir    = solver_object->directory_to_resume();
                solver_object.reset();
                solver_object = std::make_unique<Solver>(parameters, comm, out);
                solver_object->allow_repartition(true);
                solver_object->set_partition_levels(levels);
                solver_object->setup();
                solver_object->resume(dir);
              }
          }
        Solver &solver = *solver_object;
        solver.check_time_parameters();
        // from here on a signal stops the run after a step, with a
        // checkpoint (exit code 4); before, it ends the set-up (exit 2)
        StopSignalScope::enter_run_phase();
        ensure_writable_directory(parameters.output_directory,
                                  "G - Output/Directory",
                                  comm);
        output_lock = std::make_unique<DirectoryLock>(
          parameters.output_directory, "G - Output/Directory", comm, out);
        if (root)
          write_file_atomically(parameters.output_directory + "/parameters.prm",
                                "0",
                                [&](std::ostream &out) {
                                  out << parameters.used_parameters;
                                });
        solver.run();
        while (solver_object->repartition_requested() ||
               solver_object->reference_update_requested())
          {
            solver_object =
              solver_object->repartition_requested() ?
                continue_repartitioned(*solver_object, parameters, comm, out) :
                continue_on_updated_reference(*solver_object,
                                              parameters,
                                              comm,
                                              out);
            solver_object->run();
          }
      }
    catch (const InputError &e)
      {
        if (root)
          err << "Error: " << e.what() << "\n";
        return 2;
      }
    catch (const InstabilityError &e)
      {
        if (root)
          err << "Error: " << e.what() << "\n";
        return 3;
      }
    catch (const OutputError &e)
      {
        if (root)
          err << "Error: " << e.what() << "\n";
        return 5;
      }
    catch (const InterruptedError &e)
      {
        if (root)
          err << "alesph: " << e.what() << "\n";
        return 4;
      }
    catch (const std::bad_alloc &)
      {
        // the memory check (check_memory()) estimates within ~30%: a run
        // near the limit can still run out
        err << "Error: out of memory on rank "
            << Utilities::MPI::this_mpi_process(comm) << " ("
            << (solver_object && solver_object->n_steps() > 0 ?
                  "at step " + std::to_string(solver_object->n_steps()) :
                  std::string("during set-up"))
            << "): the run needs more memory than this machine has; use a "
               "coarser resolution or more nodes\n";
        return 1;
      }
    catch (const ExceptionBase &e)
      {
        // a deal.II check that bad input reached: one line, not a trace
        err << "Error: internal check failed on rank "
            << Utilities::MPI::this_mpi_process(comm) << ": "
            << one_line_message(e.what()) << "\n";
        return 1;
      }
    return 0;
  }
} // namespace alesph
