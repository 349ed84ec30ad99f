#pragma once

#include <deal.II/lac/la_parallel_vector.h>

#include <alesph/discretisation/pair_graph.h>
#include <alesph/physics/hencky_plasticity.h>
#include <alesph/state/field_layout.h>

#include <string>
#include <utility>
#include <vector>

namespace alesph
{
  /**
   * The state of one run on a PairGraph, laid out by a FieldLayout
   * (doc/architecture.md, "State"):
   * - two ghosted, node-major vectors over the graph's partitioner: `nodes`
   *   (what the pair loops read at neighbours: v, the flux P or P_chi, the
   *   position Phi, and per formulation v_hat, W, g, theta, eta_X) and
   *   `gradients` (grad v, and the heat flux Q);
   * - owned arrays, structure of arrays, n_owned x components: the evolved
   *   unknowns of (47) (p_chi, F_Phi, with ALE F_Psi, J_Psi and the
   *   material position Psi, thermal eta_chi), the derived F and J, the
   *   plastic history, and the stage rates.
   *
   * Arrays a formulation does not use stay empty. save_base() and
   * restore_base() keep the RK base state (evolved and history fields,
   * the position Phi included); serialize() and deserialize() write and
   * read the checkpointed fields of the owned particles.
   */
  class State
  {
  public:
    using Vector = dealii::LinearAlgebra::distributed::Vector<double>;

    State()              = default;
    State(const State &) = delete;
    State &
    operator=(const State &) = delete;

    /** Allocate the fields of @p layout on @p graph (all zero; F_Phi,
     * F_Psi, J_Psi, J are the identity). */
    void
    reinit(const PairGraph &graph, const FieldLayout &layout);

    const FieldLayout &
    layout() const
    {
      return field_layout;
    }
    unsigned int
    n_owned() const
    {
      return n_owned_nodes;
    }

    /** The node-vector entries of node @p a (owned or ghost). */
    double *
    node(const unsigned int a)
    {
      return nodes.begin() + field_layout.node_size * a;
    }
    const double *
    node(const unsigned int a) const
    {
      return nodes.begin() + field_layout.node_size * a;
    }

    // ghosted blocks
    Vector nodes;
    Vector gradients;
    /** Solved ALE motion: MaterialLayout per node (P_hat_W, the spring
     * factor, rho_chi). */
    Vector material;
    /** ALE with plasticity: a ghost copy of the plastic state at t^n
     * (C_p^{-1}, eps_p: 10 per node) for the gradients (72). */
    Vector plastic_ghosted;

    // evolved, owned (the RK unknowns besides the position Phi in `nodes`)
    std::vector<double> momentum;          ///< p_chi, 3 per node
    std::vector<double> F_phi;             ///< F_Phi, 9
    std::vector<double> F_psi;             ///< F_Psi, 9 (ALE but (19))
    std::vector<double> J_psi;             ///< J_Psi, 1 (ALE)
    std::vector<double> material_position; ///< Psi, 3 (ALE)
    std::vector<double> entropy;           ///< eta_chi, 1 (thermal)
    std::vector<double> material_momentum; ///< p_W, 3 (solved ALE motion)

    // derived, owned
    std::vector<double> F; ///< F = F_Phi F_Psi^{-1}, 9
    std::vector<double> J; ///< det F

    // history, owned (plastic): the state at t^n, the state a stage's
    // return mapping produced from it, and that stage's dissipation per
    // unit material volume
    std::vector<HenckyPlasticity::State> plastic;
    std::vector<HenckyPlasticity::State> plastic_trial;
    std::vector<double>                  plastic_step_dissipation;

    // rates, owned
    std::vector<double> force;                ///< T_a (+ body force), 3
    std::vector<double> rate_J_psi;           ///< (47d), 1 (ALE)
    std::vector<double> rate_entropy;         ///< (47e), 1 (thermal)
    std::vector<double> ale_gradients;        ///< grad v_hat, grad W: 18
    std::vector<double> temperature_gradient; ///< grad theta, 3 (thermal)
    std::vector<double> material_force;       ///< T_W (50), 3 (solved)
    /** grad_chi of C_p^{-1} and eps_p at t^n, (72): 10 x 3 (ALE plastic). */
    std::vector<double> plastic_gradient;

    /** F_Psi of owned node @p a (9, row-major): the identity where the
     * formulation does not carry it (the velocity-shifting form (19)). */
    const double *
    material_deformation(const unsigned int a) const
    {
      static constexpr double identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
      return F_psi.empty() ? identity : &F_psi[9 * a];
    }

    /** Copy the evolved and history fields into the base state U^n. */
    void
    save_base();
    /** Copy the base state back (an unstable step is undone). */
    void
    restore_base();
    /** The base state of an evolved owned field (for the RK update), or of
     * the position Phi ("position", 3 per owned node). */
    const std::vector<double> &
    base(const std::string &name) const;

    /** Append the checkpointed fields of the owned nodes to @p out, each
     * with its name and size; with @p derived also the owned part of the
     * node vector and F, J (a restart then needs no recomputation, and
     * continues bit for bit). */
    void
    serialize(std::vector<char> &out, const bool derived = false) const;
    /** Read what serialize() wrote (same layout, owned count and
     * @p derived); throws naming the field that does not match. Returns
     * the position after what was read. */
    std::size_t
    deserialize(const std::vector<char> &in,
                std::size_t              position = 0,
                const bool               derived  = false);

    /**
     * Bytes held (capacities) by the ghosted vectors, the owned fields and
     * the RK base state, by name (benchmarks/large_runs.cc).
     */
    std::vector<std::pair<std::string, std::size_t>>
    memory_breakdown() const;

  private:
    struct OwnedField
    {
      std::string          name;
      std::vector<double> *values;
      std::vector<double>  base;
    };
    FieldLayout                          field_layout;
    unsigned int                         n_owned_nodes = 0;
    std::vector<OwnedField>              owned_evolved;
    std::vector<double>                  position_base;
    std::vector<HenckyPlasticity::State> plastic_base;
  };
} // namespace alesph
