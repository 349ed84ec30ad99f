#pragma once

#include <alesph/physics/hencky_plasticity.h>
#include <alesph/physics/mie_gruneisen.h>
#include <alesph/physics/neo_hookean.h>
#include <alesph/physics/thermo_plasticity.h>

#include <string>
#include <variant>

namespace alesph
{
  struct RunParameters;

  /**
   * What every constitutive model gives the solver at a material point
   * (one interface for neo-Hookean (85), Mie-Gruneisen (81)-(84) and Hencky
   * von Mises plasticity (§5)): the stress P and J = det F, the temperature
   * (thermal models) and the dissipation per unit material volume of the
   * step (plastic models).
   */
  struct MaterialResponse
  {
    double J           = 1;
    double theta       = 0;
    double dissipation = 0;
  };

  /** Density and the small-strain wave speeds of a model at its reference
   * state: they scale the CFL bound (70) and the upwinding (66). */
  struct ReferenceWaveSpeeds
  {
    double rho = 0;
    double c_p = 0;
    double c_s = 0;
  };

  /**
   * The run's constitutive model behind one interface. The model is held
   * in a std::variant and the solver dispatches on it once per loop
   * (visit()), never per particle or pair; each alternative provides
   * - response(F, eta_X, history, dt, P): P, J, theta, dissipation;
   * - stored_energy(F, eta_X, history): energy per unit material volume;
   * and the wave speeds and flags below.
   */
  class Material
  {
  public:
    using Model = std::
      variant<NeoHookean, MieGruneisen, HenckyPlasticity, ThermoPlasticity>;

    Material() = default;
    explicit Material(const Model &model)
        : model(model)
    {
    }

    /** The model named in `B - Material/Model`, with its parameters. */
    static Material
    from_parameters(const RunParameters &prm);

    /** Entropy, temperature and conduction are modelled (Mie-Gruneisen,
     * thermo-plasticity). */
    bool
    is_thermal() const
    {
      return std::holds_alternative<MieGruneisen>(model) ||
             std::holds_alternative<ThermoPlasticity>(model);
    }
    /** The model carries a plastic history per particle. */
    bool
    has_history() const
    {
      return std::holds_alternative<HenckyPlasticity>(model) ||
             std::holds_alternative<ThermoPlasticity>(model);
    }
    /** Thermal models: h of (16) [W/(m K)]; 0 otherwise. */
    double
    conductivity() const;
    /** Thermal models: the entropy per unit material volume at J and
     * temperature @p theta (inverse of (17)). */
    double
    entropy(const double J, const double theta) const;

    /** Referential density rho_X. */
    double
    density() const;
    /** The wave speeds of the CFL (70) and the upwinding (66): for the
     * thermal model the adiabatic pressure speed, and for every model the
     * shear speed of the neo-Hookean solid with the same E, nu (the speed
     * the upwinding has used since the foundation; doc/architecture.md). */
    ReferenceWaveSpeeds
    reference_wave_speeds() const;
    /** Shear modulus mu (the scale of stress errors). */
    double
    shear_modulus() const;

    /** Call @p f with the concrete model (one dispatch per loop). */
    template <typename Function>
    decltype(auto)
    visit(Function &&f) const
    {
      return std::visit(std::forward<Function>(f), model);
    }

    const Model &
    model_variant() const
    {
      return model;
    }

    template <typename M>
    const M &
    get() const
    {
      return std::get<M>(model);
    }

  private:
    Model model;
    /** The neo-Hookean solid with the same density, E and nu. */
    NeoHookean elastic;
  };

  /** @name Point-wise interface of each model (inline, for the loops) */
  /** @{ */
  inline MaterialResponse
  response(const NeoHookean &m,
           const double     *F,
           const double /*eta_X*/,
           const HenckyPlasticity::State * /*old*/,
           const double /*dt*/,
           const double /*theta_R*/,
           HenckyPlasticity::State * /*updated*/,
           double *P,
           const double /*rate_floor*/ = 0.)
  {
    MaterialResponse r;
    r.J = m.stress(F, P);
    return r;
  }

  inline MaterialResponse
  response(const MieGruneisen &m,
           const double       *F,
           const double        eta_X,
           const HenckyPlasticity::State * /*old*/,
           const double /*dt*/,
           const double /*theta_R*/,
           HenckyPlasticity::State * /*updated*/,
           double *P,
           const double /*rate_floor*/ = 0.)
  {
    MaterialResponse r;
    r.J = m.stress(F, eta_X, P, r.theta);
    return r;
  }

  /** The return mapping (73) from the state @p old at t^n over @p dt at
   * temperature @p theta (isothermal runs: theta_R). */
  inline MaterialResponse
  response(const HenckyPlasticity &m,
           const double           *F,
           const double /*eta_X*/,
           const HenckyPlasticity::State *old,
           const double                   dt,
           const double                   theta,
           HenckyPlasticity::State       *updated,
           double                        *P,
           const double                   rate_floor = 0.)
  {
    MaterialResponse         r;
    HenckyPlasticity::Update info;
    r.J     = m.stress(F, *old, dt, theta, *updated, P, &info, rate_floor);
    r.theta = theta;
    r.dissipation = info.dissipation;
    return r;
  }

  /** Thermo-plasticity: the return mapping (73) at the Johnson-Cook
   * temperature @p theta_yield (the temperature at t^n: the heat of a step
   * enters after it, Algorithm 1 step 11, and softens the next), the
   * temperature (17) from (F, eta_X). */
  inline MaterialResponse
  response(const ThermoPlasticity        &m,
           const double                  *F,
           const double                   eta_X,
           const HenckyPlasticity::State *old,
           const double                   dt,
           const double                   theta_yield,
           HenckyPlasticity::State       *updated,
           double                        *P,
           const double                   rate_floor = 0.)
  {
    MaterialResponse         r;
    HenckyPlasticity::Update info;
    r.J = m.stress(
      F, eta_X, *old, dt, theta_yield, *updated, P, r.theta, &info, rate_floor);
    r.dissipation = info.dissipation;
    return r;
  }

  inline double
  stored_energy(const NeoHookean &m,
                const double     *F,
                const double /*eta_X*/,
                const HenckyPlasticity::State * /*history*/)
  {
    return m.energy(F);
  }

  inline double
  stored_energy(const MieGruneisen &m,
                const double       *F,
                const double        eta_X,
                const HenckyPlasticity::State * /*history*/)
  {
    return m.energy(F, eta_X);
  }

  inline double
  stored_energy(const HenckyPlasticity &m,
                const double           *F,
                const double /*eta_X*/,
                const HenckyPlasticity::State *history)
  {
    return m.energy(F, *history);
  }

  inline double
  stored_energy(const ThermoPlasticity        &m,
                const double                  *F,
                const double                   eta_X,
                const HenckyPlasticity::State *history)
  {
    return m.energy(F, *history, eta_X);
  }
  /** @} */
} // namespace alesph
