#include <alesph/io/parameters.h>
#include <alesph/physics/material.h>

namespace alesph
{
  Material
  Material::from_parameters(const RunParameters &prm)
  {
    Material m;
    m.elastic =
      NeoHookean::from_young_poisson(prm.density, prm.young, prm.poisson);
    JohnsonCook jc;
    jc.tau_y0           = prm.yield_stress;
    jc.H                = prm.hardening_modulus;
    jc.N                = prm.hardening_exponent;
    jc.C                = prm.rate_coefficient;
    jc.rate0            = prm.reference_rate;
    jc.M                = prm.softening_exponent;
    jc.theta_transition = prm.transition_temperature;
    jc.theta_melting    = prm.melting_temperature;
    if (prm.is_thermal() && prm.is_plastic())
      m.model = ThermoPlasticity::from_parameters(prm.density,
                                                  prm.young,
                                                  prm.poisson,
                                                  jc,
                                                  prm.specific_heat,
                                                  prm.expansion,
                                                  prm.theta_R,
                                                  prm.conductivity,
                                                  prm.mg_q);
    else if (prm.is_thermal())
      m.model = MieGruneisen::from_parameters(prm.density,
                                              prm.young,
                                              prm.poisson,
                                              prm.specific_heat,
                                              prm.expansion,
                                              prm.theta_R,
                                              prm.conductivity,
                                              prm.mg_q);
    else if (prm.is_plastic())
      m.model = HenckyPlasticity::from_young_poisson(prm.density,
                                                     prm.young,
                                                     prm.poisson,
                                                     jc);
    else
      m.model = m.elastic;
    return m;
  }

  double
  Material::density() const
  {
    return elastic.rho;
  }

  double
  Material::shear_modulus() const
  {
    return elastic.mu;
  }

  double
  Material::conductivity() const
  {
    if (const auto *m = std::get_if<MieGruneisen>(&model))
      return m->conductivity;
    if (const auto *m = std::get_if<ThermoPlasticity>(&model))
      return m->thermal.conductivity;
    return 0.;
  }

  double
  Material::entropy(const double J, const double theta) const
  {
    if (const auto *m = std::get_if<MieGruneisen>(&model))
      return m->entropy(J, theta);
    if (const auto *m = std::get_if<ThermoPlasticity>(&model))
      return m->entropy(J, theta);
    return 0.;
  }

  ReferenceWaveSpeeds
  Material::reference_wave_speeds() const
  {
    ReferenceWaveSpeeds w;
    w.rho = elastic.rho;
    w.c_p = std::holds_alternative<MieGruneisen>(model) ?
              std::get<MieGruneisen>(model).pressure_wave_speed() :
            std::holds_alternative<ThermoPlasticity>(model) ?
              std::get<ThermoPlasticity>(model).pressure_wave_speed() :
              elastic.pressure_wave_speed();
    w.c_s = elastic.shear_wave_speed();
    return w;
  }
} // namespace alesph
