#include <alesph/solver/energy_budget.h>

#include <algorithm>
#include <cmath>

namespace alesph
{
  using namespace dealii;

  void
  EnergyBudget::classify(const Scene &scene, const bool thermal)
  {
    thermal_model = thermal;
    // inputs whose power the stages add up (external_power(): support
    // reactions, body forces, tractions; with heat the heat fluxes and the
    // entropy sources, stage.cc)
    bool input = scene.has_prescribed_velocity() || scene.body_force ||
                 (thermal && scene.entropy_source);
    // inputs that reset the state instead: their energy is not counted
    std::vector<std::string> untracked;
    for (const auto &f : scene.faces)
      {
        if (f.traction || (thermal && f.heat_flux))
          input = true;
        if (thermal && f.prescribed_temperature &&
            std::find(untracked.begin(),
                      untracked.end(),
                      "prescribed face temperatures") == untracked.end())
          untracked.emplace_back("prescribed face temperatures");
      }
    if (thermal && scene.dirichlet_temperature)
      untracked.emplace_back("the Dirichlet layer's prescribed temperature");
    if (scene.dirichlet_deformation)
      untracked.emplace_back("the Dirichlet layer's prescribed strain");
    if (scene.dummy_region)
      untracked.emplace_back("the exterior dummy particles' prescribed state");
    reason.clear();
    for (unsigned int k = 0; k < untracked.size(); ++k)
      reason += (k == 0 ? "" : ", ") + untracked[k];
    if (!untracked.empty())
      mode = Accounting::unchecked;
    else if (input)
      mode = Accounting::work_tracked;
    else
      mode = Accounting::closed;
  }

  double
  EnergyBudget::external_power(const State              &state,
                               const BoundaryConditions &boundary,
                               const PairGraph          &graph,
                               const double              rho,
                               const double              t,
                               const double              time_scale,
                               const double              body_power,
                               const double             *mass_rate,
                               const unsigned char      *level,
                               const unsigned int        only) const
  {
    const FieldLayout &layout  = state.layout();
    const bool         ale     = layout.ale;
    const double       eps     = 1e-7 * std::max(time_scale, 1e-300);
    const bool         central = t >= eps;
    double             power   = body_power;
    for (const unsigned int a : boundary.driven_nodes())
      {
        if (level && level[a] != only) // (a multirate level's nodes only)
          continue;
        const double *v = state.node(a) + layout.velocity;
        // the condition acts at the node's material point (ALE: Psi)
        const double *X =
          ale ? &state.material_position[3 * a] : &graph.chi[3 * a];
        double v1[3] = {v[0], v[1], v[2]}, v2[3] = {v[0], v[1], v[2]};
        double dvdt[3];
        if (central)
          {
            boundary.prescribed_velocity(a, X, t + eps, v1);
            boundary.prescribed_velocity(a, X, t - eps, v2);
            for (unsigned int i = 0; i < 3; ++i)
              dvdt[i] = (v1[i] - v2[i]) / (2. * eps);
          }
        else
          {
            boundary.prescribed_velocity(a, X, t + eps, v1);
            boundary.prescribed_velocity(a, X, t + 2. * eps, v2);
            for (unsigned int i = 0; i < 3; ++i)
              dvdt[i] = (-3. * v[i] + 4. * v1[i] - v2[i]) / (2. * eps);
          }
        const double m  = rho * graph.volume[a] * (ale ? state.J_psi[a] : 1.);
        const double dm = (ale && mass_rate) ? rho * mass_rate[a] : 0.;
        for (unsigned int i = 0; i < 3; ++i)
          power += v[i] * (m * dvdt[i] + dm * v[i] - state.force[3 * a + i]);
      }
    return power;
  }

  void
  EnergyBudget::finish_step(const double  dt,
                            const double *weights,
                            MPI_Comm      comm)
  {
    Utilities::MPI::sum(ArrayView<const double>(stage_dissipation, 3),
                        comm,
                        ArrayView<double>(stage_dissipation, 3));
    rate = 0.;
    for (unsigned int k = 0; k < 3; ++k)
      rate += weights[k] * stage_dissipation[k];
    accumulated += dt * rate;
    if (mode == Accounting::work_tracked)
      {
        Utilities::MPI::sum(ArrayView<const double>(stage_power, 3),
                            comm,
                            ArrayView<double>(stage_power, 3));
        for (unsigned int k = 0; k < 3; ++k)
          work += dt * weights[k] * stage_power[k];
        max_work = std::max(max_work, std::abs(work));
      }
    if (projection_on)
      {
        Utilities::MPI::sum(ArrayView<const double>(stage_projection, 3),
                            comm,
                            ArrayView<double>(stage_projection, 3));
        for (unsigned int k = 0; k < 3; ++k)
          projection += dt * weights[k] * stage_projection[k];
      }
    step_exchange = std::abs(work - work0) + (accumulated - accumulated0) +
                    (plastic - plastic0) + (return_loss - return_loss0) +
                    std::abs(projection - projection0);
  }

  void
  EnergyBudget::finish_macro_step(const double dt,
                                  const double dissipation,
                                  const double power_work,
                                  MPI_Comm     comm)
  {
    double v[2] = {dissipation, power_work};
    Utilities::MPI::sum(ArrayView<const double>(v, 2),
                        comm,
                        ArrayView<double>(v, 2));
    rate = v[0] / dt;
    accumulated += v[0];
    if (mode == Accounting::work_tracked)
      {
        work += v[1];
        max_work = std::max(max_work, std::abs(work));
      }
    step_exchange = std::abs(work - work0) + (accumulated - accumulated0) +
                    (plastic - plastic0) + (return_loss - return_loss0) +
                    std::abs(projection - projection0);
  }

  void
  EnergyBudget::save()
  {
    accumulated0           = accumulated;
    plastic0               = plastic;
    remap0                 = remap;
    remap_dissipation0     = remap_dissipation;
    remap_correction0      = remap_correction;
    volumetric_convection0 = volumetric_convection;
    volumetric_correction0 = volumetric_correction;
    return_loss0           = return_loss;
    projection0            = projection;
    material0              = material;
    work0                  = work;
    max_work0              = max_work;
  }

  void
  EnergyBudget::restore()
  {
    accumulated           = accumulated0;
    plastic               = plastic0;
    remap                 = remap0;
    remap_dissipation     = remap_dissipation0;
    remap_correction      = remap_correction0;
    volumetric_convection = volumetric_convection0;
    volumetric_correction = volumetric_correction0;
    return_loss           = return_loss0;
    projection            = projection0;
    material              = material0;
    work                  = work0;
    max_work              = max_work0;
  }
} // namespace alesph
