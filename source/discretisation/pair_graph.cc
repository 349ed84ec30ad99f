#include <alesph/discretisation/huge_pages.h>
#include <alesph/discretisation/pair_graph.h>

#include <cmath>

namespace alesph
{
  std::shared_ptr<const dealii::Utilities::MPI::Partitioner>
  PairGraph::partitioner_for(const unsigned int n_components) const
  {
    if (n_components == 1)
      return partitioner;
    auto it = component_partitioners.find(n_components);
    if (it != component_partitioners.end())
      return it->second;
    auto p                               = make_partitioner(n_components);
    component_partitioners[n_components] = p;
    return p;
  }

  std::shared_ptr<const dealii::Utilities::MPI::Partitioner>
  PairGraph::make_partitioner(const unsigned int n_components) const
  {
    const auto      &owned = partitioner->locally_owned_range();
    const auto      &ghost = partitioner->ghost_indices();
    dealii::IndexSet owned_c(n_global * n_components);
    dealii::IndexSet ghost_c(n_global * n_components);
    if (owned.n_elements() > 0)
      owned_c.add_range(owned.nth_index_in_set(0) * n_components,
                        (owned.nth_index_in_set(0) + owned.n_elements()) *
                          n_components);
    // ghost ranges in increasing order (IndexSet::add_range is cheapest
    // when appending), consecutive ghosts merged into one range
    for (auto r = ghost.begin_intervals(); r != ghost.end_intervals(); ++r)
      ghost_c.add_range(*r->begin() * n_components,
                        (r->last() + 1) * n_components);
    owned_c.compress();
    ghost_c.compress();
    return std::make_shared<const dealii::Utilities::MPI::Partitioner>(owned_c,
                                                                       ghost_c,
                                                                       comm);
  }

  void
  PairGraph::finalise_pairs(const bool keep_pair_vectors)
  {
    const std::size_t n = n_pairs();
    memory::reserve_huge(normal, 3 * n);
    memory::reserve_huge(area, n);
    normal.resize(3 * n);
    area.resize(n);
    for (std::size_t k = 0; k < n; ++k)
      area[k] = pair_geometry::symmetric_normal(&c_ab[3 * k],
                                                &c_ba[3 * k],
                                                &normal[3 * k]);

    // split for the force loop (counted first: exact allocations)
    std::vector<bool> symmetric(n);
    std::size_t       n_sym = 0;
    for (std::size_t k = 0; k < n; ++k)
      {
        symmetric[k] =
          pair_geometry::is_symmetric(&c_ab[3 * k], &c_ba[3 * k], area[k]);
        n_sym += symmetric[k];
      }
    const std::size_t n_asym = n - n_sym;
    sym_row_start.assign(n_owned + 1, 0);
    asym_row_start.assign(n_owned + 1, 0);
    sym_col.clear();
    sym_normal.clear();
    sym_area.clear();
    asym_pair.clear();
    asym_col.clear();
    asym_c_ab.clear();
    asym_c_ba.clear();
    asym_normal.clear();
    asym_area.clear();
    memory::reserve_huge(sym_col, n_sym);
    memory::reserve_huge(sym_normal, 3 * n_sym);
    memory::reserve_huge(sym_area, n_sym);
    asym_pair.reserve(n_asym);
    asym_col.reserve(n_asym);
    asym_c_ab.reserve(3 * n_asym);
    asym_c_ba.reserve(3 * n_asym);
    asym_normal.reserve(3 * n_asym);
    asym_area.reserve(n_asym);
    for (unsigned int a = 0; a < n_owned; ++a)
      {
        for (unsigned int k = row_start[a]; k < row_start[a + 1]; ++k)
          if (symmetric[k])
            {
              sym_col.push_back(col[k]);
              for (unsigned int i = 0; i < 3; ++i)
                sym_normal.push_back(normal[3 * k + i]);
              sym_area.push_back(area[k]);
            }
          else
            {
              asym_pair.push_back(k);
              asym_col.push_back(col[k]);
              for (unsigned int i = 0; i < 3; ++i)
                {
                  asym_c_ab.push_back(c_ab[3 * k + i]);
                  asym_c_ba.push_back(c_ba[3 * k + i]);
                  asym_normal.push_back(normal[3 * k + i]);
                }
              asym_area.push_back(area[k]);
            }
        sym_row_start[a + 1]  = sym_col.size();
        asym_row_start[a + 1] = asym_pair.size();
      }

    boundary_area.assign(3 * n_owned, 0.);
    for (unsigned int a = 0; a < n_owned; ++a)
      for (unsigned int k = row_start[a]; k < row_start[a + 1]; ++k)
        for (unsigned int i = 0; i < 3; ++i)
          {
            const double d = 0.5 * (c_ab[3 * k + i] - c_ba[3 * k + i]);
            boundary_area[3 * a + i] -= d;
            if (col[k] < n_owned)
              boundary_area[3 * col[k] + i] += d;
          }

    // full directed list, rows in owned order, columns in increasing order
    std::vector<unsigned int> count(n_owned + 1, 0);
    for (unsigned int a = 0; a < n_owned; ++a)
      for (unsigned int k = row_start[a]; k < row_start[a + 1]; ++k)
        {
          ++count[a];
          if (col[k] < n_owned)
            ++count[col[k]];
        }
    full_row_start.assign(n_owned + 1, 0);
    for (unsigned int a = 0; a < n_owned; ++a)
      full_row_start[a + 1] = full_row_start[a] + count[a];
    memory::reserve_huge(full_col, full_row_start[n_owned]);
    memory::reserve_huge(full_c, 3 * std::size_t(full_row_start[n_owned]));
    full_col.resize(full_row_start[n_owned]);
    full_c.resize(3 * full_col.size());
    std::vector<unsigned int> fill(full_row_start.begin(),
                                   full_row_start.end() - 1);
    // rows are visited in increasing a, so the entries (b -> a) with a < b
    // land in row b before its own (b -> c > b) entries: columns ascend
    for (unsigned int a = 0; a < n_owned; ++a)
      for (unsigned int k = row_start[a]; k < row_start[a + 1]; ++k)
        {
          const unsigned int b = col[k];
          unsigned int       j = fill[a]++;
          full_col[j]          = b;
          for (unsigned int i = 0; i < 3; ++i)
            full_c[3 * j + i] = c_ab[3 * k + i];
          if (b < n_owned)
            {
              j           = fill[b]++;
              full_col[j] = a;
              for (unsigned int i = 0; i < 3; ++i)
                full_c[3 * j + i] = c_ba[3 * k + i];
            }
        }
    if (!keep_pair_vectors)
      release_pair_vectors();
  }

  void
  PairGraph::release_pair_vectors()
  {
    std::vector<double>().swap(c_ab);
    std::vector<double>().swap(c_ba);
    std::vector<double>().swap(normal);
    std::vector<double>().swap(area);
  }

  namespace
  {
    template <typename T>
    std::size_t
    bytes(const std::vector<T> &v)
    {
      return v.size() * sizeof(T); // what is resident
    }
  } // namespace

  std::vector<std::pair<std::string, std::size_t>>
  PairGraph::memory_breakdown() const
  {
    std::vector<std::pair<std::string, std::size_t>> m;
    m.emplace_back("nodes",
                   bytes(chi) + bytes(volume) + bytes(faces) +
                     bytes(global_index) + bytes(lattice_id));
    m.emplace_back("half_list", bytes(row_start) + bytes(col));
    m.emplace_back("half_pair_vectors",
                   bytes(c_ab) + bytes(c_ba) + bytes(normal) + bytes(area));
    m.emplace_back("symmetric_list",
                   bytes(sym_row_start) + bytes(sym_col) + bytes(sym_normal) +
                     bytes(sym_area));
    m.emplace_back("asymmetric_list",
                   bytes(asym_row_start) + bytes(asym_pair) + bytes(asym_col) +
                     bytes(asym_c_ab) + bytes(asym_c_ba) + bytes(asym_normal) +
                     bytes(asym_area));
    m.emplace_back("full_list",
                   bytes(full_row_start) + bytes(full_col) + bytes(full_c));
    m.emplace_back("boundary_area", bytes(boundary_area));
    std::size_t p = partitioner ? partitioner->memory_consumption() : 0;
    for (const auto &c : component_partitioners)
      p += c.second->memory_consumption();
    m.emplace_back("partitioners", p);
    return m;
  }

  void
  PairGraph::reinit_vector(
    dealii::LinearAlgebra::distributed::Vector<double> &v,
    const unsigned int                                  n_components) const
  {
    v.reinit(partitioner_for(n_components));
  }
} // namespace alesph
