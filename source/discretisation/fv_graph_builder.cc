#include <deal.II/base/geometry_info.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria_description.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <alesph/base/exceptions.h>
#include <alesph/discretisation/consistent_pairs.h>
#include <alesph/discretisation/fv_graph_builder.h>

#include <algorithm>
#include <array>
#include <bitset>
#include <cmath>
#include <map>
#include <unordered_map>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    using Vec = std::array<double, 3>;

    Vec
    operator-(const Vec &a, const Vec &b)
    {
      return {{a[0] - b[0], a[1] - b[1], a[2] - b[2]}};
    }

    Vec
    mean(const Vec &a, const Vec &b)
    {
      return {{0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])}};
    }

    double
    dot(const Vec &a, const Vec &b)
    {
      return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    }

    /** Area vector 1/2 (q - p) x (r - p) of the triangle (p, q, r). */
    Vec
    triangle_area(const Vec &p, const Vec &q, const Vec &r)
    {
      const Vec u = q - p, v = r - p;
      return {{0.5 * (u[1] * v[2] - u[2] * v[1]),
               0.5 * (u[2] * v[0] - u[0] * v[2]),
               0.5 * (u[0] * v[1] - u[1] * v[0])}};
    }

    /**
     * The quadrilateral (p, q, r, s), split along p-r: its area vector and
     * its contribution 1/3 sum_T (xbar_T - o) . A_T to the volume of a
     * closed surface it belongs to, both for the orientation p, q, r, s.
     */
    struct Quad
    {
      Vec    area;
      double volume;
    };

    Quad
    quad(const Vec &p, const Vec &q, const Vec &r, const Vec &s, const Vec &o)
    {
      const Vec t1 = triangle_area(p, q, r), t2 = triangle_area(p, r, s);
      Vec       c1, c2;
      for (unsigned int i = 0; i < 3; ++i)
        {
          c1[i] = (p[i] + q[i] + r[i]) / 3. - o[i];
          c2[i] = (p[i] + r[i] + s[i]) / 3. - o[i];
        }
      return {{{t1[0] + t2[0], t1[1] + t2[1], t1[2] + t2[2]}},
              (dot(c1, t1) + dot(c2, t2)) / 3.};
    }

    /** The lattice points per direction of a box lattice (i fastest). */
    std::array<unsigned int, 3>
    box_points(const Lattice &lattice)
    {
      const auto       &x  = lattice.position;
      const std::size_t N  = x.size();
      unsigned int      n0 = 1, n1 = 1;
      while (n0 < N && x[n0][1] == x[0][1] && x[n0][2] == x[0][2])
        ++n0;
      while (std::size_t(n1) * n0 < N && x[n1 * n0][2] == x[0][2])
        ++n1;
      const unsigned int n2 = N / (std::size_t(n0) * n1);
      AssertThrow(std::size_t(n0) * n1 * n2 == N && n0 > 1 && n1 > 1 && n2 > 1,
                  ExcMessage("build_fv_graph: not a box vertex lattice"));
      return {{n0, n1, n2}};
    }
  } // namespace

  PairGraph
  build_fv_graph(const Lattice      &lattice,
                 MPI_Comm            comm,
                 FvGraphDiagnostics *diagnostics)
  {
    // a lattice with its own hexahedra (Lattice::cylinder_mesh), or a box
    // lattice meshed by index arithmetic
    const bool meshed = !lattice.cells.empty();
    if (!meshed && lattice.shape != Lattice::Shape::box)
      throw InputError("C - Discretisation/Method",
                       "fv",
                       "sph for a cylinder particle lattice (the FV builder "
                       "meshes box lattices and the vertex lattices of "
                       "Lattice::cylinder_mesh)");
    parallel::distributed::Triangulation<3> tria(comm);
    std::vector<unsigned int>               reps(3, 1);
    std::vector<global_dof_index>           lattice_of_vertex;
    std::vector<Vec>                        X;
    if (meshed)
      {
        // the lattice's cells; each face of the boundary lies on the one
        // geometric face its four vertices share (boundary id = its bit)
        std::vector<CellData<3>> cells(lattice.cells.size());
        for (unsigned int c = 0; c < cells.size(); ++c)
          cells[c].vertices.assign(lattice.cells[c].begin(),
                                   lattice.cells[c].end());
        GridTools::consistently_order_cells(cells);
        tria.create_triangulation(lattice.position, cells, SubCellData());
        reps[0] = cells.size();
        for (const auto &cell : tria.active_cell_iterators())
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              {
                std::uint32_t common = ~0u;
                for (unsigned int i = 0; i < cell->face(f)->n_vertices(); ++i)
                  common &= lattice.faces[cell->face(f)->vertex_index(i)];
                AssertThrow(std::bitset<32>(common).count() == 1,
                            ExcMessage("build_fv_graph: a boundary face of "
                                       "the mesh is not on exactly one face "
                                       "of the lattice"));
                cell->face(f)->set_boundary_id(
                  static_cast<types::boundary_id>(__builtin_ctz(common)));
              }
        const auto &vertices = tria.get_vertices();
        AssertThrow(vertices.size() == lattice.size(), ExcInternalError());
        lattice_of_vertex.resize(vertices.size());
        X.resize(vertices.size());
        for (unsigned int v = 0; v < vertices.size(); ++v)
          {
            AssertThrow(vertices[v] == lattice.position[v], ExcInternalError());
            lattice_of_vertex[v] = v;
            for (unsigned int c = 0; c < 3; ++c)
              X[v][c] = lattice.position[v][c];
          }
      }
    else
      {
        const std::array<unsigned int, 3> n  = box_points(lattice);
        const Point<3>                   &lo = lattice.position.front();
        const Point<3>                   &hi = lattice.position.back();
        double                            d[3];
        for (unsigned int c = 0; c < 3; ++c)
          {
            reps[c] = n[c] - 1;
            d[c]    = (hi[c] - lo[c]) / reps[c];
          }

        // the mesh: one hexahedron per lattice cell, boundary ids 0..5 =
        // the lattice's face bits; p4est partitions it, one ghost layer
        GridGenerator::subdivided_hyper_rectangle(tria, reps, lo, hi, true);

        // each vertex of the mesh is a lattice point: its index by
        // arithmetic, its position the lattice's own (bit for bit the SPH
        // nodes)
        const auto &vertices = tria.get_vertices();
        lattice_of_vertex.resize(vertices.size());
        X.resize(vertices.size());
        for (unsigned int v = 0; v < vertices.size(); ++v)
          {
            global_dof_index id = 0, stride = 1;
            for (unsigned int c = 0; c < 3; ++c)
              {
                const long i = std::lround((vertices[v][c] - lo[c]) / d[c]);
                AssertThrow(i >= 0 && i < long(n[c]), ExcInternalError());
                id += stride * i;
                stride *= n[c];
              }
            AssertThrow(vertices[v].distance(lattice.position[id]) <
                          1e-9 * lattice.dx,
                        ExcInternalError());
            lattice_of_vertex[v] = id;
            for (unsigned int c = 0; c < 3; ++c)
              X[v][c] = lattice.position[id][c];
          }
      }
    const FE_Q<3> fe(1);
    DoFHandler<3> dof_handler(tria);
    dof_handler.distribute_dofs(fe);

    const IndexSet &owned_dofs = dof_handler.locally_owned_dofs();
    AssertThrow(owned_dofs.is_contiguous(), ExcInternalError());
    PairGraph graph;
    graph.comm     = comm;
    graph.h        = lattice.dx;
    graph.dx       = lattice.dx;
    graph.n_global = dof_handler.n_dofs();
    graph.n_owned  = owned_dofs.n_elements();
    const global_dof_index offset =
      graph.n_owned > 0 ? owned_dofs.nth_index_in_set(0) : 0;
    const auto is_owned = [&](const global_dof_index g) {
      return g >= offset && g < offset + graph.n_owned;
    };
    AssertThrow(graph.n_global == lattice.size(), ExcInternalError());

    // Reference hexahedron: the two faces that contain each of its lines.
    constexpr unsigned int nv = GeometryInfo<3>::vertices_per_cell;
    constexpr unsigned int nf = GeometryInfo<3>::faces_per_cell;
    constexpr unsigned int nl = GeometryInfo<3>::lines_per_cell;
    constexpr unsigned int nq = GeometryInfo<3>::vertices_per_face;
    std::array<std::array<unsigned int, 2>, nl> line_faces;
    for (unsigned int l = 0; l < nl; ++l)
      {
        const unsigned int p = GeometryInfo<3>::line_to_cell_vertices(l, 0);
        const unsigned int q = GeometryInfo<3>::line_to_cell_vertices(l, 1);
        unsigned int       k = 0;
        for (unsigned int f = 0; f < nf; ++f)
          {
            unsigned int hits = 0;
            for (unsigned int i = 0; i < nq; ++i)
              {
                const unsigned int v =
                  GeometryInfo<3>::face_to_cell_vertices(f, i);
                hits += (v == p) + (v == q);
              }
            if (hits == 2)
              {
                AssertThrow(k < 2, ExcInternalError());
                line_faces[l][k++] = f;
              }
          }
        AssertThrow(k == 2, ExcInternalError());
      }

    // Median dual, cell by cell over owned and ghost cells (every cell
    // around an owned vertex is one of them), in the triangulation's cell
    // order, which does not depend on the partition: the sums of each edge
    // and node are made in the same order on any number of ranks.
    std::vector<double> volume(graph.n_owned, 0.);
    std::vector<double> boundary(3 * graph.n_owned, 0.);
    // S oriented from the lower to the higher global index, per edge
    std::unordered_map<std::uint64_t, Vec> edges;
    const auto key = [&](const global_dof_index a, const global_dof_index b) {
      return std::uint64_t(a) * graph.n_global + b;
    };
    std::unordered_map<global_dof_index, unsigned int> vertex_of_dof;
    double                                             mesh_volume = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        if (cell->is_artificial())
          continue;
        std::array<Vec, nv>              x;
        std::array<global_dof_index, nv> g;
        Vec                              c = {{0, 0, 0}};
        for (unsigned int v = 0; v < nv; ++v)
          {
            x[v]                = X[cell->vertex_index(v)];
            g[v]                = cell->vertex_dof_index(v, 0);
            vertex_of_dof[g[v]] = cell->vertex_index(v);
            for (unsigned int i = 0; i < 3; ++i)
              c[i] += x[v][i] / nv;
          }
        if (cell->is_locally_owned())
          mesh_volume += cell->measure();
        std::array<Vec, nf> fc;
        for (unsigned int f = 0; f < nf; ++f)
          {
            fc[f] = {{0, 0, 0}};
            for (unsigned int i = 0; i < nq; ++i)
              for (unsigned int j = 0; j < 3; ++j)
                fc[f][j] +=
                  x[GeometryInfo<3>::face_to_cell_vertices(f, i)][j] / nq;
          }

        // dual facets (m_pq, f_1, c, f_2), oriented from p to q
        for (unsigned int l = 0; l < nl; ++l)
          {
            const unsigned int p = GeometryInfo<3>::line_to_cell_vertices(l, 0);
            const unsigned int q = GeometryInfo<3>::line_to_cell_vertices(l, 1);
            const bool         op = is_owned(g[p]), oq = is_owned(g[q]);
            if (!op && !oq)
              continue;
            Quad s = quad(mean(x[p], x[q]),
                          fc[line_faces[l][0]],
                          c,
                          fc[line_faces[l][1]],
                          c);
            if (dot(s.area, x[q] - x[p]) < 0)
              {
                for (auto &a : s.area)
                  a = -a;
                s.volume = -s.volume;
              }
            if (op)
              volume[g[p] - offset] += s.volume;
            if (oq)
              volume[g[q] - offset] -= s.volume;
            const bool forward = g[p] < g[q];
            Vec &S = forward ? edges[key(g[p], g[q])] : edges[key(g[q], g[p])];
            for (unsigned int i = 0; i < 3; ++i)
              S[i] += forward ? s.area[i] : -s.area[i];
          }

        // on a mesh of its own (distorted hexahedra), every other vertex
        // pair of the cell is a pair too, with S = 0 before the correction
        // to linear exactness below
        if (meshed)
          for (unsigned int p = 0; p < nv; ++p)
            for (unsigned int q = p + 1; q < nv; ++q)
              if (is_owned(g[p]) || is_owned(g[q]))
                edges.try_emplace(g[p] < g[q] ? key(g[p], g[q]) :
                                                key(g[q], g[p]),
                                  Vec{{0., 0., 0.}});

        // the quarters (a, m_1, f, m_2) of the cell's faces, outward: the
        // rest of each sub-cell's surface, and on the boundary the boundary
        // facets
        for (unsigned int f = 0; f < nf; ++f)
          for (unsigned int i = 0; i < nq; ++i)
            {
              const unsigned int a =
                GeometryInfo<3>::face_to_cell_vertices(f, i);
              if (!is_owned(g[a]))
                continue;
              const unsigned int b1 =
                GeometryInfo<3>::face_to_cell_vertices(f, i ^ 1);
              const unsigned int b2 =
                GeometryInfo<3>::face_to_cell_vertices(f, i ^ 2);
              Quad s =
                quad(x[a], mean(x[a], x[b1]), fc[f], mean(x[a], x[b2]), c);
              if (dot(s.area, fc[f] - c) < 0)
                {
                  for (auto &v : s.area)
                    v = -v;
                  s.volume = -s.volume;
                }
              const unsigned int la = g[a] - offset;
              volume[la] += s.volume;
              if (cell->face(f)->at_boundary())
                {
                  AssertThrow(
                    lattice.faces[lattice_of_vertex[cell->vertex_index(a)]] &
                      (1u << cell->face(f)->boundary_id()),
                    ExcInternalError());
                  for (unsigned int j = 0; j < 3; ++j)
                    boundary[3 * la + j] += s.area[j];
                }
            }
      }

    // neighbours of each owned node, sorted by global index; the ghosts
    std::vector<std::vector<std::pair<global_dof_index, Vec>>> neighbours(
      graph.n_owned);
    std::map<global_dof_index, unsigned int> ghosts; // global -> vertex
    for (const auto &e : edges)
      {
        const global_dof_index ga = e.first / graph.n_global;
        const global_dof_index gb = e.first % graph.n_global;
        const Vec             &S  = e.second;
        if (is_owned(ga))
          neighbours[ga - offset].emplace_back(gb, S);
        else
          ghosts[ga] = vertex_of_dof.at(ga);
        if (is_owned(gb))
          neighbours[gb - offset].emplace_back(ga, Vec{{-S[0], -S[1], -S[2]}});
        else
          ghosts[gb] = vertex_of_dof.at(gb);
      }
    for (auto &row : neighbours)
      std::sort(row.begin(), row.end(), [](const auto &x, const auto &y) {
        return x.first < y.first;
      });

    IndexSet ghost_set(graph.n_global);
    for (const auto &gh : ghosts)
      ghost_set.add_index(gh.first);
    ghost_set.compress();
    graph.partitioner =
      std::make_shared<const Utilities::MPI::Partitioner>(owned_dofs,
                                                          ghost_set,
                                                          comm);
    graph.n_ghost = ghosts.size();

    // nodes: owned (in dof order), then ghosts (in partitioner order)
    const auto add_node = [&](const global_dof_index g, const unsigned int v) {
      const global_dof_index id = lattice_of_vertex[v];
      graph.global_index.push_back(g);
      graph.lattice_id.push_back(id);
      for (unsigned int c = 0; c < 3; ++c)
        graph.chi.push_back(X[v][c]);
      graph.faces.push_back(lattice.faces[id]);
    };
    for (unsigned int a = 0; a < graph.n_owned; ++a)
      add_node(offset + a, vertex_of_dof.at(offset + a));
    for (const auto &gh : ghosts)
      add_node(gh.first, gh.second);

    // the volumes of the ghosts from their owners
    {
      LinearAlgebra::distributed::Vector<double> vol(graph.partitioner);
      for (unsigned int a = 0; a < graph.n_owned; ++a)
        vol.local_element(a) = volume[a];
      vol.update_ghost_values();
      graph.volume.assign(vol.begin(),
                          vol.begin() + graph.n_owned + graph.n_ghost);
    }

    const auto to_local = [&](const global_dof_index g) -> unsigned int {
      if (is_owned(g))
        return static_cast<unsigned int>(g - offset);
      return graph.partitioner->global_to_local(g);
    };

    // the half list: row a holds owned b > a and every ghost neighbour,
    // C_ab = S_ab, C_ba = -S_ab
    graph.row_start.assign(graph.n_owned + 1, 0);
    for (unsigned int a = 0; a < graph.n_owned; ++a)
      {
        for (const auto &nb : neighbours[a])
          {
            const unsigned int b = to_local(nb.first);
            if (b < graph.n_owned && b < a)
              continue;
            graph.col.push_back(b);
            for (unsigned int i = 0; i < 3; ++i)
              {
                graph.c_ab.push_back(nb.second[i]);
                graph.c_ba.push_back(-nb.second[i]);
              }
          }
        graph.row_start[a + 1] = graph.col.size();
      }
    graph.finalise_pairs();
    std::vector<double> dual_face;
    if (diagnostics)
      dual_face = graph.c_ab;

    // distorted cells: the smallest antisymmetric correction that makes
    // the pair vectors linearly exact with every interior dual cell still
    // closed (header)
    ConsistencyReport consistency;
    if (meshed)
      {
        // once more from the corrected vectors (iterative refinement: the
        // first solve stops at its round-off floor)
        consistency                    = make_pairs_consistent(graph);
        const ConsistencyReport second = make_pairs_consistent(graph);
        consistency.iterations += second.iterations;
        consistency.final_residual = second.final_residual;
      }

    if (diagnostics)
      {
        diagnostics->dual_face          = std::move(dual_face);
        diagnostics->consistency        = consistency;
        diagnostics->dual_boundary_area = boundary;
        for (unsigned int c = 0; c < 3; ++c)
          diagnostics->cells[c] = reps[c];
        diagnostics->mesh_volume = Utilities::MPI::sum(mesh_volume, comm);
      }
    return graph;
  }
} // namespace alesph
