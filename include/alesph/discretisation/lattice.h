#pragma once

#include <deal.II/base/point.h>

#include <array>
#include <cstdint>
#include <vector>

namespace alesph
{
  using dealii::Point;

  /**
   * A set of particles filling a body: referential positions, volumes that
   * sum to the body's volume (trapezoidal weights: particles on a face carry
   * half the volume, on an edge a quarter, at a corner an eighth) and a
   * bitmask of the boundary faces each particle lies on.
   *
   * Box faces: bit 0..5 = x-, x+, y-, y+, z-, z+ (deal.II's face numbering).
   * Cylinder faces (axis along z from z = 0): bit 0 lateral surface, 1 bottom
   * (z = 0), 2 top, 3 symmetry plane x = 0, 4 symmetry plane y = 0 (the last
   * two only for a quarter cylinder in x, y >= 0).
   */
  struct Lattice
  {
    std::vector<Point<3>>      position;
    std::vector<double>        volume;
    std::vector<std::uint32_t> faces;
    /** Largest nominal spacing: the smoothing length is h = (h/dx) * dx. */
    double dx = 0;
    /** Number of faces the geometry has (6 for a box, 3 or 5 for a cylinder).
     */
    unsigned int n_faces = 0;
    /** Area of each face of the geometry (referential) [m^2]. */
    std::vector<double> face_area;
    /**
     * Hexahedra on the lattice points (8 point indices each, in deal.II's
     * lexicographic vertex order, positively oriented): set by
     * cylinder_mesh() only, whose points are the vertices of a mesh (the FV
     * nodes), empty for the particle lattices. A box lattice is meshed by
     * build_fv_graph() from its points alone.
     */
    std::vector<std::array<unsigned int, 8>> cells;
    /** The cylinder's radius, height, rings and layers (cylinder lattices
     * only), from which cylinder_mesh() makes the FV nodes. */
    double       radius = 0, height = 0;
    unsigned int n_radial = 0, n_axial = 0;

    std::size_t
    size() const
    {
      return position.size();
    }

    /** Outward normal of face @p f at @p p. */
    dealii::Tensor<1, 3>
    normal(const unsigned int f, const Point<3> &p) const;

    /** Vertex lattice of n[0] x n[1] x n[2] points filling [lo, hi]. */
    static Lattice
    box(const Point<3> &lo, const Point<3> &hi, const unsigned int n[3]);

    /**
     * Cylinder of radius R and height H along z, standing on z = 0: rings of
     * radial spacing R / n_radial with about 2 pi k particles on ring k, and
     * n_axial layers. A quarter cylinder keeps x, y >= 0 and places
     * particles on both symmetry planes.
     */
    static Lattice
    cylinder(const double       R,
             const double       H,
             const unsigned int n_radial,
             const unsigned int n_axial,
             const bool         quarter);

    /**
     * The FV nodes of the cylinder of cylinder(R, H, n_radial, n_axial,
     * quarter): the vertices of a hexahedral mesh, extruded along z from a
     * disc (or quarter disc) mesh, with the cells in `cells`, the same face
     * bits as the particle lattice (set from the mesh boundary: the
     * lateral surface r = R, z = 0, z = H, x = 0, y = 0) and the same layers
     * z_k. The quarter disc is the "butterfly" of three blocks: a central
     * block over [0, R/2]^2 whose outer sides bulge towards the circle
     * (blend 0.3 of the arc r = R/2), n_c x n_c cells, and two outer blocks
     * of n_c x n_o cells from those sides to the arc r = R at equal
     * angles, n_c = (n_radial + 1) / 2, n_o = n_radial - n_c: n_radial
     * cells along the axes, as many rings as the particle lattice. The
     * quarter discs of the copper bar's M1-M3 (n_radial = 5, 7, 9) have
     * 30, 52, 80 nodes against the particle lattice's 30, 52, 81 per layer.
     * The full disc is the quarter turned by 0, 90, 180 and 270 degrees.
     * Volumes: each cell's volume lumped to its vertices
     * (1/8 each; the FV builder computes the median-dual volumes); face
     * areas: those of the discrete mesh. dx = max(R / n_radial, dz) as for
     * the particles. Throws InputError for n_radial < 2.
     */
    static Lattice
    cylinder_mesh(const double       R,
                  const double       H,
                  const unsigned int n_radial,
                  const unsigned int n_axial,
                  const bool         quarter);

    enum class Shape
    {
      box,
      cylinder,
      quarter_cylinder
    } shape = Shape::box;
  };
} // namespace alesph
