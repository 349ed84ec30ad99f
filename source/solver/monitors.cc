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
    std::fprintf(file,
                 "%.10e, %u, %.10e, %.16e, %.16e, %.16e, %.16e, %.16e, %.16e, "
                 "%.16e, %.16e, %.16e, %.16e",
                 m.time,
                 m.step,
                 m.dt,
                 m.kinetic_energy,
                 m.internal_energy,
                 m.total_energy,
                 m.numerical_dissipation,
                 m.linear_momentum[0],
                 m.linear_momentum[1],
                 m.linear_momentum[2],
                 m.angular_momentum[0],
                 m.angular_momentum[1],
                 m.angular_momentum[2]);
    for (const double p : m.probes)
      std::fprintf(file, ", %.16e", p);
    if (m.energy_tracked)
      std::fprintf(file,
                   ", %.16e, %.16e, %.16e, %.16e, %.16e",
                   m.accumulated_numerical_dissipation,
                   m.ballistic_energy,
                   m.external_work,
                   m.plastic_dissipation,
                   m.energy_balance);
    else
      std::fprintf(file,
                   ", %.16e, %.16e, %.16e",
                   m.accumulated_numerical_dissipation,
                   m.ballistic_energy,
                   m.plastic_dissipation);
    for (const double e : m.errors)
      std::fprintf(file, ", %.16e", e);
    for (const double e : m.extra)
      std::fprintf(file, ", %.16e", e);
    std::fprintf(file, "\n");
    if (std::fflush(file) != 0 || std::ferror(file))
      throw OutputError("cannot write output file '" + full_path(path) +
                        "': " + std::string(std::strerror(errno)));
  }

  MonitorWriter::~MonitorWriter()
  {
    if (file)
      std::fclose(file);
  }
} // namespace alesph
