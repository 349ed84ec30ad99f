#include <alesph/base/tensor_ops.h>
#include <alesph/operators/gradient.h>
#include <alesph/operators/heat_flux.h>
#include <alesph/operators/internal_forces.h>
#include <alesph/operators/material_forces.h>
#include <alesph/operators/transport.h>
#include <alesph/solver/solver.h>
#include <alesph/time/ssp_rk3.h>

#include <cmath>
#include <type_traits>

// One stage of Algorithm 1 (doc/architecture.md, "One time step"): the
// right-hand sides of (47a)-(47e), the SSP-RK3 update (69) and the derived
// fields with the strong conditions and the stress. Instantiated per
// formulation (ALE, THERMAL; CLASSICAL: the classical displacement-based
// form of doc/ctlf.md, total Lagrangian and isothermal) and, for the
// stress, per material model.

namespace alesph
{
  using namespace dealii;

  void
  Solver::material_stress(const double *F,
                          const double *F_psi,
                          const double  J_psi,
                          const double  rho_chi,
                          const double *X,
                          double       *out) const
  {
    // P_hat_W of (45) (operators/material_stress.h), the spring factor of
    // (50), rho_chi and the material point
    motion_stress.stress(F, F_psi, J_psi, out + MaterialLayout::stress);
    out[MaterialLayout::spring]  = MaterialMotionStress::spring_factor(F_psi);
    out[MaterialLayout::density] = rho_chi;
    for (unsigned int i = 0; i < 3; ++i)
      out[MaterialLayout::position + i] = X[i];
  }

  template <bool ALE, bool THERMAL, bool CLASSICAL>
  void
  Solver::evaluate_rhs(const unsigned int stage)
  {
    (void)stage;
    static_assert(!CLASSICAL || (!ALE && !THERMAL),
                  "the classical form is total Lagrangian and isothermal");
    using N = NodeLayout<ALE, THERMAL>;
    using G = GradientLayout<THERMAL>;
    Assert(N::size == fields.layout().node_size &&
             (CLASSICAL ? 0 : G::size) == fields.layout().gradient_size,
           ExcInternalError());
    const unsigned int n = pair_graph.n_owned;
    const double      *s = fields.nodes.begin();
    double            *g = fields.gradients.begin();
    if constexpr (CLASSICAL)
      {
        // (48) without upwinding (the loop reads no gradient):
        // T_ab = 1/2 (P_a C_ab - P_b C_ba), with P = P(F) of the
        // positions' gradient (update_derived)
        TimerOutput::Scope scope(computing_timer, "pair loop: forces");
        rhs_dissipation = pair_loops::internal_forces_with<
          Stabilisation::Reconstruction::constant,
          N::size,
          0,
          0,
          false>(pair_graph,
                 s,
                 N::size,
                 nullptr,
                 0,
                 stabilisation,
                 fields.force.data());
      }
    else
      {
        {
          TimerOutput::Scope scope(computing_timer, "pair loop: gradient");
          // grad theta of (47e) rides along in the same pass (thermal)
          constexpr unsigned int                     nt = THERMAL ? 1 : 0;
          std::array<unsigned int, nt>               t_off;
          std::array<pair_loops::GradientTarget, nt> t_out;
          if constexpr (THERMAL)
            {
              t_off = {{N::temperature}};
              t_out = {{{fields.temperature_gradient.data(), 3}}};
            }
          if constexpr (ALE)
            // grad v, grad v_hat and grad W of (47b)-(47c) in one gather
            pair_loops::gradient_gather<3, 3, N::size, nt>(
              pair_graph,
              s,
              N::size,
              {{N::velocity, N::v_hat, N::material_velocity}},
              {{{g + G::velocity_gradient, G::size},
                {fields.ale_gradients.data(), 18},
                {fields.ale_gradients.data() + 9, 18}}},
              t_off,
              t_out);
          else
            pair_loops::gradient_gather<1, 3, N::size, nt>(pair_graph,
                                                           s,
                                                           N::size,
                                                           {{N::velocity}},
                                                           {{{g, G::size}}},
                                                           t_off,
                                                           t_out);
          if constexpr (THERMAL)
            {
              pair_loops::heat_flux(n,
                                    model.conductivity(),
                                    fields.F_phi.data(),
                                    fields.temperature_gradient.data(),
                                    g + G::heat_flux,
                                    G::size);
            }
        }
        {
          TimerOutput::Scope scope(computing_timer, "ghost exchange");
          fields.gradients.update_ghost_values();
        }
        {
          TimerOutput::Scope scope(computing_timer, "pair loop: forces");
          // (66): ALE with the pair averages of rho_chi and of the
          // referential speeds (18); total Lagrangian with rho_X, c_p, c_s
          constexpr unsigned int um = ALE ? N::upwind_metric : 0;
          if (ALE && form.variant == Formulation::Variant::velocity_shifting)
            // (19): F_Psi = I, speeds U_X + |W . n| (shifting.cc)
            rhs_dissipation = velocity_shifting_forces();
          else
            rhs_dissipation = pair_loops::internal_forces<N::size, G::size, um>(
              pair_graph,
              s,
              N::size,
              g,
              G::size,
              stabilisation,
              fields.force.data());
        }
      }
    if constexpr (ALE)
      if (form.solved_motion)
        {
          // (47f): the material forces (50), (54b) of the solved motion
          {
            TimerOutput::Scope scope(computing_timer, "ghost exchange");
            fields.material.update_ghost_values();
          }
          // isothermal: with the J_Psi flux of (47d) in the same pass over
          // the half list (transport_fluxes() below is then not run)
          TimerOutput::Scope scope(computing_timer, "pair loop: material");
          rhs_material_dissipation =
            pair_loops::material_forces(pair_graph,
                                        material_pairs,
                                        fields.material.begin(),
                                        s,
                                        N::size,
                                        N::material_velocity,
                                        material_motion,
                                        fields.material_force.data(),
                                        N::transport,
                                        THERMAL ? nullptr :
                                                  fields.rate_J_psi.data());
        }
    // sources at the material points of the nodes, at the state's time t:
    // Omega_a f_chi (47a) and Omega_a J_Psi s / theta (47e); not on dummy
    // particles, whose state is prescribed
    rhs_body_power = add_force_sources();
    if constexpr (ALE || THERMAL)
      // (else in the material loop; (20) has no mass flux)
      if (THERMAL || (!form.solved_motion &&
                      form.variant != Formulation::Variant::updated_reference))
        {
          TimerOutput::Scope scope(computing_timer, "pair loop: transport");
          pair_loops::transport_fluxes<ALE, THERMAL>(
            pair_graph,
            s,
            N::size,
            N::transport,
            N::entropy,
            N::temperature,
            g,
            G::size,
            fields.rate_J_psi.data(),
            fields.rate_entropy.data());
        }
    if constexpr (THERMAL)
      rhs_body_power = add_entropy_sources(rhs_body_power);
  }

  double
  Solver::add_force_sources(const unsigned int level)
  {
    // (a node of the multirate level @p level only, or every node)
    const bool all = level == numbers::invalid_unsigned_int;
    const auto in  = [&](const unsigned int a) {
      return all || multirate.level[a] == level;
    };
    const bool         ale    = form.ale;
    const unsigned int n      = pair_graph.n_owned;
    const unsigned int stride = fields.layout().node_size;
    const unsigned int vel    = fields.layout().velocity;
    const double      *s      = fields.nodes.begin();
    double             power  = 0.;
    if (the_scene.body_force)
      {
        TimerOutput::Scope scope(computing_timer, "scene sources");
        for (unsigned int a = 0; a < n; ++a)
          if (!boundary.is_dummy(a) && in(a))
            {
              const double *X  = material_point(a);
              const double  Jp = ale ? fields.J_psi[a] : 1.;
              double        f[3];
              the_scene.body_force(Point<3>(X[0], X[1], X[2]), t, f);
              for (unsigned int i = 0; i < 3; ++i)
                {
                  fields.force[3 * a + i] += pair_graph.volume[a] * Jp * f[i];
                  power +=
                    pair_graph.volume[a] * Jp * f[i] * s[stride * a + vel + i];
                }
            }
      }
    if (!traction_loads.empty())
      {
        // (47a): A_a t_B at the node's material point, and its power
        TimerOutput::Scope scope(computing_timer, "scene sources");
        for (const FaceLoad &l : traction_loads)
          if (in(l.node))
            {
              const double *X  = material_point(l.node);
              auto         &tB = *the_scene.faces[l.face].traction;
              tB.set_time(t);
              const Point<3> p(X[0], X[1], X[2]);
              for (unsigned int i = 0; i < 3; ++i)
                {
                  const double f = l.area * tB.value(p, i);
                  fields.force[3 * l.node + i] += f;
                  power += f * s[stride * l.node + vel + i];
                }
            }
      }
    return power;
  }

  double
  Solver::add_entropy_sources(double power, const unsigned int level)
  {
    const bool all = level == numbers::invalid_unsigned_int;
    const auto in  = [&](const unsigned int a) {
      return all || multirate.level[a] == level;
    };
    const bool         ale    = form.ale;
    const unsigned int n      = pair_graph.n_owned;
    const unsigned int stride = fields.layout().node_size;
    const unsigned int temp   = fields.layout().temperature;
    const double      *s      = fields.nodes.begin();
    if (the_scene.entropy_source)
      {
        TimerOutput::Scope scope(computing_timer, "scene sources");
        for (unsigned int a = 0; a < n; ++a)
          if (!boundary.is_dummy(a) && in(a))
            {
              const double *X  = material_point(a);
              const double  Jp = ale ? fields.J_psi[a] : 1.;
              // the energy rate theta d(eta)/dt it puts in: Omega J_Psi s
              const double q =
                pair_graph.volume[a] * Jp *
                the_scene.entropy_source(Point<3>(X[0], X[1], X[2]), t);
              fields.rate_entropy[a] += q / s[stride * a + temp];
              power += q;
            }
      }
    if (!heat_flux_loads.empty())
      {
        // (47e): - A_a Q_B / theta_a (outward flux: the entropy leaves)
        TimerOutput::Scope scope(computing_timer, "scene sources");
        for (const FaceLoad &l : heat_flux_loads)
          if (in(l.node))
            {
              const double *X  = material_point(l.node);
              auto         &qB = *the_scene.faces[l.face].heat_flux;
              qB.set_time(t);
              const double q = l.area * qB.value(Point<3>(X[0], X[1], X[2]), 0);
              fields.rate_entropy[l.node] -= q / s[stride * l.node + temp];
              power -= q; // the heat that leaves
            }
      }
    return power;
  }

  void
  Solver::dispatch_rhs(const unsigned int stage)
  {
    if (form.classical)
      evaluate_rhs<false, false, true>(stage);
    else if (form.ale)
      form.thermal ? evaluate_rhs<true, true, false>(stage) :
                     evaluate_rhs<true, false, false>(stage);
    else
      form.thermal ? evaluate_rhs<false, true, false>(stage) :
                     evaluate_rhs<false, false, false>(stage);
  }

  template <bool ALE, bool THERMAL, bool CLASSICAL>
  void
  Solver::rk_update(const unsigned int stage, const double dt)
  {
    using N               = NodeLayout<ALE, THERMAL>;
    using G               = GradientLayout<THERMAL>;
    const unsigned int n  = pair_graph.n_owned;
    double            *s  = fields.nodes.begin();
    const double       ac = SspRk3::a[stage], bc = SspRk3::b[stage];
    const double      *g            = fields.gradients.begin();
    const bool         evolve_F_psi = form.evolves_F_psi();
    const bool         evolve_J_psi = form.evolves_J_psi();
    double            *p            = fields.momentum.data();
    double            *F_phi        = fields.F_phi.data();
    const double      *p0           = fields.base("momentum").data();
    // (the classical form has no F_Phi law: F follows from the positions)
    // (22): the Eulerian particles stay at chi, F_Phi = I
    const bool    move_particles = form.moves_particles();
    const double *F0 =
      CLASSICAL || !move_particles ? nullptr : fields.base("F_phi").data();
    const double *x0  = fields.base("position").data();
    const double *vw  = ALE ? fields.ale_gradients.data() : nullptr;
    double       *psi = ALE ? fields.material_position.data() : nullptr;
    const double *psi0 =
      ALE ? fields.base("material_position").data() : nullptr;
    double       *F_psi  = ALE ? fields.F_psi.data() : nullptr;
    const double *F_psi0 = evolve_F_psi ? fields.base("F_psi").data() : nullptr;
    const double *J0     = evolve_J_psi ? fields.base("J_psi").data() : nullptr;
    const double *eta0   = THERMAL ? fields.base("entropy").data() : nullptr;
    const double *pW0    = ALE && form.solved_motion ?
                             fields.base("material_momentum").data() :
                             nullptr;
    for (unsigned int a = 0; a < n; ++a)
      {
        const double inv_vol = dt / pair_graph.volume[a];
        for (unsigned int i = 0; i < 3; ++i)
          {
            p[3 * a + i] =
              ac * p0[3 * a + i] +
              bc * (p[3 * a + i] + inv_vol * fields.force[3 * a + i]);
            // Phi moves with v_hat (ALE) or v (total Lagrangian), (53a)
            const double rate =
              ALE ? s[N::size * a + N::v_hat + i] : s[N::size * a + i];
            double &x = s[N::size * a + N::position + i];
            if (!ALE || move_particles)
              x = ac * x0[3 * a + i] + bc * (x + dt * rate);
          }
        // (47b): F_Phi from grad v_hat (ALE) or grad v
        if constexpr (!CLASSICAL)
          if (!ALE || move_particles)
            {
              const double *gphi = ALE ? vw + 18 * a : g + G::size * a;
              for (unsigned int i = 0; i < 9; ++i)
                F_phi[9 * a + i] =
                  ac * F0[9 * a + i] + bc * (F_phi[9 * a + i] + dt * gphi[i]);
            }
        if constexpr (ALE)
          {
            for (unsigned int i = 0; i < 3; ++i)
              psi[3 * a + i] =
                ac * psi0[3 * a + i] +
                bc * (psi[3 * a + i] +
                      dt * s[N::size * a + N::material_velocity + i]);
            if (evolve_F_psi) // (47c)
              for (unsigned int i = 0; i < 9; ++i)
                F_psi[9 * a + i] =
                  ac * F_psi0[9 * a + i] +
                  bc * (F_psi[9 * a + i] + dt * vw[18 * a + 9 + i]);
            if (evolve_J_psi) // (47d)
              fields.J_psi[a] =
                ac * J0[a] +
                bc * (fields.J_psi[a] + inv_vol * fields.rate_J_psi[a]);
            if (pW0) // (47f)
              for (unsigned int i = 0; i < 3; ++i)
                fields.material_momentum[3 * a + i] =
                  ac * pW0[3 * a + i] +
                  bc * (fields.material_momentum[3 * a + i] +
                        inv_vol * fields.material_force[3 * a + i]);
          }
        if constexpr (THERMAL) // (47e)
          fields.entropy[a] =
            ac * eta0[a] +
            bc * (fields.entropy[a] + inv_vol * fields.rate_entropy[a]);
      }
  }

  void
  Solver::dispatch_update(const unsigned int stage, const double dt)
  {
    if (form.classical)
      rk_update<false, false, true>(stage, dt);
    else if (form.ale)
      form.thermal ? rk_update<true, true, false>(stage, dt) :
                     rk_update<true, false, false>(stage, dt);
    else
      form.thermal ? rk_update<false, true, false>(stage, dt) :
                     rk_update<false, false, false>(stage, dt);
  }

  void
  Solver::apply_velocity_conditions(const double                     time,
                                    const std::vector<unsigned int> *nodes)
  {
    const unsigned int n     = pair_graph.n_owned;
    const unsigned int o     = fields.layout().velocity;
    const unsigned int x     = fields.layout().position;
    const unsigned int count = nodes ? nodes->size() : n;
    for (unsigned int i = 0; i < count; ++i)
      if (const unsigned int a = nodes ? (*nodes)[i] : i;
          boundary.is_constrained(a))
        {
          boundary.prescribed_velocity(a,
                                       material_point(a),
                                       time,
                                       fields.node(a) + o);
          if (has_contact)
            boundary.apply_contact(a, fields.node(a) + x, fields.node(a) + o);
        }
  }

  template <bool ALE, bool THERMAL, bool CLASSICAL, typename Model>
  void
  Solver::update_derived(const Model &m, const std::vector<unsigned int> *nodes)
  {
    // Algorithm 1 steps 8-10 at time t: W, F = F_Phi F_Psi^{-1},
    // v = p / (J_Psi rho), strong conditions, v_hat = v + F W, theta, P and
    // the ALE flux P_chi = (P + p_X (x) W) H_Psi, g = H_Psi^T W. The
    // classical form: v = p / rho, the strong conditions (which may move
    // a contact node), then F = grad x of the current positions, P(F).
    using N                  = NodeLayout<ALE, THERMAL>;
    const unsigned int n     = pair_graph.n_owned;
    double            *s     = fields.nodes.begin();
    const double       rho   = model.density();
    const unsigned int nm    = the_scene.ale_n_modes;
    double            *p     = fields.momentum.data();
    double            *F_phi = fields.F_phi.data();
    double             coef[8];
    if (ALE && !ale_modes.empty())
      the_scene.ale_time(t, coef);
    const unsigned int count = nodes ? nodes->size() : n;
    for (unsigned int i_node = 0; i_node < count; ++i_node)
      {
        const unsigned int a  = nodes ? (*nodes)[i_node] : i_node;
        double            *Fa = &fields.F[9 * a];
        double             Jp = 1.;
        if constexpr (CLASSICAL)
          {
            (void)Fa;
            for (unsigned int i = 0; i < 3; ++i)
              s[N::size * a + N::velocity + i] = p[3 * a + i] / rho;
            continue;
          }
        if (the_scene.dirichlet_deformation && boundary.in_dirichlet(a) &&
            form.moves_particles())
          {
            // exact strain on the Dirichlet nodes: F_Phi = F(Psi_a, t) F_Psi
            // (the Eulerian form's F_Phi = I: it takes F_Psi, below)
            const double *X = material_point(a);
            double        Fex[9];
            the_scene.dirichlet_deformation(Point<3>(X[0], X[1], X[2]), t, Fex);
            if constexpr (ALE)
              tensor::mult(Fex, fields.material_deformation(a), &F_phi[9 * a]);
            else
              for (unsigned int i = 0; i < 9; ++i)
                F_phi[9 * a + i] = Fex[i];
          }
        if constexpr (ALE)
          {
            double *W = s + N::size * a + N::material_velocity;
            if (form.variant == Formulation::Variant::velocity_shifting)
              {
                // (19): F = F_Phi (F_Psi = I, not carried), W = -F^{-1} c
                // with the step's shifting velocity, tangential on the
                // faces
                for (unsigned int i = 0; i < 9; ++i)
                  Fa[i] = F_phi[9 * a + i];
                shifted_material_velocity(a, Fa, W);
                Jp = fields.J_psi[a];
                for (unsigned int i = 0; i < 3; ++i)
                  s[N::size * a + N::velocity + i] = p[3 * a + i] / (Jp * rho);
                continue;
              }
            if (form.variant == Formulation::Variant::updated_reference)
              {
                // (20): W = 0, F = F_Phi F_bar_Psi^{-1} with the history
                // field F_bar_Psi, J_Psi = det F_bar_Psi by (20c); with
                // F_bar_Psi = I each of these is exact (F = F_Phi bit for
                // bit, J_Psi = 1)
                for (unsigned int i = 0; i < 3; ++i)
                  W[i] = 0.;
                const double *F_bar = &fields.F_psi[9 * a];
                fields.J_psi[a]     = tensor::det(F_bar);
                double F_bar_inv[9];
                tensor::invert(F_bar, F_bar_inv);
                tensor::mult(&F_phi[9 * a], F_bar_inv, Fa);
                Jp = fields.J_psi[a];
                for (unsigned int i = 0; i < 3; ++i)
                  s[N::size * a + N::velocity + i] = p[3 * a + i] / (Jp * rho);
                continue;
              }
            if (form.variant == Formulation::Variant::eulerian)
              {
                // (22): F_Phi = I, so F = F_Psi^{-1}; v = p_chi / (J_Psi
                // rho_X), the spatial momentum over the spatial density
                // (21); W = -F_Psi v after the strong conditions (below).
                // On the Dirichlet layer of a scene with a known motion
                // (ours): the inflow/outflow state of the material at the
                // node, Psi_a, F_Psi, J_Psi (v and theta from the strong
                // conditions at that Psi_a)
                if (the_scene.exact_material_point && boundary.in_dirichlet(a))
                  eulerian_exact_state(a, t, false);
                tensor::invert(&fields.F_psi[9 * a], Fa);
                Jp = fields.J_psi[a];
                for (unsigned int i = 0; i < 3; ++i)
                  s[N::size * a + N::velocity + i] = p[3 * a + i] / (Jp * rho);
                continue;
              }
            if (form.solved_motion)
              {
                // W = p_W / rho_chi, rho_chi = J_Psi rho_X (41); none on
                // the dummy particles
                const double inv_rho_chi = 1. / (fields.J_psi[a] * rho);
                for (unsigned int i = 0; i < 3; ++i)
                  W[i] = boundary.is_dummy(a) ?
                           0. :
                           fields.material_momentum[3 * a + i] * inv_rho_chi;
              }
            else if (!ale_modes.empty())
              {
                const double *M = &ale_modes[3 * nm * a];
                for (unsigned int i = 0; i < 3; ++i)
                  {
                    W[i] = 0.;
                    for (unsigned int k = 0; k < nm; ++k)
                      W[i] += coef[k] * M[3 * k + i];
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
            // Algorithm 1 step 9: W tangential on the boundary (a no-op for
            // the motion (79), tangential by construction)
            boundary.make_tangential(a, W);
            if (form.solved_motion) // the normal part does not accumulate
              for (unsigned int i = 0; i < 3; ++i)
                fields.material_momentum[3 * a + i] =
                  fields.J_psi[a] * rho * W[i];
            double *Fpsi = &fields.F_psi[9 * a];
            if (form.variant == Formulation::Variant::without_F_J)
              {
                for (unsigned int i = 0; i < 9; ++i)
                  Fpsi[i] = (i % 4 == 0) ? 1. : 0.;
                fields.J_psi[a] = 1.;
              }
            else if (form.variant == Formulation::Variant::without_J)
              fields.J_psi[a] = tensor::det(Fpsi);
            double Fpsi_inv[9];
            tensor::invert(Fpsi, Fpsi_inv);
            tensor::mult(&F_phi[9 * a], Fpsi_inv, Fa);
            Jp = fields.J_psi[a];
          }
        else
          for (unsigned int i = 0; i < 9; ++i)
            Fa[i] = F_phi[9 * a + i];
        for (unsigned int i = 0; i < 3; ++i)
          s[N::size * a + N::velocity + i] = p[3 * a + i] / (Jp * rho);
      }
    apply_velocity_conditions(t, nodes);
    if constexpr (CLASSICAL)
      {
        // F_a = (1/Omega_a) sum_b 1/2 (x_b - x_a) (x) C_ab, the corrected
        // gradient (47b) applied to the current positions (exact for a
        // linear displacement), with the neighbours' positions of this
        // stage; the scene's exact strain on the Dirichlet nodes, as in
        // the other forms
        // (an instance of its own, the stride a run-time argument, so that
        // the total Lagrangian stage's grad v gather compiles as before)
        fields.nodes.update_ghost_values();
        pair_loops::gradient_gather<1, 3>(
          pair_graph, s, N::size, {{N::position}}, {{{fields.F.data(), 9}}});
        if (the_scene.dirichlet_deformation)
          for (unsigned int a = 0; a < n; ++a)
            if (boundary.in_dirichlet(a))
              {
                const double *X = material_point(a);
                the_scene.dirichlet_deformation(Point<3>(X[0], X[1], X[2]),
                                                t,
                                                &fields.F[9 * a]);
              }
      }
    for (unsigned int i_node = 0; i_node < count; ++i_node)
      {
        const unsigned int a    = nodes ? (*nodes)[i_node] : i_node;
        double            *node = s + N::size * a;
        const double       Jp   = ALE ? fields.J_psi[a] : 1.;
        for (unsigned int i = 0; i < 3; ++i)
          p[3 * a + i] = Jp * rho * node[N::velocity + i];
        double P[9];
        double eta_X = 0.;
        if constexpr (THERMAL)
          {
            eta_X = fields.entropy[a] / Jp;
            // strong temperature conditions (Algorithm 1 step 9)
            double theta_B;
            if ((pair_graph.faces[a] || boundary.in_dirichlet(a)) &&
                boundary.prescribed_temperature(
                  a, material_point(a), t, theta_B))
              {
                eta_X = m.entropy(tensor::det(&fields.F[9 * a]), theta_B);
                fields.entropy[a] = Jp * eta_X;
              }
          }
        // the return mapping (73) runs from the state at t^n over the
        // stage's time since t^n, at the reference temperature (isothermal)
        // or, with heat, at the temperature of t^n
        const MaterialResponse r = response(
          m,
          &fields.F[9 * a],
          eta_X,
          fields.plastic.empty() ? nullptr :
          use_remap_base         ? &convection.stage_base(a) :
                                   &fields.plastic[a],
          plastic_stage_dt,
          yield_temperature.empty() ? prm.theta_R : yield_temperature[a],
          fields.plastic_trial.empty() ? nullptr : &fields.plastic_trial[a],
          P,
          step_rate.empty() ? 0. : step_rate[a]);
        fields.J[a] = r.J;
        if constexpr (THERMAL)
          {
            node[N::temperature] = r.theta;
            node[N::entropy]     = eta_X;
          }
        if constexpr (std::is_same_v<Model, HenckyPlasticity> ||
                      std::is_same_v<Model, ThermoPlasticity>)
          fields.plastic_step_dissipation[a] = r.dissipation;
        if constexpr (ALE)
          {
            if (form.variant == Formulation::Variant::eulerian)
              {
                // (22): W = -F^{-1} v = -F_Psi v of the constrained v (on a
                // wall v . n = 0, so the mass flux rho_X H_Psi^T W . N =
                // -rho_X J_Psi v . N vanishes there), and v_hat = 0
                double *W_e = node + N::material_velocity;
                tensor::vmult(&fields.F_psi[9 * a], node + N::velocity, W_e);
                for (unsigned int i = 0; i < 3; ++i)
                  {
                    W_e[i]             = -W_e[i];
                    node[N::v_hat + i] = 0.;
                  }
              }
            const double *W = node + N::material_velocity;
            if (form.variant != Formulation::Variant::eulerian)
              {
                double FW[3];
                tensor::vmult(&fields.F[9 * a], W, FW);
                for (unsigned int i = 0; i < 3; ++i)
                  node[N::v_hat + i] = node[N::velocity + i] + FW[i];
              }
            if (form.variant == Formulation::Variant::velocity_shifting)
              {
                // (19): H_Psi = I, so H^T W = W and P_chi = P + p_X (x) W
                pair_loops::upwind_metric(fields.material_deformation(a),
                                          fields.J_psi[a],
                                          W,
                                          rho,
                                          node + N::upwind_metric);
                for (unsigned int i = 0; i < 3; ++i)
                  {
                    node[N::transport + i] = W[i];
                    for (unsigned int j = 0; j < 3; ++j)
                      node[N::flux + 3 * i + j] =
                        P[3 * i + j] + rho * node[N::velocity + i] * W[j];
                  }
                continue;
              }
            double H[9];
            tensor::cofactor(&fields.F_psi[9 * a], H);
            double g[3] = {0, 0, 0}; // H^T W
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = 0; j < 3; ++j)
                g[i] += H[3 * j + i] * W[j];
            // the upwinding's referential speeds (18), (66)
            pair_loops::upwind_metric(&fields.F_psi[9 * a],
                                      fields.J_psi[a],
                                      W,
                                      rho,
                                      node + N::upwind_metric);
            // P_chi = P H_Psi + p_X (x) g, p_X = rho v
            double PH[9];
            tensor::mult(P, H, PH);
            for (unsigned int i = 0; i < 3; ++i)
              {
                node[N::transport + i] = g[i];
                for (unsigned int j = 0; j < 3; ++j)
                  node[N::flux + 3 * i + j] =
                    PH[3 * i + j] + rho * node[N::velocity + i] * g[j];
              }
            if (form.solved_motion && !material_record_current)
              material_stress(&fields.F[9 * a],
                              &fields.F_psi[9 * a],
                              fields.J_psi[a],
                              fields.J_psi[a] * rho,
                              material_point(a),
                              fields.material.begin() +
                                MaterialLayout::size * a);
          }
        else
          for (unsigned int i = 0; i < 9; ++i)
            node[N::flux + i] = P[i];
      }
  }

  void
  Solver::dispatch_derived(const std::vector<unsigned int> *nodes)
  {
    // one dispatch on the formulation and the model per loop; the thermal
    // loops exist for the thermal model only
    model.visit([&](const auto &m) {
      using Model = std::decay_t<decltype(m)>;
      if constexpr (std::is_same_v<Model, MieGruneisen> ||
                    std::is_same_v<Model, ThermoPlasticity>)
        form.ale ? update_derived<true, true, false>(m, nodes) :
                   update_derived<false, true, false>(m, nodes);
      else if (form.classical)
        update_derived<false, false, true>(m, nodes);
      else
        form.ale ? update_derived<true, false, false>(m, nodes) :
                   update_derived<false, false, false>(m, nodes);
    });
  }
} // namespace alesph
