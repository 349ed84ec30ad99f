#include <deal.II/base/mpi.h>

#include <alesph/base/tensor_ops.h>
#include <alesph/solver/solver.h>
#include <alesph/time/cfl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

// The global quantities of monitors.csv (README, "Output") and the error
// norms of scenes with an exact solution.

namespace alesph
{
  using namespace dealii;

  Solver::FieldErrors
  Solver::l2_errors(const ExactSolution                         &exact,
                    const std::function<bool(const Point<3> &)> &region) const
  {
    double             sums[7] = {};
    const unsigned int n       = pair_graph.n_owned;
    for (unsigned int a = 0; a < n; ++a)
      {
        if (boundary.is_dummy(a))
          continue;
        const double *X = material_point(a);
        if (region)
          {
            const double *chi = &pair_graph.chi[3 * a];
            if (!region(Point<3>(chi[0], chi[1], chi[2])))
              continue;
          }
        double v[3], P[9], theta = prm.theta_R, Ph[9];
        exact(Point<3>(X[0], X[1], X[2]), t, v, P, theta);
        first_piola(a, Ph);
        const double  w  = pair_graph.volume[a];
        const double *vh = velocity(a);
        for (unsigned int i = 0; i < 3; ++i)
          {
            sums[0] += w * (vh[i] - v[i]) * (vh[i] - v[i]);
            sums[3] += w * v[i] * v[i];
          }
        for (unsigned int i = 0; i < 9; ++i)
          {
            sums[1] += w * (Ph[i] - P[i]) * (Ph[i] - P[i]);
            sums[4] += w * P[i] * P[i];
          }
        const double th = form.thermal ? temperature(a) : prm.theta_R;
        sums[2] += w * (th - theta) * (th - theta);
        sums[5] += w * theta * theta;
        sums[6] += w;
      }
    Utilities::MPI::sum(ArrayView<const double>(sums, 7),
                        comm,
                        ArrayView<double>(sums, 7));
    FieldErrors e;
    e.velocity         = std::sqrt(sums[0] / sums[6]);
    e.stress           = std::sqrt(sums[1] / sums[6]);
    e.temperature      = std::sqrt(sums[2] / sums[6]);
    e.velocity_norm    = std::sqrt(sums[3] / sums[6]);
    e.stress_norm      = std::sqrt(sums[4] / sums[6]);
    e.temperature_norm = std::sqrt(sums[5] / sums[6]);
    return e;
  }

  std::vector<std::string>
  Solver::extra_monitor_names() const
  {
    std::vector<std::string> names;
    if (form.remaps_plastic_state())
      {
        names.emplace_back("plastic_remap_energy");
        names.emplace_back("plastic_dissipation_after_remap");
        names.emplace_back("remap_return_loss");
        if (convection.energy_consistent())
          {
            names.emplace_back("plastic_remap_correction");
            names.emplace_back("volumetric_convection_work");
            if (convection.volumetric_consistent())
              names.emplace_back("volumetric_convection_correction");
          }
      }
    if (form.solved_motion)
      names.emplace_back("material_motion_dissipation");
    if (form.variant == Formulation::Variant::velocity_shifting)
      for (const char *name : {"max_shifting_speed", "min_J_psi", "max_J_psi"})
        names.emplace_back(name);
    if (form.plastic)
      names.emplace_back("min_neighbour_distance_ratio");
    if (prm.updates_reference())
      {
        names.emplace_back("reference_updates");
        names.emplace_back("min_lattice_distance_ratio");
      }
    if (form.plastic && form.thermal)
      names.emplace_back("max_temperature");
    if (prm.projection)
      names.emplace_back("projection_work");
    if (prm.step_levels)
      for (const char *name :
           {"stable_step_min", "step_levels", "multirate_ideal_gain"})
        names.emplace_back(name);
    if (multirate_on)
      names.emplace_back("multirate_levels");
    return names;
  }

  void
  Solver::monitor_sums(double *sums) const
  {
    const unsigned int n = pair_graph.n_owned;
    for (unsigned int k = 0; k < n_monitor_sums; ++k)
      sums[k] = 0.;
    model.visit([&](const auto &mat) {
      for (unsigned int a = 0; a < n; ++a)
        {
          if (boundary.is_dummy(a))
            continue;
          const double  w  = pair_graph.volume[a];
          const double *v  = velocity(a);
          const double *x  = position(a);
          const double *pa = &fields.momentum[3 * a];
          const double  Jp = form.ale ? fields.J_psi[a] : 1.;
          sums[0] += 0.5 * w * (pa[0] * v[0] + pa[1] * v[1] + pa[2] * v[2]);
          const double eta_X = form.thermal ? fields.entropy[a] / Jp : 0.;
          sums[1] += w * Jp *
                     stored_energy(mat,
                                   &fields.F[9 * a],
                                   eta_X,
                                   form.plastic ? &fields.plastic[a] : nullptr);
          if (form.thermal)
            sums[8] += w * fields.entropy[a];
          double c[3];
          tensor::cross(x, pa, c);
          for (unsigned int i = 0; i < 3; ++i)
            {
              sums[2 + i] += w * pa[i];
              sums[5 + i] += w * c[i];
            }
        }
    });
    Utilities::MPI::sum(ArrayView<const double>(sums, n_monitor_sums),
                        comm,
                        ArrayView<double>(sums, n_monitor_sums));
  }

  Monitors
  Solver::compute_monitors() const
  {
    return compute_monitors(nullptr);
  }

  Monitors
  Solver::compute_monitors(const double *known_sums) const
  {
    Monitors           m;
    const unsigned int n      = pair_graph.n_owned;
    const FieldLayout &layout = fields.layout();
    double             sums[n_monitor_sums];
    if (known_sums)
      std::copy(known_sums, known_sums + n_monitor_sums, sums);
    else
      monitor_sums(sums);
    m.time            = t;
    m.step            = step_number;
    m.dt              = dt_last;
    m.kinetic_energy  = sums[0];
    m.internal_energy = sums[1];
    m.total_energy    = sums[0] + sums[1];
    m.ballistic_energy =
      sums[0] + sums[1] - (form.thermal ? prm.theta_R * sums[8] : 0.);
    m.numerical_dissipation             = budget.dissipation_rate();
    m.accumulated_numerical_dissipation = budget.accumulated_dissipation();
    m.plastic_dissipation               = budget.plastic_dissipation();
    m.energy_tracked =
      budget.accounting() != EnergyBudget::Accounting::unchecked;
    m.external_work  = budget.external_work();
    m.energy_balance = budget.balance(m.total_energy);
    if (form.remaps_plastic_state())
      {
        m.extra.push_back(budget.remap_energy());
        m.extra.push_back(budget.plastic_remap_dissipation());
        m.extra.push_back(budget.remap_return_loss());
        if (convection.energy_consistent())
          {
            m.extra.push_back(budget.plastic_remap_correction());
            m.extra.push_back(budget.volumetric_convection_work());
            if (convection.volumetric_consistent())
              m.extra.push_back(budget.volumetric_convection_correction());
          }
      }
    if (form.solved_motion)
      m.extra.push_back(budget.material_dissipation());
    if (form.variant == Formulation::Variant::velocity_shifting)
      {
        // (19): the largest shifting speed |c| of the step, and the range
        // of the mass per referential volume over rho_X (19c)
        double c_max = 0., J_min = std::numeric_limits<double>::max(),
               J_max = 0.;
        for (unsigned int a = 0; a < n; ++a)
          {
            const double *c = &shift_velocity[3 * a];
            c_max =
              std::max(c_max,
                       std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]));
            J_min = std::min(J_min, fields.J_psi[a]);
            J_max = std::max(J_max, fields.J_psi[a]);
          }
        m.extra.push_back(Utilities::MPI::max(c_max, comm));
        m.extra.push_back(Utilities::MPI::min(J_min, comm));
        m.extra.push_back(Utilities::MPI::max(J_max, comm));
      }
    if (form.plastic)
      m.extra.push_back(current_ratio);
    if (prm.updates_reference())
      {
        m.extra.push_back(double(reference_updates));
        m.extra.push_back(current_lattice_ratio);
      }
    if (form.plastic && form.thermal)
      {
        double theta_max = 0.;
        for (unsigned int a = 0; a < n; ++a)
          if (!boundary.is_dummy(a))
            theta_max = std::max(theta_max, temperature(a));
        m.extra.push_back(Utilities::MPI::max(theta_max, comm));
      }
    if (prm.projection)
      m.extra.push_back(budget.projection_work());
    if (prm.step_levels)
      {
        // each particle's own step of (70) and its power-of-two level
        // below the smallest (issue 22: what multirate stepping could gain)
        std::vector<double> dt_a(n, std::numeric_limits<double>::infinity());
        double              local_min = std::numeric_limits<double>::max();
        for (unsigned int a = 0; a < n; ++a)
          if (!boundary.is_dummy(a))
            {
              dt_a[a] = prm.cfl * local_h[a] /
                        referential_wave_speed(fields, a, wave_speed);
              local_min = std::min(local_min, dt_a[a]);
            }
        const double dt_min = Utilities::MPI::min(local_min, comm);
        double       cost = 0., count = 0.;
        int          top = 0;
        for (unsigned int a = 0; a < n; ++a)
          if (!boundary.is_dummy(a))
            {
              const int level = std::clamp(static_cast<int>(std::floor(
                                             std::log2(dt_a[a] / dt_min))),
                                           0,
                                           40);
              cost += std::ldexp(1., -level);
              count += 1.;
              top = std::max(top, level);
            }
        cost  = Utilities::MPI::sum(cost, comm);
        count = Utilities::MPI::sum(count, comm);
        m.extra.push_back(dt_min);
        m.extra.push_back(1. + Utilities::MPI::max(top, comm));
        m.extra.push_back(cost > 0. ? count / cost : 1.);
      }
    if (multirate_on) // the levels of the last step (1: a global step)
      m.extra.push_back(multirate.n_levels);
    for (unsigned int i = 0; i < 3; ++i)
      {
        m.linear_momentum[i]  = sums[2 + i];
        m.angular_momentum[i] = sums[5 + i];
      }
    // displacement of the material point at the node: Phi - Psi
    m.probes = probes.values(fields.nodes.begin() + layout.position,
                             layout.node_size,
                             form.ale ? fields.material_position.data() :
                                        pair_graph.chi.data(),
                             comm);
    if (the_scene.exact)
      {
        const double      mu = model.shear_modulus();
        const FieldErrors e  = l2_errors(the_scene.exact);
        m.errors             = {e.velocity / std::max(e.velocity_norm, 1e-300),
                                e.stress / std::max(e.stress_norm, mu),
                                e.temperature / std::max(e.temperature_norm, 1e-300)};
        if (the_scene.error_region)
          {
            const FieldErrors r =
              l2_errors(the_scene.exact, the_scene.error_region);
            m.errors.push_back(r.velocity / std::max(r.velocity_norm, 1e-300));
            m.errors.push_back(r.stress / std::max(r.stress_norm, mu));
            m.errors.push_back(r.temperature /
                               std::max(r.temperature_norm, 1e-300));
          }
      }
    return m;
  }
} // namespace alesph
