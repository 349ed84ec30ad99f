#pragma once

#include <alesph/discretisation/pair_graph.h>
#include <alesph/scenes/scene.h>

#include <vector>

namespace alesph
{
  /**
   * The strong (essential) conditions of Algorithm 1 step 9 at the nodes:
   * per boundary face a prescribed velocity, a roller (zero normal
   * velocity), a clamp, or a prescribed temperature; the scene's Dirichlet
   * layer (dummy particles) with exact data; and the tangential material
   * velocity W on the boundary. Prescribed data belong to material points
   * X (Psi_a with ALE, chi_a otherwise); face normals are the scene
   * geometry's.
   */
  class BoundaryConditions
  {
  public:
    /** Flag the Dirichlet layer and the dummy particles of @p scene on the
     * owned nodes of @p graph, and list the driven nodes. Both objects must
     * outlive this one. */
    void
    reinit(const Scene &scene, const PairGraph &graph);
    /** As reinit(), on a graph whose referential positions are not the
     * scene's lattice points (the updated reference form's reference
     * update, doc/forms.md): the scene's regions and the contact planes
     * are evaluated at the node's lattice point, by lattice id. */
    void
    reinit_updated(const Scene &scene, const PairGraph &graph);

    /**
     * The strong velocity of node @p a at material point @p X and @p time,
     * into @p v (faces and Dirichlet nodes, in the order they are imposed:
     * prescribed velocity, rollers, clamps); @p v holds the free value on
     * entry. Returns false if some component is free.
     */
    bool
    prescribed_velocity(const unsigned int a,
                        const double      *X,
                        const double       time,
                        double            *v) const;

    /** Strong temperature of node @p a at @p X and @p time into
     * @p theta (the last prescribing face, then the Dirichlet layer);
     * false if none. */
    bool
    prescribed_temperature(const unsigned int a,
                           const double      *X,
                           const double       time,
                           double            &theta) const;

    /** Remove the normal component of W on the faces node @p a lies on
     * (Algorithm 1 step 9: the nodes' material points stay on the material
     * boundary). */
    void
    make_tangential(const unsigned int a, double *W) const;

    /** Unilateral contact faces of node @p a at current position @p x:
     * the normal velocity into the plane is removed where the node is on
     * or beyond it, and a node beyond it is put back onto it. Returns
     * whether @p v changed. */
    bool
    apply_contact(const unsigned int a, double *x, double *v) const;

    /** Nodes on a boundary face or in the Dirichlet layer; every node in
     * plane strain (Scene::plane_strain_axis). */
    bool
    is_constrained(const unsigned int a) const
    {
      return plane_strain || graph->faces[a] != 0 || in_dirichlet_layer[a];
    }
    bool
    in_dirichlet(const unsigned int a) const
    {
      return in_dirichlet_layer[a];
    }
    /** The scene's dummy particles (left out of monitors). */
    bool
    is_dummy(const unsigned int a) const
    {
      return dummy[a];
    }
    const std::vector<char> &
    dummy_flags() const
    {
      return dummy;
    }
    /** Owned nodes whose velocity is fully prescribed (velocity faces,
     * Dirichlet nodes): their support reactions do work. */
    const std::vector<unsigned int> &
    driven_nodes() const
    {
      return driven;
    }

  private:
    const Scene              *scene = nullptr;
    const PairGraph          *graph = nullptr;
    std::vector<char>         in_dirichlet_layer;
    std::vector<char>         dummy;
    std::vector<unsigned int> driven;
    bool                      plane_strain = false;
    /** reinit_updated(): the scene's points by lattice id. */
    bool scene_points = false;
    /** The scene's lattice point of owned node @p a. */
    Point<3>
    scene_point(const unsigned int a) const;
  };
} // namespace alesph
