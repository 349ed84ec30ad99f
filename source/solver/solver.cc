#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <alesph/base/exceptions.h>
#include <alesph/base/tensor_ops.h>
#include <alesph/discretisation/fv_graph_builder.h>
#include <alesph/discretisation/sph_graph_builder.h>
#include <alesph/operators/gradient.h>
#include <alesph/operators/particle_shifting.h>
#include <alesph/operators/plastic_convection.h>
#include <alesph/operators/plastic_heating.h>
#include <alesph/scenes/ale_motion.h>
#include <alesph/solver/solver.h>
#include <alesph/time/ssp_rk3.h>

#include <algorithm>
#include <cmath>
#include <sstream>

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
    model              = Material::from_parameters(prm);
    form.ale           = prm.is_ale();
    form.thermal       = prm.is_thermal();
    form.plastic       = prm.is_plastic();
    form.solved_motion = form.ale && prm.ale_motion->is_solved();
    form.classical     = prm.is_classical();
    if (form.ale)
      {
        convection = PlasticConvection(
          PlasticRemap::parse(prm.ale_motion->plastic_remap),
          PlasticRemap::parse_increment(prm.ale_motion->plastic_remap_gradient),
          prm.ale_motion->plastic_remap_split == "stages",
          prm.ale_motion->plastic_remap_energy == "consistent",
          prm.ale_motion->volumetric_convection_energy == "consistent");
      }
    form.variant = prm.formulation == "ale_without_J" ?
                     Formulation::Variant::without_J :
                     (prm.formulation == "ale_without_F_J" ?
                        Formulation::Variant::without_F_J :
                        Formulation::Variant::complete);
    if (prm.is_velocity_shifting())
      form.variant = Formulation::Variant::velocity_shifting;
    if (prm.is_updated_reference())
      form.variant = Formulation::Variant::updated_reference;
    if (prm.is_eulerian())
      form.variant = Formulation::Variant::eulerian;

    check_memory(prm, comm); // before the lattice is allocated
    the_scene = make_scene(prm);
    if (form.variant == Formulation::Variant::eulerian)
      check_eulerian_scene();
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
    multirate_on = prm.time_stepping == "multirate";
    if (multirate_on)
      {
        std::string why;
        if (form.classical ||
            (form.ale && form.variant != Formulation::Variant::complete))
          why = "C - Discretisation/Formulation = " + prm.formulation;
        else if (form.ale && !form.solved_motion)
          why = "C - Discretisation/Formulation = ale and I - ALE "
                "motion/Motion = " +
                prm.ale_motion->motion +
                " (multirate ALE needs Motion = solved)";
        else if (form.ale && form.plastic &&
                 (prm.ale_motion->plastic_remap_split != "corrector" ||
                  prm.ale_motion->plastic_remap_gradient != "centred"))
          why = "I - ALE motion/Plastic remap split = " +
                prm.ale_motion->plastic_remap_split +
                ", Plastic remap gradient = " +
                prm.ale_motion->plastic_remap_gradient +
                " (multirate ALE remaps with the paper's corrector and "
                "centred gradient only; Plastic remap energy and Volumetric "
                "convection energy free or consistent)";
        else if (prm.method == "fv" && prm.cfl > 0.45)
          // measured (doc/multirate.md): FV's stable CFL is below 1.2 (the
          // global Taylor bar FV stops at step 8 at 1.2; SPH runs at 1.5),
          // and a multirate particle steps at its own limit, so the Taylor
          // bar TL FV stopped at M2 / M3 at 0.9; at 0.45 M2 and M3 run to
          // 80 us within 0.02% of the global step's foot radius
          why = "C - Discretisation/Method = fv and D - Time/CFL = " +
                number_text(prm.cfl) +
                " (multirate FV needs D - Time/CFL <= 0.45: it is unstable "
                "at 0.9 on the Taylor bar from M2 on)";
        else if (prm.projection)
          why = "D - Time/Angular momentum projection = true";
        else if (the_scene.dirichlet_deformation || the_scene.dummy_region)
          why = "a scene with a prescribed-strain layer or dummy particles";
        if (!why.empty())
          throw InputError("D - Time/Time stepping",
                           "multirate",
                           "global with " + why +
                             " (multirate covers total Lagrangian and ALE "
                             "(Motion = solved) SPH runs, isothermal or with "
                             "heat, and FV runs with CFL <= 0.45, "
                             "without the angular momentum projection, "
                             "prescribed strains or dummy particles, for "
                             "now)");
      }
    if (prm.updates_reference())
      {
        // (ours, doc/forms.md): the update re-bases the state on the
        // current positions; the traction and heat flux loads, shares of
        // the referential face area, are not carried
        // (the Dirichlet layer and the dummy particles are carried: their
        // regions are evaluated at the scene's lattice points, their data
        // at the material points Psi, which the update leaves)
        std::string why;
        for (const auto &f : the_scene.faces)
          if (why.empty() && (f.traction || (f.heat_flux && form.thermal)))
            why = "a traction or heat flux face (its loads are shares of "
                  "the referential face area)";
        if (!why.empty())
          throw InputError(prm.reference_update_setting().first,
                           prm.reference_update_setting().second,
                           "0 (no reference update) for scene " +
                             the_scene.name + ", which has " + why +
                             " (not carried across the update: not built)");
      }
    budget.classify(the_scene, form.thermal);
    has_contact = false;
    for (const auto &f : the_scene.faces)
      if (f.type == FaceCondition::Type::contact)
        has_contact = true;

    SphGraphParameters &gp = graph_parameters;
    gp.kernel              = Kernel::parse(prm.kernel);
    gp.h_over_dx           = prm.h_over_dx;
    gp.boundary_consistent = prm.boundary_consistent;
    gp.all_pair_vectors    = form.ale || form.thermal; // issue 12
    gp.correction          = prm.correction == "mixed" ?
                               SphGraphParameters::Correction::mixed :
                               (prm.correction == "gradient" ?
                                  SphGraphParameters::Correction::gradient :
                                  SphGraphParameters::Correction::none);
    // multirate on several ranks: the partition of the levels it was
    // given (ours, doc/multirate.md, "The partition"); empty: the
    // equal-count partition of the global step
    if (multirate_on && prm.multirate_partition == "levels" &&
        prm.method != "fv" &&
        partition_levels.size() == the_scene.lattice.size())
      gp.partition_levels = partition_levels;
    else
      partition_levels.clear();
    SphGraphDiagnostics diagnostics;
    diagnostics.collect_neighbours = false;
    if (prm.method == "fv")
      {
        FvGraphDiagnostics fv;
        pair_graph = build_fv_graph(the_scene.lattice, comm, &fv);
        if (!the_scene.lattice.cells.empty())
          pout << "alesph: FV pair vectors made linearly exact: "
               << fv.consistency.iterations
               << " CG iterations, relative residual "
               << fv.consistency.final_residual
               << (fv.consistency.final_residual > 1e-12 ?
                     " (WARNING: not converged; linear exactness holds only "
                     "to this level)" :
                     "")
               << std::endl;
      }
    else
      // (after a reference update of (20): on the current positions,
      // doc/forms.md)
      pair_graph =
        build_sph_graph(reference ? reference->lattice : the_scene.lattice,
                        gp,
                        comm,
                        &diagnostics);
    if (gp.boundary_consistent && prm.method != "fv")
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
    if (prm.step_levels)
      {
        local_h = nearest_neighbour_distances(pair_graph);
      }
    stabilisation.rho = speeds.rho;
    stabilisation.c_p = speeds.c_p;
    stabilisation.c_s = speeds.c_s;
    // the classical form has no upwinding (54a): S_ab = 0
    stabilisation.factor = form.classical ? 0. : prm.stabilisation;
    stabilisation.reconstruction =
      prm.reconstruction == "linear_limited" ?
        Stabilisation::Reconstruction::linear_limited :
        (prm.reconstruction == "linear" ?
           Stabilisation::Reconstruction::linear :
           Stabilisation::Reconstruction::constant);

    // only the fields the formulation needs
    fields.reinit(
      pair_graph,
      FieldLayout(form.ale,
                  form.thermal,
                  form.plastic,
                  form.solved_motion,
                  form.classical,
                  form.variant == Formulation::Variant::velocity_shifting,
                  form.variant == Formulation::Variant::updated_reference,
                  form.variant == Formulation::Variant::eulerian));
    if (form.solved_motion)
      {
        // (42)-(46), (50), (68): alpha, mu_hat = zeta mu, gamma E, F-bar
        const AleMotion &am = *prm.ale_motion;
        motion_stress =
          MaterialMotionStress(am.alpha,
                               am.zeta * model.shear_modulus(),
                               am.volumetric * prm.young,
                               MaterialMotionStress::parse(am.f_bar),
                               am.f_bar_limit);
        const double motion_mu_hat  = motion_stress.mu_hat;
        const double motion_bulk    = motion_stress.bulk;
        material_motion.spring      = am.gamma * prm.young;
        material_motion.factor      = prm.stabilisation;
        material_motion.pair_spring = am.spring_stretch == "pair";
        material_pairs.reinit(pair_graph);
        if (am.stabilisation_speeds == "physical")
          {
            material_motion.c_p = speeds.c_p;
            material_motion.c_s = speeds.c_s;
          }
        else
          {
            // the potential (42) near F_Psi = I: shear modulus mu_hat (the
            // isochoric (46) has no bulk part), and the spring (43) adds
            // the Lame-type constant gamma E / 6 (Psi_spr ~ gamma E
            // (tr eps)^2 / 12)
            material_motion.c_s = std::sqrt(motion_mu_hat / speeds.rho);
            material_motion.c_p =
              std::sqrt((4. / 3. * motion_mu_hat + am.gamma * prm.young / 6. +
                         motion_bulk) /
                        speeds.rho);
          }
        // (multirate: always; each particle steps at its own limit, which
        // the material motion's waves may pass where they are the faster,
        // as coining's are: doc/multirate.md)
        if (prm.material_motion_cfl || multirate_on)
          cfl.set_material_motion_speed(
            std::sqrt((4. / 3. * motion_mu_hat + am.gamma * prm.young / 6. +
                       motion_bulk) /
                      speeds.rho));
      }
    const FieldLayout &layout = fields.layout();
    const unsigned int n      = pair_graph.n_owned;
    if (reference)
      boundary.reinit_updated(the_scene, pair_graph);
    else
      boundary.reinit(the_scene, pair_graph);
    // the weak face loads: each node's share of its discrete boundary area
    // B_a (PairGraph::boundary_area) along the face's normal, so that the
    // forces of a uniform t_B = P N balance the pair forces of P
    for (unsigned int a = 0; a < pair_graph.n_owned; ++a)
      if (const std::uint32_t mask = pair_graph.faces[a])
        for (unsigned int f = 0; f < the_scene.faces.size(); ++f)
          if (mask & (1u << f))
            {
              const auto &face = the_scene.faces[f];
              if (!face.traction && !(face.heat_flux && form.thermal))
                continue;
              const double *chi = &pair_graph.chi[3 * a];
              const auto    nrm =
                the_scene.lattice.normal(f, Point<3>(chi[0], chi[1], chi[2]));
              double area = 0.;
              for (unsigned int i = 0; i < 3; ++i)
                area += pair_graph.boundary_area[3 * a + i] * nrm[i];
              if (!(area > 0.))
                continue;
              if (face.traction)
                traction_loads.push_back({a, f, area});
              if (face.heat_flux && form.thermal)
                heat_flux_loads.push_back({a, f, area});
            }
    {
      // the shares sum to the discrete boundary area of the face, which
      // differs from the geometric one by O(dx) (16% on a 5 x 9 x 5 box
      // with the kernel pairs, 4% with boundary-consistent ones): scale
      // them so that a uniform t_B or Q_B acts on the face's true area
      const unsigned int  nf = the_scene.faces.size();
      std::vector<double> sums(2 * nf, 0.);
      for (const FaceLoad &l : traction_loads)
        sums[l.face] += l.area;
      for (const FaceLoad &l : heat_flux_loads)
        sums[nf + l.face] += l.area;
      Utilities::MPI::sum(sums, comm, sums);
      for (FaceLoad &l : traction_loads)
        l.area *= the_scene.lattice.face_area[l.face] / sums[l.face];
      for (FaceLoad &l : heat_flux_loads)
        l.area *= the_scene.lattice.face_area[l.face] / sums[nf + l.face];
    }
    if (prm.projection)
      projection.reinit(n);
    if (form.variant == Formulation::Variant::velocity_shifting)
      {
        // (19): c = 0 until the first step's law; grad C^0 of the lattice
        shift_velocity.assign(3 * n, 0.);
        if (prm.shifting_law == "fickian")
          {
            AssertDimension(pair_graph.volume.size(), pair_graph.n_total());
            shift_h = pair_graph.h;
            reference_concentration_gradient.resize(3 * n);
            pair_loops::concentration_gradient(
              pair_graph,
              Kernel(Kernel::parse(prm.kernel), shift_h),
              nullptr,
              0,
              0,
              reference_concentration_gradient.data());
          }
      }
    else if (form.ale && the_scene.ale_space)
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
    // (or the scene's theta(X, 0)); the classical form has no F_Phi (its F
    // is the gradient of the initial positions, dispatch_derived() below)
    const double rho = model.density();
    const bool   eulerian_exact =
      form.variant == Formulation::Variant::eulerian &&
      the_scene.exact_material_point;
    for (unsigned int a = 0; a < n; ++a)
      {
        double        *node = fields.node(a);
        const double  *chi  = &pair_graph.chi[3 * a];
        const Point<3> X(chi[0], chi[1], chi[2]);
        const auto     v0 = the_scene.initial_velocity(X);
        for (unsigned int i = 0; i < 3; ++i)
          {
            node[layout.velocity + i] = v0[i];
            node[layout.position + i] = chi[i];
            if (!form.classical)
              fields.F_phi[9 * a + 4 * i] = 1.;
            if (form.ale)
              {
                if (!fields.F_psi.empty())
                  fields.F_psi[9 * a + 4 * i] = 1.;
                fields.material_position[3 * a + i] = chi[i];
              }
          }
        if (form.solved_motion && !boundary.is_dummy(a))
          {
            // p_W(0) = rho_chi W(chi, 0), rho_chi = rho_X (J_Psi = 1); W = 0
            // unless `I - ALE motion/Velocity` gives an initial W
            const auto W0 = the_scene.ale_velocity(X, 0.);
            for (unsigned int i = 0; i < 3; ++i)
              fields.material_momentum[3 * a + i] = rho * W0[i];
          }
        if (the_scene.initial_position)
          {
            const Point<3> x = the_scene.initial_position(X);
            for (unsigned int i = 0; i < 3; ++i)
              node[layout.position + i] = x[i];
          }
        if (the_scene.initial_deformation && !form.classical)
          the_scene.initial_deformation(X, &fields.F_phi[9 * a]); // F_Psi = I
        if (form.thermal && the_scene.initial_temperature)
          fields.entropy[a] = model.entropy(tensor::det(&fields.F_phi[9 * a]),
                                            the_scene.initial_temperature(X));
        if (eulerian_exact)
          {
            // (22) with the scene's known motion (ours, doc/forms.md): the
            // particle stays at x = chi with F_Phi = I, and starts with the
            // state of the material at x: Psi = X(x, 0), v0(Psi),
            // F_Psi = F(Psi, 0)^{-1}, J_Psi = 1 / det F, the entropy per
            // referential volume J_Psi eta_X(det F, theta(Psi, 0))
            const double   J  = eulerian_exact_state(a, 0., true);
            const double  *Xp = material_point(a);
            const Point<3> Xm(Xp[0], Xp[1], Xp[2]);
            const auto     ve = the_scene.initial_velocity(Xm);
            for (unsigned int i = 0; i < 3; ++i)
              {
                node[layout.velocity + i] = ve[i];
                node[layout.position + i] = chi[i];
              }
            for (unsigned int i = 0; i < 9; ++i)
              fields.F_phi[9 * a + i] = i % 4 == 0 ? 1. : 0.;
            if (form.thermal)
              fields.entropy[a] =
                fields.J_psi[a] *
                (the_scene.initial_temperature ?
                   model.entropy(J, the_scene.initial_temperature(Xm)) :
                   fields.entropy[a]);
          }
      }
    double kinetic_free = 0.; // before the essential conditions act
    for (unsigned int a = 0; a < n; ++a)
      {
        // (the Eulerian momentum is per spatial volume: J_Psi rho_X v)
        const double rho_a = eulerian_exact ? fields.J_psi[a] * rho : rho;
        for (unsigned int i = 0; i < 3; ++i)
          fields.momentum[3 * a + i] =
            rho_a * fields.node(a)[layout.velocity + i];
        if (!boundary.is_dummy(a))
          for (unsigned int i = 0; i < 3; ++i)
            kinetic_free += 0.5 * pair_graph.volume[a] * rho_a *
                            fields.node(a)[layout.velocity + i] *
                            fields.node(a)[layout.velocity + i];
      }
    kinetic_free = Utilities::MPI::sum(kinetic_free, comm);
    t            = 0;
    if (form.thermal && form.plastic)
      {
        // Johnson-Cook's temperature (t^n) for the first step: the initial
        // temperature
        yield_temperature.assign(n, prm.theta_R);
        if (the_scene.initial_temperature)
          for (unsigned int a = 0; a < n; ++a)
            {
              const double *chi = &pair_graph.chi[3 * a];
              yield_temperature[a] =
                the_scene.initial_temperature(Point<3>(chi[0], chi[1], chi[2]));
            }
      }
    dispatch_derived();
    if (form.plastic) // an initial deformation beyond yield returns at once
      fields.plastic = fields.plastic_trial;

    if (reference)
      // after a reference update: on the particles they were on
      for (unsigned int q = 0; q < the_scene.probes.size(); ++q)
        the_scene.probes[q].point =
          reference->lattice.position[reference->probe_ids[q]];
    probes.reinit(the_scene.probes, pair_graph, boundary.dummy_flags());
    for (unsigned int q = 0; q < the_scene.probes.size(); ++q)
      if (!the_scene.probes[q].given_as.empty() &&
          probes.distance(q) > the_scene.lattice.dx)
        {
          std::ostringstream allowed;
          allowed << "points in the body (referential configuration); the "
                     "particle nearest to "
                  << the_scene.probes[q].name << " is " << probes.distance(q)
                  << " m away, more than the particle spacing "
                  << the_scene.lattice.dx << " m";
          throw InputError("A - Scene/Probes",
                           the_scene.probes[q].given_as,
                           allowed.str());
        }
    probes.track(fields.nodes.begin() + layout.position,
                 layout.node_size,
                 true);
    {
      // E(0) is the energy of the initial data; what the essential
      // conditions take away (or add) when first imposed, such as the
      // kinetic energy of the Taylor bar's layer on the wall, is work done
      // at t = 0 (the external_work monitor starts there)
      const Monitors m0     = compute_monitors();
      const double   loss   = kinetic_free - m0.kinetic_energy;
      budget.initial_energy = m0.total_energy + loss;
      budget.add_external_work(-loss);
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
    if (budget.accounting() == EnergyBudget::Accounting::unchecked)
      pout << "alesph: no energy balance in this run: "
           << budget.unchecked_reason()
           << " put in energy that is not counted (monitors.csv has no "
              "external_work and energy_balance columns; the energy-growth "
              "check is off)"
           << std::endl;
  }

  double
  Solver::step()
  {
    double dt;
    if (form.variant == Formulation::Variant::velocity_shifting &&
        prm.shifting_law != "none")
      {
        // (19): the step's c from the state at t^n (before the time step,
        // which bounds |F W| = |c| with it)
        TimerOutput::Scope scope(computing_timer, "particle shifting");
        update_shifting_velocity();
      }
    {
      TimerOutput::Scope scope(computing_timer, "time step (CFL)");
      // also brings ghosts up to date for stage 1
      dt = cfl.time_step(fields, wave_speed, prm.cfl);
    }
    check_time_step(dt);
    check_clumping();
    if (t + dt > prm.end_time)
      dt = std::max(prm.end_time - t, 1e-6 * dt);
    fields.save_base();
    budget.save();
    if (form.remaps_plastic_state())
      {
        plastic_gradients_at_start_of_step();
        if (convection.energy_consistent())
          {
            TimerOutput::Scope scope(computing_timer, "plastic remap");
            convection.start_step(pair_graph, boundary, hencky_part(), fields);
          }
        if (convection.split_in_stages())
          budget.add_remap_energy(Utilities::MPI::sum(
            convection.prepare_stages(
              dt, pair_graph, boundary, hencky_part(), fields),
            comm));
      }
    if (form.thermal && form.plastic) // Johnson-Cook's temperature, t^n
      for (unsigned int a = 0; a < pair_graph.n_owned; ++a)
        yield_temperature[a] = temperature(a);
    if (prm.projection)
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
                                                 rhs_body_power,
                                                 mass_rate()) :
                           0.);
        if (form.solved_motion)
          stage_material_dissipation[stage] = rhs_material_dissipation;
        if (form.remaps_plastic_state() && convection.energy_consistent())
          {
            TimerOutput::Scope scope(computing_timer, "plastic remap");
            convection.add_stage_work(dt * SspRk3::weight[stage],
                                      pair_graph,
                                      boundary,
                                      hencky_part(),
                                      model.density(),
                                      fields,
                                      std::holds_alternative<ThermoPlasticity>(
                                        model.model_variant()) ?
                                        &model.get<ThermoPlasticity>() :
                                        nullptr);
          }
        if (prm.projection)
          budget.set_stage_projection(
            stage,
            projection.project_stage_forces(stage, dt, pair_graph, fields));
        {
          TimerOutput::Scope scope(computing_timer, "update");
          dispatch_update(stage, dt);
          t                = t_start + SspRk3::c[stage] * dt;
          plastic_stage_dt = SspRk3::c[stage] * dt;
          if (convection.split_in_stages() && form.remaps_plastic_state())
            {
              convection.set_stage_base(SspRk3::c[stage], fields);
              use_remap_base = true;
            }
          dispatch_derived();
          use_remap_base = false;
        }
        if (prm.projection && stage < 2)
          projection.record_velocity(stage + 1, fields);
      }
    t = t_start + dt;
    ++step_number;
    dt_last = dt;
    if (form.solved_motion)
      {
        double d = 0.;
        for (unsigned int k = 0; k < SspRk3::n_stages; ++k)
          d += dt * SspRk3::weight[k] * stage_material_dissipation[k];
        budget.add_material_dissipation(Utilities::MPI::sum(d, comm));
      }
    bool       rederive = false;
    const bool heat     = form.thermal && form.plastic;
    if (form.plastic)
      {
        // the last stage's return mapping (at t^n + dt) is the step's (73),
        // the predictor of (73)-(74); with ALE the remap (74) follows
        step_rate.resize(pair_graph.n_owned);
        for (unsigned int a = 0; a < pair_graph.n_owned; ++a)
          step_rate[a] =
            (fields.plastic_trial[a].eps_p - fields.plastic[a].eps_p) / dt;
        commit_plastic_state();
        if (heat)
          step_heat = fields.plastic_step_dissipation;
        if (form.remaps_plastic_state() && !convection.split_in_stages())
          {
            TimerOutput::Scope scope(computing_timer, "plastic remap");
            convect_plastic_state(dt);
            rederive = true;
          }
      }
    if (rederive)
      {
        // v, v_hat and P_chi from the corrected momenta; P from the
        // remapped plastic state (a return at dt = 0 if the remap left it
        // outside the yield surface, kept as the state at t^n+1)
        TimerOutput::Scope scope(computing_timer, "update");
        plastic_stage_dt = 0.;
        // (the material stress (45) reads F, which only the volumetric
        // correction changes)
        material_record_current = !convection.volumetric_consistent();
        dispatch_derived();
        material_record_current = false;
        if (form.plastic)
          {
            // the return the remap made necessary dissipates too (without
            // it the Taylor bar's balance misses 3% of E(0) by 20 us): the
            // material's flow that the predictor-corrector splits off (the
            // share is written as plastic_dissipation_after_remap)
            commit_plastic_state(true);
            if (heat)
              for (unsigned int a = 0; a < pair_graph.n_owned; ++a)
                step_heat[a] += fields.plastic_step_dissipation[a];
          }
      }
    if (heat)
      {
        // Algorithm 1 step 11: the plastic dissipation of the step is the
        // entropy source J_Psi D_phys / theta of (47e), added as the
        // increment that puts exactly that energy into the thermal part
        // (ThermoPlasticity::entropy_increment); then theta and P again
        TimerOutput::Scope scope(computing_timer, "update");
        model.visit([&](const auto &m) {
          using Model = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<Model, ThermoPlasticity>)
            plastic_heating::add_step_heat(
              m,
              pair_graph.n_owned,
              step_heat.data(),
              form.ale ? fields.J_psi.data() : nullptr,
              [&](const unsigned int a) { return temperature(a); },
              [&](const unsigned int a) { return boundary.is_dummy(a); },
              fields.entropy);
        });
        plastic_stage_dt        = 0.;
        material_record_current = true;
        dispatch_derived();
        material_record_current = false;
        // the state already satisfies the yield condition at the yield
        // temperature of t^n: this return is elastic up to round-off
        commit_plastic_state();
      }
    step_rate.clear(); // the stages of the next step have none
    budget.finish_step(dt, SspRk3::weight, comm);

    check_state();
    probes.track(fields.nodes.begin() + fields.layout().position,
                 fields.layout().node_size,
                 false);
    return dt;
  }

  const double *
  Solver::mass_rate()
  {
    if (!form.ale || form.variant == Formulation::Variant::without_F_J ||
        form.variant == Formulation::Variant::updated_reference)
      return nullptr; // (20c): the mass per referential volume is constant
    if (form.variant == Formulation::Variant::complete ||
        form.variant == Formulation::Variant::velocity_shifting ||
        form.variant == Formulation::Variant::eulerian)
      return fields.rate_J_psi.data();
    // (only the driven nodes' entries are read)
    mass_rate_scratch.resize(pair_graph.n_owned);
    for (const unsigned int a : boundary.driven_nodes())
      {
        double H[9]; // cofactor det(F_Psi) F_Psi^{-T}
        tensor::cofactor(&fields.F_psi[9 * a], H);
        const double *dF = &fields.ale_gradients[18 * a + 9];
        double        r  = 0.;
        for (unsigned int i = 0; i < 9; ++i)
          r += H[i] * dF[i];
        mass_rate_scratch[a] = pair_graph.volume[a] * r;
      }
    return mass_rate_scratch.data();
  }

  void
  Solver::commit_plastic_state(const bool after_remap)
  {
    // a return at dt = 0 starts from the stored (remapped) state: what it
    // removes beyond its dissipation is booked apart
    // (EnergyBudget::add_return_loss())
    double loss[2] = {0., 0.};
    if (plastic_stage_dt == 0.)
      loss[1] = return_loss(nullptr);
    fields.plastic = fields.plastic_trial;
    for (unsigned int a = 0; a < pair_graph.n_owned; ++a)
      if (!boundary.is_dummy(a))
        loss[0] += pair_graph.volume[a] * (form.ale ? fields.J_psi[a] : 1.) *
                   fields.plastic_step_dissipation[a];
    Utilities::MPI::sum(ArrayView<const double>(loss, 2),
                        comm,
                        ArrayView<double>(loss, 2));
    budget.add_plastic_dissipation(loss[0]);
    if (after_remap)
      budget.add_remap_dissipation(loss[0]);
    if (plastic_stage_dt == 0.)
      budget.add_return_loss(loss[1]);
  }

  double
  Solver::return_loss(const std::vector<unsigned int> *nodes) const
  {
    // the deviatoric energy from the plastic state to the returned one
    // (plastic_trial) at the current F, less the booked tau_bar Delta
    // gamma: 3/2 mu Delta gamma^2 per unit material volume for the radial
    // return (tests/plasticity)
    const HenckyPlasticity &plastic = hencky_part();
    double                  loss    = 0.;
    const unsigned int      n = nodes ? nodes->size() : pair_graph.n_owned;
    for (unsigned int k = 0; k < n; ++k)
      {
        const unsigned int a = nodes ? (*nodes)[k] : k;
        if (boundary.is_dummy(a) ||
            fields.plastic_trial[a].eps_p == fields.plastic[a].eps_p)
          continue;
        const double *F = &fields.F[9 * a];
        loss += pair_graph.volume[a] * (form.ale ? fields.J_psi[a] : 1.) *
                (plastic.deviatoric_energy(F, fields.plastic[a]) -
                 plastic.deviatoric_energy(F, fields.plastic_trial[a]) -
                 fields.plastic_step_dissipation[a]);
      }
    return loss;
  }

  void
  Solver::plastic_gradients_at_start_of_step()
  {
    TimerOutput::Scope scope(computing_timer, "plastic remap");
    convection.gradients(pair_graph, fields);
  }

  const HenckyPlasticity &
  Solver::hencky_part() const
  {
    return std::holds_alternative<ThermoPlasticity>(model.model_variant()) ?
             model.get<ThermoPlasticity>().plastic :
             model.get<HenckyPlasticity>();
  }

  void
  Solver::convect_plastic_state(const double dt)
  {
    budget.add_remap_energy(Utilities::MPI::sum(
      convection.convect(dt, pair_graph, boundary, hencky_part(), fields),
      comm));
    if (convection.energy_consistent())
      {
        budget.add_remap_correction(
          Utilities::MPI::sum(convection.last_correction(), comm));
        budget.add_volumetric_convection(
          Utilities::MPI::sum(convection.last_volumetric_work(), comm));
        if (convection.volumetric_consistent())
          budget.add_volumetric_correction(
            Utilities::MPI::sum(convection.last_volumetric_correction(), comm));
      }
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
        tensor::cofactor(fields.material_deformation(a), H);
        tensor::invert(H, Hinv);
        tensor::mult(A, Hinv, P);
      }
    else
      for (unsigned int i = 0; i < 9; ++i)
        P[i] = node[l.flux + i];
  }
} // namespace alesph
