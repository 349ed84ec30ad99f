#pragma once

// The Taylor bar of §11.5 with the copper of Table 5 (Hencky von Mises,
// linear hardening), as prm/taylor_bar.prm sets it, for the tests.

#include <alesph/io/parameters.h>

#include "tests.h"

namespace testing
{
  /** The "Subsection/Name=value" settings of the Taylor bar M1 with Table
   * 5's copper (Hencky plasticity, linear hardening) to @p end_time,
   * without VTU output. */
  inline std::vector<std::string>
  taylor_bar_table5_sets(const double end_time)
  {
    return {"A - Scene/Scene=taylor_bar",
            "A - Scene/Resolution=M1",
            "B - Material/Model=hencky_plasticity",
            "B - Material/Density=8930",
            "B - Material/Young's modulus=117e9",
            "B - Material/Poisson's ratio=0.35",
            "B - Material/Yield stress=0.4e9",
            "B - Material/Hardening modulus=0.1e9",
            testing::assign("D - Time/End time", end_time),
            "G - Output/Write VTU=false"};
  }

  inline alesph::RunParameters
  taylor_bar_table5(const double                    end_time,
                    const std::vector<std::string> &more = {})
  {
    std::vector<std::string> sets = taylor_bar_table5_sets(end_time);
    sets.insert(sets.end(), more.begin(), more.end());
    return testing::parameters(sets);
  }
} // namespace testing
