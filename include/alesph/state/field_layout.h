#pragma once

#include <string>
#include <vector>

namespace alesph
{
  /**
   * What a field is to the time step (doc/architecture.md, "State"):
   * - evolved: integrated by the Runge-Kutta scheme (part of the RK base
   *   state that a step saves and an unstable step restores);
   * - derived: recomputed from the evolved fields after every stage;
   * - history: carried from step to step at particles but not integrated
   *   (the plastic state), saved and restored with the base state;
   * - rate: a right-hand side, overwritten by every stage.
   */
  enum class FieldKind
  {
    evolved,
    derived,
    history,
    rate
  };

  /** Which block of the State a field lives in. */
  enum class FieldBlock
  {
    /** The ghosted node vector: what the pair loops read at neighbours. */
    nodes,
    /** The ghosted gradient vector (second ghost update of a stage). */
    gradients,
    /** Owned particles only. */
    owned,
    /** The ghosted material-motion vector of the solved ALE motion (41):
     * what the material force loop (50) reads at neighbours
     * (MaterialLayout). */
    material
  };

  /** One named field of a formulation's state. */
  struct FieldInfo
  {
    std::string  name;
    unsigned int n_components;
    FieldKind    kind;
    FieldBlock   block;
    /** Offset in its ghosted block (nodes or gradients), else 0. */
    unsigned int offset;
    /** ALE convects it (the plastic state, (74)). */
    bool convected;
    /** A checkpoint stores it (the evolved and history fields). */
    bool checkpointed;

    bool
    ghosted() const
    {
      return block != FieldBlock::owned;
    }
  };

  /**
   * Offsets in the ghosted node vector (node-major, NodeLayout::size doubles
   * per node) for a formulation, as compile-time constants for the pair
   * loops. Total Lagrangian: v, P, Phi. ALE adds v_hat = v + F W, W,
   * g = H_Psi^T W (the J_Psi flux of (47d)) and the upwinding's metric
   * (B, w, rho_chi); thermal adds theta and eta_X.
   * In the ALE form the flux slot holds P_chi = P H_Psi + p_X (x) g.
   */
  template <bool ALE, bool THERMAL>
  struct NodeLayout
  {
    static constexpr unsigned int velocity          = 0;
    static constexpr unsigned int flux              = 3;
    static constexpr unsigned int position          = 12;
    static constexpr unsigned int v_hat             = 15;
    static constexpr unsigned int material_velocity = 18;
    static constexpr unsigned int transport         = 21;
    /** ALE: the data of the upwinding's referential wave speeds (18),
     * (66) (pair_loops::referential_speeds()): the symmetric
     * B = F_Psi^-1 F_Psi^-T (6: xx, yy, zz, xy, xz, yz), w = F_Psi^-1 W (3)
     * and rho_chi = J_Psi rho_X (1). */
    static constexpr unsigned int upwind_metric = 24;
    static constexpr unsigned int temperature   = ALE ? 34 : 15;
    static constexpr unsigned int entropy       = temperature + 1;
    static constexpr unsigned int size = (ALE ? 34 : 15) + (THERMAL ? 2 : 0);
  };

  /** Offsets in the ghosted gradient vector: grad v (9, row-major) and,
   * thermal, the referential heat flux Q_chi (3). */
  template <bool THERMAL>
  struct GradientLayout
  {
    static constexpr unsigned int velocity_gradient = 0;
    static constexpr unsigned int heat_flux         = 9;
    static constexpr unsigned int size              = THERMAL ? 12 : 9;
  };

  /** Offsets in the ghosted material-motion vector of the solved ALE motion
   * (41): the non-spring stress P_hat_W of (45) (9, row-major), the spring
   * factor ln(lambda_Psi) / lambda_Psi of (50), rho_chi = J_Psi rho_X of
   * the upwinding (68) and the material point Psi (the pair stretch of the
   * spring, `Spring stretch = pair`). */
  struct MaterialLayout
  {
    static constexpr unsigned int stress   = 0;
    static constexpr unsigned int spring   = 9;
    static constexpr unsigned int density  = 10;
    static constexpr unsigned int position = 11;
    static constexpr unsigned int size     = 14;
  };

  /**
   * The fields of one formulation, by name, with their kind, block, offset
   * and flags: the run-time view of NodeLayout and GradientLayout plus the
   * owned-only fields. Only the fields the formulation needs exist ("model
   * no more than a scene needs"). Offsets come from here, never as
   * literals.
   */
  class FieldLayout
  {
  public:
    FieldLayout() = default;
    FieldLayout(const bool ale,
                const bool thermal,
                const bool plastic,
                const bool solved_motion     = false,
                const bool classical         = false,
                const bool shifting          = false,
                const bool updated_reference = false,
                const bool eulerian          = false);

    bool ale     = false;
    bool thermal = false;
    bool plastic = false;
    /** The material motion is solved by (41) (p_W evolved). */
    bool solved_motion = false;
    /** The classical displacement-based form (doc/ctlf.md): the node
     * vector of the total Lagrangian one, but F_Phi is not evolved (F is
     * derived from the positions) and there is no gradient block (no
     * upwinding, so no grad v). Never with ale or thermal. */
    bool classical = false;
    /** The velocity-shifting form (19) (doc/forms.md): ALE with
     * F_Psi = I, which is not carried (no F_psi field); J_Psi carries the
     * mass per referential volume of (19c) over rho_X. Always with ale. */
    bool shifting = false;
    /** The updated reference form (20) (doc/forms.md): ALE with W = 0,
     * F_Psi = F_bar_Psi a history field (not evolved) and J_Psi =
     * det F_bar_Psi derived (not evolved). Always with ale. */
    bool updated_reference = false;
    /** The Eulerian form (22) (doc/forms.md): ALE with the particles
     * fixed (chi = x): the positions and F_Phi = I are not evolved (F_Phi
     * is kept as the constant identity that the heat flux and the CFL
     * read); F_Psi = F^{-1} and J_Psi evolved. Always with ale. */
    bool eulerian = false;

    /** Doubles per node in the node, gradient and material vectors. */
    unsigned int node_size     = 0;
    unsigned int gradient_size = 0;
    unsigned int material_size = 0;

    /** Node-vector offsets (invalid_offset where the field does not
     * exist). */
    static constexpr unsigned int invalid_offset    = ~0u;
    unsigned int                  velocity          = 0;
    unsigned int                  flux              = 0;
    unsigned int                  position          = 0;
    unsigned int                  v_hat             = invalid_offset;
    unsigned int                  material_velocity = invalid_offset;
    unsigned int                  transport         = invalid_offset;
    unsigned int                  upwind_metric     = invalid_offset;
    unsigned int                  temperature       = invalid_offset;
    unsigned int                  entropy           = invalid_offset;
    /** Gradient-vector offsets. */
    unsigned int velocity_gradient = 0;
    unsigned int heat_flux         = invalid_offset;

    /** Every field of the formulation. */
    const std::vector<FieldInfo> &
    fields() const
    {
      return field_list;
    }
    /** The field called @p name (throws if the formulation has none). */
    const FieldInfo &
    field(const std::string &name) const;
    bool
    has_field(const std::string &name) const;

  private:
    std::vector<FieldInfo> field_list;
  };
} // namespace alesph
