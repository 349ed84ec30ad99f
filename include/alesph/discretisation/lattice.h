#pragma once

#include <deal.II/base/point.h>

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

    enum class Shape
    {
      box,
      cylinder,
      quarter_cylinder
    } shape = Shape::box;
  };
} // namespace alesph
