#pragma once

#include <alesph/physics/thermo_plasticity.h>

#include <vector>

namespace alesph
{
  /**
   * The thermo-plastic heating of Algorithm 1 step 11: what a step's return
   * mappings dissipated becomes heat. Solver::step() collects each
   * particle's dissipation per unit material volume over the step (the
   * last stage's return, and with ALE the return the remap (74) made
   * necessary) and hands it here once per step.
   */
  namespace plastic_heating
  {
    /**
     * Add the step's plastic dissipation @p heat[a] (per unit material
     * volume) of each owned particle a < @p n as the entropy source
     * J_Psi D_phys / theta of (47e): eta_chi += J_Psi
     * ThermoPlasticity::entropy_increment(heat, theta), the increment that
     * puts exactly that energy into the thermal part at fixed F and plastic
     * state (so the step conserves the total energy). @p J_psi is nullptr
     * in the total Lagrangian form (J_Psi = 1); @p theta(a) gives the
     * temperature before the heat, @p skip(a) is true for particles that
     * carry no material (dummies).
     */
    template <typename Temperature, typename Skip>
    void
    add_step_heat(const ThermoPlasticity &model,
                  const unsigned int      n,
                  const double           *heat,
                  const double           *J_psi,
                  const Temperature      &theta,
                  const Skip             &skip,
                  std::vector<double>    &entropy)
    {
      for (unsigned int a = 0; a < n; ++a)
        if (!skip(a) && heat[a] > 0.)
          entropy[a] += (J_psi ? J_psi[a] : 1.) *
                        model.entropy_increment(heat[a], theta(a));
    }
  } // namespace plastic_heating
} // namespace alesph
