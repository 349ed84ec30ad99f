#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <alesph/base/exceptions.h>
#include <alesph/base/tensor_ops.h>
#include <alesph/discretisation/fv_graph_builder.h>
#include <alesph/discretisation/sph_graph_builder.h>
#include <alesph/solver/solver.h>
#include <alesph/time/ssp_rk3.h>

namespace alesph
{
  using namespace dealii;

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
    model        = Material::from_parameters(prm);
    form.ale     = prm.is_ale();
    form.thermal = prm.is_thermal();
    form.plastic = prm.is_plastic();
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
    budget.classify(the_scene, form.ale, form.thermal);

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
    if (prm.method == "fv")
      {
        if (the_scene.lattice.shape != Lattice::Shape::box)
          throw InputError("C - Discretisation/Method",
                           "fv",
                           "sph for scene '" + the_scene.name +
                             "' (the FV builder meshes box lattices only: "
                             "scenes box, manufactured, translation_patch, "
                             "twisting_column, rotating_column)");
        pair_graph = build_fv_graph(the_scene.lattice, comm);
      }
    else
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

    const ReferenceWaveSpeeds speeds = model.reference_wave_speeds();
    wave_speed                       = speeds.c_p;
    cfl.reinit(pair_graph);
    stabilisation.rho    = speeds.rho;
    stabilisation.c_p    = speeds.c_p;
    stabilisation.c_s    = speeds.c_s;
    stabilisation.factor = prm.stabilisation;
    stabilisation.reconstruction =
      prm.reconstruction == "linear_limited" ?
        Stabilisation::Reconstruction::linear_limited :
        (prm.reconstruction == "linear" ?
           Stabilisation::Reconstruction::linear :
           Stabilisation::Reconstruction::constant);

    // only the fields the formulation needs
    fields.reinit(pair_graph,
                  FieldLayout(form.ale, form.thermal, form.plastic));
    const FieldLayout &layout = fields.layout();
    const unsigned int n      = pair_graph.n_owned;
    boundary.reinit(the_scene, pair_graph);
    if (prm.projection)
      projection.reinit(n);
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

    // initial conditions: v0(X), Phi = chi (or the scene's phi(X, 0)),
    // F_Phi = I (or the scene's F(X, 0)), F_Psi = I, Psi = chi, theta_R
    // (or the scene's theta(X, 0))
    const double rho = model.density();
    for (unsigned int a = 0; a < n; ++a)
      {
        double        *node = fields.node(a);
        const double  *chi  = &pair_graph.chi[3 * a];
        const Point<3> X(chi[0], chi[1], chi[2]);
        const auto     v0 = the_scene.initial_velocity(X);
        for (unsigned int i = 0; i < 3; ++i)
          {
            node[layout.velocity + i]   = v0[i];
            node[layout.position + i]   = chi[i];
            fields.F_phi[9 * a + 4 * i] = 1.;
            if (form.ale)
              {
                fields.F_psi[9 * a + 4 * i]         = 1.;
                fields.material_position[3 * a + i] = chi[i];
              }
          }
        if (the_scene.initial_position)
          {
            const Point<3> x = the_scene.initial_position(X);
            for (unsigned int i = 0; i < 3; ++i)
              node[layout.position + i] = x[i];
          }
        if (the_scene.initial_deformation)
          the_scene.initial_deformation(X, &fields.F_phi[9 * a]); // F_Psi = I
        if (form.thermal && the_scene.initial_temperature)
          fields.entropy[a] =
            model.get<MieGruneisen>().entropy(tensor::det(&fields.F_phi[9 * a]),
                                              the_scene.initial_temperature(X));
      }
    for (unsigned int a = 0; a < n; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        fields.momentum[3 * a + i] = rho * fields.node(a)[layout.velocity + i];
    t = 0;
    dispatch_derived();
    if (form.plastic) // an initial deformation beyond yield returns at once
      fields.plastic = fields.plastic_trial;

    probes.reinit(the_scene.probes, pair_graph, boundary.dummy_flags());
    probes.track(fields.nodes.begin() + layout.position,
                 layout.node_size,
                 true);
    {
      const Monitors m0     = compute_monitors();
      budget.initial_energy = m0.total_energy;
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

  double
  Solver::step()
  {
    double dt;
    {
      TimerOutput::Scope scope(computing_timer, "time step (CFL)");
      // also brings ghosts up to date for stage 1
      dt = cfl.time_step(fields, wave_speed, prm.cfl);
    }
    check_time_step(dt);
    if (t + dt > prm.end_time)
      dt = std::max(prm.end_time - t, 1e-6 * dt);
    fields.save_base();
    budget.save();
    if (prm.projection && !form.ale)
      projection.record_velocity(0, fields);

    // SSP-RK3 (69): U = a U^n + b (U + dt R(U)); strong boundary conditions
    // and the prescribed W of stage s at t^n + c_s dt.
    const double t_start = t;
    for (unsigned int stage = 0; stage < SspRk3::n_stages; ++stage)
      {
        if (stage > 0)
          {
            TimerOutput::Scope scope(computing_timer, "ghost exchange");
            fields.nodes.update_ghost_values();
          }
        dispatch_rhs(stage);
        budget.set_stage(stage,
                         rhs_dissipation,
                         budget.accounting() ==
                             EnergyBudget::Accounting::work_tracked ?
                           budget.external_power(fields,
                                                 boundary,
                                                 pair_graph,
                                                 model.density(),
                                                 t,
                                                 prm.end_time,
                                                 rhs_body_power) :
                           0.);
        if (prm.projection && !form.ale)
          projection.project_stage_forces(stage, dt, pair_graph, fields);
        {
          TimerOutput::Scope scope(computing_timer, "update");
          dispatch_update(stage, dt);
          t                = t_start + SspRk3::c[stage] * dt;
          plastic_stage_dt = SspRk3::c[stage] * dt;
          dispatch_derived();
        }
        if (prm.projection && !form.ale && stage < 2)
          projection.record_velocity(stage + 1, fields);
      }
    t = t_start + dt;
    ++step_number;
    dt_last = dt;
    if (form.plastic)
      {
        // the last stage's return mapping (at t^n + dt) is the step's (73)
        fields.plastic = fields.plastic_trial;
        double d       = 0.;
        for (unsigned int a = 0; a < pair_graph.n_owned; ++a)
          if (!boundary.is_dummy(a))
            d += pair_graph.volume[a] * fields.plastic_step_dissipation[a];
        budget.add_plastic_dissipation(Utilities::MPI::sum(d, comm));
      }
    if (prm.projection && form.ale)
      {
        TimerOutput::Scope scope(computing_timer,
                                 "angular momentum projection");
        projection.project_momenta(initial_linear_momentum,
                                   initial_angular_momentum,
                                   pair_graph,
                                   fields);
        dispatch_derived(); // v, v_hat and P_chi from the corrected momenta
      }
    budget.finish_step(dt, SspRk3::weight, comm);

    check_state();
    probes.track(fields.nodes.begin() + fields.layout().position,
                 fields.layout().node_size,
                 false);
    return dt;
  }

  void
  Solver::restore_base_state()
  {
    fields.restore_base();
    t -= dt_last;
    if (form.plastic) // before P is evaluated again from it
      plastic_stage_dt = 0.;
    dispatch_derived();
    --step_number;
    budget.restore();
  }

  void
  Solver::evaluate_forces(std::vector<double> &forces)
  {
    fields.nodes.update_ghost_values();
    dispatch_rhs(0);
    forces = fields.force;
  }

  void
  Solver::first_piola(const unsigned int a, double *P) const
  {
    const FieldLayout &l    = fields.layout();
    const double      *node = fields.node(a);
    if (form.ale)
      {
        // P_chi = P H_Psi + p_X (x) g, so P = (P_chi - rho v (x) g) H_Psi^{-1}
        const double *Pchi = node + l.flux;
        const double *g    = node + l.transport;
        double        A[9], H[9], Hinv[9];
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            A[3 * i + j] =
              Pchi[3 * i + j] - model.density() * node[l.velocity + i] * g[j];
        tensor::cofactor(&fields.F_psi[9 * a], H);
        tensor::invert(H, Hinv);
        tensor::mult(A, Hinv, P);
      }
    else
      for (unsigned int i = 0; i < 9; ++i)
        P[i] = node[l.flux + i];
  }
} // namespace alesph
