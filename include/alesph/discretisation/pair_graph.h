#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/base/partitioner.h>
#include <deal.II/base/types.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <cstdint>
#include <map>
#include <memory>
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
    /** C_ab and C_ba, 3 per pair. */
    std::vector<double> c_ab;
    std::vector<double> c_ba;
    /**
     * Unit normal n and norm ||C|| of the symmetric pair vector
     * C = (C_ab - C_ba) / 2 used by the upwinding (66), 3 + 1 per pair
     * (precomputed by finalise_pairs()).
     */
    std::vector<double> normal;
    std::vector<double> area;
    /**
     * The half list split for the force loop: pairs whose C_ba equals
     * -C_ab to 1e-12 relative (the interior, where the corrections of a and
     * b agree) need only n and ||C|| (sym_*, 36 B per pair instead of 84 B:
     * the force loop streams less than half the data); the others keep the
     * general form and are listed by their index k in the half list.
     */
    std::vector<unsigned int> sym_row_start, sym_col;
    std::vector<double>       sym_normal, sym_area;
    std::vector<unsigned int> asym_row_start, asym_pair;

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
     */
    std::vector<unsigned int> full_row_start;
    std::vector<unsigned int> full_col;
    std::vector<double>       full_c;

    /** Fill normal, area and the full directed list from the half list. */
    void
    finalise_pairs();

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

    /** Ghosted vector of n_components per node. */
    void
    reinit_vector(dealii::LinearAlgebra::distributed::Vector<double> &v,
                  const unsigned int n_components) const;

  private:
    mutable std::map<unsigned int,
                     std::shared_ptr<const dealii::Utilities::MPI::Partitioner>>
      component_partitioners;
  };
} // namespace alesph
