#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>

#include <alesph/base/exceptions.h>
#include <alesph/base/tensor_ops.h>
#include <alesph/discretisation/consistent_pairs.h>
#include <alesph/discretisation/huge_pages.h>
#include <alesph/discretisation/sph_graph_builder.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <utility>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    struct BackgroundGrid
    {
      Point<3>     lo;
      double       width[3];
      unsigned int n[3];

      std::array<unsigned int, 3>
      cell_of(const Point<3> &p) const
      {
        std::array<unsigned int, 3> ijk;
        for (unsigned int c = 0; c < 3; ++c)
          {
            const double s = (p[c] - lo[c]) / width[c];
            ijk[c]         = std::min<unsigned int>(
              n[c] - 1, static_cast<unsigned int>(std::max(0., std::floor(s))));
          }
        return ijk;
      }
      std::size_t
      linear(const std::array<unsigned int, 3> &ijk) const
      {
        return ijk[0] +
               std::size_t(n[0]) * (ijk[1] + std::size_t(n[1]) * ijk[2]);
      }
    };


    /** Step 1 of build_sph_graph(): the background grid, cells at least
     * one support radius wide, over the lattice. */
    BackgroundGrid
    background_grid(const Lattice            &lattice,
                    const SphGraphParameters &parameters)
    {
      const double   h = parameters.h_over_dx * lattice.dx;
      const Kernel   kernel(parameters.kernel, h);
      const double   support = kernel.support_radius();
      BackgroundGrid grid;
      Point<3>       lo, hi;
      for (unsigned int c = 0; c < 3; ++c)
        {
          lo[c] = hi[c] =
            lattice.position.empty() ? 0. : lattice.position[0][c];
        }
      for (const auto &p : lattice.position)
        for (unsigned int c = 0; c < 3; ++c)
          {
            lo[c] = std::min(lo[c], p[c]);
            hi[c] = std::max(hi[c], p[c]);
          }
      const double margin = 0.25 * lattice.dx;
      for (unsigned int c = 0; c < 3; ++c)
        {
          lo[c] -= margin;
          hi[c] += margin;
          grid.n[c]     = std::max(1u,
                               static_cast<unsigned int>(std::floor(
                                 (hi[c] - lo[c]) / (support * 1.000001))));
          grid.width[c] = (hi[c] - lo[c]) / grid.n[c];
        }
      grid.lo = lo;
      return grid;
    }

    /** The cells along a curve, cut into one contiguous piece per rank of
     * equal @p weight: a cell goes to the rank whose share [r W / R, (r +
     * 1) W / R) holds its middle. @p order 3: the Morton curve (bits of
     * the cell indices i, j, k interleaved), the equal-count partition's;
     * 0, 1, 2: slabs across axis x, y or z (the cells sorted by their
     * index along it first). */
    std::vector<unsigned int>
    cut_curve(const BackgroundGrid             &grid,
              const std::vector<std::uint64_t> &weight,
              const unsigned int                n_ranks,
              const unsigned int                order)
    {
      const std::size_t n_cells =
        static_cast<std::size_t>(grid.n[0]) * grid.n[1] * grid.n[2];
      std::vector<unsigned int> owner(n_cells, 0u);
      if (n_ranks <= 1)
        return owner;
      const auto spread = [](std::uint64_t x) { // bit b to bit 3 b
        x &= 0x1fffff;
        x = (x | x << 32) & 0x1f00000000ffffULL;
        x = (x | x << 16) & 0x1f0000ff0000ffULL;
        x = (x | x << 8) & 0x100f00f00f00f00fULL;
        x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
        x = (x | x << 2) & 0x1249249249249249ULL;
        return x;
      };
      AssertThrow(std::max({grid.n[0], grid.n[1], grid.n[2]}) < (1u << 21),
                  ExcMessage("More than 2^21 background cells per direction"));
      std::vector<std::pair<std::uint64_t, std::size_t>> curve(n_cells);
      for (std::size_t l = 0; l < n_cells; ++l)
        {
          const std::uint64_t ijk[3] = {l % grid.n[0],
                                        (l / grid.n[0]) % grid.n[1],
                                        l /
                                          (std::size_t(grid.n[0]) * grid.n[1])};
          if (order == 3)
            curve[l] = {spread(ijk[0]) | spread(ijk[1]) << 1 |
                          spread(ijk[2]) << 2,
                        l};
          else
            curve[l] = {ijk[order] << 42 | ijk[(order + 1) % 3] << 21 |
                          ijk[(order + 2) % 3],
                        l};
        }
      std::sort(curve.begin(), curve.end());
      std::uint64_t n_total = 0;
      for (const auto w : weight)
        n_total += w;
      std::uint64_t before = 0;
      for (const auto &c : curve)
        {
          const std::uint64_t n = weight[c.second];
          owner[c.second]       = static_cast<unsigned int>(
            std::min<std::uint64_t>(n_ranks - 1,
                                    (2 * before + n) * n_ranks /
                                      std::max<std::uint64_t>(2 * n_total, 1)));
          before += n;
        }
      return owner;
    }

    /** The partition of build_sph_graph() (owner of each cell), and its
     * critical path counted with @p count_levels (if not empty). */
    std::vector<unsigned int>
    partition_cells(const Lattice                    &lattice,
                    const BackgroundGrid             &grid,
                    const unsigned int                n_ranks,
                    const std::vector<unsigned char> &levels,
                    const std::vector<unsigned char> &count_levels,
                    double                           *cost)
    {
      const std::size_t n_cells =
        static_cast<std::size_t>(grid.n[0]) * grid.n[1] * grid.n[2];
      std::vector<std::uint64_t> count(n_cells, 0u);
      std::vector<std::size_t>   cell(lattice.size());
      for (std::size_t i = 0; i < lattice.size(); ++i)
        {
          cell[i] = grid.linear(grid.cell_of(lattice.position[i]));
          ++count[cell[i]];
        }
      // the critical path sum_l 2^l max_r n_{l,r} of @p owner, counted
      // with @p lv
      const auto critical_path = [&](const std::vector<unsigned int>  &owner,
                                     const std::vector<unsigned char> &lv) {
        unsigned int n_levels = 1;
        for (const unsigned char l : lv)
          n_levels = std::max(n_levels, l + 1u);
        std::vector<std::uint64_t> n(std::size_t(n_levels) * n_ranks, 0u);
        for (std::size_t i = 0; i < lattice.size(); ++i)
          ++n[std::size_t(lv[i]) * n_ranks + owner[cell[i]]];
        double c = 0.;
        for (unsigned int l = 0; l < n_levels; ++l)
          c += std::ldexp(
            double(*std::max_element(n.begin() + std::size_t(l) * n_ranks,
                                     n.begin() + std::size_t(l + 1) * n_ranks)),
            int(l));
        return c;
      };
      std::vector<unsigned int> best = cut_curve(grid, count, n_ranks, 3);
      if (!levels.empty() && n_ranks > 1)
        {
          AssertDimension(levels.size(), lattice.size());
          // the candidates: the Morton curve and the slabs across x, y
          // and z, each cut by particle count or by work (2^l per
          // particle). (The slabs: a Morton curve over a long body cuts it
          // across its length whatever the axes' order, and the levels
          // follow the length, the Taylor bar's; a slab along its axis
          // shares each level.)
          std::vector<std::uint64_t> work(n_cells, 0u);
          for (std::size_t i = 0; i < lattice.size(); ++i)
            work[cell[i]] += std::uint64_t(1) << levels[i];
          double best_cost = critical_path(best, levels);
          for (unsigned int k = 1; k < 8; ++k)
            {
              // (k = 0: the equal-count Morton cut, above)
              const auto owner =
                cut_curve(grid, k % 2 == 0 ? count : work, n_ranks, 3 - k / 2);
              const double c = critical_path(owner, levels);
              if (c < best_cost * (1. - 1e-12))
                {
                  best_cost = c;
                  best      = owner;
                }
            }
        }
      if (cost)
        *cost = count_levels.empty() ? 0. : critical_path(best, count_levels);
      return best;
    }
  } // namespace

  PairGraph
  build_sph_graph(const Lattice            &lattice,
                  const SphGraphParameters &parameters,
                  MPI_Comm                  comm,
                  SphGraphDiagnostics      *diagnostics)
  {
    SetupProfile profile;
    profile.start();
    const double h = parameters.h_over_dx * lattice.dx;
    const Kernel kernel(parameters.kernel, h);
    const double support = kernel.support_radius();

    // Step 1: background grid, cells at least one support radius wide.
    const BackgroundGrid grid    = background_grid(lattice, parameters);
    const unsigned int   reps[3] = {grid.n[0], grid.n[1], grid.n[2]};

    // Partition (no triangulation: the grid is structured and every rank
    // holds the whole lattice, so each rank computes the same partition
    // without communication). The cells along a Morton curve (bits of the
    // cell indices i, j, k interleaved) are cut into one contiguous piece
    // per rank of equal particle count: a cell goes to the rank whose
    // share [r N / R, (r + 1) N / R) holds its middle particle. Compact
    // pieces, so few ghosts (doc/large_runs.md). With multirate levels
    // (SphGraphParameters::partition_levels, ours) the candidate of
    // partition_cells() with the shortest critical path.
    const std::size_t n_cells =
      static_cast<std::size_t>(reps[0]) * reps[1] * reps[2];
    std::vector<unsigned int> count(n_cells, 0u);
    for (const auto &p : lattice.position)
      ++count[grid.linear(grid.cell_of(p))];
    const unsigned int        n_ranks = Utilities::MPI::n_mpi_processes(comm);
    const unsigned int        rank    = Utilities::MPI::this_mpi_process(comm);
    std::vector<unsigned int> owner   = partition_cells(
      lattice, grid, n_ranks, parameters.partition_levels, {}, nullptr);
    profile.phase("partitioning");

    // Step 2: bin the lattice points of the owned cells (in lexicographic
    // order of the cells, x fastest: the owned numbering) and of the ghost
    // cells (the cells of the 3x3x3 blocks around owned cells that other
    // ranks own). Slots 0 .. n_owned-1 are the owned particles, in their
    // local order.
    AssertThrow(lattice.size() < std::numeric_limits<unsigned int>::max(),
                ExcMessage("More than 2^32-1 lattice points"));
    constexpr unsigned int    invalid = numbers::invalid_unsigned_int;
    std::vector<unsigned int> local_cell(n_cells, invalid); // linear -> local
    std::vector<std::size_t>  cell_linear;                  // local -> linear
    for (std::size_t l = 0; l < n_cells; ++l)
      if (owner[l] == rank)
        {
          local_cell[l] = cell_linear.size();
          cell_linear.push_back(l);
        }
    const unsigned int n_owned_cells = cell_linear.size();
    const auto         for_block     = [&](const std::size_t l, auto &&f) {
      const unsigned int i0 = l % grid.n[0];
      const unsigned int j0 = (l / grid.n[0]) % grid.n[1];
      const unsigned int k0 = l / (std::size_t(grid.n[0]) * grid.n[1]);
      for (unsigned int k = (k0 > 0 ? k0 - 1 : 0);
           k <= std::min(k0 + 1, grid.n[2] - 1);
           ++k)
        for (unsigned int j = (j0 > 0 ? j0 - 1 : 0);
             j <= std::min(j0 + 1, grid.n[1] - 1);
             ++j)
          for (unsigned int i = (i0 > 0 ? i0 - 1 : 0);
               i <= std::min(i0 + 1, grid.n[0] - 1);
               ++i)
            f(grid.linear({{i, j, k}}));
    };
    for (unsigned int c = 0; c < n_owned_cells; ++c)
      for_block(cell_linear[c], [&](const std::size_t m) {
        if (local_cell[m] == invalid)
          {
            local_cell[m] = cell_linear.size();
            cell_linear.push_back(m);
          }
      });
    const unsigned int        n_local_cells = cell_linear.size();
    std::vector<unsigned int> cell_start(n_local_cells + 1, 0);
    for (unsigned int c = 0; c < n_local_cells; ++c)
      cell_start[c + 1] = cell_start[c] + count[cell_linear[c]];
    const unsigned int        n_slots = cell_start[n_local_cells];
    std::vector<unsigned int> slot_lattice;
    memory::reserve_huge(slot_lattice, n_slots);
    slot_lattice.resize(n_slots);
    {
      std::vector<unsigned int> fill(cell_start.begin(), cell_start.end() - 1);
      for (std::size_t i = 0; i < lattice.size(); ++i)
        {
          const unsigned int c =
            local_cell[grid.linear(grid.cell_of(lattice.position[i]))];
          if (c != invalid)
            slot_lattice[fill[c]++] = i;
        }
    }

    PairGraph graph;
    graph.comm     = comm;
    graph.h        = h;
    graph.dx       = lattice.dx;
    graph.n_global = lattice.size();
    graph.n_owned  = cell_start[n_owned_cells];

    // the owned particles are numbered in cell order (locality),
    // contiguous per rank, in rank order: the first global number of the
    // particles of a cell is its owner's offset plus the particles of the
    // owner's cells before it (every rank has the counts of all cells)
    std::vector<global_dof_index> next(n_ranks + 1, 0);
    for (std::size_t l = 0; l < n_cells; ++l)
      next[owner[l] + 1] += count[l];
    for (unsigned int r = 0; r < n_ranks; ++r)
      next[r + 1] += next[r];
    const global_dof_index        offset = next[rank];
    std::vector<global_dof_index> cell_global(n_local_cells, 0);
    for (std::size_t l = 0; l < n_cells; ++l)
      {
        if (local_cell[l] != invalid)
          cell_global[local_cell[l]] = next[owner[l]];
        next[owner[l]] += count[l];
      }
    AssertThrow(cell_global.empty() || n_owned_cells == 0 ||
                  cell_global[0] == offset,
                ExcInternalError());
    std::vector<unsigned int>().swap(count);
    std::vector<unsigned int>().swap(owner);
    profile.phase("binning");

    // the owned nodes (room for the ghosts: at most the ghost-cell slots)
    memory::reserve_huge(graph.chi, 3 * std::size_t(n_slots));
    memory::reserve_huge(graph.volume, n_slots);
    memory::reserve_huge(graph.faces, n_slots);
    memory::reserve_huge(graph.global_index, n_slots);
    memory::reserve_huge(graph.lattice_id, n_slots);
    graph.chi.resize(3 * graph.n_owned);
    graph.volume.resize(graph.n_owned);
    graph.faces.resize(graph.n_owned);
    graph.global_index.resize(graph.n_owned);
    graph.lattice_id.resize(graph.n_owned);
    for (unsigned int a = 0; a < graph.n_owned; ++a)
      {
        const unsigned int i  = slot_lattice[a];
        graph.lattice_id[a]   = i;
        graph.global_index[a] = offset + a;
        for (unsigned int c = 0; c < 3; ++c)
          graph.chi[3 * a + c] = lattice.position[i][c];
        graph.volume[a] = lattice.volume[i];
        graph.faces[a]  = lattice.faces[i];
      }

    // Step 3: neighbours, in increasing global number: the cells of the
    // 3x3x3 block sorted by their first global number (the particles of a
    // cell are numbered consecutively). slot_node: local node of a slot
    // (owned: itself; ghost cells: marked when some owned particle has it
    // as a neighbour, numbered below).
    std::vector<unsigned int> slot_node;
    memory::reserve_huge(slot_node, n_slots);
    slot_node.assign(n_slots, invalid);
    for (unsigned int a = 0; a < graph.n_owned; ++a)
      slot_node[a] = a;
    std::vector<unsigned int> nbr_start(graph.n_owned + 1, 0);
    std::vector<unsigned int> nbr; // slots, then local nodes
    {
      const double ratio = support / lattice.dx;
      memory::reserve_huge(nbr,
                           static_cast<std::size_t>(
                             graph.n_owned *
                             std::min(4.8 * ratio * ratio * ratio, 1000.)));
    }
    {
      // the slots' positions, contiguous in slot order (the candidates of
      // a cell are read in a row); a candidate is kept when its distance
      // is below the support, as before: the squared distance only rejects
      // the candidates that are surely outside (the test itself is
      // unchanged, so the neighbour lists are the same)
      std::vector<double> slot_x;
      memory::reserve_huge(slot_x, 3 * std::size_t(n_slots));
      slot_x.resize(3 * std::size_t(n_slots));
      for (unsigned int s = 0; s < n_slots; ++s)
        for (unsigned int c = 0; c < 3; ++c)
          slot_x[3 * std::size_t(s) + c] = lattice.position[slot_lattice[s]][c];
      const double reject2 = support * support * (1. + 1e-12);
      std::vector<std::pair<global_dof_index, unsigned int>> block;
      for (unsigned int c = 0; c < n_owned_cells; ++c)
        {
          block.clear();
          for_block(cell_linear[c], [&](const std::size_t m) {
            const unsigned int n = local_cell[m];
            AssertThrow(n != invalid,
                        ExcMessage("A cell next to an owned cell is "
                                   "neither owned nor ghost"));
            if (cell_start[n + 1] > cell_start[n])
              block.emplace_back(cell_global[n], n);
          });
          std::sort(block.begin(), block.end());
          for (unsigned int a = cell_start[c]; a < cell_start[c + 1]; ++a)
            {
              const Point<3> xa(graph.chi[3 * a],
                                graph.chi[3 * a + 1],
                                graph.chi[3 * a + 2]);
              for (const auto &cell : block)
                for (unsigned int s = cell_start[cell.second];
                     s < cell_start[cell.second + 1];
                     ++s)
                  {
                    const double *xs = &slot_x[3 * std::size_t(s)];
                    const double  d0 = xa[0] - xs[0], d1 = xa[1] - xs[1],
                                 d2 = xa[2] - xs[2];
                    if (d0 * d0 + d1 * d1 + d2 * d2 >= reject2 || s == a)
                      continue;
                    if (xa.distance(Point<3>(xs[0], xs[1], xs[2])) < support)
                      {
                        nbr.push_back(s);
                        if (s >= graph.n_owned)
                          slot_node[s] = 0; // a ghost node, numbered below
                      }
                  }
              nbr_start[a + 1] = nbr.size();
            }
        }
    }
    profile.phase("neighbour search");

    // ghost numbering: the order of the scalar partitioner (sorted globals)
    std::vector<std::pair<global_dof_index, unsigned int>> ghosts;
    for (unsigned int c = n_owned_cells; c < n_local_cells; ++c)
      for (unsigned int s = cell_start[c]; s < cell_start[c + 1]; ++s)
        if (slot_node[s] != invalid)
          ghosts.emplace_back(cell_global[c] + (s - cell_start[c]), s);
    std::sort(ghosts.begin(), ghosts.end());
    graph.n_ghost = ghosts.size();
    IndexSet owned_set(graph.n_global), ghost_set(graph.n_global);
    if (graph.n_owned > 0)
      owned_set.add_range(offset, offset + graph.n_owned);
    {
      std::vector<global_dof_index> g(ghosts.size());
      for (std::size_t q = 0; q < ghosts.size(); ++q)
        g[q] = ghosts[q].first;
      ghost_set.add_indices(g.begin(), g.end());
    }
    owned_set.compress();
    ghost_set.compress();
    graph.partitioner =
      std::make_shared<const Utilities::MPI::Partitioner>(owned_set,
                                                          ghost_set,
                                                          comm);
    const unsigned int n_total = graph.n_owned + graph.n_ghost;
    graph.chi.resize(3 * n_total);
    graph.volume.resize(n_total);
    graph.faces.resize(n_total);
    graph.global_index.resize(n_total);
    graph.lattice_id.resize(n_total);
    for (unsigned int q = 0; q < graph.n_ghost; ++q)
      {
        const unsigned int b  = graph.n_owned + q;
        const unsigned int s  = ghosts[q].second;
        const unsigned int i  = slot_lattice[s];
        slot_node[s]          = b;
        graph.global_index[b] = ghosts[q].first;
        graph.lattice_id[b]   = i;
        for (unsigned int c = 0; c < 3; ++c)
          graph.chi[3 * b + c] = lattice.position[i][c];
        graph.volume[b] = lattice.volume[i];
        graph.faces[b]  = lattice.faces[i];
      }
    std::vector<std::pair<global_dof_index, unsigned int>>().swap(ghosts);
    for (auto &b : nbr)
      b = slot_node[b];
    std::vector<unsigned int>().swap(slot_node);
    std::vector<unsigned int>().swap(slot_lattice);
    std::vector<unsigned int>().swap(local_cell);

    if (diagnostics && diagnostics->collect_neighbours)
      {
        diagnostics->neighbours.assign(graph.n_owned, {});
        for (unsigned int a = 0; a < graph.n_owned; ++a)
          {
            auto &list = diagnostics->neighbours[a];
            list.reserve(nbr_start[a + 1] - nbr_start[a]);
            for (unsigned int k = nbr_start[a]; k < nbr_start[a + 1]; ++k)
              list.push_back(graph.lattice_id[nbr[k]]);
            std::sort(list.begin(), list.end());
          }
      }
    if (diagnostics)
      for (unsigned int c = 0; c < 3; ++c)
        diagnostics->background_cells[c] = grid.n[c];
    profile.phase("ghost pattern");

    // Step 4: corrections at owned particles. Per node: Shepard sum S,
    // G = sum_b Omega_b grad W_b, and L = M^{-T} with
    // M = sum_b Omega_b (chi_b - chi_a) (x) grad Wbar_b(chi_a).
    const unsigned int                         nc = 13;
    LinearAlgebra::distributed::Vector<double> corr(graph.make_partitioner(nc));
    double *const                              cr = corr.begin();
    const bool                                 shepard =
      parameters.correction == SphGraphParameters::Correction::mixed;
    const bool gradient =
      parameters.correction != SphGraphParameters::Correction::none;
    // per neighbour of the node at hand: d = chi_a - chi_b, W, dW/dr / r
    // (computed once, read by both sums)
    struct NeighbourTerms
    {
      double d[3], w, dw;
    };
    std::vector<NeighbourTerms> terms;
    // the first particle whose correction matrix M is singular (too few
    // neighbours in the kernel's support)
    constexpr unsigned long no_particle =
      std::numeric_limits<unsigned long>::max();
    unsigned long singular_id = no_particle, singular_neighbours = 0;
    for (unsigned int a = 0; a < graph.n_owned; ++a)
      {
        const double *xa   = &graph.chi[3 * a];
        double        S    = graph.volume[a] * kernel.value(0.);
        double        G[3] = {0, 0, 0};
        terms.resize(nbr_start[a + 1] - nbr_start[a]);
        for (unsigned int k = nbr_start[a]; k < nbr_start[a + 1]; ++k)
          {
            NeighbourTerms &t  = terms[k - nbr_start[a]];
            const double   *xb = &graph.chi[3 * nbr[k]];
            double          r2 = 0;
            for (unsigned int i = 0; i < 3; ++i)
              {
                t.d[i] = xa[i] - xb[i];
                r2 += t.d[i] * t.d[i];
              }
            kernel.value_and_gradient_factor(std::sqrt(r2), t.w, t.dw);
            const double vb = graph.volume[nbr[k]];
            S += vb * t.w;
            for (unsigned int i = 0; i < 3; ++i)
              G[i] += vb * t.dw * t.d[i];
          }
        if (!shepard)
          {
            S    = 1;
            G[0] = G[1] = G[2] = 0;
          }
        double M[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
        for (unsigned int k = nbr_start[a]; k < nbr_start[a + 1]; ++k)
          {
            const NeighbourTerms &t    = terms[k - nbr_start[a]];
            const double         *d    = t.d;
            const double          wbar = t.w / S;
            const double          dw   = t.dw;
            double                gbar[3];
            for (unsigned int i = 0; i < 3; ++i)
              gbar[i] = (dw * d[i] - wbar * G[i]) / S;
            const double vb = graph.volume[nbr[k]];
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = 0; j < 3; ++j)
                M[3 * i + j] += vb * (-d[i]) * gbar[j];
          }
        double L[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        if (gradient)
          {
            double       Minv[9];
            const double detM = tensor::invert(M, Minv);
            if (std::abs(detM) > 1e-12)
              for (unsigned int i = 0; i < 3; ++i)
                for (unsigned int j = 0; j < 3; ++j)
                  L[3 * i + j] = Minv[3 * j + i];
            else if (singular_id == no_particle)
              {
                // refused below, on every rank at once
                singular_id         = graph.lattice_id[a];
                singular_neighbours = nbr_start[a + 1] - nbr_start[a];
              }
          }
        double *out = cr + nc * a;
        out[0]      = S;
        for (unsigned int i = 0; i < 3; ++i)
          out[1 + i] = G[i];
        for (unsigned int i = 0; i < 9; ++i)
          out[4 + i] = L[i];
      }
    // bad input, not a bug: h / dx too small for the lattice (collective,
    // so that every rank stops)
    const unsigned long first_singular = Utilities::MPI::min(singular_id, comm);
    if (first_singular != no_particle)
      {
        const unsigned long count = Utilities::MPI::max(
          singular_id == first_singular ? singular_neighbours : 0ul, comm);
        std::ostringstream value;
        value << parameters.h_over_dx;
        throw InputError("C - Discretisation/h over dx",
                         value.str(),
                         "a smoothing length whose support holds enough "
                         "neighbours for the gradient correction (particle " +
                           std::to_string(first_singular) + " has " +
                           std::to_string(count) +
                           ", and its correction matrix is singular; 1.3 is "
                           "the paper's value)");
      }
    corr.update_ghost_values();
    profile.phase("corrections");

    // Step 5: the pairs (half list for owned-owned, all owned-ghost) with
    // C_ab = 2 Omega_a Omega_b L_a grad Wbar_b(chi_a) and
    // C_ba = 2 Omega_a Omega_b L_b grad Wbar_a(chi_b).
    const auto pair_vectors = [&](const unsigned int a,
                                  const unsigned int b,
                                  double            *c_ab,
                                  double            *c_ba) {
      const double *xa = &graph.chi[3 * a];
      const double *xb = &graph.chi[3 * b];
      const double *ca = cr + nc * a;
      const double *cb = cr + nc * b;
      double        d[3], r2 = 0;
      for (unsigned int i = 0; i < 3; ++i)
        {
          d[i] = xa[i] - xb[i]; // chi_a - chi_b
          r2 += d[i] * d[i];
        }
      double w, dw;
      kernel.value_and_gradient_factor(std::sqrt(r2), w, dw);
      const double fac = 2. * graph.volume[a] * graph.volume[b];
      double       ga[3], gb[3]; // grad Wbar_b(chi_a), grad Wbar_a(chi_b)
      for (unsigned int i = 0; i < 3; ++i)
        {
          ga[i] = (dw * d[i] - (w / ca[0]) * ca[1 + i]) / ca[0];
          gb[i] = (-dw * d[i] - (w / cb[0]) * cb[1 + i]) / cb[0];
        }
      double cab[3], cba[3];
      tensor::vmult(ca + 4, ga, cab);
      tensor::vmult(cb + 4, gb, cba);
      for (unsigned int i = 0; i < 3; ++i)
        {
          c_ab[i] = fac * cab[i];
          c_ba[i] = fac * cba[i];
        }
    };
    const unsigned int n_owned = graph.n_owned;
    graph.row_start.assign(n_owned + 1, 0);
    for (unsigned int a = 0; a < n_owned; ++a)
      {
        unsigned int n_half = 0;
        for (unsigned int k = nbr_start[a]; k < nbr_start[a + 1]; ++k)
          n_half += !(nbr[k] < n_owned && nbr[k] < a);
        graph.row_start[a + 1] = graph.row_start[a] + n_half;
      }
    const std::size_t n_half = graph.row_start[n_owned];
    memory::reserve_huge(graph.col, n_half);
    graph.col.resize(n_half);
    const bool keep =
      parameters.all_pair_vectors || parameters.boundary_consistent;
    if (keep)
      {
        // every pair vector, then the lists from them (finalise_pairs())
        memory::reserve_huge(graph.c_ab, 3 * n_half);
        memory::reserve_huge(graph.c_ba, 3 * n_half);
        graph.c_ab.resize(3 * n_half);
        graph.c_ba.resize(3 * n_half);
        std::size_t q = 0;
        for (unsigned int a = 0; a < n_owned; ++a)
          for (unsigned int k = nbr_start[a]; k < nbr_start[a + 1]; ++k)
            {
              const unsigned int b = nbr[k];
              if (b < n_owned && b < a)
                continue;
              graph.col[q] = b;
              pair_vectors(a, b, &graph.c_ab[3 * q], &graph.c_ba[3 * q]);
              ++q;
            }
        std::vector<unsigned int>().swap(nbr);
        std::vector<unsigned int>().swap(nbr_start);
        corr.reinit(0);
        profile.phase("pair vectors");
        graph.finalise_pairs();
      }
    else
      {
        // the force loop's lists straight from the pair vectors, which are
        // not kept: the same values as finalise_pairs() gives; no full
        // directed list (the gradient runs over these lists,
        // pair_loops::gradient_half_list())
        graph.boundary_area.assign(3 * n_owned, 0.);
        graph.sym_row_start.assign(n_owned + 1, 0);
        graph.asym_row_start.assign(n_owned + 1, 0);
        // (room for all pairs; the part the asymmetric ones leave is never
        // touched, so it is not resident)
        memory::reserve_huge(graph.sym_col, n_half);
        memory::reserve_huge(graph.sym_normal, 3 * n_half);
        memory::reserve_huge(graph.sym_area, n_half);
        memory::reserve_huge(graph.asym_pair, n_half);
        memory::reserve_huge(graph.asym_col, n_half);
        memory::reserve_huge(graph.asym_c_ab, 3 * n_half);
        memory::reserve_huge(graph.asym_c_ba, 3 * n_half);
        memory::reserve_huge(graph.asym_normal, 3 * n_half);
        memory::reserve_huge(graph.asym_area, n_half);
        std::size_t q = 0;
        for (unsigned int a = 0; a < n_owned; ++a)
          {
            for (unsigned int k = nbr_start[a]; k < nbr_start[a + 1]; ++k)
              {
                const unsigned int b = nbr[k];
                if (b < n_owned && b < a)
                  continue;
                graph.col[q] = b;
                double cab[3], cba[3], n[3];
                pair_vectors(a, b, cab, cba);
                const double area =
                  pair_geometry::symmetric_normal(cab, cba, n);
                if (pair_geometry::is_symmetric(cab, cba, area))
                  {
                    graph.sym_col.push_back(b);
                    for (unsigned int i = 0; i < 3; ++i)
                      graph.sym_normal.push_back(n[i]);
                    graph.sym_area.push_back(area);
                  }
                else
                  {
                    graph.asym_pair.push_back(q);
                    graph.asym_col.push_back(b);
                    for (unsigned int i = 0; i < 3; ++i)
                      {
                        graph.asym_c_ab.push_back(cab[i]);
                        graph.asym_c_ba.push_back(cba[i]);
                        graph.asym_normal.push_back(n[i]);
                      }
                    graph.asym_area.push_back(area);
                  }
                for (unsigned int i = 0; i < 3; ++i)
                  {
                    const double d = 0.5 * (cab[i] - cba[i]);
                    graph.boundary_area[3 * a + i] -= d;
                    if (b < n_owned)
                      graph.boundary_area[3 * b + i] += d;
                  }
                ++q;
              }
            graph.sym_row_start[a + 1]  = graph.sym_col.size();
            graph.asym_row_start[a + 1] = graph.asym_pair.size();
          }
        std::vector<unsigned int>().swap(nbr);
        std::vector<unsigned int>().swap(nbr_start);
        corr.reinit(0);
        profile.phase("pair vectors");
      }
    if (parameters.boundary_consistent)
      {
        const auto report = make_pairs_consistent(graph);
        if (diagnostics)
          diagnostics->consistency = report;
      }
    if (!parameters.all_pair_vectors)
      graph.release_pair_vectors();
    profile.phase("pair lists");
    graph.setup_profile = std::move(profile);
    return graph;
  }

  double
  sph_partition_cost(const Lattice                    &lattice,
                     const SphGraphParameters         &parameters,
                     const unsigned int                n_ranks,
                     const std::vector<unsigned char> &levels,
                     const bool                        equal_count)
  {
    AssertDimension(levels.size(), lattice.size());
    double cost = 0.;
    partition_cells(lattice,
                    background_grid(lattice, parameters),
                    n_ranks,
                    equal_count ? std::vector<unsigned char>() : levels,
                    levels,
                    &cost);
    return cost;
  }
} // namespace alesph
