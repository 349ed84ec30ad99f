#pragma once

#include <alesph/discretisation/consistent_pairs.h>
#include <alesph/discretisation/lattice.h>
#include <alesph/discretisation/pair_graph.h>

#include <vector>

namespace alesph
{
  /** Optional output of the FV builder, used by tests. */
  struct FvGraphDiagnostics
  {
    /**
     * The geometric dual-face area vector S_ab of each pair of the half list
     * (3 per pair, oriented from a to b): the interior part of the dual
     * cell's surface (on the box mesh equal to the stored C_ab).
     */
    std::vector<double> dual_face;
    /**
     * The geometric boundary area vector B_a of each owned node: the sum of
     * the outward area vectors of its boundary facets (zero in the
     * interior). The dual cell closes when sum_b S_ab + B_a = 0.
     */
    std::vector<double> dual_boundary_area;
    /** Number of mesh cells per direction (box), or {cells, 1, 1} (a
     * lattice with its own cells). */
    unsigned int cells[3] = {0, 0, 0};
    /** The correction to linear exactness (lattices with their own cells). */
    ConsistencyReport consistency;
    /** Volume of the mesh (sum of the cell volumes, global). */
    double mesh_volume = 0;
  };

  /**
   * Build the vertex-centred finite volume pair graph (the paper's
   * comparison method, its ref. [26]) of a box lattice or of a lattice
   * with its own hexahedra (Lattice::cylinder_mesh): nodes are the
   * vertices of a hexahedral mesh, Omega_a their median-dual volumes and the
   * pairs the mesh edges, in the same PairGraph the SPH builder fills, so
   * that every operator runs on it unchanged (DESIGN §1).
   *
   * <h3>Mesh and partition</h3>
   * A parallel::distributed::Triangulation<3> made by
   * GridGenerator::subdivided_hyper_rectangle (colorized: boundary ids 0..5
   * = x-, x+, y-, y+, z-, z+, the Lattice's face bits) with n_i - 1 cells
   * along direction i, so that its vertices are the lattice points (the
   * geometry is computed from the lattice's own positions, to which each
   * vertex is matched by index arithmetic; `sph` and `fv` of one prm have the
   * same nodes, bit for bit). p4est partitions the cells; a FE_Q(1)
   * DoFHandler numbers the vertices, so that the owned nodes of a rank are
   * the contiguous range of its locally owned vertex dofs (in cell order,
   * for memory locality) and the owner of a vertex is the one deal.II
   * assigns. A p::d::Triangulation rather than the SPH builder's particle
   * rule because the median dual of an owned vertex needs every cell
   * around it: one layer of ghost cells, which p4est provides, holds them
   * all (and with them every edge and boundary facet of an owned node).
   * Ghost nodes are the edge neighbours of owned nodes owned elsewhere,
   * numbered in the order of the scalar partitioner (sorted global
   * indices), as in the SPH builder; their volumes are sent by their
   * owners.
   *
   * <h3>Median dual</h3>
   * In each cell K and for each of its vertices a, the dual sub-cell is the
   * hexahedron spanned by a, the midpoints m of the three edges at a, the
   * centroids f of the three faces at a and the cell centroid c. For an
   * edge ab of K, the dual facet between the sub-cells of a and b is the
   * quadrilateral (m_ab, f_1, c, f_2), f_1, f_2 the centroids of the two
   * faces of K that contain the edge; it is split into the triangles
   * (m_ab, f_1, c) and (m_ab, c, f_2) and its area vector, oriented from a
   * to b, is the sum of theirs. S_ab is the sum over the cells around the
   * edge. Omega_a is the sum of the sub-cell volumes, each from the
   * divergence theorem over its (triangulated, closed) surface,
   * V = 1/3 sum_T x_T . A_T. On a boundary face F of the mesh, the boundary
   * facet of its vertex a is the quadrilateral (a, m_1, f_F, m_2) with m_1,
   * m_2 the midpoints of the two edges ab_1, ab_2 of F at a; its outward area
   * vector is A_q and B_a = sum_q A_q, so that sum_b S_ab + B_a = 0 (the
   * dual cell closes).
   *
   * <h3>Difference form and the boundary facets</h3>
   * The solver's gradient (47b) is Omega_a G_a = sum_b 1/2 (f_b - f_a)
   * C_ab. It is exact for every linear f iff
   *
   *   (E)  sum_b 1/2 (chi_b - chi_a) (x) C_ab = Omega_a I.
   *
   * The exact identity to compare with is the first moment of the closed
   * (triangulated) surface of the dual cell, Omega_a I = sum_facets
   * (xbar_f - chi_a) (x) A_f (xbar_f the facet's centroid, A_f its outward
   * area vector). Grouping the facets by dual face and by boundary facet,
   * C_ab = S_ab gives (E) up to the defect
   *
   *   D_a = sum_b (xbar_ab - m_ab) (x) S_ab + sum_q (xbar_q - chi_a) (x) A_q,
   *
   * xbar_ab the centroid of the dual face of ab, m_ab the edge midpoint.
   * On the box mesh (uniform spacing per direction) every dual cell is a
   * rectangular box [chi_a - l^-, chi_a + l^+] (l^- = 0 towards a boundary)
   * whose faces are the dual faces and the boundary facets; the normal
   * offset of a dual face is l^+_i = dx_i / 2 = (chi_b - chi_a)_i / 2, that
   * of a boundary facet 0, and the transverse offsets of two opposite faces
   * are equal while their areas are opposite: D_a = 0 at every node,
   * interior, face, edge line and corner. So on the box the plain median
   * dual, C_ab = S_ab = -C_ba for every pair, is exact for linear fields at
   * every node with no correction, and the pair vectors stay antisymmetric
   * (the force loop's symmetric branch; the pair forces sum to zero). The
   * boundary facets then enter as they should: the flux through them is the
   * traction (zero on a free face: the FV momentum balance with natural
   * faces is exactly the pair sum of 1/2 (P_a + P_b) S_ab), and
   * PairGraph::boundary_area = -sum_b S_ab equals their geometric sum B_a.
   *
   * Folding the boundary facets into the boundary edges (the value of f at
   * a facet's centroid written with the facet's two edges, C_ab += 2 w A_q)
   * would add sum_q (xbar_q - chi_a) (x) A_q to (E), which vanishes on a
   * face but not on an edge line of the box (there it is -dx dz^2 / 8
   * e_z (x) e_y - dx dy^2 / 8 e_y (x) e_z for the x-directed edge line at
   * y-, z-, an O(1) relative error of the gradient): the off-centre dual
   * faces of the boundary edges and the boundary facets' moments cancel
   * only together.
   *
   * <h3>Distorted hexahedra (the cylinder meshes)</h3>
   * A Lattice with `cells` (Lattice::cylinder_mesh) is meshed with exactly
   * those cells (GridTools::consistently_order_cells, create_triangulation;
   * vertex v is lattice point v; the boundary id of a boundary face is the
   * one face bit its four vertices share). There the dual faces are not
   * planar and not centred on the edge midpoints, and D_a != 0 at interior
   * nodes as well (an O(1) relative error of the gradient at the nodes
   * where three or five cells meet around the axis). The pair vectors are
   * then corrected, C_ab = S_ab + delta_ab, with
   *
   *   (A)  delta_ba = -delta_ab            (antisymmetric: the pair forces
   *                                          still cancel, momentum and the
   *                                          power balance are kept),
   *   (E)  sum_b 1/2 (chi_b - chi_a) (x) delta_ab = Omega_a I
   *          - sum_b 1/2 (chi_b - chi_a) (x) S_ab = D_a   at every node,
   *   (K)  sum_b delta_ab = 0 at every interior node (its dual cell stays
   *                                          closed: sum_b C_ab = 0),
   *
   * 12 conditions per interior node. The mesh edges alone cannot carry
   * them: a hexahedral mesh has about 3 edges per node, 9 unknowns against
   * 12 conditions. So the pairs are all vertex pairs of the cells (edges,
   * face and body diagonals: the stencil of the trilinear element, 13
   * pairs per interior node of a structured region, 39 unknowns), the
   * diagonals starting from S = 0, and delta is the smallest (least
   * squares) correction satisfying (A), (E), (K): make_pairs_consistent(),
   * delta_ab = 1/2 (Y_a + Y_b)^T (chi_b - chi_a) + z_a - z_b from the
   * multipliers (Y_a, z_a) solved by CG (z_a = 0 at boundary nodes),
   * twice (iterative refinement).
   *
   * Closure cannot be kept at the boundary nodes too, against the
   * geometric B_a: for every quadratic vector field z, Y_a = grad z(chi_a),
   * z_a = z(chi_a) gives A^T y = 0 (the mid-point rule is exact for it),
   * so with (K) at every node the conditions are solvable only if
   * sum_a Omega_a div z(chi_a) = sum_a z(chi_a) . B_a for all quadratic z
   * (the divergence theorem with nodal quadrature for quadratics; it needs,
   * among others, sum_a Omega_a chi_a = the body's first moment), which
   * distorted meshes do not satisfy: CG diverged. (For linear z it is
   * sum_a B_a = 0 and sum_a chi_a (x) B_a = V I, which the extruded
   * cylinder meshes satisfy: their lateral boundary faces are rectangles,
   * whose quarter facets carry the first moment exactly at the vertices,
   * and the vertex-rule errors of the two end faces, the same disc mesh,
   * cancel.) So B_a = -sum_b C_ab (PairGraph::boundary_area) changes at
   * the boundary nodes, by up to 30% of the largest |B_a| on the Taylor
   * bar's M1 mesh, while sum_a B_a = 0 and sum_a chi_a (x) B_a = V I still
   * hold (they follow from (A) and (E)). FvGraphDiagnostics keeps the
   * geometric S_ab and B_a.
   *
   * The pairs join adjacent layers only, so the z rows of alternate layers
   * are dependent (Y_a = (-1)^k e_z (x) w gives A^T y = 0) and the system
   * is consistent only to round-off: CG reaches a floor and diverges
   * beyond it, and make_pairs_consistent() returns its best iterate.
   * The volumes and the boundary facets are not changed; box lattices are
   * not corrected (D_a = 0 already: bit for bit the graph of before).
   *
   * Filled as the SPH builder fills them: chi (the lattice positions),
   * volume, faces (the Lattice's bitmask of each vertex), global_index,
   * lattice_id (= the lattice index of the vertex), the half list (row a:
   * owned neighbours b > a and every ghost neighbour, in increasing global
   * index), the partitioner, then PairGraph::finalise_pairs(). h and dx are
   * the lattice spacing (there is no kernel).
   *
   * Throws InputError("C - Discretisation/Method", "fv", ...) for a lattice
   * that is neither a box nor has cells of its own (the cylinder particle
   * lattices: make_scene() replaces them by Lattice::cylinder_mesh with fv).
   */
  PairGraph
  build_fv_graph(const Lattice      &lattice,
                 MPI_Comm            comm,
                 FvGraphDiagnostics *diagnostics = nullptr);
} // namespace alesph
