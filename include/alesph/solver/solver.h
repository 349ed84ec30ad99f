#pragma once

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/timer.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <alesph/discretisation/pair_graph.h>
#include <alesph/io/parameters.h>
#include <alesph/operators/tl_pair_loops.h>
#include <alesph/physics/hencky_plasticity.h>
#include <alesph/physics/mie_gruneisen.h>
#include <alesph/physics/neo_hookean.h>
#include <alesph/scenes/scene.h>
#include <alesph/solver/monitors.h>

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace alesph
{
  /**
   * Which laws a run carries (DESIGN §2, "model no more than a scene
   * needs"). Fields a formulation does not use are not allocated, and the
   * stage loops are instantiated per (ale, thermal) pair, so the total
   * Lagrangian isothermal path contains no ALE or thermal code.
   */
  struct Formulation
  {
    /** Prescribed material motion W (otherwise W = 0: total Lagrangian). */
    bool ale = false;
    enum class Variant
    {
      complete,   ///< F_Psi by (47c) and J_Psi by (47d)
      without_J,  ///< J_Psi = det F_Psi
      without_F_J ///< F_Psi = I and J_Psi = 1 while the particles move
    } variant = Variant::complete;
    /** Entropy, temperature and heat conduction (Mie-Gruneisen). */
    bool thermal = false;
    /** Hencky von Mises plasticity: C_p^{-1} and eps_p per particle. */
    bool plastic = false;
  };

  /**
   * Godunov SPH for the first-order system (13) on the fixed referential
   * configuration: the ALE system (47a)-(47e) with a prescribed material
   * motion, and its total Lagrangian form (W = 0, the paper's TLF).
   *
   * Unknowns per particle: p_chi, F_Phi (= F when W = 0), and with ALE
   * F_Psi, J_Psi, with thermal effects the entropy eta_chi; geometries Phi
   * (spatial position of the node) and, with ALE, Psi (its material
   * position). SSP-RK3 (69) with the CFL condition (70); strong boundary
   * conditions on v (and v_hat = v + F W, temperature); optional angular
   * momentum projection (75)-(78) (total Lagrangian only).
   *
   * Node vector (ghosted, node-major), offsets: v 0, P_chi 3, Phi 12; ALE:
   * v_hat 15, W 18, g = H_Psi^T W 21; thermal: theta, eta_X after those.
   * Gradient vector (ghosted): grad v (9); thermal: Q_chi (3).
   */
  class Solver
  {
  public:
    Solver(const RunParameters &parameters, MPI_Comm comm, std::ostream &log);

    /** Build the scene, the pair graph and the initial state. */
    void
    setup();

    /**
     * Run to the end time: progress on the log, VTU output, monitors.csv.
     * Writes into the output directory, which it creates.
     */
    void
    run();

    /** One SSP-RK3 step; returns the time step used. */
    double
    step();

    /** Global monitors of the current state. */
    Monitors
    compute_monitors() const;

    /** Write a VTU/PVTU of the current state and update the .pvd record. */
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
    /** Rate of numerical dissipation (64) of the last step (global) [W]. */
    double
    last_dissipation_rate() const
    {
      return dissipation_rate;
    }
    /** Energy removed by the upwinding since t = 0 (global) [J]. */
    double
    accumulated_dissipation() const
    {
      return dissipation_accumulated;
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
      return nv.begin() + stride * a + 12;
    }
    /** Physical velocity v of owned node a. */
    const double *
    velocity(const unsigned int a) const
    {
      return nv.begin() + stride * a;
    }
    /** Physical deformation gradient F = F_Phi F_Psi^{-1} of owned node a. */
    const double *
    deformation_gradient(const unsigned int a) const
    {
      return &F[9 * a];
    }
    /** F_Psi and J_Psi of owned node a (ALE only). */
    const double *
    material_deformation_gradient(const unsigned int a) const
    {
      return &F_psi[9 * a];
    }
    double
    material_jacobian(const unsigned int a) const
    {
      return J_psi[a];
    }
    /** Material position Psi of owned node a (ALE only). */
    const double *
    material_position(const unsigned int a) const
    {
      return &psi[3 * a];
    }
    /** Temperature of owned node a (thermal only). */
    double
    temperature(const unsigned int a) const
    {
      return nv.begin()[stride * a + theta_offset];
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
    template <bool ALE, bool THERMAL>
    void
    evaluate_rhs(const unsigned int stage);
    template <bool ALE, bool THERMAL>
    void
    rk_update(const unsigned int stage, const double dt);
    template <bool ALE, bool THERMAL>
    void
    update_derived();
    void
    dispatch_rhs(const unsigned int stage);
    void
    dispatch_update(const unsigned int stage, const double dt);
    void
    dispatch_derived();

    void
    project_angular_momentum(const unsigned int stage, const double dt);
    void
    project_momenta(const double *L_target, const double *A_target);
    void
    apply_boundary_conditions(const double time);
    /** The strong velocity of node a at @p time (faces and Dirichlet
     * nodes, in the order apply_boundary_conditions imposes them); returns
     * false if some component is free. */
    bool
    prescribed_velocity(const unsigned int a,
                        const double       time,
                        double            *v) const;
    /** Power of the support reactions and body forces at the stage state
     * (total Lagrangian): sum over driven nodes of v . (m dv_D/dt - T - f)
     * plus sum over nodes of v . f; needs the forces of that stage. */
    double
    external_power() const;
    double
    compute_time_step();
    void
    check_state();
    void
    track_probes();
    void
    restore_base_state();

    RunParameters              prm;
    MPI_Comm                   comm;
    dealii::ConditionalOStream pout;
    dealii::TimerOutput        computing_timer;

    Scene            the_scene;
    PairGraph        pair_graph;
    Formulation      form;
    NeoHookean       material;
    MieGruneisen     thermal_material;
    HenckyPlasticity plastic_material;
    Stabilisation    stabilisation;
    /** Plastic state at t^n (and at the start of the step, for restores),
     * the state a stage's return mapping produced, its dissipation per unit
     * volume, and the stage's time since t^n (the return mapping's step). */
    std::vector<HenckyPlasticity::State> plastic_state, plastic_state0,
      plastic_trial;
    std::vector<double> plastic_step_dissipation;
    double              plastic_stage_dt                 = 0;
    double              plastic_dissipation_accumulated  = 0;
    double              plastic_dissipation_accumulated0 = 0;
    /** How the energy-growth check sees the body: closed (E <= E(0)),
     * work_tracked (E - W_ext <= E(0), W_ext the external work of the
     * prescribed velocities and body forces), or unchecked. */
    enum class EnergyAccounting
    {
      closed,
      work_tracked,
      unchecked
    } energy_accounting = EnergyAccounting::closed;
    /** Owned nodes whose velocity is fully prescribed (velocity faces,
     * Dirichlet nodes): their support reactions do work. */
    std::vector<unsigned int> driven_nodes;
    double                    stage_power[3]     = {0, 0, 0};
    double                    stage_body_power   = 0;
    double                    external_work      = 0;
    double                    external_work0     = 0;
    double                    max_external_work  = 0;
    double                    max_external_work0 = 0;
    double                    wave_speed         = 0;
    /** Smallest referential pair distance (fixed neighbours), for (70). */
    double h_min_referential = 0;
    /** The first time step, against which a collapse of (70) is judged. */
    double dt_first = 0;

    unsigned int stride       = 15;
    unsigned int gstride      = 9;
    unsigned int theta_offset = 0;
    unsigned int eta_offset   = 0;

    // state of owned particles
    std::vector<double> p, F_phi, F_psi, J_psi, eta, psi;   // conserved + Psi
    std::vector<double> p0, F0, F_psi0, J0, eta0, x0, psi0; // RK base state
    std::vector<double> v_n, v_1, v_2;                      // stage velocities
    std::vector<double> force, dJ, deta, grad_vw, grad_theta; // rates
    std::vector<double> F, J;      // physical F, det F
    std::vector<double> ale_modes; // tabulated spatial modes of W
    std::vector<char>   in_dirichlet_layer;
    /** 1 for the scene's dummy particles (left out of the monitors). */
    std::vector<char> is_dummy;

    dealii::LinearAlgebra::distributed::Vector<double> nv; // ghosted nodes
    dealii::LinearAlgebra::distributed::Vector<double> gv; // ghosted gradients

    double       t                           = 0;
    unsigned int step_number                 = 0;
    double       dt_last                     = 0;
    double       stage_dissipation[3]        = {0, 0, 0};
    double       dissipation_rate            = 0;
    double       dissipation_accumulated     = 0;
    double       dissipation_accumulated0    = 0;
    double       initial_energy              = 0;
    double       initial_linear_momentum[3]  = {0, 0, 0};
    double       initial_angular_momentum[3] = {0, 0, 0};

    // probes: owner rank holds local index, else -1
    std::vector<int>    probe_local;
    std::vector<double> probe_twist;
    std::vector<double> probe_last_angle;

    // output bookkeeping
    unsigned int                                output_number    = 0;
    double                                      last_output_time = -1;
    std::vector<std::pair<double, std::string>> pvd_records;
  };

  /** The name the foundation's tests and benchmarks use. */
  using TotalLagrangianSolver = Solver;
} // namespace alesph
