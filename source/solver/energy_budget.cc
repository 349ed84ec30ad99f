#include <alesph/solver/energy_budget.h>

#include <algorithm>
#include <cmath>

namespace alesph
{
  using namespace dealii;

  void
  EnergyBudget::classify(const Scene &scene, const bool ale, const bool thermal)
  {
    bool thermal_input = static_cast<bool>(scene.entropy_source);
    bool traction      = false;
    for (const auto &f : scene.faces)
      {
        if ((f.prescribed_temperature || f.heat_flux) && thermal)
          thermal_input = true;
        if (f.traction)
          traction = true;
      }
    if (scene.dirichlet_temperature && thermal)
      thermal_input = true;
    // prescribed strains (dirichlet_deformation) change the stored energy
    // by what W_ext does not count
    if (scene.dirichlet_deformation)
      thermal_input = true;
    if (!scene.has_prescribed_velocity() && !scene.body_force &&
        !thermal_input && !traction)
      mode = Accounting::closed;
    else if (!ale && !thermal_input && !scene.dummy_region)
      mode = Accounting::work_tracked;
    else
      mode = Accounting::unchecked;
  }

  double
  EnergyBudget::external_power(const State              &state,
                               const BoundaryConditions &boundary,
                               const PairGraph          &graph,
                               const double              rho,
                               const double              t,
                               const double              time_scale,
                               const double              body_power) const
  {
    const FieldLayout &layout  = state.layout();
    const double       eps     = 1e-7 * std::max(time_scale, 1e-300);
    const bool         central = t >= eps;
    double             power   = body_power;
    for (const unsigned int a : boundary.driven_nodes())
      {
        const double *v     = state.node(a) + layout.velocity;
        const double *X     = &graph.chi[3 * a];
        double        v1[3] = {v[0], v[1], v[2]}, v2[3] = {v[0], v[1], v[2]};
        double        dvdt[3];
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
        const double m = rho * graph.volume[a];
        for (unsigned int i = 0; i < 3; ++i)
          power += v[i] * (m * dvdt[i] - state.force[3 * a + i]);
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
  }

  void
  EnergyBudget::save()
  {
    accumulated0 = accumulated;
    plastic0     = plastic;
    remap0       = remap;
    material0    = material;
    work0        = work;
    max_work0    = max_work;
  }

  void
  EnergyBudget::restore()
  {
    accumulated = accumulated0;
    plastic     = plastic0;
    remap       = remap0;
    material    = material0;
    work        = work0;
    max_work    = max_work0;
  }
} // namespace alesph
