#pragma once

#include <deal.II/base/function.h>
#include <deal.II/base/tensor.h>

#include <alesph/discretisation/lattice.h>
#include <alesph/io/parameters.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <mpi.h>

namespace alesph
{
  /** Strong (essential) condition on the particles of one boundary face. */
  struct FaceCondition
  {
    /** The parameter path of the face's condition ("E - Box/Face y+/
     * Condition"), for messages; empty for a scene's own faces. */
    std::string name;
    enum class Type
    {
      free,
      clamped,
      roller,
      velocity,
      /** Frictionless unilateral contact with the rigid plane where the
       * face starts: its nodes may leave the plane, and their normal
       * velocity is removed only while they are on or beyond it and move
       * into it (the bilateral roller removes it always). */
      contact
    } type = Type::free;
    /** For Type::velocity: v(chi, t), three components. */
    std::shared_ptr<dealii::Function<3>> velocity;
    /** For Type::velocity: the part of the face it acts on, a predicate on
     * the material point X of a node (Psi_a with ALE, chi_a otherwise);
     * empty: the whole face. The rest of the face is free. */
    std::function<bool(const dealii::Point<3> &)> region;
    /** If set, the boundary traction t_B(X, t) of (47a) [Pa] per unit
     * referential area on this face (three components; weak: the force
     * A_a t_B on each of its nodes, A_a the part of the node's discrete
     * boundary area PairGraph::boundary_area along the face's normal). */
    std::shared_ptr<dealii::Function<3>> traction;
    /** If set (thermal scenes), the outward boundary heat flux Q_B(X, t) of
     * (47e) [W/m^2] on this face (one component; weak). */
    std::shared_ptr<dealii::Function<3>> heat_flux;
    /** Thermal scenes: prescribe the temperature strongly on this face. */
    bool   prescribed_temperature = false;
    double temperature            = 293.15;
    /** If set, the prescribed temperature theta(X, t) (else the constant). */
    std::function<double(const dealii::Point<3> &, double)>
      temperature_function;
  };

  /** A point followed in monitors.csv: displacement and accumulated twist. */
  struct Probe
  {
    std::string      name;
    dealii::Point<3> point;
    /** Twist is the rotation of (x - axis_point) about axis_direction. */
    dealii::Point<3>     axis_point;
    dealii::Tensor<1, 3> axis_direction;
    /** For a probe the user gave (A - Scene/Probes): that parameter's
     * item, for the message if the point lies outside the body; empty for
     * the scene's own probes. */
    std::string given_as;
  };

  /**
   * Geometry, initial and boundary conditions of one run (paper §11 or a
   * generic box or cylinder). The material and the discretisation come from
   * the parameters; a scene only says what the body is and how it is held.
   */
  struct Scene
  {
    std::string                name;
    Lattice                    lattice;
    std::vector<FaceCondition> faces;
    /** Initial velocity v0(X). */
    std::function<dealii::Tensor<1, 3>(const dealii::Point<3> &)>
                       initial_velocity;
    std::vector<Probe> probes;
    /**
     * Plane strain along this axis (0, 1, 2; -1: none): every node keeps
     * v_i = 0 and, with ALE, W_i = 0 along it, so the slice stays a slice.
     * The rollers on the slice's two faces hold only the nodes on them;
     * the interior nodes of a thin slice are otherwise free to move across
     * it, and under strong compression they do (coining at M2, 4 nodes
     * across: the two inner nodes of one line met at mid-thickness).
     */
    int plane_strain_axis = -1;

    /**
     * Prescribed material velocity W(chi, t) of the ALE formulations (set
     * for every scene; unused in the total Lagrangian form), and the
     * material displacement Psi(chi, t) - chi it integrates to, when known
     * in closed form (for tests and error norms).
     */
    std::function<dealii::Tensor<1, 3>(const dealii::Point<3> &, double)>
      ale_velocity;
    std::function<dealii::Tensor<1, 3>(const dealii::Point<3> &, double)>
      ale_displacement;
    /**
     * Optional separable form of the same W, W(chi, t) = sum_m c_m(t)
     * M_m(chi), which lets the solver tabulate the spatial modes once:
     * ale_space(chi, M) fills 3 * ale_n_modes values (mode-major),
     * ale_time(t, c) fills ale_n_modes coefficients.
     */
    unsigned int                                            ale_n_modes = 0;
    std::function<void(const dealii::Point<3> &, double *)> ale_space;
    std::function<void(double, double *)>                   ale_time;

    /** Optional initial state other than the undeformed one: F(X, 0),
     * temperature theta(X, 0) and spatial position phi(X, 0). */
    std::function<void(const dealii::Point<3> &, double *)> initial_deformation;
    std::function<double(const dealii::Point<3> &)>         initial_temperature;
    std::function<dealii::Point<3>(const dealii::Point<3> &)> initial_position;

    /** Optional sources (per unit material volume, at material point X):
     * body force f_X of (9a) and entropy source s_X of (9e). */
    std::function<void(const dealii::Point<3> &, double, double *)> body_force;
    std::function<double(const dealii::Point<3> &, double)> entropy_source;
    /**
     * Optional Dirichlet layer (dummy particles): nodes whose referential
     * position satisfies dirichlet_region take v and theta from
     * dirichlet_velocity / dirichlet_temperature (at their material point)
     * at every stage. Used where a layer of one kernel support must carry
     * exact data because the conservative pair forces (48) spread the
     * discrete boundary area over that layer (see doc/architecture.md).
     */
    std::function<bool(const dealii::Point<3> &)> dirichlet_region;
    std::function<void(const dealii::Point<3> &, double, double *)>
      dirichlet_velocity;
    std::function<double(const dealii::Point<3> &, double)>
      dirichlet_temperature;
    /**
     * Optional band of dummy particles outside the body (referential
     * position inside dummy_region): they carry the Dirichlet data
     * (dirichlet_velocity, dirichlet_deformation, dirichlet_temperature) at
     * every stage, so that the body's particles next to a Dirichlet face
     * have complete, interior-like neighbourhoods instead of one-sided ones.
     * They are left out of the energies, momenta, errors and probes (the
     * numerical dissipation includes the pairs they take part in) and are
     * written to the output with dummy = 1.
     */
    std::function<bool(const dealii::Point<3> &)> dummy_region;
    /** Optional exact F(X, t) on the same nodes (Dirichlet data for the
     * strain: F_Phi = F F_Psi there). */
    std::function<void(const dealii::Point<3> &, double, double *)>
      dirichlet_deformation;
    /**
     * Optional inverse of the exact motion (ours), X = phi^{-1}(x, t): the
     * material point at spatial point x at time t, for the verification
     * scenes whose motion is known in closed form. Only the Eulerian form
     * (22) reads it (doc/forms.md, "Inflow and outflow"): its particles
     * are fixed (chi = x) and the material flows through them, so it starts
     * from the exact state of the material at x (Psi = X(x, 0), v0(X),
     * F_Psi = F(X, 0)^{-1}, J_Psi = 1 / det F, theta(X, 0)) and, on the
     * Dirichlet layer, prescribes at every stage the full state of the
     * material that is at the node at t: Psi = X(x, t), F_Psi and J_Psi from
     * dirichlet_deformation, v and theta from dirichlet_velocity and
     * dirichlet_temperature. That layer is the inflow/outflow boundary:
     * the fluxes through the body's faces carry its state in.
     */
    std::function<dealii::Point<3>(const dealii::Point<3> &, double)>
      exact_material_point;

    /**
     * Exact solution, for verification scenes: v, P and theta at material
     * point X and time t. When set, monitors.csv reports the relative L2
     * errors of the three fields.
     */
    std::function<void(const dealii::Point<3> &X,
                       double                  t,
                       double                 *v,
                       double                 *P,
                       double                 &theta)>
      exact;
    /** Optional sub-region (referential) over which monitors.csv also
     * reports the errors (columns l2_region_error_*), e.g. away from the
     * faces. */
    std::function<bool(const dealii::Point<3> &)> error_region;

    /** True when some face carries clamped, roller or velocity conditions, or
     * Dirichlet nodes carry a prescribed velocity. */
    bool
    has_essential_conditions() const;
    /** True when some face or the Dirichlet nodes prescribe a velocity (work
     * enters the body). */
    bool
    has_prescribed_velocity() const;
  };

  class ParameterDeclarations;

  /**
   * What a scene's lattice will hold, known before it is built: for the
   * memory check (check_memory(), issue 24) of the scenes whose particle
   * counts are parameters. particles = 0: a fixed, small lattice.
   */
  struct SceneSize
  {
    double particles = 0;
    /** The largest lattice spacing [m] (h = h/dx times it). */
    double largest_spacing = 0;
    /** The body's volume [m^3]. */
    double volume = 0;
    /** The parameter that sets the count, and its value (for the message). */
    std::string parameter, value;
  };

  /**
   * One kind of scene, a plugin in the style of ASPECT's: it declares its
   * own parameters (bound to its members) and builds its Scene from them and
   * the run's material and discretisation. Each scene lives in one file of
   * source/scenes/ and registers itself there with ALESPH_REGISTER_SCENE, so
   * adding a scene touches no central list.
   */
  class SceneModel
  {
  public:
    virtual ~SceneModel() = default;

    /** Declare this scene's parameters (in its own subsection; entries
     * shared with other scenes are declared alike by each). */
    virtual void
    declare_parameters(ParameterDeclarations &declarations) = 0;

    /** The scene: lattice, faces, initial conditions, probes, ... (the
     * ALE motion and gravity are added by make_scene()). */
    virtual Scene
    create(const RunParameters &parameters) const = 0;

    /** Checks that involve more than one of this scene's entries
     * (InputError); single values are checked where they are declared. */
    virtual void
    check() const
    {
    }

    /** The lattice create() will build (before it is built), for the
     * scenes whose particle counts are parameters. */
    virtual SceneSize
    size(const RunParameters &) const
    {
      return {};
    }
  };

  /**
   * Refuse a scene that would not fit in memory before anything is
   * allocated (InputError naming the parameter that sets the particle
   * count): the estimate, measured on the box (doc/large_runs.md, within
   * about 30% from 1e5 to 5e6 particles): about 60 MB, plus 0.5 kB (SPH)
   * or 3.7 kB (FV) per particle, plus 60 B (the total Lagrangian elastic
   * form) or 220 B (ALE, heat or plasticity) per stored pair, the pairs counted
   * from the kernel's support (SPH) or the mesh edges (FV); each node's share
   * against its MemAvailable. Collective.
   */
  void
  check_memory(const RunParameters &prm, MPI_Comm comm);

  /** The registry of scenes: name -> factory. */
  namespace scene_registry
  {
    using Factory = std::function<std::unique_ptr<SceneModel>()>;

    /** Register a scene; @p description documents it in A - Scene/Scene.
     * Returns true (so that a static initialiser can call it). */
    bool
    add(const std::string &name,
        const std::string &description,
        const Factory     &factory);

    /** Every registered name, sorted. */
    std::vector<std::string>
    names();

    /** "name: description" of every scene, for the documentation. */
    std::string
    documentation();

    /** A new model of scene @p name (with its parameters' defaults once
     * declared). */
    std::unique_ptr<SceneModel>
    create(const std::string &name);
  } // namespace scene_registry

  /** Build the scene named in @p parameters, with the ALE motion of
   * I - ALE motion and the gravity of A - Scene/Gravity. */
  Scene
  make_scene(const RunParameters &parameters);
} // namespace alesph

/**
 * Register scene class @p classname under @p name (a string), documented by
 * @p description: one line in the scene's own .cc file, inside namespace
 * alesph, after the class.
 */
#define ALESPH_REGISTER_SCENE(classname, name, description)              \
  [[maybe_unused]] const bool classname##_registered =                   \
    ::alesph::scene_registry::add(                                       \
      name, description, []() -> std::unique_ptr<::alesph::SceneModel> { \
        return std::make_unique<classname>();                            \
      })
