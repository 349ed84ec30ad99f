#include <alesph/io/atomic_file.h>
#include <alesph/solver/monitors.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace alesph
{
  void
  MonitorWriter::open(const std::string              &filename,
                      const std::vector<std::string> &probe_names,
                      const bool                      with_errors,
                      const bool                      with_region_errors,
                      const std::vector<std::string> &extra_names,
                      const bool                      with_energy_balance)
  {
    file = std::fopen(filename.c_str(), "w");
    if (!file)
      throw std::runtime_error("Cannot open " + filename + " for writing.");
    std::fprintf(file,
                 "time, step, dt, kinetic_energy, internal_energy, "
                 "total_energy, numerical_dissipation, linear_momentum_x, "
                 "linear_momentum_y, linear_momentum_z, angular_momentum_x, "
                 "angular_momentum_y, angular_momentum_z");
    for (const auto &n : probe_names)
      for (const auto &q : probe_quantities())
        std::fprintf(file, ", probe_%s_%s", n.c_str(), q.c_str());
    std::fprintf(file,
                 with_energy_balance ?
                   ", accumulated_numerical_dissipation, ballistic_energy, "
                   "external_work, plastic_dissipation, energy_balance" :
                   ", accumulated_numerical_dissipation, ballistic_energy, "
                   "plastic_dissipation");
    if (with_errors)
      std::fprintf(
        file, ", l2_error_velocity, l2_error_stress, l2_error_temperature");
    if (with_region_errors)
      std::fprintf(file,
                   ", l2_region_error_velocity, l2_region_error_stress, "
                   "l2_region_error_temperature");
    for (const auto &n : extra_names)
      std::fprintf(file, ", %s", n.c_str());
    std::fprintf(file, "\n");
    std::fflush(file);
  }

  void
  MonitorWriter::resume(const std::string &filename, const unsigned int step)
  {
    std::ifstream in(filename);
    if (!in)
      throw std::runtime_error("Cannot read " + filename +
                               " to continue it after a restart.");
    const std::string tmp = filename + ".tmp";
    {
      std::ofstream out(tmp);
      std::string   line;
      bool          header = true;
      while (std::getline(in, line))
        {
          if (!header)
            {
              // the step is the second column; a torn last row is dropped
              const auto c1 = line.find(',');
              const auto c2 = line.find(',', c1 + 1);
              if (c1 == std::string::npos || c2 == std::string::npos)
                continue;
              const unsigned long s =
                std::strtoul(line.c_str() + c1 + 1, nullptr, 10);
              if (s > step)
                break;
            }
          out << line << "\n";
          header = false;
        }
      if (!out)
        throw std::runtime_error("Cannot write " + tmp + ".");
    }
    std::filesystem::rename(tmp, filename);
    file = std::fopen(filename.c_str(), "a");
    if (!file)
      throw std::runtime_error("Cannot open " + filename + " for writing.");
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
      throw OutputError("cannot write output file 'monitors.csv': " +
                        std::string(std::strerror(errno)));
  }

  MonitorWriter::~MonitorWriter()
  {
    if (file)
      std::fclose(file);
  }
} // namespace alesph
