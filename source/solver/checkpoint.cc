#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <alesph/base/exceptions.h>
#include <alesph/io/atomic_file.h>
#include <alesph/solver/monitors.h>
#include <alesph/solver/solver.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <boost/serialization/utility.hpp>

// Checkpoint and restart (README, "Checkpoints"): per rank one binary file
// with the solver's counters, the energy budget, the probes and the State
// (evolved, history and derived fields of the owned nodes), so that a
// resumed run continues bit for bit.
//
// Format 2, every integer a uint64_t in the machine's byte order:
//
//   preamble  17, "alesph checkpoint", format version (2), file size
//   records   each: name size, name, payload size, payload, and the
//             FNV-1a checksum (64 bits) of the record's bytes before it
//   trailer   file size, FNV-1a checksum of every byte before it
//
// The records are, in this order: header (ranks, rank, particles, owned
// particles), parameters (the physics parameters, "path = value" lines),
// counters, budget, probes, pvd, [partition], [ids], state
// (State::serialize(), last). "partition" (multirate, Multirate
// partition = levels) holds the levels the partition was made with, "ids"
// the owned particles' lattice ids in the State's order; a checkpoint
// without "ids" (of before) resumes on its own rank count only. On another
// rank count (doc/multirate.md, "Checkpoints and --resume") rank r reads
// the files r, r + M, ..., each particle's rows go to its rank by lattice
// id, the global records come from rank 0's file, the counts of shortened
// remaps are summed onto rank 0 and each probe's twist goes to its
// particle's rank.
// A file whose size is not the recorded one, or a record or the file whose
// checksum does not match, is damaged; a resume without a named directory
// then falls back to the previous checkpoint.

namespace alesph
{
  using namespace dealii;

  namespace
  {
    constexpr char          magic[]        = "alesph checkpoint";
    constexpr std::uint64_t format_version = 2;
    constexpr std::size_t   magic_size     = sizeof(magic) - 1;
    /** Offsets in the preamble: the version, the file size, the first
     * record. */
    constexpr std::size_t version_at  = 8 + magic_size;
    constexpr std::size_t size_at     = version_at + 8;
    constexpr std::size_t records_at  = size_at + 8;
    constexpr std::size_t trailer_len = 16;

    const std::vector<std::string> &
    record_names()
    {
      static const std::vector<std::string> names = {
        "header", "parameters", "counters", "budget", "probes", "pvd", "state"};
      return names;
    }

    /** The optional records between "pvd" and "state" (ours), taken out
     * of @p records: "partition" (multirate, Multirate partition = levels:
     * the levels the partition was made with) and "ids" (the owned
     * particles' lattice ids, since format 2's resume on another rank
     * count; a checkpoint of before has none). */
    struct Optional
    {
      bool        has_partition = false, has_ids = false;
      std::size_t partition_begin = 0, partition_end = 0, ids_begin = 0,
                  ids_end = 0;
    };

    template <typename RecordList>
    Optional
    take_optional_records(RecordList &records)
    {
      Optional o;
      for (const char *name : {"ids", "partition"})
        if (records.size() > 2 &&
            records[records.size() - 2].name == std::string(name))
          {
            const auto &r = records[records.size() - 2];
            if (std::string(name) == "ids")
              {
                o.has_ids   = true;
                o.ids_begin = r.begin;
                o.ids_end   = r.end;
              }
            else
              {
                o.has_partition   = true;
                o.partition_begin = r.begin;
                o.partition_end   = r.end;
              }
            records.erase(records.end() - 2);
          }
      return o;
    }

    /** The 64-bit FNV-1a hash of @p n bytes at @p p, continuing @p h. */
    std::uint64_t
    fnv1a(const char       *p,
          const std::size_t n,
          std::uint64_t     h = 0xcbf29ce484222325ULL)
    {
      for (std::size_t i = 0; i < n; ++i)
        {
          h ^= static_cast<unsigned char>(p[i]);
          h *= 0x100000001b3ULL;
        }
      return h;
    }

    /** Both: the hash @p a of one record and @p b of the whole file, in
     * one pass over the bytes. */
    void
    fnv1a_both(const char       *p,
               const std::size_t n,
               std::uint64_t    &a,
               std::uint64_t    &b)
    {
      for (std::size_t i = 0; i < n; ++i)
        {
          const auto c = static_cast<unsigned char>(p[i]);
          a            = (a ^ c) * 0x100000001b3ULL;
          b            = (b ^ c) * 0x100000001b3ULL;
        }
    }

    std::uint64_t
    uint64_at(const std::vector<char> &d, const std::size_t at)
    {
      std::uint64_t x;
      std::memcpy(&x, d.data() + at, sizeof(x));
      return x;
    }

    /** The parameters that change the physics, as "path = value" lines. */
    std::string
    physics_parameters(const RunParameters &prm)
    {
      std::ostringstream s;
      for (const auto &[path, value] : prm.values)
        if (path.rfind("G - Output/", 0) != 0 &&
            path.rfind("J - Checkpoint/", 0) != 0 &&
            path.rfind("H - Stability/", 0) != 0 &&
            path != "D - Time/End time" && path != "D - Time/Maximum steps" &&
            path != "D - Time/Step level statistics")
          s << path << " = " << value << "\n";
      return s.str();
    }

    /** @p v as a list of numbers separated by commas, semicolons or blanks
     * (a single number too); false if any part of it is not a number. */
    bool
    numbers_of(const std::string &v, std::vector<double> &x)
    {
      const auto separator = [](const char c) {
        return c == ',' || c == ';' ||
               std::isspace(static_cast<unsigned char>(c));
      };
      x.clear();
      for (std::size_t i = 0; i < v.size();)
        {
          if (separator(v[i]))
            {
              ++i;
              continue;
            }
          std::size_t j = i;
          while (j < v.size() && !separator(v[j]))
            ++j;
          const std::string token = v.substr(i, j - i);
          char             *end   = nullptr;
          x.push_back(std::strtod(token.c_str(), &end));
          if (end != token.c_str() + token.size())
            return false;
          i = j;
        }
      return !x.empty();
    }

    /** Equal values: equal texts, or equal numbers (8930.0 and 8930). */
    bool
    same_value(const std::string &a, const std::string &b)
    {
      if (a == b)
        return true;
      std::vector<double> x, y;
      return numbers_of(a, x) && numbers_of(b, y) && x == y;
    }

    /** The entries of physics_parameters() that differ between @p stored
     * and @p current, the first few with both values; empty if none. */
    std::string
    parameter_difference(const std::string &stored, const std::string &current)
    {
      using Entries      = std::vector<std::pair<std::string, std::string>>;
      const auto entries = [](const std::string &text) {
        Entries            e;
        std::istringstream in(text);
        std::string        line;
        while (std::getline(in, line))
          {
            const auto k = line.find(" = ");
            if (k == std::string::npos)
              e.emplace_back(line, "");
            else
              e.emplace_back(line.substr(0, k), line.substr(k + 3));
          }
        return e;
      };
      const Entries a = entries(stored), b = entries(current);
      std::string   what;
      const auto    add = [&what](const std::string &s) {
        what += (what.empty() ? "" : "; ") + s;
      };
      // both in the order of prm.values (sorted by path)
      std::size_t i = 0, j = 0;
      while ((i < a.size() || j < b.size()) && what.size() <= 400)
        if (j == b.size() || (i < a.size() && a[i].first < b[j].first))
          {
            add("checkpoint '" + a[i].first + " = " + a[i].second +
                "', this run: no such entry");
            ++i;
          }
        else if (i == a.size() || b[j].first < a[i].first)
          {
            add("checkpoint: no such entry, this run '" + b[j].first + " = " +
                b[j].second + "'");
            ++j;
          }
        else
          {
            if (!same_value(a[i].second, b[j].second))
              add("checkpoint '" + a[i].first + " = " + a[i].second +
                  "', this run '" + b[j].first + " = " + b[j].second + "'");
            ++i;
            ++j;
          }
      return what;
    }

    /** @p x as text, to 10 significant digits. */
    std::string
    number(const double x)
    {
      std::ostringstream s;
      s.precision(10);
      s << x;
      return s.str();
    }

    /** A record's name as a message can show it (it may be damaged). */
    std::string
    printable(const std::string &name)
    {
      std::string s = name.substr(0, 40);
      for (char &c : s)
        if (!std::isprint(static_cast<unsigned char>(c)))
          c = '?';
      return s;
    }

    class Writer
    {
    public:
      Writer()
      {
        pod(std::uint64_t(magic_size));
        data.insert(data.end(), magic, magic + magic_size);
        pod(format_version);
        pod(std::uint64_t(0)); // the file size, set by finish()
      }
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
      void
      begin_record(const std::string &name)
      {
        record_start = data.size();
        text(name);
        payload_size_at = data.size();
        pod(std::uint64_t(0));
      }
      void
      end_record()
      {
        const std::uint64_t size = data.size() - payload_size_at - 8;
        std::memcpy(data.data() + payload_size_at, &size, sizeof(size));
        pod(fnv1a(data.data() + record_start, data.size() - record_start));
      }
      /** Append the trailer and set the file size. */
      void
      finish()
      {
        const std::uint64_t size = data.size() + trailer_len;
        std::memcpy(data.data() + size_at, &size, sizeof(size));
        pod(size);
        pod(fnv1a(data.data(), data.size()));
      }
      std::vector<char> data;

    private:
      std::size_t record_start = 0, payload_size_at = 0;
    };

    /** A checkpoint file that is not what this alesph reads. */
    struct Malformed
    {
      std::string reason;
    };

    /** Reads the payload [pos, end) of one record, bounds-checked. */
    class Reader
    {
    public:
      Reader(const std::vector<char> &d,
             const std::size_t        begin,
             const std::size_t        end,
             const std::string       &name)
          : data(d)
          , pos(begin)
          , end(end)
          , name(name)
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
        const auto  n = pod<std::uint64_t>();
        std::string s(check(n, 1), ' ');
        take(s.data(), s.size());
        return s;
      }
      std::vector<double>
      numbers()
      {
        const auto          n = pod<std::uint64_t>();
        std::vector<double> v(check(n, sizeof(double)));
        take(v.data(), v.size() * sizeof(double));
        return v;
      }
      /** Everything read? */
      void
      done() const
      {
        if (pos != end)
          throw Malformed{"record '" + name + "' holds " +
                          std::to_string(end - pos) + " bytes more than read"};
      }

    private:
      std::size_t
      check(const std::uint64_t n, const std::size_t bytes) const
      {
        if (n > (end - pos) / bytes)
          throw Malformed{"record '" + name + "' ends early"};
        return n;
      }
      void
      take(void *to, const std::size_t n)
      {
        if (n > end - pos)
          throw Malformed{"record '" + name + "' ends early"};
        std::memcpy(to, data.data() + pos, n);
        pos += n;
      }
      const std::vector<char> &data;
      std::size_t              pos, end;
      const std::string        name;
    };

    /** A record's payload in the file: [begin, end). */
    struct Record
    {
      std::string name;
      std::size_t begin, end;
    };

    /** What the check of a checkpoint found, on one rank or agreed. */
    struct Verdict
    {
      enum Kind
      {
        good        = 0,
        damaged     = 1, ///< size, checksum, unreadable: try an older one
        mismatch    = 2, ///< another format, rank count, physics: refuse
        repartition = 3  ///< another (multirate) partition: rebuild first
      };
      int         kind = good;
      std::string value;  ///< the InputError's value (a path)
      std::string what;   ///< what a valid checkpoint is
      std::string reason; ///< why this one is not (damaged)
      std::string file;   ///< the file's name within its directory

      /** The InputError's "allowed" text. */
      std::string
      allowed() const
      {
        return reason.empty() ? what : what + " (" + reason + ")";
      }
    };

    constexpr char intact[] =
      "a complete, undamaged checkpoint file as alesph writes it";

    /**
     * Check the size, the trailer and the checksums of the checkpoint file
     * @p data (format 2) and list its records; a reason (empty: intact)
     * and whether the file is of another format rather than damaged.
     */
    std::string
    verify(const std::vector<char> &data,
           std::vector<Record>     &records,
           bool                    &other_format)
    {
      other_format        = false;
      const std::size_t n = data.size();
      if (n < records_at + trailer_len)
        return "size " + std::to_string(n) +
               " bytes, shorter than an empty "
               "checkpoint (" +
               std::to_string(records_at + trailer_len) + ")";
      if (uint64_at(data, 0) != magic_size ||
          std::memcmp(data.data() + 8, magic, magic_size) != 0)
        return "it does not begin with the mark '" + std::string(magic) + "'";
      const std::uint64_t version = uint64_at(data, version_at);
      if (version == 1)
        {
          other_format = true;
          return "it has format 1, written by an older alesph";
        }
      const std::uint64_t recorded = uint64_at(data, size_at);
      if (recorded != n)
        return "size " + std::to_string(n) + " bytes, expected " +
               std::to_string(recorded) +
               (n > recorded ? ": bytes appended after its end" :
                               ": it ends early");
      if (uint64_at(data, n - trailer_len) != n)
        return "its trailer records size " +
               std::to_string(uint64_at(data, n - trailer_len)) +
               ", the file has " + std::to_string(n) + " bytes";

      // the records, and the whole file's checksum in the same pass
      std::uint64_t whole = fnv1a(data.data(), records_at);
      std::string   reason;
      records.clear();
      for (std::size_t pos = records_at, i = 0; pos < n - trailer_len; ++i)
        {
          const std::size_t left  = n - trailer_len - pos;
          const std::string where = "record " + std::to_string(i + 1);
          if (left < 8 || uint64_at(data, pos) > left - 8)
            return where + " runs past the end of the records";
          const std::size_t name_size = uint64_at(data, pos);
          const std::string name(data.data() + pos + 8, name_size);
          const std::size_t at = pos + 8 + name_size;
          if (n - trailer_len - at < 8 ||
              uint64_at(data, at) > n - trailer_len - at - 8 ||
              n - trailer_len - at - 8 - uint64_at(data, at) < 8)
            return where + " ('" + printable(name) +
                   "') runs past the end of the records";
          const std::size_t payload = uint64_at(data, at);
          const std::size_t end     = at + 8 + payload;
          std::uint64_t     h       = 0xcbf29ce484222325ULL;
          fnv1a_both(data.data() + pos, end - pos, h, whole);
          whole = fnv1a(data.data() + end, 8, whole);
          if (h != uint64_at(data, end) && reason.empty())
            reason = where + " ('" + printable(name) + "') checksum mismatch";
          records.push_back({name, at + 8, end});
          pos = end + 8;
        }
      whole                    = fnv1a(data.data() + n - trailer_len, 8, whole);
      const bool whole_matches = whole == uint64_at(data, n - 8);
      if (version != format_version)
        {
          // a flipped bit, or a newer alesph's file (if it checks out)
          other_format = reason.empty() && whole_matches;
          if (other_format)
            return "it has format " + std::to_string(version) +
                   ", written by a newer alesph";
          return "its format field reads " + std::to_string(version) +
                 " and its checksums do not match";
        }
      if (!reason.empty())
        return reason;
      if (!whole_matches)
        return "file checksum mismatch";
      return "";
    }

    /** What read_verified() found wrong with a rank file. */
    enum class FileProblem
    {
      none,
      unreadable,
      damaged,
      other_format
    };

    /** Read the rank file @p file into @p data and check it (verify())
     * into @p records; the reason of a problem in @p reason (unreadable:
     * the system's). Shared by the resume on the writing rank count and
     * on another one. */
    FileProblem
    read_verified(const std::string   &file,
                  std::vector<char>   &data,
                  std::vector<Record> &records,
                  std::string         &reason)
    {
      std::ifstream in(file, std::ios::binary);
      if (!in)
        {
          reason = std::strerror(errno);
          return FileProblem::unreadable;
        }
      data.assign(std::istreambuf_iterator<char>(in),
                  std::istreambuf_iterator<char>());
      if (in.bad())
        {
          reason = "it cannot be read to its end";
          return FileProblem::damaged;
        }
      bool other_format = false;
      reason            = verify(data, records, other_format);
      if (reason.empty())
        return FileProblem::none;
      return other_format ? FileProblem::other_format : FileProblem::damaged;
    }

    /** The optional records taken out of @p records (take_optional_records())
     * and the rest checked to be record_names() in order; throws
     * Malformed naming them otherwise. */
    Optional
    ordered_records(std::vector<Record> &records)
    {
      const Optional optional = take_optional_records(records);
      bool           in_order = records.size() == record_names().size();
      for (std::size_t i = 0; in_order && i < records.size(); ++i)
        in_order = records[i].name == record_names()[i];
      if (!in_order)
        {
          std::string names;
          for (const auto &r : records)
            names += (names.empty() ? "'" : ", '") + printable(r.name) + "'";
          throw Malformed{"its records are " + names};
        }
      return optional;
    }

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

    /** Collective: the verdict of the lowest rank whose check failed, on
     * every rank (@p mine if none failed). */
    Verdict
    agree(const Verdict &mine, const MPI_Comm comm)
    {
      const unsigned int rank  = Utilities::MPI::this_mpi_process(comm);
      const unsigned int ranks = Utilities::MPI::n_mpi_processes(comm);
      const unsigned int failing =
        Utilities::MPI::min(mine.kind != Verdict::good ? rank : ranks, comm);
      if (failing == ranks)
        return mine;
      const std::vector<std::string> sent = {std::to_string(mine.kind),
                                             mine.value,
                                             mine.what,
                                             mine.reason,
                                             mine.file};
      const auto got = Utilities::MPI::broadcast(comm, sent, failing);
      Verdict    v;
      v.kind   = std::stoi(got.at(0));
      v.value  = got.at(1);
      v.what   = got.at(2);
      v.reason = got.at(3);
      v.file   = got.at(4);
      return v;
    }

    /** What resume() takes from a checkpoint besides the State. */
    struct Loaded
    {
      std::vector<double>                         counters, budget, probes;
      std::vector<std::pair<double, std::string>> pvd;
      std::vector<unsigned char>                  partition;
      /** Written on another rank count (n_written ranks): the particles of
       * the files this rank read, their lattice ids and State rows (as
       * State::serialize() lays them out), and the sum of their counts of
       * shortened remaps. */
      bool                          other_ranks = false;
      unsigned int                  n_written   = 0;
      std::vector<global_dof_index> ids;
      std::vector<char>             state;
      double                        limited = 0;
    };

    std::vector<char>
    redistribute_state(const char                          *data,
                       const std::size_t                    size,
                       const std::vector<global_dof_index> &old_ids,
                       const std::vector<global_dof_index> &new_ids,
                       const std::size_t                    n_lattice,
                       const MPI_Comm                       comm);

    /** The rank files rank_0000.bin, rank_0001.bin, ... in @p dir: how
     * many, counted from 0 up to the first one missing. */
    unsigned int
    count_rank_files(const std::string &dir)
    {
      unsigned int n = 0;
      while (std::filesystem::exists(rank_file(dir, n)))
        ++n;
      return n;
    }

    /** The fields of State::serialize()'s @p data: name, where its bytes
     * begin, how many; false if they do not fit @p data. */
    struct StateField
    {
      std::string name;
      std::size_t at, bytes;
    };
    bool
    state_fields(const char              *data,
                 const std::size_t        size,
                 std::vector<StateField> &f)
    {
      f.clear();
      for (std::size_t pos = 0; pos < size;)
        {
          std::uint64_t n = 0, b = 0;
          if (size - pos < 8)
            return false;
          std::memcpy(&n, data + pos, 8);
          if (n > size - pos - 8 || size - pos - 8 - n < 8)
            return false;
          StateField x;
          x.name.assign(data + pos + 8, n);
          std::memcpy(&b, data + pos + 8 + n, 8);
          if (b > size - pos - 16 - n)
            return false;
          x.at    = pos + 16 + n;
          x.bytes = b;
          f.push_back(x);
          pos = x.at + b;
        }
      return true;
    }
  } // namespace

  std::string
  Solver::write_checkpoint()
  {
    TimerOutput::Scope scope(computing_timer, "checkpoint");
    const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
    const std::string  name = prm.output_directory + "/checkpoint_" +
                             Utilities::int_to_string(step_number, 8);
    const std::string tmp = name + ".tmp";
    if (rank == 0)
      {
        std::filesystem::remove_all(tmp);
        std::filesystem::create_directories(tmp);
      }
    MPI_Barrier(comm);
    const std::vector<char> bytes = checkpoint_bytes();

    // each rank's file complete and on the disk (a full disk is an
    // OutputError on every rank, exit code 5) ...
    std::string error;
    try
      {
        write_file_atomically(rank_file(tmp, rank),
                              std::to_string(rank),
                              [&](std::ostream &out) {
                                out.write(bytes.data(), bytes.size());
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

  std::vector<char>
  Solver::checkpoint_bytes()
  {
    const unsigned int rank  = Utilities::MPI::this_mpi_process(comm);
    const unsigned int ranks = Utilities::MPI::n_mpi_processes(comm);
    Writer             w;
    w.begin_record("header");
    w.pod(std::uint64_t(ranks));
    w.pod(std::uint64_t(rank));
    w.pod(std::uint64_t(pair_graph.n_global));
    w.pod(std::uint64_t(pair_graph.n_owned));
    w.end_record();
    w.begin_record("parameters");
    w.text(physics_parameters(prm));
    w.end_record();
    w.begin_record("counters");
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
               double(convection.n_limited())});
    w.end_record();
    w.begin_record("budget");
    w.numbers(budget.checkpoint_values());
    w.end_record();
    w.begin_record("probes");
    w.numbers(probes.checkpoint_values());
    w.end_record();
    w.begin_record("pvd");
    w.pod(std::uint64_t(pvd_records.size()));
    for (const auto &[time, file] : pvd_records)
      {
        w.pod(time);
        w.text(file);
      }
    w.end_record();
    if (!partition_levels.empty())
      {
        // (multirate, Multirate partition = levels: the levels the
        // partition was made with; a resumed run makes the same one)
        w.begin_record("partition");
        w.pod(std::uint64_t(partition_levels.size()));
        w.data.insert(w.data.end(),
                      partition_levels.begin(),
                      partition_levels.end());
        w.end_record();
      }
    // (the owned particles' lattice ids, in the State's order: a resume
    // on another rank count finds each particle's rows by them)
    w.begin_record("ids");
    w.pod(std::uint64_t(pair_graph.n_owned));
    for (unsigned int a = 0; a < pair_graph.n_owned; ++a)
      w.pod(std::uint64_t(pair_graph.lattice_id[a]));
    w.end_record();
    w.begin_record("state");
    fields.serialize(w.data, true);
    w.end_record();
    w.finish();
    return std::move(w.data);
  }

  void
  Solver::resume(const std::string &path)
  {
    const unsigned int rank  = Utilities::MPI::this_mpi_process(comm);
    const unsigned int ranks = Utilities::MPI::n_mpi_processes(comm);
    if (prm.updates_reference())
      throw InputError(prm.reference_update_setting().first,
                       prm.reference_update_setting().second,
                       "0 (no reference update) with --resume (a checkpoint "
                       "does not hold the updated referential configuration: "
                       "not built; doc/forms.md)");

    // this rank's file of the checkpoint @p dir: checked, the State read
    // into fields, the rest into @p l
    // a checkpoint of another rank count, @p n_files rank files: this rank
    // reads the files rank, rank + ranks, ... (none if rank >= n_files),
    // checks each as load() does and keeps its particles (lattice ids and
    // State rows) in @p l; what is global it keeps from file 0 (rank 0),
    // resume() then sends it to every rank and each particle to its rank
    const auto load_other = [&](const std::string &dir,
                                const unsigned int n_files,
                                Loaded            &l) -> Verdict {
      l.other_ranks = true;
      l.n_written   = n_files;
      Verdict v;
      v.value             = dir;
      const auto mismatch = [&](const std::string &value,
                                const std::string &allowed) {
        v.kind  = Verdict::mismatch;
        v.value = value;
        v.what  = allowed;
        return v;
      };
      const auto damaged = [&](const std::string &reason,
                               const std::string &what = intact) {
        v.kind   = Verdict::damaged;
        v.what   = what;
        v.reason = reason;
        return v;
      };
      // this run's State fields and their bytes per particle (a rank
      // without particles learns them from the others; collective, so
      // before any return)
      std::vector<char> own;
      fields.serialize(own, true);
      std::vector<StateField> mine;
      AssertThrow(state_fields(own.data(), own.size(), mine),
                  ExcInternalError());
      std::vector<double> per_particle(mine.size(), 0.);
      for (std::size_t k = 0; k < mine.size(); ++k)
        if (pair_graph.n_owned > 0)
          per_particle[k] = double(mine[k].bytes / pair_graph.n_owned);
      Utilities::MPI::max(per_particle, comm, per_particle);
      std::vector<std::vector<char>> rows(mine.size());
      l.probes.assign(probes.checkpoint_values().size(), 0.);

      if (prm.method == "fv")
        return mismatch(dir,
                        "a run on the rank count that wrote it (" +
                          std::to_string(n_files) + " rank files; this run " +
                          "has " + std::to_string(ranks) +
                          " ranks): with C - Discretisation/Method = fv a "
                          "checkpoint resumes on its own rank count only");
      for (unsigned int f = rank; f < n_files; f += ranks)
        {
          const std::string file = rank_file(dir, f);
          v.value                = file;
          v.file = std::filesystem::path(file).filename().string();
          std::vector<char>   data;
          std::vector<Record> records;
          std::string         reason;
          switch (read_verified(file, data, records, reason))
            {
              case FileProblem::unreadable:
                return damaged("the file cannot be read: " + reason);
              case FileProblem::damaged:
                return damaged(reason);
              case FileProblem::other_format:
                return mismatch(dir,
                                "a checkpoint of format " +
                                  std::to_string(format_version) + " (" +
                                  reason + ")");
              case FileProblem::none:
                break;
            }
          try
            {
              const Optional optional = ordered_records(records);
              const auto     reader   = [&](const std::size_t i) {
                return Reader(data,
                              records[i].begin,
                              records[i].end,
                              records[i].name);
              };
              Reader     h = reader(0);
              const auto n = h.pod<std::uint64_t>();
              if (n > n_files)
                return damaged(
                  "it was written by " + std::to_string(n) + " ranks, and " +
                    std::filesystem::path(rank_file(dir, n_files))
                      .filename()
                      .string() +
                    " is missing",
                  "a checkpoint directory with the files of all the ranks "
                  "that wrote it");
              if (n < n_files)
                throw Malformed{"it was written by " + std::to_string(n) +
                                " ranks, the directory holds " +
                                std::to_string(n_files) + " rank files"};
              if (const auto r = h.pod<std::uint64_t>(); r != f)
                throw Malformed{"it holds the part of rank " +
                                std::to_string(r)};
              const auto n_global = h.pod<std::uint64_t>();
              const auto n_owned  = h.pod<std::uint64_t>();
              h.done();
              if (n_global != pair_graph.n_global)
                return mismatch(dir,
                                "a checkpoint of this discretisation (" +
                                  std::to_string(pair_graph.n_global) +
                                  " particles; it has " +
                                  std::to_string(n_global) + ")");
              if (!optional.has_ids)
                return mismatch(
                  dir,
                  "a run on the rank count that wrote it (" +
                    std::to_string(n) + " ranks; this run has " +
                    std::to_string(ranks) +
                    "), or a checkpoint that records its particles' "
                    "lattice ids (record 'ids'; this one, of an older "
                    "alesph, has none)");
              {
                Reader id(data, optional.ids_begin, optional.ids_end, "ids");
                if (id.pod<std::uint64_t>() != n_owned)
                  throw Malformed{"record 'ids' does not hold " +
                                  std::to_string(n_owned) + " ids"};
                for (std::uint64_t a = 0; a < n_owned; ++a)
                  {
                    const auto i = id.pod<std::uint64_t>();
                    if (i >= the_scene.lattice.size())
                      throw Malformed{"record 'ids' holds the id " +
                                      std::to_string(i) + ", beyond the " +
                                      std::to_string(the_scene.lattice.size()) +
                                      " lattice points"};
                    l.ids.push_back(i);
                  }
                id.done();
              }
              Reader            p      = reader(1);
              const std::string stored = p.text();
              p.done();
              if (const std::string what =
                    parameter_difference(stored, physics_parameters(prm));
                  !what.empty())
                return mismatch(dir,
                                "a checkpoint written with the same physics "
                                "parameters (" +
                                  what + ")");
              const auto numbers = [&](const std::size_t i,
                                       const std::size_t size) {
                Reader r = reader(i);
                auto   x = r.numbers();
                r.done();
                if (x.size() != size)
                  throw Malformed{"record '" + records[i].name + "' holds " +
                                  std::to_string(x.size()) + " numbers, not " +
                                  std::to_string(size)};
                return x;
              };
              const auto counters = numbers(2, 14);
              const auto budget_v =
                numbers(3, budget.checkpoint_values().size());
              const auto probes_v = numbers(4, l.probes.size());
              l.limited += counters[13];
              for (std::size_t i = 0; i < probes_v.size(); ++i)
                l.probes[i] += probes_v[i];
              Reader            pv = reader(5);
              const std::size_t np = pv.pod<std::uint64_t>();
              if (np > (records[5].end - records[5].begin) / 16)
                throw Malformed{"record 'pvd' ends early"};
              std::vector<std::pair<double, std::string>> pvd(np);
              for (auto &[time, name] : pvd)
                {
                  time = pv.pod<double>();
                  name = pv.text();
                }
              pv.done();
              if (f == 0)
                {
                  l.counters = counters;
                  l.budget   = budget_v;
                  l.pvd      = pvd;
                  if (optional.has_partition)
                    {
                      Reader     pr(data,
                                optional.partition_begin,
                                optional.partition_end,
                                "partition");
                      const auto m = pr.pod<std::uint64_t>();
                      if (m !=
                          optional.partition_end - optional.partition_begin - 8)
                        throw Malformed{"record 'partition' ends early"};
                      l.partition.assign(data.begin() +
                                           optional.partition_begin + 8,
                                         data.begin() + optional.partition_end);
                    }
                }
              // the State: the fields this run's State has, each particle's
              // rows appended
              std::vector<StateField> theirs;
              if (!state_fields(data.data() + records[6].begin,
                                records[6].end - records[6].begin,
                                theirs))
                throw Malformed{"record 'state' does not hold State fields"};
              for (std::size_t k = 0; k < std::max(mine.size(), theirs.size());
                   ++k)
                {
                  const std::uint64_t want =
                    std::uint64_t(per_particle[std::min(k, mine.size() - 1)]) *
                    n_owned;
                  if (k >= mine.size() || k >= theirs.size() ||
                      theirs[k].name != mine[k].name || theirs[k].bytes != want)
                    return mismatch(
                      dir,
                      "a checkpoint of this formulation (its State holds " +
                        (k < theirs.size() ?
                           "field '" + theirs[k].name + "' (" +
                             std::to_string(theirs[k].bytes) + " bytes)" :
                           std::string("no more fields")) +
                        " where " +
                        (k < mine.size() ?
                           "'" + mine[k].name + "' (" + std::to_string(want) +
                             " bytes) was expected)" :
                           std::string("none was expected)")));
                  const char *at =
                    data.data() + records[6].begin + theirs[k].at;
                  rows[k].insert(rows[k].end(), at, at + theirs[k].bytes);
                }
            }
          catch (const Malformed &e)
            {
              return mismatch(file,
                              "a checkpoint file as this alesph writes it (" +
                                e.reason + ")");
            }
        }
      // the rows of the files read, as State::serialize() lays them out
      for (std::size_t k = 0; k < mine.size(); ++k)
        {
          const std::uint64_t n = mine[k].name.size(), b = rows[k].size();
          const char         *c = reinterpret_cast<const char *>(&n);
          l.state.insert(l.state.end(), c, c + 8);
          l.state.insert(l.state.end(),
                         mine[k].name.begin(),
                         mine[k].name.end());
          c = reinterpret_cast<const char *>(&b);
          l.state.insert(l.state.end(), c, c + 8);
          l.state.insert(l.state.end(), rows[k].begin(), rows[k].end());
        }
      v.kind = Verdict::good;
      return v;
    };

    const auto load = [&](const std::string &dir, Loaded &l) -> Verdict {
      l = Loaded();
      if (const unsigned int n_files = count_rank_files(dir);
          n_files > 0 && n_files != ranks)
        return load_other(dir, n_files, l);
      const std::string file = rank_file(dir, rank);
      Verdict           v;
      v.value            = file;
      v.file             = std::filesystem::path(file).filename().string();
      const auto damaged = [&](const std::string &reason,
                               const std::string &what = intact) {
        v.kind   = Verdict::damaged;
        v.what   = what;
        v.reason = reason;
        return v;
      };
      const auto mismatch = [&](const std::string &value,
                                const std::string &allowed) {
        v.kind  = Verdict::mismatch;
        v.value = value;
        v.what  = allowed;
        return v;
      };

      std::vector<char>   data;
      std::vector<Record> records;
      std::string         reason;
      switch (read_verified(file, data, records, reason))
        {
          case FileProblem::unreadable:
            return damaged(
              "the file cannot be read: " + reason,
              "a checkpoint directory written by this many ranks (" +
                std::to_string(ranks) + ")");
          case FileProblem::damaged:
            return damaged(reason);
          case FileProblem::other_format:
            return mismatch(dir,
                            "a checkpoint of format " +
                              std::to_string(format_version) + " (" + reason +
                              ")");
          case FileProblem::none:
            break;
        }
      try
        {
          // (a multirate run's "partition" record and the "ids", ours,
          // before the state)
          const Optional optional = ordered_records(records);
          const auto     reader   = [&](const std::size_t i) {
            return Reader(data,
                          records[i].begin,
                          records[i].end,
                          records[i].name);
          };

          Reader h = reader(0);
          // (as many rank files as ranks: a header of another rank count
          // is a directory that lacks files, or holds foreign ones)
          if (const auto n = h.pod<std::uint64_t>(); n > ranks)
            return damaged(
              "it was written by " + std::to_string(n) + " ranks, and " +
                std::filesystem::path(rank_file(dir, ranks))
                  .filename()
                  .string() +
                " is missing",
              "a checkpoint directory with the files of all the ranks "
              "that wrote it");
          else if (n != ranks)
            throw Malformed{"it was written by " + std::to_string(n) +
                            " ranks, the directory holds " +
                            std::to_string(ranks) + " rank files"};
          if (const auto r = h.pod<std::uint64_t>(); r != rank)
            throw Malformed{"it holds the part of rank " + std::to_string(r)};
          const auto n_global = h.pod<std::uint64_t>();
          const auto n_owned  = h.pod<std::uint64_t>();
          h.done();
          std::vector<unsigned char> levels;
          if (optional.has_partition)
            {
              Reader     pr(data,
                        optional.partition_begin,
                        optional.partition_end,
                        "partition");
              const auto n = pr.pod<std::uint64_t>();
              if (n != optional.partition_end - optional.partition_begin - 8)
                throw Malformed{"record 'partition' ends early"};
              levels.assign(data.begin() + optional.partition_begin + 8,
                            data.begin() + optional.partition_end);
            }
          if (n_global == pair_graph.n_global && levels != partition_levels &&
              multirate_on && prm.multirate_partition == "levels" &&
              (levels.empty() || levels.size() == n_global))
            {
              // written on another partition: to be resumed on that one
              l.partition = levels;
              v.kind      = Verdict::repartition;
              return v;
            }
          if (n_global != pair_graph.n_global || n_owned != pair_graph.n_owned)
            return mismatch(dir,
                            "a checkpoint of this discretisation (" +
                              std::to_string(pair_graph.n_global) +
                              " particles; it has " + std::to_string(n_global) +
                              ")");

          Reader            p      = reader(1);
          const std::string stored = p.text();
          p.done();
          if (const std::string what =
                parameter_difference(stored, physics_parameters(prm));
              !what.empty())
            return mismatch(dir,
                            "a checkpoint written with the same physics "
                            "parameters (" +
                              what + ")");

          const auto numbers = [&](const std::size_t    i,
                                   std::vector<double> &x,
                                   const std::size_t    size) {
            Reader r = reader(i);
            x        = r.numbers();
            r.done();
            if (x.size() != size)
              throw Malformed{"record '" + records[i].name + "' holds " +
                              std::to_string(x.size()) + " numbers, not " +
                              std::to_string(size)};
          };
          numbers(2, l.counters, 14);
          numbers(3, l.budget, budget.checkpoint_values().size());
          numbers(4, l.probes, probes.checkpoint_values().size());
          Reader            pv = reader(5);
          const std::size_t n  = pv.pod<std::uint64_t>();
          // (each entry has at least its time and its name's size)
          if (n > (records[5].end - records[5].begin) / 16)
            throw Malformed{"record 'pvd' ends early"};
          l.pvd.resize(n);
          for (auto &[time, name] : l.pvd)
            {
              time = pv.pod<double>();
              name = pv.text();
            }
          pv.done();

          // the State, last in the file: read up to its record's end, its
          // fields (names and sizes, in order) those this run's State has
          data.resize(records[6].end);
          try
            {
              if (fields.deserialize(data, records[6].begin, true) !=
                  data.size())
                throw std::runtime_error("it holds more fields than this "
                                         "run's State");
            }
          catch (const std::runtime_error &e)
            {
              return mismatch(dir,
                              "a checkpoint of this formulation (" +
                                std::string(e.what()) + ")");
            }
        }
      catch (const Malformed &e)
        {
          return mismatch(file,
                          "a checkpoint file as this alesph writes it (" +
                            e.reason + ")");
        }
      return v;
    };

    std::vector<std::string> candidates;
    if (path.empty())
      {
        const auto all = list_checkpoints(prm.output_directory);
        if (all.empty())
          throw InputError("--resume",
                           prm.output_directory,
                           "an output directory (G - Output/Directory) that "
                           "holds a checkpoint_* directory");
        for (auto c = all.rbegin(); c != all.rend(); ++c)
          candidates.push_back(c->string());
      }
    else
      candidates.push_back(path);

    // newest first: a damaged one is skipped when no directory was named
    Loaded                   loaded;
    std::string              dir;
    std::vector<std::string> skipped;
    Verdict                  newest;
    for (std::size_t i = 0; i < candidates.size(); ++i)
      {
        const Verdict v = agree(load(candidates[i], loaded), comm);
        if (v.kind == Verdict::good && loaded.other_ranks)
          {
            // written on another rank count: what is global from rank 0
            // (file 0), the counts of shortened remaps summed onto rank 0,
            // each probe's twist to its particle's rank
            loaded.counters = Utilities::MPI::broadcast(comm, loaded.counters);
            loaded.budget   = Utilities::MPI::broadcast(comm, loaded.budget);
            loaded.pvd      = Utilities::MPI::broadcast(comm, loaded.pvd);
            loaded.partition =
              Utilities::MPI::broadcast(comm, loaded.partition);
            const double limited = Utilities::MPI::sum(loaded.limited, comm);
            loaded.counters[13]  = rank == 0 ? limited : 0.;
            Utilities::MPI::sum(loaded.probes, comm, loaded.probes);
            const unsigned int nq = the_scene.probes.size();
            for (unsigned int q = 0; q < nq; ++q)
              if (!probes.owns(q))
                {
                  loaded.probes[q] = 0.;
                  for (unsigned int k = 0; k < 3; ++k)
                    loaded.probes[nq + 3 * q + k] = 0.;
                }
            // (Multirate partition = levels: the partition made anew, for
            // this rank count, from the checkpoint's levels, then read
            // again on it; on 1 rank there is none to make)
            if (ranks > 1 && multirate_on &&
                prm.multirate_partition == "levels" &&
                loaded.partition != partition_levels &&
                loaded.partition.size() == the_scene.lattice.size())
              {
                pending_partition = loaded.partition;
                pending_directory = candidates[i];
                for (const auto &line : skipped)
                  pout << line << std::endl;
                return;
              }
            // each particle's rows to the rank that owns it now
            const std::vector<global_dof_index> ids(
              pair_graph.lattice_id.begin(),
              pair_graph.lattice_id.begin() + pair_graph.n_owned);
            const std::vector<char> state =
              redistribute_state(loaded.state.data(),
                                 loaded.state.size(),
                                 loaded.ids,
                                 ids,
                                 the_scene.lattice.size(),
                                 comm);
            AssertThrow(fields.deserialize(state, 0, true) == state.size(),
                        ExcInternalError());
            pout << "alesph: checkpoint " << candidates[i] << " was written on "
                 << loaded.n_written
                 << (loaded.n_written == 1 ? " rank" : " ranks") << ": its "
                 << pair_graph.n_global << " particles read by lattice id onto "
                 << ranks << (ranks == 1 ? " rank" : " ranks") << std::endl;
          }
        if (v.kind == Verdict::good)
          {
            dir = candidates[i];
            break;
          }
        if (v.kind == Verdict::repartition)
          {
            // (every rank reads the same levels: they are global)
            pending_partition = loaded.partition;
            pending_directory = candidates[i];
            for (const auto &line : skipped)
              pout << line << std::endl;
            return;
          }
        if (v.kind == Verdict::mismatch)
          throw InputError("--resume", v.value, v.allowed());
        if (i == 0)
          newest = v;
        if (i + 1 == candidates.size())
          {
            if (candidates.size() == 2)
              newest.reason += "; the older one is damaged too";
            else if (candidates.size() > 2)
              newest.reason += "; the " +
                               std::to_string(candidates.size() - 1) +
                               " older ones are damaged too";
            throw InputError("--resume", newest.value, newest.allowed());
          }
        skipped.push_back("alesph: checkpoint " + candidates[i] +
                          " is damaged (" + v.file + ": " + v.reason +
                          "); resuming from the previous one, " +
                          candidates[i + 1]);
      }

    const std::vector<double> &s    = loaded.counters;
    const double               t_c  = s[0];
    const unsigned int         step = static_cast<unsigned int>(s[1]);
    const auto given = [&](const std::string &p, const std::string &fallback) {
      const auto it = prm.values.find(p);
      return it == prm.values.end() ? fallback : it->second;
    };
    if (prm.end_time <=
        t_c + 1e-12 * std::max(std::abs(prm.end_time), std::abs(t_c)))
      throw InputError("D - Time/End time",
                       given("D - Time/End time", number(prm.end_time)),
                       "an end time after the checkpoint's t = " + number(t_c) +
                         " s (" + dir + ")");
    if (prm.max_steps != 0 && prm.max_steps <= step)
      throw InputError("D - Time/Maximum steps",
                       given("D - Time/Maximum steps",
                             std::to_string(prm.max_steps)),
                       "a step limit above the checkpoint's step " +
                         std::to_string(step) + " (or 0) (" + dir + ")");

    // monitors.csv: this run's header, cut back to the checkpoint's step
    // (rank 0 checks and writes it, all ranks agree on the outcome)
    {
      const std::string  monitors_file = prm.output_directory + "/monitors.csv";
      Verdict            v;
      MonitorWriter::Cut cut;
      std::string        output_error;
      if (rank == 0)
        {
          const std::string header = monitor_header(); // run()'s columns
          try
            {
              cut = MonitorWriter::cut_back(monitors_file, header, step);
            }
          catch (const InputError &e)
            {
              v.kind  = Verdict::mismatch;
              v.value = e.value;
              // (InputError's text ends with what is allowed)
              const std::string head = "Invalid input: parameter '" +
                                       e.parameter + "' has value '" + e.value +
                                       "'; allowed: ";
              v.what = std::string(e.what()).substr(head.size());
            }
          catch (const OutputError &e)
            {
              output_error = e.what();
            }
        }
      throw_output_error_on_all_ranks(output_error, comm);
      if (const Verdict a = agree(v, comm); a.kind != Verdict::good)
        throw InputError("--resume", a.value, a.allowed());
      for (const auto &line : skipped)
        pout << line << std::endl;
      if (cut.after > 0 || cut.torn > 0)
        pout << "alesph: monitors.csv cut back to step " << step << " ("
             << cut.after << (cut.after == 1 ? " row" : " rows")
             << " after the checkpoint dropped"
             << (cut.torn == 0 ? std::string() :
                 cut.torn == 1 ? std::string(", one torn row dropped") :
                                 ", " + std::to_string(cut.torn) +
                                   " torn rows dropped")
             << ")" << std::endl;
      // rows that were lost before the resume (a file cut short) cannot
      // be written again: say so
      if (const unsigned int expected = step - step % prm.monitor_interval;
          cut.last_step < expected)
        pout << "alesph: monitors.csv has no rows after step " << cut.last_step
             << " up to the checkpoint's step " << step
             << " (lost before this resume)" << std::endl;
    }

    t                = s[0];
    step_number      = step;
    dt_last          = s[2];
    dt_first         = s[3];
    plastic_stage_dt = s[4];
    output_number    = static_cast<unsigned int>(s[5]);
    last_output_time = s[6];
    for (unsigned int i = 0; i < 3; ++i)
      {
        initial_linear_momentum[i]  = s[7 + i];
        initial_angular_momentum[i] = s[10 + i];
      }
    // this rank's count of shortened plastic remaps (74)
    convection.set_n_limited(static_cast<unsigned long>(s[13]));
    budget.restore_checkpoint_values(loaded.budget);
    probes.restore_checkpoint_values(loaded.probes);
    pvd_records = loaded.pvd;
    resumed     = true;
    pout << "alesph: resumed from " << dir << " at t = " << t << " s, step "
         << step_number << std::endl;
  }

  // Multirate on several ranks (ours, doc/multirate.md, "The partition"):
  // the state moved to a partition made with the current levels.

  namespace
  {
    /**
     * The State's fields as State::serialize() wrote them for @p old_ids
     * (this rank's owned lattice ids, in order), rearranged for @p new_ids
     * (this rank's owned lattice ids in the new partition): each node's
     * rows sent to its new rank. Collective.
     */
    std::vector<char>
    redistribute_state(const char                          *data,
                       const std::size_t                    size,
                       const std::vector<global_dof_index> &old_ids,
                       const std::vector<global_dof_index> &new_ids,
                       const std::size_t                    n_lattice,
                       const MPI_Comm                       comm)
    {
      const unsigned int ranks = Utilities::MPI::n_mpi_processes(comm);
      const unsigned int rank  = Utilities::MPI::this_mpi_process(comm);
      // the fields: name, bytes, where
      struct Field
      {
        std::string   name;
        std::uint64_t bytes, at, per_node;
      };
      std::vector<Field> f;
      for (std::size_t pos = 0; pos < size;)
        {
          std::uint64_t n = 0, b = 0;
          std::memcpy(&n, data + pos, 8);
          Field x;
          x.name.assign(data + pos + 8, n);
          std::memcpy(&b, data + pos + 8 + n, 8);
          x.bytes = b;
          x.at    = pos + 16 + n;
          AssertThrow(old_ids.empty() || b % old_ids.size() == 0,
                      ExcInternalError());
          x.per_node = old_ids.empty() ? 0 : b / old_ids.size();
          f.push_back(x);
          pos = x.at + b;
        }
      // (a rank without particles learns the row sizes from the others)
      for (auto &x : f)
        x.per_node = Utilities::MPI::max(x.per_node, comm);
      std::uint64_t row = 8;
      for (const auto &x : f)
        row += x.per_node;
      // the new owner of every lattice point
      std::vector<int> owner(n_lattice, -1);
      for (const auto i : new_ids)
        owner[i] = int(rank);
      MPI_Allreduce(
        MPI_IN_PLACE, owner.data(), int(n_lattice), MPI_INT, MPI_MAX, comm);
      std::vector<std::vector<char>> out(ranks);
      for (std::size_t a = 0; a < old_ids.size(); ++a)
        {
          AssertThrow(owner[old_ids[a]] >= 0, ExcInternalError());
          auto               &o  = out[owner[old_ids[a]]];
          const std::uint64_t id = old_ids[a];
          const char         *c  = reinterpret_cast<const char *>(&id);
          o.insert(o.end(), c, c + 8);
          for (const auto &x : f)
            o.insert(o.end(),
                     data + x.at + a * x.per_node,
                     data + x.at + (a + 1) * x.per_node);
        }
      std::vector<int> send(ranks), recv(ranks), sdispl(ranks + 1, 0),
        rdispl(ranks + 1, 0);
      std::vector<char> sendbuf;
      for (unsigned int r = 0; r < ranks; ++r)
        {
          AssertThrow(out[r].size() < (std::size_t(1) << 31),
                      ExcMessage("a repartition moves more than 2 GB"));
          send[r] = int(out[r].size());
          sendbuf.insert(sendbuf.end(), out[r].begin(), out[r].end());
          sdispl[r + 1] = sdispl[r] + send[r];
        }
      MPI_Alltoall(send.data(), 1, MPI_INT, recv.data(), 1, MPI_INT, comm);
      for (unsigned int r = 0; r < ranks; ++r)
        rdispl[r + 1] = rdispl[r] + recv[r];
      std::vector<char> recvbuf(rdispl[ranks]);
      MPI_Alltoallv(sendbuf.data(),
                    send.data(),
                    sdispl.data(),
                    MPI_CHAR,
                    recvbuf.data(),
                    recv.data(),
                    rdispl.data(),
                    MPI_CHAR,
                    comm);
      // this rank's new rows, in its new local order
      std::vector<std::pair<global_dof_index, unsigned int>> order;
      for (unsigned int a = 0; a < new_ids.size(); ++a)
        order.emplace_back(new_ids[a], a);
      std::sort(order.begin(), order.end());
      const std::size_t n_new = new_ids.size();
      AssertThrow(recvbuf.size() == n_new * row, ExcInternalError());
      std::vector<std::vector<char>> rows(f.size());
      for (std::size_t k = 0; k < f.size(); ++k)
        rows[k].resize(n_new * f[k].per_node);
      for (std::size_t pos = 0; pos < recvbuf.size(); pos += row)
        {
          std::uint64_t id = 0;
          std::memcpy(&id, recvbuf.data() + pos, 8);
          const auto it =
            std::lower_bound(order.begin(),
                             order.end(),
                             std::make_pair(global_dof_index(id), 0u));
          AssertThrow(it != order.end() && it->first == id, ExcInternalError());
          std::size_t at = pos + 8;
          for (std::size_t k = 0; k < f.size(); ++k)
            {
              std::memcpy(rows[k].data() + it->second * f[k].per_node,
                          recvbuf.data() + at,
                          f[k].per_node);
              at += f[k].per_node;
            }
        }
      std::vector<char> result;
      const auto        append = [&](const void *p, const std::size_t n) {
        const char *c = static_cast<const char *>(p);
        result.insert(result.end(), c, c + n);
      };
      for (std::size_t k = 0; k < f.size(); ++k)
        {
          const std::uint64_t n = f[k].name.size(), b = rows[k].size();
          append(&n, 8);
          append(f[k].name.data(), n);
          append(&b, 8);
          append(rows[k].data(), b);
        }
      return result;
    }
  } // namespace

  bool
  Solver::repartition_due()
  {
    const unsigned int ranks = Utilities::MPI::n_mpi_processes(comm);
    if (!multirate_on || prm.multirate_partition != "levels" || ranks == 1 ||
        prm.method == "fv" || step_number % 16 != 0 ||
        the_scene.lattice.size() != pair_graph.n_global)
      return false;
    // the levels of the last macro step, per lattice point
    const unsigned int         n = pair_graph.n_owned;
    std::vector<unsigned char> levels(the_scene.lattice.size(), 0);
    const bool                 levelled = multirate.level.size() >= n;
    for (unsigned int a = 0; a < n; ++a)
      levels[pair_graph.lattice_id[a]] = levelled ? multirate.level[a] : 0;
    MPI_Allreduce(MPI_IN_PLACE,
                  levels.data(),
                  int(levels.size()),
                  MPI_UNSIGNED_CHAR,
                  MPI_MAX,
                  comm);
    // the critical path of this partition: sum_l 2^l max_r n_{l,r}
    std::vector<double> count(16, 0.);
    for (unsigned int a = 0; a < n; ++a)
      count[levels[pair_graph.lattice_id[a]]] += 1.;
    Utilities::MPI::max(count, comm, count);
    double now = 0.;
    for (unsigned int l = 0; l < count.size(); ++l)
      now += std::ldexp(count[l], int(l));
    const double next =
      sph_partition_cost(the_scene.lattice, graph_parameters, ranks, levels);
    if (!(next < 0.9 * now))
      return false;
    pout << "alesph: multirate: repartition at step " << step_number
         << " (t = " << t << " s): critical path sum_l 2^l max_r n_l,r " << now
         << " -> " << next << " particle steps per macro step" << std::endl;
    pending_partition = std::move(levels);
    return true;
  }

  Solver::Snapshot
  Solver::snapshot()
  {
    Snapshot s;
    s.data = checkpoint_bytes();
    s.lattice_ids.assign(pair_graph.lattice_id.begin(),
                         pair_graph.lattice_id.begin() + pair_graph.n_owned);
    s.particle_stages = mr.particle_stages;
    s.extrapolated    = mr.extrapolated;
    s.critical_path   = mr.critical_path;
    s.all_ranks_path  = mr.all_ranks_path;
    s.wall            = wall_before;
    s.smallest_ratio  = smallest_ratio;
    s.n_repartitions  = repartitions;
    return s;
  }

  void
  Solver::restore(const Snapshot &s)
  {
    std::vector<Record> records;
    bool                other_format = false;
    AssertThrow(verify(s.data, records, other_format).empty(),
                ExcInternalError());
    take_optional_records(records); // (the partition, the ids)
    AssertThrow(records.size() == record_names().size(), ExcInternalError());
    const auto numbers = [&](const std::size_t i) {
      Reader r(s.data, records[i].begin, records[i].end, records[i].name);
      return r.numbers();
    };
    const std::vector<double> c = numbers(2);
    budget.restore_checkpoint_values(numbers(3));
    {
      // a probe's twist is kept by its particle's rank: to its new one
      std::vector<double> p = numbers(4);
      Utilities::MPI::sum(p, comm, p);
      const unsigned int nq = the_scene.probes.size();
      for (unsigned int q = 0; q < nq; ++q)
        if (!probes.owns(q))
          {
            p[q] = 0.;
            for (unsigned int i = 0; i < 3; ++i)
              p[nq + 3 * q + i] = 0.;
          }
      probes.restore_checkpoint_values(p);
    }
    {
      Reader pv(s.data, records[5].begin, records[5].end, records[5].name);
      pvd_records.resize(pv.pod<std::uint64_t>());
      for (auto &[time, name] : pvd_records)
        {
          time = pv.pod<double>();
          name = pv.text();
        }
    }
    std::vector<global_dof_index> ids(pair_graph.lattice_id.begin(),
                                      pair_graph.lattice_id.begin() +
                                        pair_graph.n_owned);
    const std::vector<char>       state =
      redistribute_state(s.data.data() + records[6].begin,
                         records[6].end - records[6].begin,
                         s.lattice_ids,
                         ids,
                         pair_graph.n_global,
                         comm);
    AssertThrow(fields.deserialize(state, 0, true) == state.size(),
                ExcInternalError());
    t                = c[0];
    step_number      = static_cast<unsigned int>(c[1]);
    dt_last          = c[2];
    dt_first         = c[3];
    plastic_stage_dt = c[4];
    output_number    = static_cast<unsigned int>(c[5]);
    last_output_time = c[6];
    for (unsigned int i = 0; i < 3; ++i)
      {
        initial_linear_momentum[i]  = c[7 + i];
        initial_angular_momentum[i] = c[10 + i];
      }
    convection.set_n_limited(static_cast<unsigned long>(c[13]));
    mr.particle_stages = s.particle_stages;
    mr.extrapolated    = s.extrapolated;
    mr.critical_path   = s.critical_path;
    mr.all_ranks_path  = s.all_ranks_path;
    smallest_ratio     = s.smallest_ratio;
    repartitions       = s.n_repartitions + 1;
    wall_before        = s.wall;
    resumed            = true;
  }

  std::unique_ptr<Solver>
  continue_repartitioned(Solver              &solver,
                         const RunParameters &parameters,
                         MPI_Comm             comm,
                         std::ostream        &log)
  {
    const Solver::Snapshot s = solver.snapshot();
    auto next                = std::make_unique<Solver>(parameters, comm, log);
    next->set_partition_levels(solver.next_partition());
    next->allow_repartition(true);
    next->setup();
    next->restore(s);
    return next;
  }
} // namespace alesph
