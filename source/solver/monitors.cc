#include <alesph/base/exceptions.h>
#include <alesph/io/atomic_file.h>
#include <alesph/solver/monitors.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <sys/types.h>
#include <unistd.h>

namespace alesph
{
  std::string
  MonitorWriter::header(const std::vector<std::string> &probe_names,
                        const bool                      with_errors,
                        const bool                      with_region_errors,
                        const std::vector<std::string> &extra_names,
                        const bool                      with_energy_balance)
  {
    std::string h = "time, step, dt, kinetic_energy, internal_energy, "
                    "total_energy, numerical_dissipation, linear_momentum_x, "
                    "linear_momentum_y, linear_momentum_z, angular_momentum_x, "
                    "angular_momentum_y, angular_momentum_z";
    for (const auto &n : probe_names)
      for (const auto &q : probe_quantities())
        h += ", probe_" + n + "_" + q;
    h += with_energy_balance ?
           ", accumulated_numerical_dissipation, ballistic_energy, "
           "external_work, plastic_dissipation, energy_balance" :
           ", accumulated_numerical_dissipation, ballistic_energy, "
           "plastic_dissipation";
    if (with_errors)
      h += ", l2_error_velocity, l2_error_stress, l2_error_temperature";
    if (with_region_errors)
      h += ", l2_region_error_velocity, l2_region_error_stress, "
           "l2_region_error_temperature";
    for (const auto &n : extra_names)
      h += ", " + n;
    return h;
  }

  void
  MonitorWriter::open(const std::string              &filename,
                      const std::vector<std::string> &probe_names,
                      const bool                      with_errors,
                      const bool                      with_region_errors,
                      const std::vector<std::string> &extra_names,
                      const bool                      with_energy_balance)
  {
    open(filename,
         header(probe_names,
                with_errors,
                with_region_errors,
                extra_names,
                with_energy_balance));
  }

  void
  MonitorWriter::open(const std::string &filename,
                      const std::string &header_line)
  {
    file = std::fopen(filename.c_str(), "w");
    if (!file)
      throw OutputError("cannot write output file '" + full_path(filename) +
                        "': " + std::strerror(errno));
    path = filename;
    std::fprintf(file, "%s\n", header_line.c_str());
    if (std::fflush(file) != 0 || std::ferror(file))
      throw OutputError("cannot write output file '" + full_path(filename) +
                        "': " + std::strerror(errno));
  }

  namespace
  {
    /** The comma-separated fields of @p line, without the blanks around
     * them. */
    std::vector<std::string>
    fields_of(const std::string &line)
    {
      std::vector<std::string> fields;
      std::size_t              begin = 0;
      while (true)
        {
          const std::size_t comma = line.find(',', begin);
          std::string       f =
            line.substr(begin,
                        comma == std::string::npos ? std::string::npos :
                                                     comma - begin);
          const auto first = f.find_first_not_of(" \t");
          const auto last  = f.find_last_not_of(" \t");
          fields.push_back(first == std::string::npos ?
                             std::string() :
                             f.substr(first, last - first + 1));
          if (comma == std::string::npos)
            return fields;
          begin = comma + 1;
        }
    }

    /** Whether @p f is a number, all of it. */
    bool
    is_number(const std::string &f)
    {
      if (f.empty())
        return false;
      char *end = nullptr;
      std::strtod(f.c_str(), &end);
      return end == f.c_str() + f.size();
    }

    /** What differs between the header @p found and @p expected. */
    std::string
    header_difference(const std::string &found, const std::string &expected)
    {
      const auto a = fields_of(found), b = fields_of(expected);
      for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        if (a[i] != b[i])
          return "its column " + std::to_string(i + 1) + " is '" + a[i] +
                 "', this run's is '" + b[i] + "'";
      return "it has " + std::to_string(a.size()) + " columns, this run " +
             std::to_string(b.size());
    }
  } // namespace

  MonitorWriter::Cut
  MonitorWriter::cut_back(const std::string &filename,
                          const std::string &expected_header,
                          const unsigned int step)
  {
    const std::string what = "the monitors.csv of the run that wrote the "
                             "checkpoint, with the header this run writes";
    std::ifstream     in(filename, std::ios::binary);
    if (!in)
      throw InputError("--resume",
                       filename,
                       what + (std::filesystem::exists(filename) ?
                                 " (it cannot be read)" :
                                 " (it is missing)"));
    std::ostringstream content;
    content << in.rdbuf();
    const std::string text = content.str();
    const auto        eol  = text.find('\n');
    if (eol == std::string::npos)
      throw InputError("--resume",
                       filename,
                       what + (text.empty() ? " (it is empty)" :
                                              " (its header line is torn)"));
    const std::string head = text.substr(0, eol);
    if (!expected_header.empty() && head != expected_header)
      throw InputError("--resume",
                       filename,
                       what + " (" + header_difference(head, expected_header) +
                         ")");

    const std::size_t columns = fields_of(head).size();
    std::string       kept    = head + "\n";
    Cut               cut;
    for (std::size_t begin = eol + 1; begin < text.size();)
      {
        const auto        end  = text.find('\n', begin);
        const std::string line = text.substr(
          begin, end == std::string::npos ? std::string::npos : end - begin);
        begin = end == std::string::npos ? text.size() : end + 1;

        const auto fields = fields_of(line);
        bool       complete =
          end != std::string::npos && fields.size() == columns && columns > 1;
        for (std::size_t i = 0; complete && i < fields.size(); ++i)
          complete = is_number(fields[i]);
        // the step is the second column, an unsigned integer
        char         *step_end = nullptr;
        unsigned long s        = 0;
        if (complete)
          {
            s        = std::strtoul(fields[1].c_str(), &step_end, 10);
            complete = fields[1][0] != '-' &&
                       step_end == fields[1].c_str() + fields[1].size();
          }
        if (!complete)
          ++cut.torn;
        else if (s > step)
          ++cut.after;
        else
          {
            kept += line + "\n";
            cut.last_step = s;
          }
      }
    if (cut.after > 0 || cut.torn > 0)
      write_file_atomically(filename, "0", [&](std::ostream &out) {
        out << kept;
      });
    return cut;
  }

  void
  MonitorWriter::resume(const std::string &filename, const unsigned int step)
  {
    cut_back(filename, "", step);
    file = std::fopen(filename.c_str(), "a");
    if (!file)
      throw OutputError("cannot write output file '" + full_path(filename) +
                        "': " + std::strerror(errno));
    path = filename;
  }

  void
  MonitorWriter::write(const Monitors &m)
  {
    if (!file)
      return;
    // the whole row first, then one write: a full disk leaves the file as
    // it was before the row (cut back to its length), never a torn row
    std::string row;
    char        number[64];
    const auto  add = [&](const char *format, const auto value) {
      std::snprintf(number, sizeof(number), format, value);
      row += number;
    };
    add("%.10e", m.time);
    add(", %u", m.step);
    add(", %.10e", m.dt);
    for (const double x : {m.kinetic_energy,
                           m.internal_energy,
                           m.total_energy,
                           m.numerical_dissipation,
                           m.linear_momentum[0],
                           m.linear_momentum[1],
                           m.linear_momentum[2],
                           m.angular_momentum[0],
                           m.angular_momentum[1],
                           m.angular_momentum[2]})
      add(", %.16e", x);
    for (const double p : m.probes)
      add(", %.16e", p);
    add(", %.16e", m.accumulated_numerical_dissipation);
    add(", %.16e", m.ballistic_energy);
    if (m.energy_tracked)
      add(", %.16e", m.external_work);
    add(", %.16e", m.plastic_dissipation);
    if (m.energy_tracked)
      add(", %.16e", m.energy_balance);
    for (const double e : m.errors)
      add(", %.16e", e);
    for (const double e : m.extra)
      add(", %.16e", e);
    row += "\n";

    std::fflush(file); // (nothing is buffered: rows bypass stdio)
    const int   fd     = ::fileno(file);
    const off_t before = ::lseek(fd, 0, SEEK_END);
    std::size_t done   = 0;
    int         error  = 0;
    while (done < row.size())
      {
        const ssize_t n = ::write(fd, row.data() + done, row.size() - done);
        if (n < 0 && errno == EINTR)
          continue;
        if (n <= 0)
          {
            error = n < 0 ? errno : ENOSPC;
            break;
          }
        done += n;
      }
    if (error != 0)
      {
        if (before >= 0)
          {
            const int ignored = ::ftruncate(fd, before);
            (void)ignored;
          }
        throw OutputError("cannot write output file '" + full_path(path) +
                          "': " + std::strerror(error));
      }
  }

  MonitorWriter::~MonitorWriter()
  {
    if (file)
      std::fclose(file);
  }
} // namespace alesph
