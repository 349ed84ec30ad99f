#pragma once

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/timer.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <alesph/discretisation/pair_graph.h>
#include <alesph/io/parameters.h>
#include <alesph/operators/tl_pair_loops.h>
#include <alesph/physics/neo_hookean.h>
#include <alesph/scenes/scene.h>
#include <alesph/solver/monitors.h>

#include <ostream>
#include <string>
#include <vector>

namespace alesph
{
  /**
   * Total Lagrangian Godunov SPH (the paper's TLF: the ALE system (13) with
   * W = 0). Unknowns per particle: linear momentum p and deformation gradient
   * F, plus the spatial position x = phi; SSP-RK3 (69) in time with the CFL
   * condition (70); strong boundary conditions on v; optional angular
   * momentum projection (75)-(78).
   *
   * Storage: owned particles first, then ghosts (PairGraph). Fields read by
   * the pair loops live in ghosted deal.II vectors, node-major:
   * vpx = [v (3), P (9), x (3)] per node, grad_v (9) per node.
   */
  class TotalLagrangianSolver
  {
  public:
    TotalLagrangianSolver(const RunParameters &parameters,
                          MPI_Comm             comm,
                          std::ostream        &log);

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
    /** Smallest pair-wise dissipation rate in the last step (global). */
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
    /** Per owned particle spatial position, 3 doubles each. */
    const double *
    position(const unsigned int a) const
    {
      return vpx.begin() + stride * a + 12;
    }
    const double *
    velocity(const unsigned int a) const
    {
      return vpx.begin() + stride * a;
    }
    const double *
    deformation_gradient(const unsigned int a) const
    {
      return &F[9 * a];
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
    static constexpr unsigned int stride = 15;

    void
    evaluate_rhs(const unsigned int stage);
    void
    project_angular_momentum(const unsigned int stage, const double dt);
    void
    apply_boundary_conditions(const double time);
    void
    update_derived(const unsigned int stage);
    double
    compute_time_step();
    void
    check_state(const char *where);
    void
    track_probes();

    RunParameters              prm;
    MPI_Comm                   comm;
    dealii::ConditionalOStream pout;
    dealii::TimerOutput        computing_timer;

    Scene         the_scene;
    PairGraph     pair_graph;
    NeoHookean    material;
    Stabilisation stabilisation;
    bool          closed_system = true;

    // state of owned particles
    std::vector<double> p, F;          // 3, 9 per owned
    std::vector<double> p0, F0, x0;    // RK base state
    std::vector<double> v_n, v_1, v_2; // stage velocities for (75)
    std::vector<double> force;         // 3 per owned
    std::vector<double> J;             // per owned
    std::vector<std::vector<dealii::Tensor<1, 3>>> face_normals;

    dealii::LinearAlgebra::distributed::Vector<double> vpx;    // ghosted
    dealii::LinearAlgebra::distributed::Vector<double> grad_v; // ghosted

    double       t                       = 0;
    unsigned int step_number             = 0;
    double       dt_last                 = 0;
    double       stage_dissipation[3]    = {0, 0, 0};
    double       dissipation_rate        = 0;
    double       dissipation_accumulated = 0;
    double       initial_energy          = 0;

    // probes: owner rank holds local index, else -1
    std::vector<int>    probe_local;
    std::vector<double> probe_twist;
    std::vector<double> probe_last_angle;

    // output bookkeeping
    unsigned int                                output_number    = 0;
    double                                      last_output_time = -1;
    std::vector<std::pair<double, std::string>> pvd_records;
    std::string                                 failure;
  };
} // namespace alesph
