#pragma once

// The Taylor bar of §11.5 with the copper of Table 5 (Hencky von Mises,
// linear hardening), as prm/taylor_bar.prm sets it, for the tests.

#include <alesph/io/parameters.h>

namespace testing
{
  inline alesph::RunParameters
  taylor_bar_table5(const double end_time)
  {
    alesph::RunParameters prm;
    prm.scene             = "taylor_bar";
    prm.resolution        = "M1";
    prm.material          = "hencky_plasticity";
    prm.density           = 8930.;
    prm.young             = 117e9;
    prm.poisson           = 0.35;
    prm.yield_stress      = 0.4e9;
    prm.hardening_modulus = 0.1e9;
    prm.end_time          = end_time;
    prm.write_vtu         = false;
    return prm;
  }
} // namespace testing
