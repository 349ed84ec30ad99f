#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <alesph/base/exceptions.h>
#include <alesph/io/atomic_file.h>
#include <alesph/solver/solver.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

// Checkpoint and restart (README, "Checkpoints"): per rank one binary file
// with the solver's counters, the energy budget, the probes and the State
// (evolved, history and derived fields of the owned nodes), so that a
// resumed run continues bit for bit.

namespace alesph
{
  using namespace dealii;

  namespace
  {
    constexpr char          magic[]        = "alesph checkpoint";
    constexpr std::uint64_t format_version = 1;

    /** The parameters that change the physics, as "path = value" lines. */
    std::string
    physics_parameters(const RunParameters &prm)
    {
      std::ostringstream s;
      for (const auto &[path, value] : prm.values)
        if (path.rfind("G - Output/", 0) != 0 &&
            path.rfind("J - Checkpoint/", 0) != 0 &&
            path.rfind("H - Stability/", 0) != 0 &&
            path != "D - Time/End time" && path != "D - Time/Maximum steps")
          s << path << " = " << value << "\n";
      return s.str();
    }

    class Writer
    {
    public:
      template <typename T>
      void
      pod(const T &x)
      {
        const char *c = reinterpret_cast<const char *>(&x);
        data.insert(data.end(), c, c + sizeof(T));
      }
      void
      text(const std::string &s)
      {
        pod(std::uint64_t(s.size()));
        data.insert(data.end(), s.begin(), s.end());
      }
      void
      numbers(const std::vector<double> &v)
      {
        pod(std::uint64_t(v.size()));
        const char *c = reinterpret_cast<const char *>(v.data());
        data.insert(data.end(), c, c + v.size() * sizeof(double));
      }
      std::vector<char> data;
    };

    class Reader
    {
    public:
      Reader(const std::vector<char> &d, const std::string &file)
          : data(d)
          , file(file)
      {
      }
      template <typename T>
      T
      pod()
      {
        T x;
        take(&x, sizeof(T));
        return x;
      }
      std::string
      text()
      {
        std::string s(pod<std::uint64_t>(), ' ');
        take(s.data(), s.size());
        return s;
      }
      std::vector<double>
      numbers()
      {
        std::vector<double> v(pod<std::uint64_t>());
        take(v.data(), v.size() * sizeof(double));
        return v;
      }
      const std::vector<char> &data;
      const std::string        file;
      std::size_t              pos = 0;

    private:
      void
      take(void *to, const std::size_t n)
      {
        if (pos + n > data.size())
          throw InputError("--resume",
                           file,
                           "a complete alesph checkpoint (the file ends "
                           "early)");
        std::memcpy(to, data.data() + pos, n);
        pos += n;
      }
    };

    std::string
    rank_file(const std::string &dir, const unsigned int rank)
    {
      return dir + "/rank_" + Utilities::int_to_string(rank, 4) + ".bin";
    }

    /** The checkpoint directories in @p dir, oldest first. */
    std::vector<std::filesystem::path>
    list_checkpoints(const std::string &dir)
    {
      std::vector<std::filesystem::path> found;
      if (!std::filesystem::is_directory(dir))
        return found;
      for (const auto &e : std::filesystem::directory_iterator(dir))
        {
          const std::string name = e.path().filename().string();
          if (e.is_directory() && name.rfind("checkpoint_", 0) == 0 &&
              name.find(".tmp") == std::string::npos)
            found.push_back(e.path());
        }
      std::sort(found.begin(), found.end());
      return found;
    }
  } // namespace

  std::string
  Solver::write_checkpoint()
  {
    TimerOutput::Scope scope(computing_timer, "checkpoint");
    const unsigned int rank  = Utilities::MPI::this_mpi_process(comm);
    const unsigned int ranks = Utilities::MPI::n_mpi_processes(comm);
    const std::string  name  = prm.output_directory + "/checkpoint_" +
                             Utilities::int_to_string(step_number, 8);
    const std::string tmp = name + ".tmp";
    if (rank == 0)
      {
        std::filesystem::remove_all(tmp);
        std::filesystem::create_directories(tmp);
      }
    MPI_Barrier(comm);

    Writer w;
    w.text(magic);
    w.pod(format_version);
    w.pod(std::uint64_t(ranks));
    w.pod(std::uint64_t(rank));
    w.pod(std::uint64_t(pair_graph.n_global));
    w.pod(std::uint64_t(pair_graph.n_owned));
    w.text(physics_parameters(prm));
    w.numbers({t,
               double(step_number),
               dt_last,
               dt_first,
               plastic_stage_dt,
               double(output_number),
               last_output_time,
               initial_linear_momentum[0],
               initial_linear_momentum[1],
               initial_linear_momentum[2],
               initial_angular_momentum[0],
               initial_angular_momentum[1],
               initial_angular_momentum[2],
               double(remap_limited)});
    w.numbers(budget.checkpoint_values());
    w.numbers(probes.checkpoint_values());
    w.pod(std::uint64_t(pvd_records.size()));
    for (const auto &[time, file] : pvd_records)
      {
        w.pod(time);
        w.text(file);
      }
    fields.serialize(w.data, true);

    // each rank's file complete and on the disk (a full disk is an
    // OutputError on every rank, exit code 5) ...
    std::string error;
    try
      {
        write_file_atomically(rank_file(tmp, rank),
                              std::to_string(rank),
                              [&](std::ostream &out) {
                                out.write(w.data.data(), w.data.size());
                              });
      }
    catch (const OutputError &e)
      {
        error = e.what();
      }
    throw_output_error_on_all_ranks(error, comm);
    // ... before the directory gets its final name
    if (rank == 0)
      {
        try
          {
            std::filesystem::remove_all(name);
            std::filesystem::rename(tmp, name);
            sync_directory(prm.output_directory);
            const auto all = list_checkpoints(prm.output_directory);
            for (std::size_t i = 0; i + prm.checkpoint_keep < all.size(); ++i)
              std::filesystem::remove_all(all[i]);
          }
        catch (const std::exception &e)
          {
            error = std::string("cannot complete the checkpoint '") + name +
                    "': " + e.what();
          }
      }
    throw_output_error_on_all_ranks(error, comm);
    return name;
  }

  void
  Solver::resume(const std::string &path)
  {
    const unsigned int rank  = Utilities::MPI::this_mpi_process(comm);
    const unsigned int ranks = Utilities::MPI::n_mpi_processes(comm);
    std::string        dir   = path;
    if (dir.empty())
      {
        const auto all = list_checkpoints(prm.output_directory);
        if (all.empty())
          throw InputError("--resume",
                           prm.output_directory,
                           "an output directory (G - Output/Directory) that "
                           "holds a checkpoint_* directory");
        dir = all.back().string();
      }
    const std::string file = rank_file(dir, rank);
    std::ifstream     in(file, std::ios::binary);
    if (!in)
      throw InputError("--resume",
                       dir,
                       "a checkpoint directory written by this many ranks (" +
                         std::to_string(ranks) + "); " + file +
                         " cannot be read");
    const std::vector<char> data((std::istreambuf_iterator<char>(in)),
                                 std::istreambuf_iterator<char>());
    Reader                  r(data, file);
    if (r.text() != magic)
      throw InputError("--resume", dir, "an alesph checkpoint");
    if (const auto v = r.pod<std::uint64_t>(); v != format_version)
      throw InputError("--resume",
                       dir,
                       "a checkpoint of format " +
                         std::to_string(format_version) + " (it has format " +
                         std::to_string(v) + ", from another version)");
    if (const auto n = r.pod<std::uint64_t>(); n != ranks)
      throw InputError("--resume",
                       dir,
                       "a run on the rank count that wrote it (" +
                         std::to_string(n) + " ranks; this run has " +
                         std::to_string(ranks) +
                         "): the particle partition, and with it the "
                         "order of the sums, depends on it");
    r.pod<std::uint64_t>(); // rank
    const auto n_global = r.pod<std::uint64_t>();
    const auto n_owned  = r.pod<std::uint64_t>();
    if (n_global != pair_graph.n_global || n_owned != pair_graph.n_owned)
      throw InputError("--resume",
                       dir,
                       "a checkpoint of this discretisation (" +
                         std::to_string(pair_graph.n_global) +
                         " particles; it has " + std::to_string(n_global) +
                         ")");
    const std::string stored = r.text(), current = physics_parameters(prm);
    if (stored != current)
      {
        // name the first entries that differ
        std::istringstream a(stored), b(current);
        std::string        la, lb, what;
        while (std::getline(a, la) && std::getline(b, lb))
          if (la != lb)
            {
              what += (what.empty() ? "" : "; ") + std::string("checkpoint '") +
                      la + "', this run '" + lb + "'";
              if (what.size() > 400)
                break;
            }
        throw InputError("--resume",
                         dir,
                         "a checkpoint written with the same physics "
                         "parameters (" +
                           (what.empty() ? std::string("a different set of "
                                                       "entries") :
                                           what) +
                           ")");
      }
    const std::vector<double> s = r.numbers();
    t                           = s.at(0);
    step_number                 = static_cast<unsigned int>(s.at(1));
    dt_last                     = s.at(2);
    dt_first                    = s.at(3);
    plastic_stage_dt            = s.at(4);
    output_number               = static_cast<unsigned int>(s.at(5));
    last_output_time            = s.at(6);
    for (unsigned int i = 0; i < 3; ++i)
      {
        initial_linear_momentum[i]  = s.at(7 + i);
        initial_angular_momentum[i] = s.at(10 + i);
      }
    // this rank's count of shortened plastic remaps (74); absent from the
    // checkpoints written before session 8
    remap_limited = s.size() > 13 ? static_cast<unsigned long>(s.at(13)) : 0;
    budget.restore_checkpoint_values(r.numbers());
    probes.restore_checkpoint_values(r.numbers());
    pvd_records.resize(r.pod<std::uint64_t>());
    for (auto &[time, name] : pvd_records)
      {
        time = r.pod<double>();
        name = r.text();
      }
    try
      {
        r.pos = fields.deserialize(data, r.pos, true);
      }
    catch (const std::runtime_error &e)
      {
        throw InputError("--resume",
                         dir,
                         "a checkpoint of this formulation (" +
                           std::string(e.what()) + ")");
      }
    resumed = true;
    pout << "alesph: resumed from " << dir << " at t = " << t << " s, step "
         << step_number << std::endl;
  }
} // namespace alesph
