#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <alesph/base/exceptions.h>
#include <alesph/base/tensor_ops.h>
#include <alesph/discretisation/sph_graph_builder.h>
#include <alesph/solver/tl_solver.h>
#include <alesph/time/ssp_rk3.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    /** Solve the dense n x n system A x = b by Gaussian elimination with
     * partial pivoting (A, b overwritten; x returned in b). */
    void
    dense_solve(const unsigned int n, double *A, double *b)
    {
      for (unsigned int k = 0; k < n; ++k)
        {
          unsigned int piv = k;
          for (unsigned int i = k + 1; i < n; ++i)
            if (std::abs(A[i * n + k]) > std::abs(A[piv * n + k]))
              piv = i;
          if (piv != k)
            {
              for (unsigned int j = 0; j < n; ++j)
                std::swap(A[k * n + j], A[piv * n + j]);
              std::swap(b[k], b[piv]);
            }
          const double d = A[k * n + k];
          AssertThrow(d != 0., ExcMessage("Singular projection system."));
          for (unsigned int i = k + 1; i < n; ++i)
            {
              const double m = A[i * n + k] / d;
              if (m == 0.)
                continue;
              for (unsigned int j = k; j < n; ++j)
                A[i * n + j] -= m * A[k * n + j];
              b[i] -= m * b[k];
            }
        }
      for (int k = n - 1; k >= 0; --k)
        {
          double s = b[k];
          for (unsigned int j = k + 1; j < n; ++j)
            s -= A[k * n + j] * b[j];
          b[k] = s / A[k * n + k];
        }
    }

    std::string
    format_point(const double *x)
    {
      std::ostringstream s;
      s << std::setprecision(6) << "[" << x[0] << ", " << x[1] << ", " << x[2]
        << "]";
      return s.str();
    }
  } // namespace

  TotalLagrangianSolver::TotalLagrangianSolver(const RunParameters &parameters,
                                               MPI_Comm             comm,
                                               std::ostream        &log)
      : prm(parameters)
      , comm(comm)
      , pout(log, Utilities::MPI::this_mpi_process(comm) == 0)
      , computing_timer(comm, pout, TimerOutput::never, TimerOutput::wall_times)
  {
  }

  void
  TotalLagrangianSolver::setup()
  {
    TimerOutput::Scope scope(computing_timer, "setup");
    material =
      NeoHookean::from_young_poisson(prm.density, prm.young, prm.poisson);
    the_scene = make_scene(prm);
    if (prm.projection && the_scene.has_essential_conditions())
      throw InputError("D - Time/Angular momentum projection",
                       "true",
                       "false for a scene with clamped, roller or velocity "
                       "faces (support reactions change the angular momentum)");
    closed_system = !the_scene.has_prescribed_velocity();

    SphGraphParameters gp;
    gp.kernel     = Kernel::parse(prm.kernel);
    gp.h_over_dx  = prm.h_over_dx;
    gp.correction = prm.correction == "mixed" ?
                      SphGraphParameters::Correction::mixed :
                      (prm.correction == "gradient" ?
                         SphGraphParameters::Correction::gradient :
                         SphGraphParameters::Correction::none);
    pair_graph    = build_sph_graph(the_scene.lattice, gp, comm);

    stabilisation.rho    = material.rho;
    stabilisation.c_p    = material.pressure_wave_speed();
    stabilisation.c_s    = material.shear_wave_speed();
    stabilisation.factor = prm.stabilisation;
    stabilisation.reconstruction =
      prm.reconstruction == "linear_limited" ?
        Stabilisation::Reconstruction::linear_limited :
        (prm.reconstruction == "linear" ?
           Stabilisation::Reconstruction::linear :
           Stabilisation::Reconstruction::constant);

    const unsigned int n = pair_graph.n_owned;
    pair_graph.reinit_vector(vpx, stride);
    pair_graph.reinit_vector(grad_v, 9);
    p.assign(3 * n, 0.);
    F.assign(9 * n, 0.);
    J.assign(n, 1.);
    force.assign(3 * n, 0.);
    p0  = p;
    F0  = F;
    x0  = p;
    v_n = v_1 = v_2 = p;
    double *s       = vpx.begin();
    for (unsigned int a = 0; a < n; ++a)
      {
        const double  *chi = &pair_graph.chi[3 * a];
        const Point<3> X(chi[0], chi[1], chi[2]);
        const auto     v0 = the_scene.initial_velocity(X);
        for (unsigned int i = 0; i < 3; ++i)
          {
            s[stride * a + i]      = v0[i];
            s[stride * a + 12 + i] = chi[i];
            F[9 * a + 4 * i]       = 1.;
          }
      }
    apply_boundary_conditions(0.);
    for (unsigned int a = 0; a < n; ++a)
      {
        for (unsigned int i = 0; i < 3; ++i)
          p[3 * a + i] = material.rho * s[stride * a + i];
        J[a] = material.stress(&F[9 * a], s + stride * a + 3);
      }

    // probes: the particle nearest to each probe point
    const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
    probe_local.assign(the_scene.probes.size(), -1);
    probe_twist.assign(the_scene.probes.size(), 0.);
    probe_last_angle.assign(3 * the_scene.probes.size(), 0.);
    for (unsigned int q = 0; q < the_scene.probes.size(); ++q)
      {
        const auto &pt   = the_scene.probes[q].point;
        double      best = std::numeric_limits<double>::max();
        int         arg  = -1;
        for (unsigned int a = 0; a < n; ++a)
          {
            const double *chi = &pair_graph.chi[3 * a];
            const double  d   = Point<3>(chi[0], chi[1], chi[2]).distance(pt);
            if (d < best)
              {
                best = d;
                arg  = a;
              }
          }
        const double       gbest = Utilities::MPI::min(best, comm);
        const unsigned int owner =
          Utilities::MPI::min(best == gbest ? rank : 1u << 30, comm);
        if (owner == rank)
          probe_local[q] = arg;
      }
    track_probes();
    initial_energy = compute_monitors().total_energy;

    pout << "alesph: scene " << the_scene.name << ", " << pair_graph.n_global
         << " particles on " << Utilities::MPI::n_mpi_processes(comm)
         << " rank(s), " << Utilities::MPI::sum(pair_graph.n_pairs(), comm)
         << " stored pairs, h = " << pair_graph.h << " m" << std::endl;
  }

  void
  TotalLagrangianSolver::apply_boundary_conditions(const double time)
  {
    const unsigned int n     = pair_graph.n_owned;
    double            *s     = vpx.begin();
    const auto        &faces = the_scene.faces;
    for (unsigned int a = 0; a < n; ++a)
      {
        const std::uint32_t mask = pair_graph.faces[a];
        if (mask == 0)
          continue;
        double        *v   = s + stride * a;
        const double  *chi = &pair_graph.chi[3 * a];
        const Point<3> X(chi[0], chi[1], chi[2]);
        bool           clamp = false;
        for (unsigned int f = 0; f < faces.size(); ++f)
          if ((mask & (1u << f)) &&
              faces[f].type == FaceCondition::Type::velocity)
            {
              faces[f].velocity->set_time(time);
              for (unsigned int i = 0; i < 3; ++i)
                v[i] = faces[f].velocity->value(X, i);
            }
        for (unsigned int f = 0; f < faces.size(); ++f)
          if (mask & (1u << f))
            {
              if (faces[f].type == FaceCondition::Type::roller)
                {
                  const auto   nrm = the_scene.lattice.normal(f, X);
                  const double vn =
                    v[0] * nrm[0] + v[1] * nrm[1] + v[2] * nrm[2];
                  for (unsigned int i = 0; i < 3; ++i)
                    v[i] -= vn * nrm[i];
                }
              else if (faces[f].type == FaceCondition::Type::clamped)
                clamp = true;
            }
        if (clamp)
          v[0] = v[1] = v[2] = 0.;
      }
  }

  double
  TotalLagrangianSolver::compute_time_step()
  {
    vpx.update_ghost_values();
    const double      *s  = vpx.begin();
    const unsigned int n  = pair_graph.n_owned;
    double             h2 = std::numeric_limits<double>::max();
    for (unsigned int a = 0; a < n; ++a)
      {
        const double *xa = s + stride * a + 12;
        for (unsigned int k = pair_graph.row_start[a];
             k < pair_graph.row_start[a + 1];
             ++k)
          {
            const double *xb = s + stride * pair_graph.col[k] + 12;
            const double  d0 = xb[0] - xa[0], d1 = xb[1] - xa[1],
                         d2 = xb[2] - xa[2];
            h2              = std::min(h2, d0 * d0 + d1 * d1 + d2 * d2);
          }
      }
    const double h_min = std::sqrt(Utilities::MPI::min(h2, comm));
    return prm.cfl * h_min / material.pressure_wave_speed();
  }

  void
  TotalLagrangianSolver::evaluate_rhs(const unsigned int stage)
  {
    {
      TimerOutput::Scope scope(computing_timer, "pair loop: gradient");
      pair_loops::velocity_gradient(
        pair_graph, vpx.begin(), stride, grad_v.begin(), 9);
    }
    {
      TimerOutput::Scope scope(computing_timer, "ghost exchange");
      grad_v.update_ghost_values();
    }
    TimerOutput::Scope scope(computing_timer, "pair loop: forces");
    stage_dissipation[stage] = pair_loops::internal_forces(pair_graph,
                                                           vpx.begin(),
                                                           stride,
                                                           grad_v.begin(),
                                                           stabilisation,
                                                           force.data());
  }

  void
  TotalLagrangianSolver::evaluate_forces(std::vector<double> &forces)
  {
    vpx.update_ghost_values();
    evaluate_rhs(0);
    forces = force;
  }

  void
  TotalLagrangianSolver::project_angular_momentum(const unsigned int stage,
                                                  const double       dt)
  {
    TimerOutput::Scope scope(computing_timer, "angular momentum projection");
    // Stage positions of (75): they make the angular momentum of a free body
    // after the whole SSP-RK3 step exactly that before it (derivation in
    // doc/architecture.md).
    const unsigned int  n = pair_graph.n_owned;
    std::vector<double> X(3 * n);
    for (unsigned int i = 0; i < 3 * n; ++i)
      {
        if (stage == 0)
          X[i] = x0[i] - dt * v_n[i];
        else if (stage == 1)
          X[i] = x0[i] + dt / 6. * (v_1[i] - v_n[i]);
        else
          X[i] = x0[i] + dt / 6. * (v_n[i] + v_1[i] + 4. * v_2[i]);
      }
    // sums: M0, M1 (3), I2 (9), sum f (3), sum X x f (3)
    double sums[19] = {};
    for (unsigned int a = 0; a < n; ++a)
      {
        const double  w  = pair_graph.volume[a];
        const double *x  = &X[3 * a];
        const double *f  = &force[3 * a];
        const double  xx = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
        sums[0] += w;
        for (unsigned int i = 0; i < 3; ++i)
          {
            sums[1 + i] += w * x[i];
            for (unsigned int j = 0; j < 3; ++j)
              sums[4 + 3 * i + j] += w * ((i == j ? xx : 0.) - x[i] * x[j]);
            sums[13 + i] += f[i];
          }
        double c[3];
        tensor::cross(x, f, c);
        for (unsigned int i = 0; i < 3; ++i)
          sums[16 + i] += c[i];
      }
    Utilities::MPI::sum(ArrayView<const double>(sums, 19),
                        comm,
                        ArrayView<double>(sums, 19));
    const double *M1 = sums + 1;
    // [m]_x such that [m]_x y = m x y
    const double Mx[9] = {0, -M1[2], M1[1], M1[2], 0, -M1[0], -M1[1], M1[0], 0};
    double       A[36], b[6];
    for (unsigned int i = 0; i < 3; ++i)
      {
        for (unsigned int j = 0; j < 3; ++j)
          {
            A[6 * i + j]           = sums[4 + 3 * i + j]; // I2
            A[6 * i + 3 + j]       = Mx[3 * i + j];
            A[6 * (3 + i) + j]     = -Mx[3 * i + j];
            A[6 * (3 + i) + 3 + j] = (i == j) ? sums[0] : 0.;
          }
        b[i]     = -sums[16 + i];
        b[3 + i] = -sums[13 + i];
      }
    dense_solve(6, A, b);
    const double *lambda = b, *mu = b + 3;
    for (unsigned int a = 0; a < n; ++a)
      {
        double c[3];
        tensor::cross(lambda, &X[3 * a], c);
        const double w = pair_graph.volume[a];
        for (unsigned int i = 0; i < 3; ++i)
          force[3 * a + i] += w * (c[i] + mu[i]);
      }
  }

  void
  TotalLagrangianSolver::update_derived(const unsigned int)
  {
    const unsigned int n   = pair_graph.n_owned;
    double            *s   = vpx.begin();
    const double       rho = material.rho;
    for (unsigned int a = 0; a < n; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        s[stride * a + i] = p[3 * a + i] / rho;
    apply_boundary_conditions(t);
    for (unsigned int a = 0; a < n; ++a)
      {
        for (unsigned int i = 0; i < 3; ++i)
          p[3 * a + i] = rho * s[stride * a + i];
        J[a] = material.stress(&F[9 * a], s + stride * a + 3);
      }
  }

  double
  TotalLagrangianSolver::step()
  {
    double dt;
    {
      TimerOutput::Scope scope(computing_timer, "time step (CFL)");
      dt = compute_time_step(); // also brings ghosts up to date for stage 1
    }
    if (t + dt > prm.end_time)
      dt = std::max(prm.end_time - t, 1e-6 * dt);
    const unsigned int n = pair_graph.n_owned;
    double            *s = vpx.begin();
    p0                   = p;
    F0                   = F;
    for (unsigned int a = 0; a < n; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        {
          x0[3 * a + i]  = s[stride * a + 12 + i];
          v_n[3 * a + i] = s[stride * a + i];
        }

    // SSP-RK3 (69): U = a U^n + b (U + dt R(U)); strong boundary conditions
    // of stage s at t^n + c_s dt.
    const double t_start = t;
    for (unsigned int stage = 0; stage < 3; ++stage)
      {
        if (stage > 0)
          {
            TimerOutput::Scope scope(computing_timer, "ghost exchange");
            vpx.update_ghost_values();
          }
        evaluate_rhs(stage);
        if (prm.projection)
          project_angular_momentum(stage, dt);

        TimerOutput::Scope scope(computing_timer, "update");
        const double       ac = SspRk3::a[stage], bc = SspRk3::b[stage];
        const double      *g = grad_v.begin();
        for (unsigned int a = 0; a < n; ++a)
          {
            const double inv_vol = dt / pair_graph.volume[a];
            for (unsigned int i = 0; i < 3; ++i)
              {
                p[3 * a + i] = ac * p0[3 * a + i] +
                               bc * (p[3 * a + i] + inv_vol * force[3 * a + i]);
                double &x = s[stride * a + 12 + i];
                x = ac * x0[3 * a + i] + bc * (x + dt * s[stride * a + i]);
              }
            for (unsigned int i = 0; i < 9; ++i)
              F[9 * a + i] =
                ac * F0[9 * a + i] + bc * (F[9 * a + i] + dt * g[9 * a + i]);
          }
        t = t_start + SspRk3::c[stage] * dt;
        update_derived(stage);
        if (stage == 0)
          for (unsigned int a = 0; a < n; ++a)
            for (unsigned int i = 0; i < 3; ++i)
              v_1[3 * a + i] = s[stride * a + i];
        else if (stage == 1)
          for (unsigned int a = 0; a < n; ++a)
            for (unsigned int i = 0; i < 3; ++i)
              v_2[3 * a + i] = s[stride * a + i];
      }
    t = t_start + dt;
    ++step_number;
    dt_last = dt;

    Utilities::MPI::sum(ArrayView<const double>(stage_dissipation, 3),
                        comm,
                        ArrayView<double>(stage_dissipation, 3));
    dissipation_rate = 0.;
    for (unsigned int k = 0; k < SspRk3::n_stages; ++k)
      dissipation_rate += SspRk3::weight[k] * stage_dissipation[k];
    dissipation_accumulated += dt * dissipation_rate;

    check_state("after the step");
    track_probes();
    return dt;
  }

  void
  TotalLagrangianSolver::check_state(const char *)
  {
    const unsigned int n = pair_graph.n_owned;
    const double      *s = vpx.begin();
    std::string        local;
    for (unsigned int a = 0; a < n && local.empty(); ++a)
      {
        bool finite = std::isfinite(J[a]);
        for (unsigned int i = 0; i < stride; ++i)
          finite = finite && std::isfinite(s[stride * a + i]);
        std::string what;
        if (!finite)
          what = "a value that is not a number (NaN or inf) in v, P or x";
        else if (!(J[a] > 0.))
          what =
            "J = det F = " + std::to_string(J[a]) + " <= 0 (inverted particle)";
        if (!what.empty())
          {
            std::ostringstream m;
            m << "Instability at t = " << t << " s, step " << step_number
              << ": particle " << pair_graph.lattice_id[a] << " (referential "
              << format_point(&pair_graph.chi[3 * a]) << ", current "
              << format_point(s + stride * a + 12) << ") has " << what << ".";
            local = m.str();
          }
      }
    const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
    const unsigned int first =
      Utilities::MPI::min(local.empty() ? (1u << 30) : rank, comm);
    std::string message;
    if (first != (1u << 30))
      message = Utilities::MPI::broadcast(comm, local, first);
    else if (closed_system && initial_energy > 0.)
      {
        const Monitors m = compute_monitors();
        if (!(m.total_energy <= (1. + prm.energy_tolerance) * initial_energy))
          {
            // where: the fastest particle
            double       vmax = -1;
            unsigned int amax = 0;
            for (unsigned int a = 0; a < n; ++a)
              {
                const double *v  = s + stride * a;
                const double  vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
                if (vv > vmax)
                  {
                    vmax = vv;
                    amax = a;
                  }
              }
            const double       gmax = Utilities::MPI::max(vmax, comm);
            const unsigned int owner =
              Utilities::MPI::min(vmax == gmax && n > 0 ? rank : (1u << 30),
                                  comm);
            std::ostringstream where;
            if (owner == rank)
              where << "; the fastest particle is "
                    << pair_graph.lattice_id[amax] << " (referential "
                    << format_point(&pair_graph.chi[3 * amax]) << ", current "
                    << format_point(s + stride * amax + 12)
                    << ") with |v| = " << std::sqrt(vmax) << " m/s";
            const std::string where_text =
              Utilities::MPI::broadcast(comm, where.str(), owner);
            std::ostringstream msg;
            msg << "Instability at t = " << t << " s, step " << step_number
                << ": total energy " << m.total_energy
                << " J exceeds the initial " << initial_energy << " J by more "
                << "than the tolerance H - Stability/Energy growth tolerance = "
                << prm.energy_tolerance << where_text << ".";
            message = msg.str();
          }
      }
    if (message.empty())
      return;

    // restore the last good state (the start of this step) and write it
    double *sw = vpx.begin();
    p          = p0;
    F          = F0;
    t -= dt_last;
    for (unsigned int a = 0; a < n; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        {
          sw[stride * a + 12 + i] = x0[3 * a + i];
          sw[stride * a + i]      = v_n[3 * a + i];
        }
    for (unsigned int a = 0; a < n; ++a)
      J[a] = material.stress(&F[9 * a], sw + stride * a + 3);
    --step_number;
    failure = message;
    if (prm.write_vtu && std::filesystem::exists(prm.output_directory))
      write_output();
    throw InstabilityError(message +
                           " The last good state (t = " + std::to_string(t) +
                           " s) was written to " + prm.output_directory + ".");
  }

  void
  TotalLagrangianSolver::track_probes()
  {
    const double *s = vpx.begin();
    for (unsigned int q = 0; q < probe_local.size(); ++q)
      {
        if (probe_local[q] < 0)
          continue;
        const auto   &pr = the_scene.probes[q];
        const double *x  = s + stride * probe_local[q] + 12;
        double        r[3];
        for (unsigned int i = 0; i < 3; ++i)
          r[i] = x[i] - pr.axis_point[i];
        const double ra = r[0] * pr.axis_direction[0] +
                          r[1] * pr.axis_direction[1] +
                          r[2] * pr.axis_direction[2];
        for (unsigned int i = 0; i < 3; ++i)
          r[i] -= ra * pr.axis_direction[i];
        double *last = &probe_last_angle[3 * q];
        if (step_number > 0)
          {
            double c[3];
            tensor::cross(last, r, c);
            const double sn = c[0] * pr.axis_direction[0] +
                              c[1] * pr.axis_direction[1] +
                              c[2] * pr.axis_direction[2];
            const double cs = last[0] * r[0] + last[1] * r[1] + last[2] * r[2];
            probe_twist[q] += std::atan2(sn, cs);
          }
        for (unsigned int i = 0; i < 3; ++i)
          last[i] = r[i];
      }
  }

  Monitors
  TotalLagrangianSolver::compute_monitors() const
  {
    Monitors           m;
    const unsigned int n       = pair_graph.n_owned;
    const double      *s       = vpx.begin();
    double             sums[8] = {};
    for (unsigned int a = 0; a < n; ++a)
      {
        const double  w  = pair_graph.volume[a];
        const double *v  = s + stride * a;
        const double *x  = s + stride * a + 12;
        const double *pa = &p[3 * a];
        sums[0] += 0.5 * w * (pa[0] * v[0] + pa[1] * v[1] + pa[2] * v[2]);
        sums[1] += w * material.energy(&F[9 * a]);
        double c[3];
        tensor::cross(x, pa, c);
        for (unsigned int i = 0; i < 3; ++i)
          {
            sums[2 + i] += w * pa[i];
            sums[5 + i] += w * c[i];
          }
      }
    std::vector<double> pr(4 * probe_local.size(), 0.);
    for (unsigned int q = 0; q < probe_local.size(); ++q)
      if (probe_local[q] >= 0)
        {
          const unsigned int a = probe_local[q];
          for (unsigned int i = 0; i < 3; ++i)
            pr[4 * q + i] = s[stride * a + 12 + i] - pair_graph.chi[3 * a + i];
          pr[4 * q + 3] = probe_twist[q];
        }
    Utilities::MPI::sum(ArrayView<const double>(sums, 8),
                        comm,
                        ArrayView<double>(sums, 8));
    if (!pr.empty())
      Utilities::MPI::sum(ArrayView<const double>(pr.data(), pr.size()),
                          comm,
                          ArrayView<double>(pr.data(), pr.size()));
    m.time                              = t;
    m.step                              = step_number;
    m.dt                                = dt_last;
    m.kinetic_energy                    = sums[0];
    m.internal_energy                   = sums[1];
    m.total_energy                      = sums[0] + sums[1];
    m.numerical_dissipation             = dissipation_rate;
    m.accumulated_numerical_dissipation = dissipation_accumulated;
    for (unsigned int i = 0; i < 3; ++i)
      {
        m.linear_momentum[i]  = sums[2 + i];
        m.angular_momentum[i] = sums[5 + i];
      }
    m.probes = pr;
    return m;
  }

  void
  TotalLagrangianSolver::write_output()
  {
    TimerOutput::Scope scope(computing_timer, "output");
    const unsigned int n    = pair_graph.n_owned;
    const double      *s    = vpx.begin();
    const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
    const unsigned int size = Utilities::MPI::n_mpi_processes(comm);

    const std::vector<std::string> names = {"displacement",
                                            "displacement",
                                            "displacement",
                                            "velocity",
                                            "velocity",
                                            "velocity",
                                            "pressure",
                                            "von_mises_stress",
                                            "J",
                                            "particle_id"};
    std::vector<
      std::tuple<unsigned int,
                 unsigned int,
                 std::string,
                 DataComponentInterpretation::DataComponentInterpretation>>
      vectors = {{0,
                  2,
                  "displacement",
                  DataComponentInterpretation::component_is_part_of_vector},
                 {3,
                  5,
                  "velocity",
                  DataComponentInterpretation::component_is_part_of_vector}};

    std::vector<DataOutBase::Patch<0, 3>> patches(n);
    for (unsigned int a = 0; a < n; ++a)
      {
        auto         &patch = patches[a];
        const double *x     = s + stride * a + 12;
        const double *v     = s + stride * a;
        const double *P     = s + stride * a + 3;
        const double *Fa    = &F[9 * a];
        patch.vertices[0]   = Point<3>(x[0], x[1], x[2]);
        patch.patch_index   = a;
        patch.data.reinit(names.size(), 1);
        for (unsigned int i = 0; i < 3; ++i)
          {
            patch.data(i, 0)     = x[i] - pair_graph.chi[3 * a + i];
            patch.data(3 + i, 0) = v[i];
          }
        // Cauchy stress sigma = P F^T / J; pressure = tr(sigma) / 3 (mean
        // stress, positive in tension, = kappa (J - 1) for (85))
        double sigma[9];
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            {
              double sum = 0;
              for (unsigned int k = 0; k < 3; ++k)
                sum += P[3 * i + k] * Fa[3 * j + k];
              sigma[3 * i + j] = sum / J[a];
            }
        const double pm = (sigma[0] + sigma[4] + sigma[8]) / 3.;
        double       dd = 0;
        for (unsigned int i = 0; i < 9; ++i)
          {
            const double d = sigma[i] - ((i % 4 == 0) ? pm : 0.);
            dd += d * d;
          }
        patch.data(6, 0) = pm;
        patch.data(7, 0) = std::sqrt(1.5 * dd);
        patch.data(8, 0) = J[a];
        patch.data(9, 0) = pair_graph.lattice_id[a];
      }

    last_output_time = t;
    DataOutBase::VtkFlags flags;
    flags.time  = t;
    flags.cycle = step_number;
    const std::string base =
      "solution_" + Utilities::int_to_string(output_number, 4);
    {
      std::ofstream out(prm.output_directory + "/" + base + "." +
                        Utilities::int_to_string(rank, 3) + ".vtu");
      DataOutBase::write_vtu(patches, names, vectors, flags, out);
    }
    if (rank == 0)
      {
        std::vector<std::string> pieces;
        for (unsigned int r = 0; r < size; ++r)
          pieces.push_back(base + "." + Utilities::int_to_string(r, 3) +
                           ".vtu");
        std::ofstream pvtu(prm.output_directory + "/" + base + ".pvtu");
        DataOutBase::write_pvtu_record(pvtu, pieces, names, vectors, flags);
        pvd_records.emplace_back(t, base + ".pvtu");
        std::ofstream pvd(prm.output_directory + "/solution.pvd");
        DataOutBase::write_pvd_record(pvd, pvd_records);
      }
    ++output_number;
  }

  void
  TotalLagrangianSolver::run()
  {
    const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
    if (rank == 0)
      std::filesystem::create_directories(prm.output_directory);
    MPI_Barrier(comm);

    MonitorWriter monitors;
    if (rank == 0)
      {
        std::vector<std::string> names;
        for (const auto &pr : the_scene.probes)
          names.push_back(pr.name);
        monitors.open(prm.output_directory + "/monitors.csv", names);
      }
    monitors.write(compute_monitors());
    if (prm.write_vtu)
      write_output();

    const auto   wall_start  = std::chrono::steady_clock::now();
    auto         last_report = wall_start;
    double       next_output = prm.output_interval;
    double       next_report = 0.1 * prm.end_time;
    bool         wrote_last  = true;
    const double eps         = 1e-12 * prm.end_time;
    while (t < prm.end_time - eps &&
           (prm.max_steps == 0 || step_number < prm.max_steps))
      {
        step();
        wrote_last = false;
        if (step_number % prm.monitor_interval == 0)
          {
            monitors.write(compute_monitors());
            wrote_last = true;
          }
        if (prm.write_vtu && t >= next_output - eps)
          {
            write_output();
            while (next_output <= t + eps)
              next_output += prm.output_interval;
          }
        const auto   now = std::chrono::steady_clock::now();
        const double wall =
          std::chrono::duration<double>(now - wall_start).count();
        if (std::chrono::duration<double>(now - last_report).count() >=
              prm.progress_interval ||
            t >= next_report - eps)
          {
            last_report = now;
            while (next_report <= t + eps)
              next_report += 0.1 * prm.end_time;
            const double eta = wall * (prm.end_time - t) / std::max(t, 1e-300);
            pout << "  t = " << std::setw(11) << std::scientific
                 << std::setprecision(4) << t << " s  step " << std::setw(7)
                 << step_number << "  dt = " << dt_last << " s  wall "
                 << std::fixed << std::setprecision(1) << wall << " s  left ~"
                 << eta << " s" << std::endl;
            pout << std::defaultfloat << std::setprecision(6);
          }
      }
    if (!wrote_last)
      monitors.write(compute_monitors());
    if (prm.write_vtu && last_output_time < t)
      write_output();
    const double wall = std::chrono::duration<double>(
                          std::chrono::steady_clock::now() - wall_start)
                          .count();
    pout << "alesph: reached t = " << t << " s in " << step_number << " steps, "
         << wall << " s wall; output in " << prm.output_directory << std::endl;
    computing_timer.print_summary();
  }
} // namespace alesph
