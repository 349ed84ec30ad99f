#include <deal.II/base/bounding_box.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/particles/particle_handler.h>

#include <alesph/base/tensor_ops.h>
#include <alesph/discretisation/consistent_pairs.h>
#include <alesph/discretisation/sph_graph_builder.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <unordered_map>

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

    // properties carried by each particle in the ParticleHandler
    enum Property : unsigned int
    {
      prop_volume = 0,
      prop_faces,
      prop_global,
      n_props
    };
  } // namespace

  PairGraph
  build_sph_graph(const Lattice            &lattice,
                  const SphGraphParameters &parameters,
                  MPI_Comm                  comm,
                  SphGraphDiagnostics      *diagnostics)
  {
    const double h = parameters.h_over_dx * lattice.dx;
    const Kernel kernel(parameters.kernel, h);
    const double support = kernel.support_radius();

    // Step 1: background grid, cells at least one support radius wide.
    BackgroundGrid grid;
    Point<3>       lo, hi;
    for (unsigned int c = 0; c < 3; ++c)
      {
        lo[c] = hi[c] = lattice.position.empty() ? 0. : lattice.position[0][c];
      }
    for (const auto &p : lattice.position)
      for (unsigned int c = 0; c < 3; ++c)
        {
          lo[c] = std::min(lo[c], p[c]);
          hi[c] = std::max(hi[c], p[c]);
        }
    const double              margin = 0.25 * lattice.dx;
    std::vector<unsigned int> reps(3);
    for (unsigned int c = 0; c < 3; ++c)
      {
        lo[c] -= margin;
        hi[c] += margin;
        reps[c]       = std::max(1u,
                           static_cast<unsigned int>(std::floor(
                             (hi[c] - lo[c]) / (support * 1.000001))));
        grid.n[c]     = reps[c];
        grid.width[c] = (hi[c] - lo[c]) / reps[c];
      }
    grid.lo = lo;

    parallel::distributed::Triangulation<3> tria(comm);
    GridGenerator::subdivided_hyper_rectangle(tria, reps, lo, hi);

    // particle count per background cell: the weight of the partition
    const std::size_t n_cells =
      static_cast<std::size_t>(reps[0]) * reps[1] * reps[2];
    std::vector<unsigned int> count(n_cells, 0u);
    for (const auto &p : lattice.position)
      ++count[grid.linear(grid.cell_of(p))];
    tria.signals.weight.connect(
      [&](const parallel::distributed::Triangulation<3>::cell_iterator &cell,
          const parallel::distributed::Triangulation<3>::CellStatus) {
        return 10u * count[grid.linear(grid.cell_of(cell->center()))];
      });
    tria.repartition();

    std::unordered_map<
      std::size_t,
      parallel::distributed::Triangulation<3>::active_cell_iterator>
      owned_cells;
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        owned_cells[grid.linear(grid.cell_of(cell->center()))] = cell;

    // Step 2: insert the particles of owned cells.
    MappingQ1<3>                  mapping;
    Particles::ParticleHandler<3> handler(tria, mapping, n_props);
    for (std::size_t i = 0; i < lattice.size(); ++i)
      {
        const Point<3> &p  = lattice.position[i];
        auto            it = owned_cells.find(grid.linear(grid.cell_of(p)));
        if (it == owned_cells.end())
          continue;
        const auto &cell = it->second;
        Point<3>    ref;
        for (unsigned int c = 0; c < 3; ++c)
          ref[c] = (p[c] - cell->vertex(0)[c]) / grid.width[c];
        const double props[n_props] = {lattice.volume[i],
                                       static_cast<double>(lattice.faces[i]),
                                       0.};
        handler.insert_particle(
          p, ref, i, cell, ArrayView<const double>(props, n_props));
      }
    handler.update_cached_numbers();

    PairGraph graph;
    graph.comm     = comm;
    graph.h        = h;
    graph.dx       = lattice.dx;
    graph.n_global = lattice.size();
    graph.n_owned  = handler.n_locally_owned_particles();

    // number owned particles in cell order (locality), contiguous per rank
    global_dof_index offset = 0;
    {
      const unsigned long long mine   = graph.n_owned;
      unsigned long long       prefix = 0;
      MPI_Exscan(&mine, &prefix, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
      if (Utilities::MPI::this_mpi_process(comm) > 0)
        offset = prefix;
    }
    std::unordered_map<global_dof_index, unsigned int>
      owned_local; // lattice id -> local
    {
      unsigned int local = 0;
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned())
          for (auto &particle : handler.particles_in_cell(cell))
            {
              particle.get_properties()[prop_global] =
                static_cast<double>(offset + local);
              owned_local[particle.get_id()] = local;
              graph.lattice_id.push_back(particle.get_id());
              graph.global_index.push_back(offset + local);
              for (unsigned int c = 0; c < 3; ++c)
                graph.chi.push_back(particle.get_location()[c]);
              graph.volume.push_back(particle.get_properties()[prop_volume]);
              graph.faces.push_back(static_cast<std::uint32_t>(
                particle.get_properties()[prop_faces]));
              ++local;
            }
      AssertThrow(local == graph.n_owned, ExcInternalError());
    }

    handler.exchange_ghost_particles();

    // Step 3: candidate neighbours from the vertex patch of each cell.
    const auto vertex_to_cells = GridTools::vertex_to_cell_map(tria);
    struct Candidate
    {
      global_dof_index global;
      global_dof_index lattice;
      Point<3>         chi;
      double           volume;
      std::uint32_t    faces;
    };
    std::vector<std::vector<Candidate>>   full(graph.n_owned);
    std::map<global_dof_index, Candidate> ghost_data;
    {
      unsigned int local = 0;
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            std::set<
              parallel::distributed::Triangulation<3>::active_cell_iterator>
              patch;
            for (unsigned int v = 0; v < cell->n_vertices(); ++v)
              for (const auto &n : vertex_to_cells[cell->vertex_index(v)])
                if (!n->is_artificial())
                  patch.insert(n);
            std::vector<Candidate> candidates;
            for (const auto &n : patch)
              for (const auto &particle : handler.particles_in_cell(n))
                {
                  Candidate c;
                  c.global = static_cast<global_dof_index>(
                    std::llround(particle.get_properties()[prop_global]));
                  c.lattice = particle.get_id();
                  c.chi     = particle.get_location();
                  c.volume  = particle.get_properties()[prop_volume];
                  c.faces   = static_cast<std::uint32_t>(
                    particle.get_properties()[prop_faces]);
                  candidates.push_back(c);
                }
            for (unsigned int k = 0; k < handler.n_particles_in_cell(cell);
                 ++k, ++local)
              {
                const Point<3> xa(graph.chi[3 * local],
                                  graph.chi[3 * local + 1],
                                  graph.chi[3 * local + 2]);
                for (const auto &c : candidates)
                  {
                    if (c.global == offset + local)
                      continue;
                    if (xa.distance(c.chi) < support)
                      {
                        full[local].push_back(c);
                        if (c.global < offset ||
                            c.global >= offset + graph.n_owned)
                          ghost_data[c.global] = c;
                      }
                  }
                std::sort(full[local].begin(),
                          full[local].end(),
                          [](const Candidate &x, const Candidate &y) {
                            return x.global < y.global;
                          });
              }
          }
    }

    // ghost numbering: the order of the scalar partitioner (sorted globals)
    IndexSet owned_set(graph.n_global), ghost_set(graph.n_global);
    if (graph.n_owned > 0)
      owned_set.add_range(offset, offset + graph.n_owned);
    for (const auto &g : ghost_data)
      ghost_set.add_index(g.first);
    owned_set.compress();
    ghost_set.compress();
    graph.partitioner =
      std::make_shared<const Utilities::MPI::Partitioner>(owned_set,
                                                          ghost_set,
                                                          comm);
    graph.n_ghost = ghost_data.size();
    for (const auto &g : ghost_data)
      {
        graph.global_index.push_back(g.first);
        graph.lattice_id.push_back(g.second.lattice);
        for (unsigned int c = 0; c < 3; ++c)
          graph.chi.push_back(g.second.chi[c]);
        graph.volume.push_back(g.second.volume);
        graph.faces.push_back(g.second.faces);
      }
    const auto to_local = [&](const global_dof_index g) -> unsigned int {
      if (g >= offset && g < offset + graph.n_owned)
        return static_cast<unsigned int>(g - offset);
      return graph.partitioner->global_to_local(g);
    };

    if (diagnostics)
      {
        diagnostics->neighbours.assign(graph.n_owned, {});
        for (unsigned int a = 0; a < graph.n_owned; ++a)
          {
            for (const auto &c : full[a])
              diagnostics->neighbours[a].push_back(c.lattice);
            std::sort(diagnostics->neighbours[a].begin(),
                      diagnostics->neighbours[a].end());
          }
        for (unsigned int c = 0; c < 3; ++c)
          diagnostics->background_cells[c] = grid.n[c];
      }

    // Step 4: corrections at owned particles. Per node: Shepard sum S,
    // G = sum_b Omega_b grad W_b, and L = M^{-T} with
    // M = sum_b Omega_b (chi_b - chi_a) (x) grad Wbar_b(chi_a).
    const unsigned int                         nc = 13;
    LinearAlgebra::distributed::Vector<double> corr;
    graph.reinit_vector(corr, nc);
    double *const cr = corr.begin();
    const bool    shepard =
      parameters.correction == SphGraphParameters::Correction::mixed;
    const bool gradient =
      parameters.correction != SphGraphParameters::Correction::none;
    for (unsigned int a = 0; a < graph.n_owned; ++a)
      {
        const double *xa   = &graph.chi[3 * a];
        double        S    = graph.volume[a] * kernel.value(0.);
        double        G[3] = {0, 0, 0};
        for (const auto &c : full[a])
          {
            double d[3], r2 = 0;
            for (unsigned int i = 0; i < 3; ++i)
              {
                d[i] = xa[i] - c.chi[i];
                r2 += d[i] * d[i];
              }
            const double r = std::sqrt(r2);
            S += c.volume * kernel.value(r);
            const double dw = kernel.derivative(r) / r;
            for (unsigned int i = 0; i < 3; ++i)
              G[i] += c.volume * dw * d[i];
          }
        if (!shepard)
          {
            S    = 1;
            G[0] = G[1] = G[2] = 0;
          }
        double M[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
        for (const auto &c : full[a])
          {
            double d[3], r2 = 0;
            for (unsigned int i = 0; i < 3; ++i)
              {
                d[i] = xa[i] - c.chi[i];
                r2 += d[i] * d[i];
              }
            const double r    = std::sqrt(r2);
            const double wbar = kernel.value(r) / S;
            const double dw   = kernel.derivative(r) / r;
            double       gbar[3];
            for (unsigned int i = 0; i < 3; ++i)
              gbar[i] = (dw * d[i] - wbar * G[i]) / S;
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = 0; j < 3; ++j)
                M[3 * i + j] += c.volume * (-d[i]) * gbar[j];
          }
        double L[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        if (gradient)
          {
            double       Minv[9];
            const double detM = tensor::invert(M, Minv);
            AssertThrow(std::abs(detM) > 1e-12,
                        ExcMessage("Singular gradient correction at particle " +
                                   std::to_string(graph.lattice_id[a]) +
                                   ": too few neighbours (increase h/dx)."));
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = 0; j < 3; ++j)
                L[3 * i + j] = Minv[3 * j + i];
          }
        double *out = cr + nc * a;
        out[0]      = S;
        for (unsigned int i = 0; i < 3; ++i)
          out[1 + i] = G[i];
        for (unsigned int i = 0; i < 9; ++i)
          out[4 + i] = L[i];
      }
    corr.update_ghost_values();

    // Step 5: the pairs (half list for owned-owned, all owned-ghost) with
    // C_ab = 2 Omega_a Omega_b L_a grad Wbar_b(chi_a) and
    // C_ba = 2 Omega_a Omega_b L_b grad Wbar_a(chi_b).
    graph.row_start.assign(graph.n_owned + 1, 0);
    for (unsigned int a = 0; a < graph.n_owned; ++a)
      {
        const double *xa = &graph.chi[3 * a];
        const double *ca = cr + nc * a;
        for (const auto &c : full[a])
          {
            const unsigned int b = to_local(c.global);
            if (b < graph.n_owned && b < a)
              continue;
            const double *cb = cr + nc * b;
            double        d[3], r2 = 0;
            for (unsigned int i = 0; i < 3; ++i)
              {
                d[i] = xa[i] - c.chi[i]; // chi_a - chi_b
                r2 += d[i] * d[i];
              }
            const double r   = std::sqrt(r2);
            const double w   = kernel.value(r);
            const double dw  = kernel.derivative(r) / r;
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
            graph.col.push_back(b);
            for (unsigned int i = 0; i < 3; ++i)
              {
                graph.c_ab.push_back(fac * cab[i]);
                graph.c_ba.push_back(fac * cba[i]);
              }
          }
        graph.row_start[a + 1] = graph.col.size();
      }
    graph.finalise_pairs();
    if (parameters.boundary_consistent)
      {
        const auto report = make_pairs_consistent(graph);
        if (diagnostics)
          diagnostics->consistency = report;
      }
    return graph;
  }
} // namespace alesph
