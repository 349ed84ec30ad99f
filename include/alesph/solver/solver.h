#pragma once

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/timer.h>

#include <alesph/discretisation/pair_graph.h>
#include <alesph/discretisation/row_exchange.h>
#include <alesph/discretisation/sph_graph_builder.h>
#include <alesph/io/parameters.h>
#include <alesph/io/probes.h>
#include <alesph/operators/boundary_conditions.h>
#include <alesph/operators/material_forces.h>
#include <alesph/operators/material_stress.h>
#include <alesph/operators/momentum_projection.h>
#include <alesph/operators/plastic_convection.h>
#include <alesph/operators/upwinding.h>
#include <alesph/physics/material.h>
#include <alesph/scenes/scene.h>
#include <alesph/solver/energy_budget.h>
#include <alesph/solver/monitors.h>
#include <alesph/state/state.h>
#include <alesph/time/cfl.h>
#include <alesph/time/multirate.h>

#include <functional>
#include <limits>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace alesph
{
  /**
   * Which laws a run carries (DESIGN §2, "model no more than a scene
   * needs"). Fields a formulation does not use are not allocated
   * (FieldLayout), and the stage loops are instantiated per formulation, so
   * the total Lagrangian isothermal path contains no ALE or thermal code.
   */
  struct Formulation
  {
    /** Prescribed material motion W (otherwise W = 0: total Lagrangian). */
    bool ale = false;
    enum class Variant
    {
      complete,    ///< F_Psi by (47c) and J_Psi by (47d)
      without_J,   ///< J_Psi = det F_Psi
      without_F_J, ///< F_Psi = I and J_Psi = 1 while the particles move
      /**
       * The velocity-shifting form (19) of §4.1 (doc/forms.md). With
       * {F_Psi, H_Psi, J_Psi} ~ {I, I, 1} but W != 0, (8) gives
       * W = -F^{-1} c for the shifting velocity c = v - v_hat, and the ALE
       * system (9) becomes:
       * - (9a) -> (19a): the momentum flux (P + p_X (x) W) H_Psi =
       *   P - (p_X (x) c) F^{-T}; the pair force (48) with
       *   P_chi = P + rho_X v (x) W, evolved p_chi = J_Psi rho_X v;
       * - (9b) -> (19b): F_Phi = F (F_Psi = I) by (47b) with
       *   v_hat = v + F W = v - c: F is strained by -grad c, the
       *   approximation of the form (it has no F_Psi to take the shift);
       * - (9c) is dropped: F_Psi is not carried (FieldLayout::shifting);
       * - (9d) -> (19c): the mass per referential volume J_Psi rho_X by
       *   (47d) with H_Psi^T W = W: J_Psi is kept as that density over
       *   rho_X (not a det F_Psi), so v = p_chi / (J_Psi rho_X);
       * - (9e) -> (19d): the entropy flux eta_X W of (47e);
       * - (53a) -> (19e): the particles move with v_hat = v - c; the
       *   material points Psi with W (what the scene's functions of X
       *   read).
       * The upwinding (66) takes the referential speeds (18) with
       * F_Psi = I, U_X + |W . n| (referential_speeds<true>), the CFL (70)
       * (c_p + |F W|) / sigma_min(F). With c = 0 every term above reduces
       * to the total Lagrangian one exactly (test ale_patch).
       */
      velocity_shifting,
      /**
       * The updated reference Lagrangian form (20) of §4.2
       * (doc/forms.md): W = 0 (so v_hat = v), F_Psi = F_bar_Psi, which the
       * form does not evolve: a history field (saved and restored with the
       * step, checkpointed) set by an F bar law. The ALE system (9)
       * becomes:
       * - (9a) -> (20a): the momentum J_bar_Psi p_X (the evolved
       *   p_chi = J_Psi rho_X v) with the flux P H_bar_Psi (P_chi of (48)
       *   with W = 0);
       * - (9b) -> (20b): F_Phi by (47b) with v_hat = v;
       * - (9c) -> F_bar_Psi of the law (W = 0 makes (47c) zero);
       * - (9d) -> (20c): d(J_bar_Psi rho_X)/dt = 0: J_Psi is derived,
       *   J_Psi = det F_bar_Psi, not evolved (no (47d));
       * - (9e) -> (20d): the entropy without its convective flux;
       * - (53a) -> (20e): the particles move with v; the material points
       *   stay Psi = chi (W = 0; still carried, as in every ALE form).
       * F = F_Phi F_bar_Psi^{-1}; the upwinding (66) takes the referential
       * speeds (18) at W = 0 (B = F_bar^{-1} F_bar^{-T}). The printed
       * (20a) and (20d) write "p_chi", "eta_chi" where, from (9), the
       * material densities p_X, eta_X are meant (the PDF extraction
       * drops the subscripts; J_bar_Psi p_X is the momentum per
       * referential volume). F_bar_Psi = I until the first reference
       * update (the total Lagrangian system, to round-off: test
       * ale_patch); the update (ours, the re-referencing of the paper's
       * refs. [33, 37]; C - Discretisation/Reference update interval and
       * Reference update stretch, Solver::make_reference_update()) sets
       * chi := x, F_Phi := I, F_bar_Psi := F^{-1} and builds the pair
       * graph again on chi.
       */
      updated_reference,
      /**
       * The Eulerian form (22) of §4.3 (doc/forms.md): v_hat = 0 and
       * F_Phi = I, so chi = x (the particles do not move: the positions
       * and F_Phi are not integrated), F_Psi = F^{-1}, W = -F^{-1} v =
       * -F_Psi v. In the ALE system (9):
       * - (9a) -> (22b): the momentum p_chi = J_Psi rho_X v (the spatial
       *   momentum density, J_Psi = J^{-1}) by (48) with
       *   P_chi = (P + p_X (x) W) H_Psi = sigma - p (x) v (with
       *   H_Psi = J^{-1} F^T, P H_Psi = sigma);
       * - (9b): dropped (F_Phi = I);
       * - (9c) -> (22c): F_Psi = F^{-1} by (47c) with grad W;
       * - (9d) -> (22a): the spatial density J_Psi rho_X by (47d), the
       *   flux rho_X H_Psi^T W = -rho v;
       * - (9e) -> (22d); (53a) -> (22e): the material points Psi move
       *   with W.
       * W is a function of the state, set after the strong conditions on
       * v (so that v . n = 0 on a wall gives H_Psi^T W . N = 0: no mass
       * crosses it); v_hat = 0 exactly. Only scenes whose every face is
       * clamped or roller, or lies in an inflow/outflow layer carrying the
       * exact state of the material (ours: Scene::exact_material_point,
       * eulerian_exact_state()), are accepted (check_eulerian_scene()).
       */
      eulerian
    } variant = Variant::complete;
    /** F_Psi by (47c): the complete and the without_J ALE systems and
     * the Eulerian form (22c). */
    bool
    evolves_F_psi() const
    {
      return ale &&
             (variant == Variant::complete || variant == Variant::without_J ||
              variant == Variant::eulerian);
    }
    /** J_Psi by (47d): the complete ALE system, and the velocity-shifting
     * form, whose J_Psi rho_X is the mass per referential volume of (19c)
     * (H_Psi = I in the flux). */
    bool
    evolves_J_psi() const
    {
      return ale && (variant == Variant::complete ||
                     variant == Variant::velocity_shifting ||
                     variant == Variant::eulerian);
    }
    /** The positions Phi and F_Phi are integrated (all but the Eulerian
     * form (22), where chi = x). */
    bool
    moves_particles() const
    {
      return variant != Variant::eulerian;
    }
    /** Entropy, temperature and heat conduction (Mie-Gruneisen). */
    bool thermal = false;
    /** Hencky von Mises plasticity: C_p^{-1} and eps_p per particle. */
    bool plastic = false;
    /** The plastic state is remapped by (71)-(74) (ALE plasticity): not in
     * the updated reference form (20), whose W = 0 makes the particles
     * material points (the plastic state stays on its particle, as in the
     * total Lagrangian form). */
    bool
    remaps_plastic_state() const
    {
      return ale && plastic && variant != Variant::updated_reference;
    }
    /** ALE with the material motion solved by (41), (47f): p_W evolved,
     * W = p_W / (J_Psi rho_X). */
    bool solved_motion = false;
    /** The classical displacement-based total Lagrangian SPH (the paper's
     * CTLF, ref. [86]; doc/ctlf.md): unknowns x and p, F the corrected
     * gradient of the current positions (no F law), the pair force (48)
     * without upwinding. Never with ale or thermal. */
    bool classical = false;
  };

  /**
   * Godunov SPH for the first-order system (13) on the fixed referential
   * configuration: the ALE system (47a)-(47e) with a prescribed material
   * motion, and its total Lagrangian form (W = 0, the paper's TLF). The
   * parts (doc/architecture.md): the State laid out by a FieldLayout, the
   * Material, the pair operators (gradient, internal forces, transport,
   * heat flux), the BoundaryConditions, the MomentumProjection, the
   * CflCondition and SSP-RK3 (69), the EnergyBudget, Probes and output.
   * This class holds them and runs one step (solver.cc), the stage
   * right-hand side and update (stage.cc), the diagnostics
   * (diagnostics.cc) and the instability guard (instability_guard.cc).
   */
  class Solver
  {
  public:
    Solver(const RunParameters &parameters, MPI_Comm comm, std::ostream &log);

    /** Build the scene, the pair graph and the initial state. */
    void
    setup();

    /**
     * Run to the end time: progress on the log, particle output (VTU or
     * HDF5, G - Output/Format), monitors.csv.
     * Writes into the output directory, which it creates.
     */
    void
    run();

    /**
     * Write a checkpoint of the current state (checkpoint.cc): every rank
     * writes its part into OUTPUT/checkpoint_SSSSSSSS.tmp/, then the
     * directory is renamed to checkpoint_SSSSSSSS (S the step), so a killed
     * run never leaves a torn one; the oldest beyond `J - Checkpoint/Keep`
     * are removed. Returns the checkpoint's path.
     */
    std::string
    write_checkpoint();

    /**
     * Continue from the checkpoint at @p path (its directory; empty: the
     * newest in the output directory, or the newest undamaged one) after
     * setup(). Refused with an InputError saying what differs when it was
     * written by another rank count, another format, or parameters that
     * change the physics (everything but `G - Output`, `J - Checkpoint`,
     * `D - Time/End time` and `D - Time/Maximum steps`); when a file's size
     * or a record's checksum is wrong (damaged), when the end time or the
     * step limit is already passed, or when monitors.csv is missing or has
     * another run's header. monitors.csv is cut back to the checkpoint's
     * step (README, "Checkpoints").
     */
    void
    resume(const std::string &path);

    /**
     * Multirate on several ranks (ours, doc/multirate.md, "The
     * partition"): the level of each lattice point that the graph's
     * partition is made with (SphGraphParameters::partition_levels); set
     * before setup(). Empty: the equal-count partition.
     */
    void
    set_partition_levels(std::vector<unsigned char> levels)
    {
      partition_levels = std::move(levels);
    }
    const std::vector<unsigned char> &
    partition() const
    {
      return partition_levels;
    }
    /** After resume(): the checkpoint was written on another partition
     * (its levels, partition_to_resume()); nothing was loaded: resume it
     * with a Solver made on that partition (resume_partitioned()). */
    bool
    resume_needs_partition() const
    {
      return !pending_directory.empty();
    }
    const std::vector<unsigned char> &
    partition_to_resume() const
    {
      return pending_partition;
    }
    const std::string &
    directory_to_resume() const
    {
      return pending_directory;
    }
    /**
     * Collective, after a macro step (Multirate partition = levels, more
     * than one rank, every 16 macro steps): whether the partition made
     * with the current levels would shorten the critical path sum_l 2^l
     * max_r n_{l,r} of the last macro step by 10% or more; then
     * next_partition() holds those levels. Logs the check's numbers.
     */
    bool
    repartition_due();
    const std::vector<unsigned char> &
    next_partition() const
    {
      return pending_partition;
    }
    /** This run's state as a checkpoint holds it (in memory), with the
     * owned particles' lattice ids and the work counters: what a Solver
     * on another partition continues from (restore()). */
    struct Snapshot
    {
      std::vector<char>             data;
      std::vector<global_dof_index> lattice_ids;
      unsigned long                 particle_stages = 0, extrapolated = 0;
      double                        critical_path = 0., all_ranks_path = 0.;
      double                        smallest_ratio = 0., wall = 0.;
      unsigned int                  n_repartitions = 0;
    };
    Snapshot
    snapshot();
    /** Collective: continue from @p s, the particles' state moved to the
     * ranks that own them in this Solver's partition. */
    void
    restore(const Snapshot &s);
    /** run() returns after a macro step at which repartition_due() (set by
     * the application, which then continues on a new Solver:
     * continue_repartitioned()). */
    void
    allow_repartition(const bool allow)
    {
      repartition_allowed = allow;
    }
    bool
    repartition_requested() const
    {
      return repartition_pending;
    }
    /** Counts of the partitions' work (the log's last lines): per level,
     * the particles of each rank at the last check. */
    unsigned int
    n_repartitions() const
    {
      return repartitions;
    }

    /**
     * The reference update of the updated reference form (20) (ours where
     * the paper is silent; the re-referencing of its refs. [33, 37],
     * doc/forms.md, "The reference update"): the new referential
     * configuration, per lattice id, the current positions x with the
     * volumes J_Phi Omega (faces, dx and geometry the scene's), the probes'
     * particles, and the count and step of the update.
     */
    struct ReferenceUpdate
    {
      Lattice                       lattice;
      std::vector<global_dof_index> probe_ids;
      unsigned int                  count = 0, step = 0;
    };
    /** Collective, after a step: C - Discretisation/Reference update
     * interval steps since the last update, or the largest stretch of
     * F_Phi (largest_reference_stretch()) beyond C - Discretisation/
     * Reference update stretch. Always false in other forms. */
    bool
    reference_update_due();
    /** Collective: max_a max(sigma_max(F_Phi), 1 / sigma_min(F_Phi)) - 1,
     * sigma the singular values (0 at F_Phi = I). */
    double
    largest_reference_stretch() const;
    /** Collective: the referential configuration of an update now. */
    ReferenceUpdate
    make_reference_update() const;
    /** Before setup(): build the pair graph on @p u's lattice (the scene's
     * faces, regions and contact planes stay those of its own lattice,
     * looked up by lattice id). */
    void
    set_reference(ReferenceUpdate u)
    {
      reference         = std::make_unique<ReferenceUpdate>(std::move(u));
      reference_updates = reference->count;
      reference_step    = reference->step;
    }
    /** After restore() of the state before the update: re-base it on the
     * new referential configuration, chi = x: F_Phi := I, F_bar_Psi :=
     * F_bar_Psi F_Phi^{-1} = F^{-1}, the momentum and entropy per
     * referential volume divided by J_Phi; then the derived fields. */
    void
    rebase_reference();
    /** run() returned for a reference update (the application continues
     * on a new Solver: continue_on_updated_reference()). */
    bool
    reference_update_requested() const
    {
      return reference_pending;
    }
    /** Reference updates so far. */
    unsigned int
    n_reference_updates() const
    {
      return reference_updates;
    }

    /**
     * Before the first step (after setup() and resume()): the first time
     * step (70) is a positive finite number (else an InstabilityError,
     * exit code 3) and the end time, the output interval and the
     * checkpoint interval are each at least 1e-6 of it (else an
     * InputError naming the parameter): below that no step resolves them
     * (the last step is never shorter than 1e-6 of the one before).
     */
    void
    check_time_parameters();

    /** The header line of this run's monitors.csv (its columns: probes,
     * errors, extras, the energy balance); run() writes it, resume()
     * expects it. */
    std::string
    monitor_header() const;

    /** One SSP-RK3 step; returns the time step used. */
    double
    step();

    /** One macro step of D - Time/Time stepping = multirate (ours;
     * multirate_step.cc, doc/multirate.md): every particle advances by the
     * macro step in SSP-RK3 steps of its level; returns the macro step. A
     * step() when one level would do. */
    double
    multirate_step();

    /** One step of D - Time/Time stepping: step() or multirate_step(). */
    double
    take_step()
    {
      return multirate_on ? multirate_step() : step();
    }

    /** Names of the formulation's extra monitor columns (Monitors::extra). */
    std::vector<std::string>
    extra_monitor_names() const;

    /** Global monitors of the current state. */
    Monitors
    compute_monitors() const;

    /** Write the particle fields of the current state (VTU/PVTU and the
     * .pvd series, or one HDF5 file and the .xdmf series: G - Output/Format;
     * io/particle_output.cc) and record it in pvd_records. */
    void
    write_output();

    const PairGraph &
    graph() const
    {
      return pair_graph;
    }
    const Scene &
    scene() const
    {
      return the_scene;
    }
    const Formulation &
    formulation() const
    {
      return form;
    }
    const State &
    state() const
    {
      return fields;
    }
    const Material &
    material() const
    {
      return model;
    }
    double
    time() const
    {
      return t;
    }
    unsigned int
    n_steps() const
    {
      return step_number;
    }
    /**
     * Smallest ratio |x_b - x_a| / |chi_b - chi_a| of current to
     * referential distance over the neighbour pairs, at the starts of the
     * steps taken so far by this object (global; infinity before the first
     * step). The particle clumping guard compares it with
     * H - Stability/Clumping fraction.
     */
    double
    smallest_neighbour_ratio() const
    {
      return smallest_ratio;
    }
    /** Rate of numerical dissipation (64) of the last step (global) [W]. */
    double
    last_dissipation_rate() const
    {
      return budget.dissipation_rate();
    }
    /** Energy removed by the upwinding since t = 0 (global) [J]. */
    double
    accumulated_dissipation() const
    {
      return budget.accumulated_dissipation();
    }
    dealii::TimerOutput &
    timer()
    {
      return computing_timer;
    }
    /** Spatial position Phi of owned node a. */
    const double *
    position(const unsigned int a) const
    {
      return fields.node(a) + fields.layout().position;
    }
    /** Physical velocity v of owned node a. */
    const double *
    velocity(const unsigned int a) const
    {
      return fields.node(a) + fields.layout().velocity;
    }
    /** Physical deformation gradient F = F_Phi F_Psi^{-1} of owned node a. */
    const double *
    deformation_gradient(const unsigned int a) const
    {
      return &fields.F[9 * a];
    }
    /** J = det F of owned node a. */
    double
    jacobian(const unsigned int a) const
    {
      return fields.J[a];
    }
    /** F_Psi and J_Psi of owned node a (ALE only; F_Psi = I in the
     * velocity-shifting form, which does not carry it). */
    const double *
    material_deformation_gradient(const unsigned int a) const
    {
      return fields.material_deformation(a);
    }
    /** The velocity-shifting form (19): the shifting velocity c of owned
     * node a over the current step (3; empty otherwise). */
    const double *
    shifting_velocity(const unsigned int a) const
    {
      return &shift_velocity[3 * a];
    }
    double
    material_jacobian(const unsigned int a) const
    {
      return fields.J_psi[a];
    }
    /** Material position Psi of owned node a (ALE only). */
    const double *
    material_position(const unsigned int a) const
    {
      return &fields.material_position[3 * a];
    }
    /** The material point of owned node a: Psi_a (ALE) or chi_a. */
    const double *
    material_point(const unsigned int a) const
    {
      return form.ale ? &fields.material_position[3 * a] :
                        &pair_graph.chi[3 * a];
    }
    /** Temperature of owned node a (thermal only). */
    double
    temperature(const unsigned int a) const
    {
      return fields.node(a)[fields.layout().temperature];
    }
    /** Equivalent plastic strain of owned node a (plastic only). */
    double
    plastic_strain(const unsigned int a) const
    {
      return fields.plastic[a].eps_p;
    }
    /** True for the scene's dummy particles. */
    bool
    is_dummy(const unsigned int a) const
    {
      return boundary.is_dummy(a);
    }
    /** First Piola-Kirchhoff stress P of owned node a (recovered from
     * P_chi with ALE). */
    void
    first_piola(const unsigned int a, double *P) const;

    /** Volume-weighted RMS errors against an exact solution, and the RMS of
     * the exact fields (for relative errors). */
    struct FieldErrors
    {
      double velocity = 0, stress = 0, temperature = 0;
      double velocity_norm = 0, stress_norm = 0, temperature_norm = 0;
    };
    /** Exact v(X, t), P(X, t), theta(X, t) at material point X. */
    using ExactSolution = std::function<void(const dealii::Point<3> &X,
                                             double                  t,
                                             double                 *v,
                                             double                 *P,
                                             double                 &theta)>;
    /** Errors of the current state, the nodes' material points being Psi_a
     * (ALE) or chi_a (total Lagrangian). Global. */
    FieldErrors
    l2_errors(
      const ExactSolution                                 &exact,
      const std::function<bool(const dealii::Point<3> &)> &region = {}) const;

    /**
     * ALE plasticity, the remap of Algorithm 1 step 12: the corrected
     * gradients (72) of the plastic state at t^n (called at the start of a
     * step), and the corrector (74) over @p dt with the material velocity
     * of the current state (called after the stages). Public for the tests
     * (a uniform plastic state stays unchanged); step() calls both.
     */
    void
    plastic_gradients_at_start_of_step();
    void
    convect_plastic_state(const double dt);
    /** How many remaps (74) on this rank so far were shortened to keep
     * C_p^{-1} positive definite (the safeguard of convect_plastic_state).
     */
    unsigned long
    n_remaps_limited() const
    {
      return convection.n_limited();
    }
    /** The ALE remap of the plastic state (for the tests). */
    const PlasticConvection &
    plastic_convection() const
    {
      return convection;
    }
    /** The plastic state of owned node @p a, writable (for the tests). */
    /** Multirate with Plastic remap energy = consistent: drop the pair
     * flux T_a from the remaps' corrections (a test's switch,
     * tests/conservation: the energy balance then moves). */
    void
    set_multirate_remap_flux(const bool on)
    {
      convection.set_multirate_flux(on);
    }
    HenckyPlasticity::State &
    plastic_state(const unsigned int a)
    {
      return fields.plastic[a];
    }

    /** Evaluate the internal forces of the current state (for tests). */
    void
    evaluate_forces(std::vector<double> &forces);

    /** The (validated) run parameters. */
    const RunParameters &
    parameters() const
    {
      return prm;
    }

  private:
    // the stage (stage.cc), instantiated per formulation
    // (CLASSICAL: the classical form, with ALE = THERMAL = false)
    template <bool ALE, bool THERMAL, bool CLASSICAL>
    void
    evaluate_rhs(const unsigned int stage);
    template <bool ALE, bool THERMAL, bool CLASSICAL>
    void
    rk_update(const unsigned int stage, const double dt);
    template <bool ALE, bool THERMAL, bool CLASSICAL, typename Model>
    void
    update_derived(const Model &m, const std::vector<unsigned int> *nodes);
    void
    dispatch_rhs(const unsigned int stage);
    void
    dispatch_update(const unsigned int stage, const double dt);
    /** Algorithm 1 steps 8-10 at time t: the derived fields, the strong
     * conditions, the stress; of the owned @p nodes only when given (a
     * multirate level), of all owned nodes otherwise. */
    void
    dispatch_derived(const std::vector<unsigned int> *nodes = nullptr);
    /** The material-motion entries (MaterialLayout) of a node from its F,
     * F_Psi, rho_chi and material point X: P_hat_W of (45) with (46) and
     * F-bar, the spring factor of (50), rho_chi and X. */
    void
    material_stress(const double *F,
                    const double *F_psi,
                    const double  J_psi,
                    const double  rho_chi,
                    const double *X,
                    double       *out) const;
    /** Strong velocities at time @p time on the constrained nodes. */
    void
    apply_velocity_conditions(const double                     time,
                              const std::vector<unsigned int> *nodes = nullptr);

    // the instability guard (instability_guard.cc)
    /** Stop if the time step (70) collapsed below H - Stability/Time step
     * collapse fraction of the first. */
    void
    check_time_step(const double dt);
    /** Stop if a pair of neighbours came closer than H - Stability/Clumping
     * fraction of its referential distance (state at the start of the
     * step, ghosts up to date): the state is written, and InstabilityError
     * says when, where and what. Keeps the run's smallest ratio.
     *
     * With @p level (multirate, ours): the same check over the pairs of
     * the restricted graph @p level only, at the end of a fine level's
     * step, so that a pair the finest steps crush stops the run as
     * clumping before it turns into a NaN; it does not change the ratios
     * the monitors report (those of the macro steps). Collective. */
    void
    check_clumping(const PairGraph *level = nullptr);
    /** Stop on NaN, J <= 0, J_Psi <= 0 or energy growth: the state at the
     * start of the step is restored and written, and InstabilityError says
     * when, where and what. */
    void
    check_state();
    void
    restore_base_state();
    /** Keep the last return mapping's state (plastic_trial) as the plastic
     * state and add its dissipation, sum_a Omega_a J_Psi D_a, to the
     * budget; @p after_remap: the return at dt = 0 after the remap (74),
     * whose share is also recorded apart. */
    void
    commit_plastic_state(const bool after_remap = false);
    /** The stored energy the returns at dt = 0 of this rank's owned
     * particles (all, or @p nodes) remove beyond their plastic dissipation,
     * before the commit: EnergyBudget::add_return_loss() [J]. */
    double
    return_loss(const std::vector<unsigned int> *nodes) const;

    // multirate time stepping (multirate_step.cc)
    /** Each owned node's stable step alpha_CFL h_a / max(c_a, c_b) over
     * its pairs ab (h_a its smallest referential pair distance). */
    void
    multirate_stable_steps();
    /** Advance the nodes of level @p l from @p t0 by @p h (and, inside,
     * the finer levels by two steps of h / 2 each). */
    void
    multirate_advance(const unsigned int l, const double t0, const double h);
    /** Stage @p stage's right-hand side of level @p l's nodes (step @p h):
     * grad v and the forces over the level's pairs, the impulses of the
     * pairs across levels, the dissipation and external work. */
    void
    multirate_evaluate(const unsigned int l,
                       const unsigned int stage,
                       const double       h);
    /** multirate_evaluate() with or without heat (the node and gradient
     * layouts of NodeLayout and GradientLayout<THERMAL>): with heat also
     * grad theta, the heat flux (16) of the level's nodes and the entropy
     * rate of (47e) (conduction and, ALE, the convective flux) over the
     * level's pairs, refluxed as the forces are. */
    template <bool THERMAL>
    void
    multirate_evaluate_with(const unsigned int l,
                            const unsigned int stage,
                            const double       h);
    /** The owned @p nodes of level @p l at @p time, linearly from the
     * start of their step (u0 + (time - t0) R(u0)), derived fields
     * included. */
    void
    multirate_extrapolate(const std::vector<unsigned int> &nodes,
                          const unsigned int               l,
                          const double                     time);
    /** Swap the node and gradient rows of the nodes finer than @p l with
     * the snapshot. */
    void
                    multirate_swap_snapshot(const unsigned int l);
    MultirateLevels multirate;
    /** Per owned node unless said: the base of its level's step (p, Phi,
     * F_Phi), the rates at its start (force, v, grad v), the impulses of
     * the pairs with finer nodes (refluxed: fine, coarse), the force of
     * those pairs in a stage, a gradient scratch, the snapshot rows. */
    struct MultirateData
    {
      std::vector<double> p0, x0, F0, f0, v0, G0, fine, coarse, force_up,
        gradient_scratch, h, dt, c_eff;
      std::vector<std::vector<double>> snapshot_nodes, snapshot_gradients;
      /** ALE with the solved motion: the base of Psi, F_Psi, J_Psi and p_W,
       * the rates at the step's start (W, grad W, Omega dJ_Psi/dt, T_W;
       * v0 and G0 hold v_hat and grad v_hat), the refluxed impulses of
       * T_W and of the J_Psi flux, their stage values over the pairs with
       * finer nodes, the gradient and plastic-gradient scratch, the
       * material rows of the snapshot, the material pair geometry of
       * MultirateLevels::all and up (of its lists' generation). */
      std::vector<double> psi0, F_psi0, J0, pW0, W0, GW0, rJ0, fW0, fine_W,
        coarse_W, fine_J, coarse_J, force_W_up, rate_J_up, ale_gradient_scratch,
        plastic_gradient_scratch, level_step_rate;
      /** With heat: the base of the entropy eta_chi, its rate at the
       * step's start (Omega d eta_chi/dt), the refluxed impulses of the
       * entropy rate of (47e) (conduction (16) and the convective flux),
       * its stage value over the pairs with finer nodes, grad theta's
       * scratch and the level step's plastic heat per unit material
       * volume (Algorithm 1 step 11). */
      std::vector<double> eta0, reta0, fine_eta, coarse_eta, rate_eta_up,
        theta_gradient_scratch, heat;
      std::vector<std::vector<double>>              snapshot_material;
      std::vector<pair_loops::MaterialPairGeometry> material_all, material_up;
      unsigned long                                 generation = 0;
      /** The start time of each level's current step. */
      std::vector<double> level_start;
      /** This macro step's local dissipation, external and plastic work;
       * ALE: the material-motion dissipation, the remap energy and the
       * dissipation of the returns after the remaps. */
      double dissipation = 0, work = 0, plastic = 0, material = 0, remap = 0,
             remap_plastic = 0, return_loss = 0;
      /** Since the run's start (or resume), on this rank: the particle
       * stages evaluated and updated (3 per particle and level step, or
       * per particle and global step), and the coarser neighbours'
       * extrapolations (the log's last lines). */
      unsigned long particle_stages = 0, extrapolated = 0;
      /** Several ranks: sum over the macro steps of 3 sum_l 2^l max_r
       * n_{l,r} (each level's stages wait for its busiest rank) and of 3
       * sum_l 2^l sum_r n_{l,r}, since the run's start (or resume). */
      double critical_path = 0., all_ranks_path = 0.;
      /** Ghosted scalar (wave speeds, levels). */
      dealii::LinearAlgebra::distributed::Vector<double> scalar;
      /** Several ranks: per level l >= 1, the exchange of the ghost rows
       * its pair loops read (the ghost columns of MultirateLevels::all[l]),
       * of the lists' generation (exchange_generation); level 0 exchanges
       * every ghost row (doc/multirate.md, "The ghost exchange of a
       * level"). */
      std::vector<RowExchange> level_exchange;
      unsigned long            exchange_generation = 0;
    } mr;
    /** The ghost rows level @p l's stage reads, of the node rows, the
     * gradient rows and (solved motion) the material rows: every ghost row
     * at level 0 and on one rank, mr.level_exchange[l] otherwise. */
    /** The scene's sources of (47a) at the nodes' material points at the
     * time t, added into `force`: the body force Omega_a J_Psi f_chi and
     * the traction loads A_a t_B; of the nodes of multirate level @p level
     * only, or (invalid_unsigned_int) of every node. Returns their power
     * sum_a f_a . v_a. Not on dummy particles. */
    double
    add_force_sources(
      const unsigned int level = dealii::numbers::invalid_unsigned_int);
    /** The same for (47e), into `rate_entropy`: the entropy source
     * Omega_a J_Psi s / theta_a and the heat flux loads - A_a Q_B /
     * theta_a; returns @p power plus their heat rate (the order of the
     * sum: @p power first, then node by node). */
    double
    add_entropy_sources(
      double             power,
      const unsigned int level = dealii::numbers::invalid_unsigned_int);
    /** mr.level_exchange[l] for a level l >= 1 on several ranks, else
     * nullptr (every ghost row). */
    RowExchange *
    level_exchange(const unsigned int l);
    void
    multirate_exchange(const unsigned int                                  l,
                       dealii::LinearAlgebra::distributed::Vector<double> &v,
                       const unsigned int width);

    RunParameters              prm;
    MPI_Comm                   comm;
    dealii::ConditionalOStream pout;
    dealii::TimerOutput        computing_timer;

    Scene              the_scene;
    PairGraph          pair_graph;
    Formulation        form;
    Material           model;
    State              fields;
    Stabilisation      stabilisation;
    BoundaryConditions boundary;
    MomentumProjection projection;
    CflCondition       cfl;
    EnergyBudget       budget;
    Probes             probes;
    /** The referential pressure speed of the model (the CFL's c_p). */
    double wave_speed = 0;
    /** The first time step, against which a collapse of (70) is judged. */
    double dt_first = 0;
    /** Smallest |x_b - x_a| / |chi_b - chi_a| over the pairs seen by
     * check_clumping() in this process (global). */
    double smallest_ratio = std::numeric_limits<double>::infinity();
    /** The same ratio at the start of the last step (1 before the first:
     * the particles start at chi). */
    double current_ratio = 1.;
    /** With reference updates: the smallest |x_b - x_a| / |X_b - X_a|
     * over the pairs, X the scene's lattice points (the total Lagrangian
     * ratio's reference), at the start of the last step. */
    double current_lattice_ratio = 1.;
    /** The return mapping's step: the stage's time since t^n. */
    double plastic_stage_dt = 0;
    /** Thermo-plasticity: the temperature at t^n of each owned node, at
     * which the return mappings of a step evaluate Johnson-Cook (24)-(25)
     * (empty for the other models: the reference temperature). */
    std::vector<double> yield_temperature;
    /** Thermo-plasticity: the plastic dissipation of the step per unit
     * material volume of each owned node, the heat of (47e). */
    std::vector<double> step_heat;
    /** Plasticity, while the state of t^n+1 is evaluated again with no
     * time passing (after the remap or the heat): each owned node's plastic
     * rate over the step, the floor of Johnson-Cook's rate factor; empty
     * otherwise. */
    std::vector<double> step_rate;
    /** What the last evaluate_rhs() found on this rank: the dissipation
     * rate (64) and the power of the body forces. */
    double rhs_dissipation = 0;
    double rhs_body_power  = 0;
    /** ALE: Omega dJ_Psi/dt of each owned node at the stage state (the
     * rate of its mass over rho_X, EnergyBudget::external_power()):
     * State::rate_J_psi of (47d), or, where J_Psi = det F_Psi
     * (ale_without_J), det F_Psi F_Psi^{-T} : dF_Psi/dt into
     * mass_rate_scratch; nullptr where J_Psi does not change. */
    const double                     *
    mass_rate();
    std::vector<double> mass_rate_scratch;
    /** Tabulated spatial modes of a separable prescribed W. */
    std::vector<double> ale_modes;
    /** The velocity-shifting form (19), Shifting law = fickian: the
     * kernel's smoothing length h, grad C^0 of the referential lattice (3
     * per owned node, set-up), and the shifting velocity c of the current
     * step (3 per owned node; zero with Shifting law = none), which
     * update_derived() turns into W = -F^{-1} c. */
    double              shift_h = 0.;
    std::vector<double> reference_concentration_gradient;
    std::vector<double> shift_velocity;
    /** c at the start of a step from the state at t^n (the Fickian law of
     * doc/forms.md, particle_shifting.h), and the derived node data of
     * t^n that depend on W (v_hat, H_Psi^T W, the upwind metric, P_chi). */
    void
    update_shifting_velocity();
    /** The internal forces (48), (54a) of the velocity-shifting form
     * (referential speeds at F_Psi = I, referential_speeds<true>) into
     * State::force; returns this rank's dissipation rate (64). In its own
     * translation unit (shifting.cc), so that the other forms' stage code
     * compiles as before. */
    double
    velocity_shifting_forces();
    /** The Eulerian form (22) (forms.cc): refuse, with an InputError
     * naming the face's parameter (or the scene), its condition and what
     * is allowed, a scene that the material could leave or enter: a free,
     * traction, contact or velocity face, dummy particles, a
     * prescribed-strain layer, or an initial position or deformation
     * (the particles must start at chi = x with F_Phi = I), unless the
     * scene gives the inflow/outflow state (ours: Scene::
     * exact_material_point with the Dirichlet layer's v, F and theta) and
     * every such face lies in that layer. */
    void
    check_eulerian_scene() const;
    /** The Eulerian form with Scene::exact_material_point (forms.cc): the
     * state of the material at the fixed node @p a at time @p time into
     * Psi_a, F_Psi = F(Psi_a, t)^{-1} and J_Psi = 1 / det F, from the
     * scene's initial deformation (@p initial) or the Dirichlet layer's
     * (the inflow/outflow state, each stage); returns det F. */
    double
    eulerian_exact_state(const unsigned int a,
                         const double       time,
                         const bool         initial);
    /** W = -F^{-1} c of owned node @p a from its F (the velocity-shifting
     * form), tangential on the faces; 0 on dummy particles. */
    void
    shifted_material_velocity(const unsigned int a,
                              const double      *F,
                              double            *W) const;
    /** Solved ALE motion: the constants of (50), (68), and alpha, mu_hat
     * and the F-bar axis of (42)-(46) (-1: identity, 3: full F). */
    MaterialMotionCoefficients material_motion;
    /** Solved ALE motion: N_ab and 1 / |chi_b - chi_a| of each pair. */
    pair_loops::MaterialPairGeometry material_pairs;
    /** Solved ALE motion: the stress P_hat_W of (42)-(46). */
    MaterialMotionStress motion_stress;
    /** A weak face load on one owned node: the traction t_B of (47a) or
     * the heat flux Q_B of (47e) of face @p face, acting on the part
     * @p area of the node's discrete boundary area along the face's
     * normal. */
    struct FaceLoad
    {
      unsigned int node;
      unsigned int face;
      double       area;
    };
    std::vector<FaceLoad> traction_loads, heat_flux_loads;
    /** Some face is a unilateral contact. */
    bool has_contact = false;
    /** D - Time/Time stepping = multirate. */
    bool multirate_on = false;
    /** The remap (71)-(74) of the plastic state with ALE, its choices
     * (I - ALE motion/Plastic remap, its gradient and split) and its
     * counter of shortened remaps (operators/plastic_convection.h). */
    PlasticConvection convection;
    /** Plastic remap split = stages: each stage's return starts from
     * convection.stage_base() (set while this is true). */
    bool use_remap_base = false;
    /** The material-motion record (MaterialLayout: P_hat_W, the spring
     * factor, rho_chi, Psi) of the solved motion is current: set while
     * step() derives the state again after the plastic remap or the heat
     * of the step, which change none of its inputs (F, F_Psi, J_Psi,
     * Psi), so update_derived() keeps it (the same bits) instead of
     * evaluating the stress of (45) a fourth time. */
    bool material_record_current = false;
    /** The plastic (Hencky) part of the model, whose deviatoric energy
     * the remap changes (plastic models only). */
    const HenckyPlasticity &
    hencky_part() const;
    /** Dissipation of the material motion's upwinding, this rank, last
     * stage (not part of the physical energy). */
    double rhs_material_dissipation      = 0;
    double stage_material_dissipation[3] = {0, 0, 0};

    double       t                           = 0;
    unsigned int step_number                 = 0;
    double       dt_last                     = 0;
    double       initial_linear_momentum[3]  = {0, 0, 0};
    double       initial_angular_momentum[3] = {0, 0, 0};

    /** Set by resume(): run() continues monitors.csv and the .pvd / .xdmf. */
    bool resumed = false;

    // monitor sums shared by the energy check and the monitor row
    // (diagnostics.cc)
    /** Number of the global sums of compute_monitors(). */
    static constexpr unsigned int n_monitor_sums = 9;
    /** The global sums of the current state (over the ranks): kinetic
     * energy, internal energy, linear momentum, angular momentum, entropy. */
    void
    monitor_sums(double *sums) const;
    /** compute_monitors() with the global sums given (@p sums, from
     * monitor_sums() of the same state) or computed (nullptr). */
    Monitors
    compute_monitors(const double *sums) const;
    /** The sums of the energy check of the step just taken (check_state());
     * the time loop's monitor row right after step() reuses them
     * (time_loop.cc) instead of summing again. */
    double check_sums[n_monitor_sums] = {};
    /** check_sums holds the sums of the state after step check_sums_step. */
    bool         check_sums_valid = false;
    unsigned int check_sums_step  = 0;

    // output bookkeeping
    unsigned int output_number    = 0;
    double       last_output_time = -1;
    /** (time, file name) of every particle output so far, on rank 0: the
     * .pvtu files of the .pvd series and the .h5 files of the .xdmf series
     * (told apart by their extension; a resumed run may change the format),
     * kept in the checkpoint (record "pvd"). */
    std::vector<std::pair<double, std::string>> pvd_records;
    /** Each owned particle's smallest referential pair distance h_a (only
     * with D - Time/Step level statistics). */
    std::vector<double> local_h;

    /** The graph builder's parameters (setup()). */
    SphGraphParameters graph_parameters;
    /** The partition's levels (set_partition_levels()), the levels of a
     * pending repartition or of the checkpoint to resume, its directory. */
    std::vector<unsigned char>       partition_levels, pending_partition;
    std::string                      pending_directory;
    bool                             repartition_allowed = false;
    bool                             repartition_pending = false;
    unsigned int                     repartitions        = 0;
    std::unique_ptr<ReferenceUpdate> reference;
    unsigned int                     reference_updates = 0;
    unsigned int                     reference_step    = 0;
    bool                             reference_pending = false;
    /** The wall time of the run's earlier partitions (restore()). */
    double wall_before = 0.;
    /** This rank's checkpoint file, in memory. */
    std::vector<char>
    checkpoint_bytes();
  };

  /**
   * Multirate on several ranks: @p solver continued on the partition of
   * its repartition_due() levels, in a new Solver (set up, its state
   * restored); collective.
   */
  std::unique_ptr<Solver>
  continue_repartitioned(Solver              &solver,
                         const RunParameters &parameters,
                         MPI_Comm             comm,
                         std::ostream        &log);

  /**
   * The reference update of the updated reference form (20) (ours;
   * doc/forms.md): the state of @p solver in memory (a snapshot, as for a
   * repartition), a new Solver whose pair graph is built on the current
   * positions, the state restored on it by lattice id and re-based
   * (Solver::rebase_reference()). Collective.
   */
  std::unique_ptr<Solver>
  continue_on_updated_reference(Solver              &solver,
                                const RunParameters &parameters,
                                MPI_Comm             comm,
                                std::ostream        &log);
} // namespace alesph
