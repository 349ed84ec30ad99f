#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/utilities.h>

#include <alesph/base/exceptions.h>
#include <alesph/base/tensor_ops.h>
#include <alesph/discretisation/sph_graph_builder.h>
#include <alesph/operators/ale_pair_loops.h>
#include <alesph/solver/solver.h>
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

    /**
     * The least-squares projection of (76)-(78): the correction
     * c_a = lambda x X_a + mu, weighted by w_a, that changes sum_a w_a c_a by
     * dL and sum_a w_a X_a x c_a by dA, i.e. the 6 x 6 system
     * [I2, [M1]x; -[M1]x, M0] [lambda; mu] = [dA; dL] with M0 = sum w,
     * M1 = sum w X, I2 = sum w ((X.X) I - X (x) X), summed over ranks.
     * X has 3 values per node at stride @p stride.
     */
    void
    projection_multipliers(const unsigned int n,
                           const double      *X,
                           const unsigned int stride,
                           const double      *w,
                           const double      *dA,
                           const double      *dL,
                           MPI_Comm           comm,
                           double            *lambda,
                           double            *mu)
    {
      double sums[13] = {};
      for (unsigned int a = 0; a < n; ++a)
        {
          const double *x  = X + stride * a;
          const double  xx = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
          sums[0] += w[a];
          for (unsigned int i = 0; i < 3; ++i)
            {
              sums[1 + i] += w[a] * x[i];
              for (unsigned int j = 0; j < 3; ++j)
                sums[4 + 3 * i + j] +=
                  w[a] * ((i == j ? xx : 0.) - x[i] * x[j]);
            }
        }
      Utilities::MPI::sum(ArrayView<const double>(sums, 13),
                          comm,
                          ArrayView<double>(sums, 13));
      const double *M1 = sums + 1;
      // [m]_x such that [m]_x y = m x y
      const double Mx[9] = {
        0, -M1[2], M1[1], M1[2], 0, -M1[0], -M1[1], M1[0], 0};
      double A[36], b[6];
      for (unsigned int i = 0; i < 3; ++i)
        {
          for (unsigned int j = 0; j < 3; ++j)
            {
              A[6 * i + j]           = sums[4 + 3 * i + j];
              A[6 * i + 3 + j]       = Mx[3 * i + j];
              A[6 * (3 + i) + j]     = -Mx[3 * i + j];
              A[6 * (3 + i) + 3 + j] = (i == j) ? sums[0] : 0.;
            }
          b[i]     = dA[i];
          b[3 + i] = dL[i];
        }
      dense_solve(6, A, b);
      for (unsigned int i = 0; i < 3; ++i)
        {
          lambda[i] = b[i];
          mu[i]     = b[3 + i];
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

  Solver::Solver(const RunParameters &parameters,
                 MPI_Comm             comm,
                 std::ostream        &log)
      : prm(parameters)
      , comm(comm)
      , pout(log, Utilities::MPI::this_mpi_process(comm) == 0)
      , computing_timer(comm, pout, TimerOutput::never, TimerOutput::wall_times)
  {
  }

  void
  Solver::setup()
  {
    TimerOutput::Scope scope(computing_timer, "setup");
    material =
      NeoHookean::from_young_poisson(prm.density, prm.young, prm.poisson);
    thermal_material = MieGruneisen::from_parameters(prm.density,
                                                     prm.young,
                                                     prm.poisson,
                                                     prm.specific_heat,
                                                     prm.expansion,
                                                     prm.theta_R,
                                                     prm.conductivity,
                                                     prm.mg_q);
    form.ale         = prm.is_ale();
    form.thermal     = prm.is_thermal();
    form.plastic     = prm.is_plastic();
    if (form.plastic)
      {
        JohnsonCook jc;
        jc.tau_y0           = prm.yield_stress;
        jc.H                = prm.hardening_modulus;
        jc.N                = prm.hardening_exponent;
        jc.C                = prm.rate_coefficient;
        jc.rate0            = prm.reference_rate;
        jc.M                = prm.softening_exponent;
        jc.theta_transition = prm.transition_temperature;
        jc.theta_melting    = prm.melting_temperature;
        plastic_material    = HenckyPlasticity::from_young_poisson(prm.density,
                                                                prm.young,
                                                                prm.poisson,
                                                                jc);
      }
    form.variant = prm.formulation == "ale_without_J" ?
                     Formulation::Variant::without_J :
                     (prm.formulation == "ale_without_F_J" ?
                        Formulation::Variant::without_F_J :
                        Formulation::Variant::complete);

    the_scene = make_scene(prm);
    if (prm.projection && the_scene.has_essential_conditions())
      throw InputError("D - Time/Angular momentum projection",
                       "true",
                       "false for a scene with clamped, roller or velocity "
                       "faces (support reactions change the angular momentum)");
    if (prm.projection && the_scene.body_force)
      throw InputError("D - Time/Angular momentum projection",
                       "true",
                       "false for a scene with a body force (it changes the "
                       "momenta)");
    // energy enters through prescribed velocities, body forces,
    // temperatures and sources: the growth check then compares E - W_ext
    // with E(0) where the work W_ext is tracked (total Lagrangian,
    // mechanical inputs only), and is off otherwise
    {
      bool thermal_input = static_cast<bool>(the_scene.entropy_source);
      for (const auto &f : the_scene.faces)
        if (f.prescribed_temperature && form.thermal)
          thermal_input = true;
      if (the_scene.dirichlet_temperature && form.thermal)
        thermal_input = true;
      // prescribed strains (dirichlet_deformation) change the stored energy
      // by what W_ext does not count
      if (the_scene.dirichlet_deformation)
        thermal_input = true;
      if (!the_scene.has_prescribed_velocity() && !the_scene.body_force &&
          !thermal_input)
        energy_accounting = EnergyAccounting::closed;
      else if (!form.ale && !thermal_input && !the_scene.dummy_region)
        energy_accounting = EnergyAccounting::work_tracked;
      else
        energy_accounting = EnergyAccounting::unchecked;
    }

    SphGraphParameters gp;
    gp.kernel              = Kernel::parse(prm.kernel);
    gp.h_over_dx           = prm.h_over_dx;
    gp.boundary_consistent = prm.boundary_consistent;
    gp.correction          = prm.correction == "mixed" ?
                               SphGraphParameters::Correction::mixed :
                               (prm.correction == "gradient" ?
                                  SphGraphParameters::Correction::gradient :
                                  SphGraphParameters::Correction::none);
    SphGraphDiagnostics diagnostics;
    pair_graph = build_sph_graph(the_scene.lattice, gp, comm, &diagnostics);
    if (gp.boundary_consistent)
      pout << "alesph: boundary-consistent pair vectors: "
           << diagnostics.consistency.iterations
           << " CG iterations, relative residual "
           << diagnostics.consistency.final_residual
           << (diagnostics.consistency.final_residual > 1e-12 ?
                 " (WARNING: not converged; linear exactness holds only to "
                 "this level)" :
                 "")
           << std::endl;

    wave_speed = form.thermal ? thermal_material.pressure_wave_speed() :
                                material.pressure_wave_speed();
    {
      double h2 = std::numeric_limits<double>::max();
      for (unsigned int a = 0; a < pair_graph.n_owned; ++a)
        for (unsigned int k = pair_graph.row_start[a];
             k < pair_graph.row_start[a + 1];
             ++k)
          {
            const double *xa = &pair_graph.chi[3 * a];
            const double *xb = &pair_graph.chi[3 * pair_graph.col[k]];
            double        d2 = 0;
            for (unsigned int i = 0; i < 3; ++i)
              d2 += (xb[i] - xa[i]) * (xb[i] - xa[i]);
            h2 = std::min(h2, d2);
          }
      h_min_referential = std::sqrt(Utilities::MPI::min(h2, comm));
    }
    stabilisation.rho    = material.rho;
    stabilisation.c_p    = wave_speed;
    stabilisation.c_s    = material.shear_wave_speed();
    stabilisation.factor = prm.stabilisation;
    stabilisation.reconstruction =
      prm.reconstruction == "linear_limited" ?
        Stabilisation::Reconstruction::linear_limited :
        (prm.reconstruction == "linear" ?
           Stabilisation::Reconstruction::linear :
           Stabilisation::Reconstruction::constant);

    // layout of the ghosted node vector: only what the formulation needs
    stride       = form.ale ? 24 : 15;
    theta_offset = stride;
    eta_offset   = stride + 1;
    if (form.thermal)
      stride += 2;
    gstride = form.thermal ? 12 : 9;

    const unsigned int n = pair_graph.n_owned;
    pair_graph.reinit_vector(nv, stride);
    pair_graph.reinit_vector(gv, gstride);
    p.assign(3 * n, 0.);
    F_phi.assign(9 * n, 0.);
    F.assign(9 * n, 0.);
    J.assign(n, 1.);
    force.assign(3 * n, 0.);
    x0.assign(3 * n, 0.);
    v_n.assign(3 * n, 0.);
    v_1 = v_2 = v_n;
    if (form.ale)
      {
        F_psi.assign(9 * n, 0.);
        J_psi.assign(n, 1.);
        psi.assign(3 * n, 0.);
        dJ.assign(n, 0.);
        grad_vw.assign(18 * n, 0.);
      }
    in_dirichlet_layer.assign(n, 0);
    is_dummy.assign(n, 0);
    for (unsigned int a = 0; a < n; ++a)
      {
        const Point<3> chi(pair_graph.chi[3 * a],
                           pair_graph.chi[3 * a + 1],
                           pair_graph.chi[3 * a + 2]);
        if (the_scene.dummy_region)
          is_dummy[a] = the_scene.dummy_region(chi);
        if (the_scene.dirichlet_region)
          in_dirichlet_layer[a] = the_scene.dirichlet_region(chi);
        AssertThrow(!is_dummy[a] || in_dirichlet_layer[a],
                    ExcMessage("scene '" + the_scene.name +
                               "': a dummy particle outside the Dirichlet "
                               "region would carry no data"));
      }
    driven_nodes.clear();
    for (unsigned int a = 0; a < n; ++a)
      {
        bool driven = the_scene.dirichlet_velocity && in_dirichlet_layer[a];
        for (unsigned int f = 0; f < the_scene.faces.size(); ++f)
          if ((pair_graph.faces[a] & (1u << f)) &&
              the_scene.faces[f].type == FaceCondition::Type::velocity)
            driven = true;
        if (driven)
          driven_nodes.push_back(a);
      }
    if (form.ale && the_scene.ale_space)
      {
        const unsigned int nm = the_scene.ale_n_modes;
        ale_modes.resize(3 * nm * n);
        for (unsigned int a = 0; a < n; ++a)
          {
            const double *chi = &pair_graph.chi[3 * a];
            the_scene.ale_space(Point<3>(chi[0], chi[1], chi[2]),
                                &ale_modes[3 * nm * a]);
          }
      }
    if (form.thermal)
      {
        eta.assign(n, 0.);
        deta.assign(n, 0.);
        grad_theta.assign(3 * n, 0.);
      }
    if (form.plastic)
      {
        plastic_state.assign(n, HenckyPlasticity::State());
        plastic_state0 = plastic_trial = plastic_state;
        plastic_step_dissipation.assign(n, 0.);
      }

    double *s = nv.begin();
    for (unsigned int a = 0; a < n; ++a)
      {
        const double  *chi = &pair_graph.chi[3 * a];
        const Point<3> X(chi[0], chi[1], chi[2]);
        const auto     v0 = the_scene.initial_velocity(X);
        for (unsigned int i = 0; i < 3; ++i)
          {
            s[stride * a + i]      = v0[i];
            s[stride * a + 12 + i] = chi[i];
            F_phi[9 * a + 4 * i]   = 1.;
            if (form.ale)
              {
                F_psi[9 * a + 4 * i] = 1.;
                psi[3 * a + i]       = chi[i];
              }
          }
        if (the_scene.initial_position)
          {
            const Point<3> x = the_scene.initial_position(X);
            for (unsigned int i = 0; i < 3; ++i)
              s[stride * a + 12 + i] = x[i];
          }
        if (the_scene.initial_deformation)
          the_scene.initial_deformation(X, &F_phi[9 * a]); // F_Psi = I
        // initial temperature theta_R unless the scene says otherwise
        if (form.thermal && the_scene.initial_temperature)
          eta[a] = thermal_material.entropy(tensor::det(&F_phi[9 * a]),
                                            the_scene.initial_temperature(X));
      }
    for (unsigned int a = 0; a < n; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        p[3 * a + i] = material.rho * s[stride * a + i];
    t = 0;
    dispatch_derived();
    if (form.plastic) // an initial deformation beyond yield returns at once
      plastic_state = plastic_trial;

    // probes: the body's particle nearest to each probe point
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
            if (d < best && !is_dummy[a])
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
    {
      const Monitors m0 = compute_monitors();
      initial_energy    = m0.total_energy;
      // a free body (the projection is refused otherwise) keeps these
      for (unsigned int i = 0; i < 3; ++i)
        {
          initial_linear_momentum[i]  = m0.linear_momentum[i];
          initial_angular_momentum[i] = m0.angular_momentum[i];
        }
    }

    pout << "alesph: scene " << the_scene.name << ", " << pair_graph.n_global
         << " particles on " << Utilities::MPI::n_mpi_processes(comm)
         << " rank(s), " << Utilities::MPI::sum(pair_graph.n_pairs(), comm)
         << " stored pairs, h = " << pair_graph.h << " m; formulation "
         << prm.formulation << (form.thermal ? ", thermal" : ", isothermal")
         << std::endl;
  }

  bool
  Solver::prescribed_velocity(const unsigned int a,
                              const double       time,
                              double            *v) const
  {
    // prescribed data belong to material points: X = Psi_a with ALE
    const double  *chi = form.ale ? &psi[3 * a] : &pair_graph.chi[3 * a];
    const Point<3> X(chi[0], chi[1], chi[2]);
    if (the_scene.dirichlet_velocity && in_dirichlet_layer[a])
      {
        the_scene.dirichlet_velocity(X, time, v);
        return true;
      }
    const std::uint32_t mask = pair_graph.faces[a];
    if (mask == 0)
      return false;
    const auto &faces = the_scene.faces;
    bool        clamp = false, full = false;
    for (unsigned int f = 0; f < faces.size(); ++f)
      if ((mask & (1u << f)) && faces[f].type == FaceCondition::Type::velocity)
        {
          faces[f].velocity->set_time(time);
          for (unsigned int i = 0; i < 3; ++i)
            v[i] = faces[f].velocity->value(X, i);
          full = true;
        }
    for (unsigned int f = 0; f < faces.size(); ++f)
      if (mask & (1u << f))
        {
          if (faces[f].type == FaceCondition::Type::roller)
            {
              const auto   nrm = the_scene.lattice.normal(f, X);
              const double vn  = v[0] * nrm[0] + v[1] * nrm[1] + v[2] * nrm[2];
              for (unsigned int i = 0; i < 3; ++i)
                v[i] -= vn * nrm[i];
            }
          else if (faces[f].type == FaceCondition::Type::clamped)
            clamp = true;
        }
    if (clamp)
      v[0] = v[1] = v[2] = 0.;
    return full || clamp;
  }

  void
  Solver::apply_boundary_conditions(const double time)
  {
    const unsigned int n = pair_graph.n_owned;
    double            *s = nv.begin();
    for (unsigned int a = 0; a < n; ++a)
      if (pair_graph.faces[a] != 0 || in_dirichlet_layer[a])
        prescribed_velocity(a, time, s + stride * a);
  }

  double
  Solver::external_power() const
  {
    // v . (m dv_D/dt - F) at the driven nodes, F = T + Omega f the force of
    // this stage, m = rho Omega (total Lagrangian); dv_D/dt by a central
    // difference of the prescribed data
    // (one-sided, second order, before t = eps: the data need not exist
    // for t < 0)
    const double *s       = nv.begin();
    const double  eps     = 1e-7 * std::max(prm.end_time, 1e-300);
    const bool    central = t >= eps;
    double        power   = stage_body_power;
    for (const unsigned int a : driven_nodes)
      {
        const double *v     = s + stride * a;
        double        v1[3] = {v[0], v[1], v[2]}, v2[3] = {v[0], v[1], v[2]};
        double        dvdt[3];
        if (central)
          {
            prescribed_velocity(a, t + eps, v1);
            prescribed_velocity(a, t - eps, v2);
            for (unsigned int i = 0; i < 3; ++i)
              dvdt[i] = (v1[i] - v2[i]) / (2. * eps);
          }
        else
          {
            prescribed_velocity(a, t + eps, v1);
            prescribed_velocity(a, t + 2. * eps, v2);
            for (unsigned int i = 0; i < 3; ++i)
              dvdt[i] = (-3. * v[i] + 4. * v1[i] - v2[i]) / (2. * eps);
          }
        const double m = material.rho * pair_graph.volume[a];
        for (unsigned int i = 0; i < 3; ++i)
          power += v[i] * (m * dvdt[i] - force[3 * a + i]);
      }
    return power;
  }

  namespace
  {
    /** Smallest singular value of a 3x3 matrix (row-major). */
    double
    smallest_singular_value(const double *A)
    {
      SymmetricTensor<2, 3> C; // A^T A
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = i; j < 3; ++j)
          for (unsigned int k = 0; k < 3; ++k)
            C[i][j] += A[3 * k + i] * A[3 * k + j];
      return std::sqrt(std::max(eigenvalues(C)[2], 0.)); // descending order
    }
  } // namespace

  /**
   * Time step of (70), dt = alpha_CFL h_min / max_a c_p^chi,a, with h_min
   * the smallest referential distance between neighbours (fixed) and the
   * referential pressure wave speed bounded per node in two steps:
   * - material speed at finite strain: a front with material normal N_X
   *   that moves at U_x through the spatial configuration moves at
   *   U_X = U_x |F^-T N_X| through the material one (phi(x) = f(X(x)),
   *   grad_x = F^-T grad_X), so U_X <= c_p / sigma_min(F), c_p the
   *   small-strain speed standing in for the spatial one (an estimate, not
   *   a bound for every model: the Hencky volumetric tangent
   *   kappa (1 - ln J) is a few percent stiffer under impact pressures, and
   *   alpha_CFL = 0.9 is the margin);
   * - referential speed, (18): U_chi = |H_Psi N| / J_Psi (U_X - W . N_X)
   *   (the extracted (18) prints the same symbol for both normals; the
   *   reading follows in the same way from grad_chi = F_Psi^T grad_X), and
   *   |H_Psi N| / J_Psi = |F_Psi^-T N| <= 1 / sigma_min(F_Psi), so
   *   c_p^chi <= (c_p / sigma_min(F) + |W|) / sigma_min(F_Psi).
   * In the total Lagrangian form F_Psi = I and W = 0. The current distances
   * between particles do not enter: the discrete operators live on the
   * referential configuration, and particles that clump in the current one
   * (at the Taylor bar's wall) do not limit the step.
   */
  double
  Solver::compute_time_step()
  {
    nv.update_ghost_values();
    const double      *s     = nv.begin();
    const unsigned int n     = pair_graph.n_owned;
    double             c_ref = wave_speed; // largest c_p^chi
    for (unsigned int a = 0; a < n; ++a)
      {
        double c = wave_speed / std::max(smallest_singular_value(&F[9 * a]),
                                         1e-300);
        if (form.ale)
          {
            const double *W = s + stride * a + 18;
            c               = (c + std::sqrt(W[0] * W[0] + W[1] * W[1] +
                                             W[2] * W[2])) /
                std::max(smallest_singular_value(&F_psi[9 * a]), 1e-300);
          }
        c_ref = std::max(c_ref, c);
      }
    c_ref = Utilities::MPI::max(c_ref, comm);
    return prm.cfl * h_min_referential / c_ref;
  }

  template <bool ALE, bool THERMAL>
  void
  Solver::evaluate_rhs(const unsigned int stage)
  {
    // the node and gradient strides of this formulation, as constants
    constexpr unsigned int NS = (ALE ? 24 : 15) + (THERMAL ? 2 : 0);
    constexpr unsigned int GS = THERMAL ? 12 : 9;
    Assert(NS == stride && GS == gstride, ExcInternalError());
    const double *s = nv.begin();
    {
      TimerOutput::Scope scope(computing_timer, "pair loop: gradient");
      if constexpr (ALE)
        pair_loops::ale_gradients(
          pair_graph, s, stride, gv.begin(), gstride, grad_vw.data());
      else
        pair_loops::velocity_gradient<NS, GS>(
          pair_graph, s, stride, gv.begin(), gstride);
      if constexpr (THERMAL)
        {
          pair_loops::component_gradient<1>(
            pair_graph, s, stride, theta_offset, grad_theta.data(), 3);
          // Fourier (16) in the referential description:
          // Q = -h J_Phi^{-1} H_Phi^T H_Phi grad theta
          const double h = thermal_material.conductivity;
          for (unsigned int a = 0; a < pair_graph.n_owned; ++a)
            {
              double H[9];
              tensor::cofactor(&F_phi[9 * a], H);
              const double  Jphi = tensor::det(&F_phi[9 * a]);
              const double *gt   = &grad_theta[3 * a];
              double        y[3], Q[3] = {0, 0, 0};
              tensor::vmult(H, gt, y); // H grad theta
              for (unsigned int i = 0; i < 3; ++i)
                for (unsigned int j = 0; j < 3; ++j)
                  Q[i] += H[3 * j + i] * y[j]; // H^T (H grad theta)
              double *out = gv.begin() + gstride * a + 9;
              for (unsigned int i = 0; i < 3; ++i)
                out[i] = -h / Jphi * Q[i];
            }
        }
    }
    {
      TimerOutput::Scope scope(computing_timer, "ghost exchange");
      gv.update_ghost_values();
    }
    {
      TimerOutput::Scope scope(computing_timer, "pair loop: forces");
      stage_dissipation[stage] =
        pair_loops::internal_forces<NS, GS>(pair_graph,
                                            s,
                                            stride,
                                            gv.begin(),
                                            gstride,
                                            stabilisation,
                                            force.data());
    }
    // sources at the material points of the nodes, at the state's time t:
    // Omega_a f_chi (47a) and Omega_a J_Psi s / theta (47e); not on dummy
    // particles, whose state is prescribed
    stage_body_power = 0.;
    if (the_scene.body_force)
      {
        TimerOutput::Scope scope(computing_timer, "scene sources");
        for (unsigned int a = 0; a < pair_graph.n_owned; ++a)
          if (!is_dummy[a])
            {
              const double *X  = ALE ? &psi[3 * a] : &pair_graph.chi[3 * a];
              const double  Jp = ALE ? J_psi[a] : 1.;
              double        f[3];
              the_scene.body_force(Point<3>(X[0], X[1], X[2]), t, f);
              for (unsigned int i = 0; i < 3; ++i)
                {
                  force[3 * a + i] += pair_graph.volume[a] * Jp * f[i];
                  stage_body_power +=
                    pair_graph.volume[a] * Jp * f[i] * s[stride * a + i];
                }
            }
      }
    if constexpr (ALE || THERMAL)
      {
        TimerOutput::Scope scope(computing_timer, "pair loop: transport");
        pair_loops::transport_fluxes<ALE, THERMAL>(pair_graph,
                                                   s,
                                                   stride,
                                                   21,
                                                   eta_offset,
                                                   theta_offset,
                                                   gv.begin(),
                                                   gstride,
                                                   dJ.data(),
                                                   deta.data());
      }
    if constexpr (THERMAL)
      if (the_scene.entropy_source)
        {
          TimerOutput::Scope scope(computing_timer, "scene sources");
          for (unsigned int a = 0; a < pair_graph.n_owned; ++a)
            if (!is_dummy[a])
              {
                const double *X  = ALE ? &psi[3 * a] : &pair_graph.chi[3 * a];
                const double  Jp = ALE ? J_psi[a] : 1.;
                deta[a] +=
                  pair_graph.volume[a] * Jp *
                  the_scene.entropy_source(Point<3>(X[0], X[1], X[2]), t) /
                  s[stride * a + theta_offset];
              }
        }
  }

  void
  Solver::dispatch_rhs(const unsigned int stage)
  {
    if (form.ale)
      form.thermal ? evaluate_rhs<true, true>(stage) :
                     evaluate_rhs<true, false>(stage);
    else
      form.thermal ? evaluate_rhs<false, true>(stage) :
                     evaluate_rhs<false, false>(stage);
  }

  void
  Solver::evaluate_forces(std::vector<double> &forces)
  {
    nv.update_ghost_values();
    dispatch_rhs(0);
    forces = force;
  }

  template <bool ALE, bool THERMAL>
  void
  Solver::rk_update(const unsigned int stage, const double dt)
  {
    const unsigned int n  = pair_graph.n_owned;
    double            *s  = nv.begin();
    const double       ac = SspRk3::a[stage], bc = SspRk3::b[stage];
    const double      *g    = gv.begin();
    const bool evolve_F_psi = form.variant != Formulation::Variant::without_F_J;
    const bool evolve_J_psi = form.variant == Formulation::Variant::complete;
    for (unsigned int a = 0; a < n; ++a)
      {
        const double inv_vol = dt / pair_graph.volume[a];
        for (unsigned int i = 0; i < 3; ++i)
          {
            p[3 * a + i] = ac * p0[3 * a + i] +
                           bc * (p[3 * a + i] + inv_vol * force[3 * a + i]);
            // Phi moves with v_hat (ALE) or v (total Lagrangian), (53a)
            const double rate =
              ALE ? s[stride * a + 15 + i] : s[stride * a + i];
            double &x = s[stride * a + 12 + i];
            x         = ac * x0[3 * a + i] + bc * (x + dt * rate);
          }
        // (47b): F_Phi from grad v_hat (ALE) or grad v
        const double *gphi = ALE ? &grad_vw[18 * a] : g + gstride * a;
        for (unsigned int i = 0; i < 9; ++i)
          F_phi[9 * a + i] =
            ac * F0[9 * a + i] + bc * (F_phi[9 * a + i] + dt * gphi[i]);
        if constexpr (ALE)
          {
            for (unsigned int i = 0; i < 3; ++i)
              psi[3 * a + i] =
                ac * psi0[3 * a + i] +
                bc * (psi[3 * a + i] + dt * s[stride * a + 18 + i]);
            if (evolve_F_psi) // (47c)
              for (unsigned int i = 0; i < 9; ++i)
                F_psi[9 * a + i] =
                  ac * F_psi0[9 * a + i] +
                  bc * (F_psi[9 * a + i] + dt * grad_vw[18 * a + 9 + i]);
            if (evolve_J_psi) // (47d)
              J_psi[a] = ac * J0[a] + bc * (J_psi[a] + inv_vol * dJ[a]);
          }
        if constexpr (THERMAL) // (47e)
          eta[a] = ac * eta0[a] + bc * (eta[a] + inv_vol * deta[a]);
      }
  }

  void
  Solver::dispatch_update(const unsigned int stage, const double dt)
  {
    if (form.ale)
      form.thermal ? rk_update<true, true>(stage, dt) :
                     rk_update<true, false>(stage, dt);
    else
      form.thermal ? rk_update<false, true>(stage, dt) :
                     rk_update<false, false>(stage, dt);
  }

  template <bool ALE, bool THERMAL>
  void
  Solver::update_derived()
  {
    // Algorithm 1 step 8-10 at time t: W, F = F_Phi F_Psi^{-1},
    // v = p / (J_Psi rho), strong conditions, v_hat = v + F W, theta, P and
    // the ALE flux P_chi = (P + p_X (x) W) H_Psi, g = H_Psi^T W.
    const unsigned int n   = pair_graph.n_owned;
    double            *s   = nv.begin();
    const double       rho = material.rho;
    const unsigned int nm  = the_scene.ale_n_modes;
    double             coef[8];
    if (ALE && !ale_modes.empty())
      the_scene.ale_time(t, coef);
    for (unsigned int a = 0; a < n; ++a)
      {
        double *Fa = &F[9 * a];
        double  Jp = 1.;
        if (the_scene.dirichlet_deformation && in_dirichlet_layer[a])
          {
            // exact strain on the Dirichlet nodes: F_Phi = F(Psi_a, t) F_Psi
            const double *X = ALE ? &psi[3 * a] : &pair_graph.chi[3 * a];
            double        Fex[9];
            the_scene.dirichlet_deformation(Point<3>(X[0], X[1], X[2]), t, Fex);
            if constexpr (ALE)
              tensor::mult(Fex, &F_psi[9 * a], &F_phi[9 * a]);
            else
              for (unsigned int i = 0; i < 9; ++i)
                F_phi[9 * a + i] = Fex[i];
          }
        if constexpr (ALE)
          {
            double *W = s + stride * a + 18;
            if (!ale_modes.empty())
              {
                const double *M = &ale_modes[3 * nm * a];
                for (unsigned int i = 0; i < 3; ++i)
                  {
                    W[i] = 0.;
                    for (unsigned int m = 0; m < nm; ++m)
                      W[i] += coef[m] * M[3 * m + i];
                  }
              }
            else
              {
                const double *chi = &pair_graph.chi[3 * a];
                const auto    Wf =
                  the_scene.ale_velocity(Point<3>(chi[0], chi[1], chi[2]), t);
                for (unsigned int i = 0; i < 3; ++i)
                  W[i] = Wf[i];
              }
            // Algorithm 1 step 9: W tangential on the boundary, so that the
            // nodes' material points stay on the material boundary (a no-op
            // for the motion (79), tangential by construction; it matters
            // for muParser motions)
            if (const std::uint32_t mask = pair_graph.faces[a])
              {
                const double  *chi = &pair_graph.chi[3 * a];
                const Point<3> X(chi[0], chi[1], chi[2]);
                for (unsigned int f = 0; f < the_scene.lattice.n_faces; ++f)
                  if (mask & (1u << f))
                    {
                      const auto   nrm = the_scene.lattice.normal(f, X);
                      const double wn =
                        W[0] * nrm[0] + W[1] * nrm[1] + W[2] * nrm[2];
                      for (unsigned int i = 0; i < 3; ++i)
                        W[i] -= wn * nrm[i];
                    }
              }
            double *Fpsi = &F_psi[9 * a];
            if (form.variant == Formulation::Variant::without_F_J)
              {
                for (unsigned int i = 0; i < 9; ++i)
                  Fpsi[i] = (i % 4 == 0) ? 1. : 0.;
                J_psi[a] = 1.;
              }
            else if (form.variant == Formulation::Variant::without_J)
              J_psi[a] = tensor::det(Fpsi);
            double Fpsi_inv[9];
            tensor::invert(Fpsi, Fpsi_inv);
            tensor::mult(&F_phi[9 * a], Fpsi_inv, Fa);
            Jp = J_psi[a];
          }
        else
          for (unsigned int i = 0; i < 9; ++i)
            Fa[i] = F_phi[9 * a + i];
        for (unsigned int i = 0; i < 3; ++i)
          s[stride * a + i] = p[3 * a + i] / (Jp * rho);
      }
    apply_boundary_conditions(t);
    const auto &faces = the_scene.faces;
    for (unsigned int a = 0; a < n; ++a)
      {
        double      *node = s + stride * a;
        const double Jp   = ALE ? J_psi[a] : 1.;
        for (unsigned int i = 0; i < 3; ++i)
          p[3 * a + i] = Jp * rho * node[i];
        double P[9];
        if constexpr (THERMAL)
          {
            double eta_X = eta[a] / Jp;
            // strong temperature conditions (Algorithm 1 step 9)
            const std::uint32_t mask = pair_graph.faces[a];
            if (mask)
              for (unsigned int f = 0; f < faces.size(); ++f)
                if ((mask & (1u << f)) && faces[f].prescribed_temperature)
                  {
                    double theta_B = faces[f].temperature;
                    if (faces[f].temperature_function)
                      {
                        const double *X =
                          ALE ? &psi[3 * a] : &pair_graph.chi[3 * a];
                        theta_B = faces[f].temperature_function(
                          Point<3>(X[0], X[1], X[2]), t);
                      }
                    eta_X =
                      thermal_material.entropy(tensor::det(&F[9 * a]), theta_B);
                    eta[a] = Jp * eta_X;
                  }
            if (the_scene.dirichlet_temperature && in_dirichlet_layer[a])
              {
                const double *X = ALE ? &psi[3 * a] : &pair_graph.chi[3 * a];
                eta_X =
                  thermal_material.entropy(tensor::det(&F[9 * a]),
                                           the_scene.dirichlet_temperature(
                                             Point<3>(X[0], X[1], X[2]), t));
                eta[a] = Jp * eta_X;
              }
            double theta;
            J[a] = thermal_material.stress(&F[9 * a], eta_X, P, theta);
            node[theta_offset] = theta;
            node[eta_offset]   = eta_X;
          }
        else if (form.plastic)
          {
            // return mapping (73) from the state at t^n over the stage's
            // time since t^n, at the reference temperature (isothermal)
            HenckyPlasticity::Update info;
            J[a]                        = plastic_material.stress(&F[9 * a],
                                           plastic_state[a],
                                           plastic_stage_dt,
                                           prm.theta_R,
                                           plastic_trial[a],
                                           P,
                                           &info);
            plastic_step_dissipation[a] = info.dissipation;
          }
        else
          J[a] = material.stress(&F[9 * a], P);
        if constexpr (ALE)
          {
            const double *W = node + 18;
            double        FW[3];
            tensor::vmult(&F[9 * a], W, FW);
            for (unsigned int i = 0; i < 3; ++i)
              node[15 + i] = node[i] + FW[i];
            double H[9];
            tensor::cofactor(&F_psi[9 * a], H);
            double g[3] = {0, 0, 0}; // H^T W
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = 0; j < 3; ++j)
                g[i] += H[3 * j + i] * W[j];
            // P_chi = P H_Psi + p_X (x) g, p_X = rho v
            double PH[9];
            tensor::mult(P, H, PH);
            for (unsigned int i = 0; i < 3; ++i)
              {
                node[21 + i] = g[i];
                for (unsigned int j = 0; j < 3; ++j)
                  node[3 + 3 * i + j] = PH[3 * i + j] + rho * node[i] * g[j];
              }
          }
        else
          for (unsigned int i = 0; i < 9; ++i)
            node[3 + i] = P[i];
      }
  }

  void
  Solver::dispatch_derived()
  {
    if (form.ale)
      form.thermal ? update_derived<true, true>() :
                     update_derived<true, false>();
    else
      form.thermal ? update_derived<false, true>() :
                     update_derived<false, false>();
  }

  double
  Solver::step()
  {
    double dt;
    {
      TimerOutput::Scope scope(computing_timer, "time step (CFL)");
      dt = compute_time_step(); // also brings ghosts up to date for stage 1
    }
    if (dt_first == 0.)
      dt_first = dt;
    else if (!(dt >= 1e-9 * dt_first))
      {
        // the step (70) collapsed: some particle's F has nearly lost rank
        const unsigned int n    = pair_graph.n_owned;
        double             smin = std::numeric_limits<double>::max();
        unsigned int       amin = 0;
        for (unsigned int a = 0; a < n; ++a)
          {
            const double sa = smallest_singular_value(&F[9 * a]);
            if (sa < smin)
              {
                smin = sa;
                amin = a;
              }
          }
        const double       gmin  = Utilities::MPI::min(smin, comm);
        const unsigned int rank  = Utilities::MPI::this_mpi_process(comm);
        const unsigned int owner = Utilities::MPI::min(
          smin == gmin && n > 0 ? rank : (1u << 30), comm);
        std::ostringstream where;
        if (owner == rank)
          where << "particle " << pair_graph.lattice_id[amin]
                << " (referential " << format_point(&pair_graph.chi[3 * amin])
                << ") has sigma_min(F) = " << smin;
        std::ostringstream msg;
        msg << "Instability at t = " << t << " s, step " << step_number
            << ": the time step (70) fell to " << dt << " s, below 1e-9 of the "
            << "first one (" << dt_first << " s): "
            << Utilities::MPI::broadcast(comm, where.str(), owner)
            << ", so its finite-strain wave speed c_p / sigma_min(F) "
               "diverges.";
        if (prm.write_vtu && std::filesystem::exists(prm.output_directory))
          write_output();
        throw InstabilityError(msg.str() +
                               " The last good state was written to " +
                               prm.output_directory + ".");
      }
    if (t + dt > prm.end_time)
      dt = std::max(prm.end_time - t, 1e-6 * dt);
    const unsigned int n = pair_graph.n_owned;
    double            *s = nv.begin();
    p0                   = p;
    F0                   = F_phi;
    if (form.ale)
      {
        F_psi0 = F_psi;
        J0     = J_psi;
        psi0   = psi;
      }
    if (form.thermal)
      eta0 = eta;
    for (unsigned int a = 0; a < n; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        {
          x0[3 * a + i]  = s[stride * a + 12 + i];
          v_n[3 * a + i] = s[stride * a + i];
        }
    dissipation_accumulated0 = dissipation_accumulated;
    if (form.plastic)
      {
        plastic_state0                   = plastic_state;
        plastic_dissipation_accumulated0 = plastic_dissipation_accumulated;
      }
    external_work0     = external_work;
    max_external_work0 = max_external_work;

    // SSP-RK3 (69): U = a U^n + b (U + dt R(U)); strong boundary conditions
    // and the prescribed W of stage s at t^n + c_s dt.
    const double t_start = t;
    for (unsigned int stage = 0; stage < SspRk3::n_stages; ++stage)
      {
        if (stage > 0)
          {
            TimerOutput::Scope scope(computing_timer, "ghost exchange");
            nv.update_ghost_values();
          }
        dispatch_rhs(stage);
        if (energy_accounting == EnergyAccounting::work_tracked)
          stage_power[stage] = external_power();
        if (prm.projection && !form.ale)
          project_angular_momentum(stage, dt);
        {
          TimerOutput::Scope scope(computing_timer, "update");
          dispatch_update(stage, dt);
          t                = t_start + SspRk3::c[stage] * dt;
          plastic_stage_dt = SspRk3::c[stage] * dt;
          dispatch_derived();
        }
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
    if (form.plastic)
      {
        // the last stage's return mapping (at t^n + dt) is the step's (73)
        plastic_state = plastic_trial;
        double d      = 0.;
        for (unsigned int a = 0; a < n; ++a)
          if (!is_dummy[a])
            d += pair_graph.volume[a] * plastic_step_dissipation[a];
        plastic_dissipation_accumulated += Utilities::MPI::sum(d, comm);
      }
    if (prm.projection && form.ale)
      project_momenta(initial_linear_momentum, initial_angular_momentum);

    Utilities::MPI::sum(ArrayView<const double>(stage_dissipation, 3),
                        comm,
                        ArrayView<double>(stage_dissipation, 3));
    dissipation_rate = 0.;
    for (unsigned int k = 0; k < SspRk3::n_stages; ++k)
      dissipation_rate += SspRk3::weight[k] * stage_dissipation[k];
    dissipation_accumulated += dt * dissipation_rate;
    if (energy_accounting == EnergyAccounting::work_tracked)
      {
        Utilities::MPI::sum(ArrayView<const double>(stage_power, 3),
                            comm,
                            ArrayView<double>(stage_power, 3));
        for (unsigned int k = 0; k < SspRk3::n_stages; ++k)
          external_work += dt * SspRk3::weight[k] * stage_power[k];
        max_external_work =
          std::max(max_external_work, std::abs(external_work));
      }

    check_state();
    track_probes();
    return dt;
  }

  void
  Solver::restore_base_state()
  {
    const unsigned int n = pair_graph.n_owned;
    double            *s = nv.begin();
    p                    = p0;
    F_phi                = F0;
    if (form.ale)
      {
        F_psi = F_psi0;
        J_psi = J0;
        psi   = psi0;
      }
    if (form.thermal)
      eta = eta0;
    t -= dt_last;
    for (unsigned int a = 0; a < n; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        s[stride * a + 12 + i] = x0[3 * a + i];
    if (form.plastic) // before P is evaluated again from it
      {
        plastic_state                   = plastic_state0;
        plastic_dissipation_accumulated = plastic_dissipation_accumulated0;
        plastic_stage_dt                = 0.;
      }
    dispatch_derived();
    --step_number;
    dissipation_accumulated = dissipation_accumulated0;
    external_work     = external_work0;
    max_external_work = max_external_work0;
  }

  void
  Solver::project_angular_momentum(const unsigned int stage, const double dt)
  {
    TimerOutput::Scope scope(computing_timer, "angular momentum projection");
    // Stage positions of (75): they make the angular momentum of a free body
    // after the whole SSP-RK3 step exactly that before it (derivation in
    // doc/architecture.md). Total Lagrangian only (v = p / rho).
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
    // required changes: the projected forces sum to zero, and so do their
    // moments about the stage positions
    double fm[6] = {0, 0, 0, 0, 0, 0};
    for (unsigned int a = 0; a < n; ++a)
      {
        double c[3];
        tensor::cross(&X[3 * a], &force[3 * a], c);
        for (unsigned int i = 0; i < 3; ++i)
          {
            fm[i] -= c[i];
            fm[3 + i] -= force[3 * a + i];
          }
      }
    Utilities::MPI::sum(ArrayView<const double>(fm, 6),
                        comm,
                        ArrayView<double>(fm, 6));
    double lambda[3], mu[3];
    projection_multipliers(
      n, X.data(), 3, pair_graph.volume.data(), fm, fm + 3, comm, lambda, mu);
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
  Solver::first_piola(const unsigned int a, double *P) const
  {
    const double *node = nv.begin() + stride * a;
    if (form.ale)
      {
        // P_chi = P H_Psi + p_X (x) g, so P = (P_chi - rho v (x) g) H_Psi^{-1}
        const double *Pchi = node + 3;
        const double *g    = node + 21;
        double        A[9], H[9], Hinv[9];
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            A[3 * i + j] = Pchi[3 * i + j] - material.rho * node[i] * g[j];
        tensor::cofactor(&F_psi[9 * a], H);
        tensor::invert(H, Hinv);
        tensor::mult(A, Hinv, P);
      }
    else
      for (unsigned int i = 0; i < 9; ++i)
        P[i] = node[3 + i];
  }

  Solver::FieldErrors
  Solver::l2_errors(const ExactSolution                         &exact,
                    const std::function<bool(const Point<3> &)> &region) const
  {
    double             sums[7] = {};
    const unsigned int n       = pair_graph.n_owned;
    for (unsigned int a = 0; a < n; ++a)
      {
        if (is_dummy[a])
          continue;
        const double *X = form.ale ? &psi[3 * a] : &pair_graph.chi[3 * a];
        if (region)
          {
            const double *chi = &pair_graph.chi[3 * a];
            if (!region(Point<3>(chi[0], chi[1], chi[2])))
              continue;
          }
        double v[3], P[9], theta = thermal_material.theta_R, Ph[9];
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
        const double th =
          form.thermal ? temperature(a) : thermal_material.theta_R;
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

  void
  Solver::project_momenta(const double *L_target, const double *A_target)
  {
    TimerOutput::Scope scope(computing_timer, "angular momentum projection");
    // With ALE motion the stage positions that make (75) exact would need
    // J_Psi of the later stages (v = p / (J_Psi rho)); instead the momenta
    // after the step get the least-squares correction
    // p_a += lambda x Phi_a + mu (the structure of (77)) that restores
    // sum Omega p = L^n and sum Omega Phi x p = A^n, with the 6x6 system of
    // (78) at the new positions.
    const unsigned int n    = pair_graph.n_owned;
    const double      *s    = nv.begin();
    double             d[6] = {0, 0, 0, 0, 0, 0}; // dA, dL
    for (unsigned int a = 0; a < n; ++a)
      {
        const double w = pair_graph.volume[a];
        double       c[3];
        tensor::cross(s + stride * a + 12, &p[3 * a], c);
        for (unsigned int i = 0; i < 3; ++i)
          {
            d[i] -= w * c[i];
            d[3 + i] -= w * p[3 * a + i];
          }
      }
    Utilities::MPI::sum(ArrayView<const double>(d, 6),
                        comm,
                        ArrayView<double>(d, 6));
    for (unsigned int i = 0; i < 3; ++i)
      {
        d[i] += A_target[i];
        d[3 + i] += L_target[i];
      }
    double lambda[3], mu[3];
    projection_multipliers(
      n, s + 12, stride, pair_graph.volume.data(), d, d + 3, comm, lambda, mu);
    for (unsigned int a = 0; a < n; ++a)
      {
        double c[3];
        tensor::cross(lambda, s + stride * a + 12, c);
        for (unsigned int i = 0; i < 3; ++i)
          p[3 * a + i] += c[i] + mu[i];
      }
    dispatch_derived(); // v, v_hat and P_chi from the corrected momenta
  }

  void
  Solver::check_state()
  {
    const unsigned int n = pair_graph.n_owned;
    const double      *s = nv.begin();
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
        else if (form.ale && !(J_psi[a] > 0.))
          what = "J_Psi = " + std::to_string(J_psi[a]) +
                 " <= 0 (the ALE motion inverted the material map)";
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
    else if (energy_accounting != EnergyAccounting::unchecked)
      {
        // E - W_ext = E(0) - D <= E(0) (W_ext = 0 for a closed body), up to
        // the time discretisation error; the tolerance is relative to the
        // larger of E(0) and the work put in so far
        const Monitors m     = compute_monitors();
        const double   work  = external_work;
        const double   scale = std::max(initial_energy, max_external_work);
        if (scale > 0. && !(m.total_energy - work - initial_energy <=
                            prm.energy_tolerance * scale))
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
                << ": total energy " << m.total_energy << " J";
            if (energy_accounting == EnergyAccounting::work_tracked)
              msg << " minus the external work " << work << " J";
            msg << " exceeds the initial " << initial_energy << " J by more "
                << "than the tolerance H - Stability/Energy growth tolerance = "
                << prm.energy_tolerance << " (relative to " << scale << " J)"
                << where_text << ".";
            message = msg.str();
          }
      }
    if (message.empty())
      return;

    // restore the last good state (the start of this step) and write it
    restore_base_state();
    if (prm.write_vtu && std::filesystem::exists(prm.output_directory))
      write_output();
    throw InstabilityError(message +
                           " The last good state (t = " + std::to_string(t) +
                           " s) was written to " + prm.output_directory + ".");
  }

  void
  Solver::track_probes()
  {
    const double *s = nv.begin();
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
  Solver::compute_monitors() const
  {
    Monitors           m;
    const unsigned int n       = pair_graph.n_owned;
    const double      *s       = nv.begin();
    double             sums[9] = {};
    for (unsigned int a = 0; a < n; ++a)
      {
        if (is_dummy[a])
          continue;
        const double  w  = pair_graph.volume[a];
        const double *v  = s + stride * a;
        const double *x  = s + stride * a + 12;
        const double *pa = &p[3 * a];
        const double  Jp = form.ale ? J_psi[a] : 1.;
        sums[0] += 0.5 * w * (pa[0] * v[0] + pa[1] * v[1] + pa[2] * v[2]);
        if (form.thermal)
          {
            sums[1] += w * Jp * thermal_material.energy(&F[9 * a], eta[a] / Jp);
            sums[8] += w * eta[a];
          }
        else
          sums[1] += w * Jp *
                     (form.plastic ?
                        plastic_material.energy(&F[9 * a], plastic_state[a]) :
                        material.energy(&F[9 * a]));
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
          // displacement of the material point at the node: Phi - Psi
          for (unsigned int i = 0; i < 3; ++i)
            pr[4 * q + i] =
              s[stride * a + 12 + i] -
              (form.ale ? psi[3 * a + i] : pair_graph.chi[3 * a + i]);
          pr[4 * q + 3] = probe_twist[q];
        }
    Utilities::MPI::sum(ArrayView<const double>(sums, 9),
                        comm,
                        ArrayView<double>(sums, 9));
    if (!pr.empty())
      Utilities::MPI::sum(ArrayView<const double>(pr.data(), pr.size()),
                          comm,
                          ArrayView<double>(pr.data(), pr.size()));
    m.time            = t;
    m.step            = step_number;
    m.dt              = dt_last;
    m.kinetic_energy  = sums[0];
    m.internal_energy = sums[1];
    m.total_energy    = sums[0] + sums[1];
    m.ballistic_energy =
      sums[0] + sums[1] -
      (form.thermal ? thermal_material.theta_R * sums[8] : 0.);
    m.numerical_dissipation             = dissipation_rate;
    m.accumulated_numerical_dissipation = dissipation_accumulated;
    m.plastic_dissipation               = plastic_dissipation_accumulated;
    m.external_work = energy_accounting == EnergyAccounting::unchecked ?
                        std::numeric_limits<double>::quiet_NaN() :
                        external_work;
    for (unsigned int i = 0; i < 3; ++i)
      {
        m.linear_momentum[i]  = sums[2 + i];
        m.angular_momentum[i] = sums[5 + i];
      }
    m.probes = pr;
    if (the_scene.exact)
      {
        const FieldErrors e = l2_errors(the_scene.exact);
        m.errors            = {e.velocity / std::max(e.velocity_norm, 1e-300),
                               e.stress / std::max(e.stress_norm, material.mu),
                               e.temperature / std::max(e.temperature_norm, 1e-300)};
        if (the_scene.error_region)
          {
            const FieldErrors r =
              l2_errors(the_scene.exact, the_scene.error_region);
            m.errors.push_back(r.velocity / std::max(r.velocity_norm, 1e-300));
            m.errors.push_back(r.stress / std::max(r.stress_norm, material.mu));
            m.errors.push_back(r.temperature /
                               std::max(r.temperature_norm, 1e-300));
          }
      }
    return m;
  }

  void
  Solver::write_output()
  {
    TimerOutput::Scope scope(computing_timer, "output");
    const unsigned int n    = pair_graph.n_owned;
    const double      *s    = nv.begin();
    const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
    const unsigned int size = Utilities::MPI::n_mpi_processes(comm);

    std::vector<std::string> names = {"displacement",
                                      "displacement",
                                      "displacement",
                                      "velocity",
                                      "velocity",
                                      "velocity",
                                      "pressure",
                                      "von_mises_stress",
                                      "J",
                                      "particle_id"};
    if (form.thermal)
      names.push_back("temperature");
    if (form.plastic)
      names.push_back("plastic_strain");
    const bool dummies = static_cast<bool>(the_scene.dummy_region);
    if (dummies)
      names.push_back("dummy");
    if (form.ale)
      {
        names.push_back("J_Psi");
        for (unsigned int i = 0; i < 3; ++i)
          names.push_back("material_displacement");
      }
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
        double        P[9];
        first_piola(a, P);
        const double *Fa  = &F[9 * a];
        patch.vertices[0] = Point<3>(x[0], x[1], x[2]);
        patch.patch_index = a;
        patch.data.reinit(names.size(), 1);
        // displacement of the material point at the node, Phi - Psi
        const double *X = form.ale ? &psi[3 * a] : &pair_graph.chi[3 * a];
        for (unsigned int i = 0; i < 3; ++i)
          {
            patch.data(i, 0)     = x[i] - X[i];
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
        unsigned int row = 10;
        if (form.thermal)
          patch.data(row++, 0) = s[stride * a + theta_offset];
        if (form.plastic)
          patch.data(row++, 0) = plastic_state[a].eps_p;
        if (dummies)
          patch.data(row++, 0) = is_dummy[a];
        if (form.ale)
          {
            patch.data(row++, 0) = J_psi[a];
            for (unsigned int i = 0; i < 3; ++i)
              patch.data(row++, 0) = psi[3 * a + i] - pair_graph.chi[3 * a + i];
          }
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
  Solver::run()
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
        monitors.open(prm.output_directory + "/monitors.csv",
                      names,
                      static_cast<bool>(the_scene.exact),
                      static_cast<bool>(the_scene.error_region));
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
