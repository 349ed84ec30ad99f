#include <alesph/discretisation/setup_profile.h>

#include <ctime>
#include <fstream>
#include <sstream>

namespace alesph
{
  void
  SetupProfile::start()
  {
    last     = std::chrono::steady_clock::now();
    last_cpu = process_cpu_seconds();
  }

  double
  SetupProfile::process_cpu_seconds()
  {
    timespec t{};
    if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t) != 0)
      return 0.;
    return t.tv_sec + 1e-9 * t.tv_nsec;
  }

  void
  SetupProfile::phase(const std::string &name)
  {
    const auto now = std::chrono::steady_clock::now();
    Phase      p;
    p.name           = name;
    p.seconds        = std::chrono::duration<double>(now - last).count();
    const double cpu = process_cpu_seconds();
    p.cpu_seconds    = cpu - last_cpu;
    p.resident       = memory::resident_bytes();
    p.peak_resident  = memory::peak_resident_bytes();
    phases.push_back(p);
    last     = std::chrono::steady_clock::now();
    last_cpu = process_cpu_seconds();
  }

  namespace memory
  {
    namespace
    {
      // the value in kB of a "Key:   N kB" line of /proc/self/status
      std::size_t
      status_entry(const std::string &key)
      {
        std::ifstream in("/proc/self/status");
        std::string   line;
        while (std::getline(in, line))
          if (line.compare(0, key.size(), key) == 0)
            {
              std::istringstream s(line.substr(key.size()));
              std::size_t        kb = 0;
              s >> kb;
              return kb * 1024;
            }
        return 0;
      }
    } // namespace

    std::size_t
    resident_bytes()
    {
      return status_entry("VmRSS:");
    }

    std::size_t
    peak_resident_bytes()
    {
      return status_entry("VmHWM:");
    }
  } // namespace memory
} // namespace alesph
