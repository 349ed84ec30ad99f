#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/base/partitioner.h>
#include <deal.II/base/types.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <alesph/discretisation/setup_profile.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace alesph
{
  using dealii::types::global_dof_index;

  /**
   * The geometry of a discretisation as a graph of node pairs with area
   * vectors: everything a pair loop needs, computed once in the referential
   * configuration chi and never changed (DESIGN §1). SPH builds it from a
   * corrected kernel; the vertex-centred FV path builds the same structure
   * from a median dual. The operators do not know which.
   *
   * Index space: nodes 0 .. n_owned-1 are owned by this rank, n_owned ..
   * n_owned+n_ghost-1 are ghosts in the order of the scalar partitioner.
   *
   * Pairs: CSR over owned rows a. Row a holds every neighbour b > a that is
   * owned, and every ghost neighbour. A pair loop therefore visits each
   * owned-owned pair once (writing a and b) and each owned-ghost pair on both
   * ranks (each writing only its owned node). For each pair k = (a, b) the
   * pseudo-area vectors of (49) are stored, C_ab = 2 Omega_a Omega_b
   * grad~W_b(chi_a) and C_ba = 2 Omega_a Omega_b grad~W_a(chi_b); from the
   * FV builder (build_fv_graph()), the median-dual face area vector of the
   * mesh edge ab, C_ab = S_ab = -C_ba.
   */
  namespace pair_geometry
  {
    /**
     * Unit normal @p n and norm of C = (C_ab - C_ba) / 2 of one pair (the
     * upwinding's (66)); the one place this is computed, so that every
     * builder path gives the same bits.
     */
    inline double
    symmetric_normal(const double *cab, const double *cba, double *n)
    {
      double c[3], norm2 = 0;
      for (unsigned int i = 0; i < 3; ++i)
        {
          c[i] = 0.5 * (cab[i] - cba[i]);
          norm2 += c[i] * c[i];
        }
      const double norm = std::sqrt(norm2);
      for (unsigned int i = 0; i < 3; ++i)
        n[i] = norm > 0 ? c[i] / norm : 0.;
      return norm;
    }

    /** Whether C_ba = -C_ab to 1e-12 relative to ||C|| = @p area. */
    inline bool
    is_symmetric(const double *cab, const double *cba, const double area)
    {
      double sum2 = 0;
      for (unsigned int i = 0; i < 3; ++i)
        {
          const double d = cab[i] + cba[i];
          sum2 += d * d;
        }
      return std::sqrt(sum2) <= 1e-12 * area;
    }
  } // namespace pair_geometry

  struct PairGraph
  {
    MPI_Comm     comm    = MPI_COMM_SELF;
    unsigned int n_owned = 0;
    unsigned int n_ghost = 0;

    unsigned int
    n_total() const
    {
      return n_owned + n_ghost;
    }
    std::size_t
    n_pairs() const
    {
      return col.size();
    }

    /** Referential positions, 3 per node (owned then ghost). */
    std::vector<double> chi;
    /** Referential volumes Omega_a. */
    std::vector<double> volume;
    /** Bitmask of the boundary faces a node lies on (see Lattice). */
    std::vector<std::uint32_t> faces;
    /** Global index of each local node (contiguous per rank). */
    std::vector<global_dof_index> global_index;
    /** Index of the node in the lattice that created it (for probes, tests). */
    std::vector<global_dof_index> lattice_id;

    std::vector<unsigned int> row_start;
    std::vector<unsigned int> col;
    /**
     * C_ab and C_ba, 3 per pair. Empty when the graph was built for the
     * force loop only (has_pair_vectors() false: the total Lagrangian,
     * isothermal time loop reads the symmetric and asymmetric lists,
     * never these, nor the full list).
     */
    std::vector<double> c_ab;
    std::vector<double> c_ba;
    /**
     * Unit normal n and norm ||C|| of the symmetric pair vector
     * C = (C_ab - C_ba) / 2 used by the upwinding (66), 3 + 1 per pair
     * (precomputed by finalise_pairs(); empty with c_ab).
     */
    std::vector<double> normal;
    std::vector<double> area;
    /**
     * The half list split for the force loop: pairs whose C_ba equals
     * -C_ab to 1e-12 relative (the interior, where the corrections of a and
     * b agree) need only n and ||C|| (sym_*, 36 B per pair instead of 84 B:
     * the force loop streams less than half the data); the others keep the
     * general form, listed by their index k in the half list (asym_pair)
     * and with their own copies of b, C_ab, C_ba, n and ||C|| (asym_*,
     * indexed like asym_pair), so that the force loop needs nothing of the
     * per-pair arrays above.
     */
    std::vector<unsigned int> sym_row_start, sym_col;
    std::vector<double>       sym_normal, sym_area;
    std::vector<unsigned int> asym_row_start, asym_pair, asym_col;
    std::vector<double>       asym_c_ab, asym_c_ba, asym_normal, asym_area;

    /**
     * Boundary area vector of each owned node, B_a = -1/2 sum_b (C_ab -
     * C_ba): the pair forces of a uniform stress P sum to -P B_a, so B_a is
     * the discrete boundary area (times normal) that a traction t = P N
     * acts on in the A_a t_B term of (47a). Zero away from the boundary.
     */
    std::vector<double> boundary_area;

    /**
     * The same pairs as a full directed list over owned rows (each owned
     * neighbour appears in both rows): row a holds every neighbour b with
     * C_ab. Gather-only loops (gradients) use it: no scattered writes.
     * Empty in a lean graph (has_full_list() false: the total Lagrangian
     * isothermal time loop, issue 12), whose gradient is summed over the
     * symmetric and asymmetric lists instead
     * (pair_loops::gradient_half_list(); 28 B per directed pair less).
     */
    std::vector<unsigned int> full_row_start;
    std::vector<unsigned int> full_col;
    std::vector<double>       full_c;

    /** Whether the full directed list is held (see full_col). */
    bool
    has_full_list() const
    {
      return full_row_start.size() == n_owned + 1;
    }

    /**
     * Fill normal, area, the symmetric/asymmetric split, the boundary
     * areas and the full directed list from the half list (col, c_ab,
     * c_ba). With @p keep_pair_vectors false, c_ab, c_ba, normal and area
     * are released afterwards (what a total Lagrangian isothermal time loop
     * does not read).
     */
    void
    finalise_pairs(const bool keep_pair_vectors = true);

    /** Whether c_ab, c_ba, normal and area are held for every pair. */
    bool
    has_pair_vectors() const
    {
      return c_ab.size() == 3 * col.size();
    }

    /** Release c_ab, c_ba, normal and area (their memory included). */
    void
    release_pair_vectors();

    /**
     * Bytes held by each array of the graph (capacities), by name, and by
     * the partitioners; the builder's set-up profile is not counted.
     */
    std::vector<std::pair<std::string, std::size_t>>
    memory_breakdown() const;

    /** Time and memory of the set-up phases of the builder that made it. */
    SetupProfile setup_profile;

    /**
     * A restricted graph (time/multirate.h, restrict_pairs()): the pair
     * loops visit only the owned rows in @p rows (ascending; the others are
     * empty, and their nodes need no sum of their own) and write only the
     * owned nodes in @p touched (ascending: the rows and their owned
     * neighbours). false: every owned row, as built.
     */
    bool                      row_subset = false;
    std::vector<unsigned int> rows, touched;

    /** Smoothing length and nominal spacing. */
    double           h        = 0;
    double           dx       = 0;
    global_dof_index n_global = 0;

    std::shared_ptr<const dealii::Utilities::MPI::Partitioner> partitioner;

    /**
     * Partitioner for a field of @p n_components doubles per node, laid out
     * node-major (value c of node a at a*n_components + c), ghosts included.
     */
    std::shared_ptr<const dealii::Utilities::MPI::Partitioner>
    partitioner_for(const unsigned int n_components) const;

    /**
     * A new partitioner like partitioner_for() that is not kept by the
     * graph (for set-up data such as the builder's corrections).
     */
    std::shared_ptr<const dealii::Utilities::MPI::Partitioner>
    make_partitioner(const unsigned int n_components) const;

    /** Ghosted vector of n_components per node. */
    void
    reinit_vector(dealii::LinearAlgebra::distributed::Vector<double> &v,
                  const unsigned int n_components) const;

  private:
    mutable std::map<unsigned int,
                     std::shared_ptr<const dealii::Utilities::MPI::Partitioner>>
      component_partitioners;
  };

  /**
   * Call @p f(a, b) once for every pair of the force loop's lists of
   * @p graph, the half list (a an owned row, b owned or ghost; an
   * owned-owned pair once, with a < b): for set-up passes over the pairs
   * that update both ends (b only when b < n_owned).
   */
  template <typename F>
  inline void
  for_each_half_pair(const PairGraph &graph, const F &f)
  {
    for (unsigned int a = 0; a < graph.n_owned; ++a)
      {
        for (unsigned int q = graph.sym_row_start[a];
             q < graph.sym_row_start[a + 1];
             ++q)
          f(a, graph.sym_col[q]);
        for (unsigned int q = graph.asym_row_start[a];
             q < graph.asym_row_start[a + 1];
             ++q)
          f(a, graph.asym_col[q]);
      }
  }

  /**
   * The referential distance |chi_b - chi_a| of each owned node a to its
   * nearest neighbour b over all of a's pairs (both ends of the half list;
   * infinity for a node without pairs): the length of the per-node step
   * of (70) in D - Time/Time stepping = multirate and in
   * D - Time/Step level statistics.
   */
  inline std::vector<double>
  nearest_neighbour_distances(const PairGraph &graph)
  {
    std::vector<double> h(graph.n_owned,
                          std::numeric_limits<double>::infinity());
    for_each_half_pair(graph, [&](const unsigned int a, const unsigned int b) {
      const double *xa = &graph.chi[3 * a];
      const double *xb = &graph.chi[3 * b];
      const double  d  = std::sqrt((xb[0] - xa[0]) * (xb[0] - xa[0]) +
                                 (xb[1] - xa[1]) * (xb[1] - xa[1]) +
                                 (xb[2] - xa[2]) * (xb[2] - xa[2]));
      h[a]             = std::min(h[a], d);
      if (b < graph.n_owned)
        h[b] = std::min(h[b], d);
    });
    return h;
  }
} // namespace alesph
