#pragma once

#include <alesph/discretisation/consistent_pairs.h>
#include <alesph/discretisation/kernel.h>
#include <alesph/discretisation/lattice.h>
#include <alesph/discretisation/pair_graph.h>

#include <string>
#include <vector>

namespace alesph
{
  /** What the SPH graph builder needs to know. */
  struct SphGraphParameters
  {
    Kernel::Type kernel    = Kernel::Type::wendland_c2;
    double       h_over_dx = 1.3;
    /**
     * mixed: Shepard kernel correction and gradient correction (Bonet &
     * Kulasegaram 2000), zero- and first-order complete; gradient: first
     * order correction of the plain kernel gradient only; none: plain kernel
     * gradient.
     */
    enum class Correction
    {
      mixed,
      gradient,
      none
    } correction = Correction::mixed;
    /**
     * Replace the kernel pseudo-area vectors by the closest antisymmetric
     * ones that keep linear exactness and close every interior particle
     * (make_pairs_consistent()).
     */
    bool boundary_consistent = false;
    /**
     * Keep C_ab, C_ba, n and ||C|| of every half-list pair (PairGraph::c_ab
     * and the others; what the ALE and thermal loops read). False: the
     * force loop's lists only, 84 B per half-list pair less, and no full
     * directed list, 28 B per directed pair less (a lean graph,
     * PairGraph::has_full_list(); the total Lagrangian isothermal time
     * loop, whose gradient then runs over the force loop's lists). With
     * boundary_consistent the full list is kept.
     */
    bool all_pair_vectors = true;
    /**
     * Multirate time stepping (ours, not in the paper; doc/multirate.md,
     * "The partition"): each lattice point's level l (its particle takes
     * 2^l steps per macro step), or empty: the cells along the Morton
     * curve are cut into pieces of equal particle count, as always. With
     * levels (and more than one rank), the partition is the one of
     * sph_partition_candidates() whose critical path, sum_l 2^l max_r
     * n_{l,r} (n_{l,r}: rank r's particles of level l; every rank runs
     * every level's stages, so each level waits for its busiest rank), is
     * the smallest; the first candidate, the equal-count cut, wins ties.
     */
    std::vector<unsigned char> partition_levels;
  };

  /**
   * The critical path sum_l 2^l max_r n_{l,r} of the partition that
   * build_sph_graph() makes on @p n_ranks ranks with @p levels as
   * SphGraphParameters::partition_levels, counted with @p levels (one per
   * lattice point); with @p equal_count, that of the equal-count partition
   * (no levels) instead. Every rank computes the same number, without
   * communication.
   */
  double
  sph_partition_cost(const Lattice                    &lattice,
                     const SphGraphParameters         &parameters,
                     const unsigned int                n_ranks,
                     const std::vector<unsigned char> &levels,
                     const bool                        equal_count = false);

  /** Optional output of the builder, used by tests. */
  struct SphGraphDiagnostics
  {
    /** Fill neighbours (8 B per directed pair; off for large runs). */
    bool collect_neighbours = true;
    /** Full neighbour list (lattice ids, sorted, self excluded) per owned node.
     */
    std::vector<std::vector<global_dof_index>> neighbours;
    /** Number of background cells per direction. */
    unsigned int background_cells[3] = {0, 0, 0};
    /** The pair-vector correction, when boundary_consistent. */
    ConsistencyReport consistency;
  };

  /**
   * Build the SPH pair graph of a lattice (DESIGN §1, paper (49)):
   *
   * 1. a structured background grid of cells at least one support radius
   *    wide covers the body; the cells, ordered along a Morton curve, are
   *    cut into one piece per rank of equal particle count (every rank
   *    holds the whole lattice and computes the same partition, without
   *    communication and without a triangulation);
   * 2. every rank bins the lattice points of its owned cells and of the
   *    ghost cells (the other ranks' cells in the 3x3x3 blocks around its
   *    own; counting sort by cell), numbers the owned ones in cell order
   *    (lexicographic, memory locality), contiguous per rank in rank
   *    order; the first global number of every cell follows from the
   *    counts, which every rank has;
   * 3. neighbours of a particle are searched in the 3x3x3 block of cells
   *    around its cell (owned and ghost), once, in the referential
   *    configuration, in increasing global number; the ghost nodes are
   *    the ghost-cell particles that are some owned particle's neighbour;
   * 4. the kernel and gradient corrections are evaluated at owned particles
   *    and sent to ghosts, and the pseudo-area vectors C_ab, C_ba of every
   *    pair are stored.
   */
  PairGraph
  build_sph_graph(const Lattice            &lattice,
                  const SphGraphParameters &parameters,
                  MPI_Comm                  comm,
                  SphGraphDiagnostics      *diagnostics = nullptr);
} // namespace alesph
