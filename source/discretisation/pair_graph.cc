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

    const auto      &owned = partitioner->locally_owned_range();
    const auto      &ghost = partitioner->ghost_indices();
    dealii::IndexSet owned_c(n_global * n_components);
    dealii::IndexSet ghost_c(n_global * n_components);
    if (owned.n_elements() > 0)
      owned_c.add_range(owned.nth_index_in_set(0) * n_components,
                        (owned.nth_index_in_set(0) + owned.n_elements()) *
                          n_components);
    for (const auto g : ghost)
      ghost_c.add_range(g * n_components, (g + 1) * n_components);
    owned_c.compress();
    ghost_c.compress();
    auto p =
      std::make_shared<const dealii::Utilities::MPI::Partitioner>(owned_c,
                                                                  ghost_c,
                                                                  comm);
    component_partitioners[n_components] = p;
    return p;
  }

  void
  PairGraph::finalise_pairs()
  {
    const std::size_t n = n_pairs();
    normal.resize(3 * n);
    area.resize(n);
    for (std::size_t k = 0; k < n; ++k)
      {
        double c[3], norm2 = 0;
        for (unsigned int i = 0; i < 3; ++i)
          {
            c[i] = 0.5 * (c_ab[3 * k + i] - c_ba[3 * k + i]);
            norm2 += c[i] * c[i];
          }
        const double norm = std::sqrt(norm2);
        area[k]           = norm;
        for (unsigned int i = 0; i < 3; ++i)
          normal[3 * k + i] = norm > 0 ? c[i] / norm : 0.;
      }

    // split for the force loop
    sym_row_start.assign(n_owned + 1, 0);
    asym_row_start.assign(n_owned + 1, 0);
    sym_col.clear();
    sym_normal.clear();
    sym_area.clear();
    asym_pair.clear();
    for (unsigned int a = 0; a < n_owned; ++a)
      {
        for (unsigned int k = row_start[a]; k < row_start[a + 1]; ++k)
          {
            double sum2 = 0;
            for (unsigned int i = 0; i < 3; ++i)
              {
                const double d = c_ab[3 * k + i] + c_ba[3 * k + i];
                sum2 += d * d;
              }
            if (std::sqrt(sum2) <= 1e-12 * area[k])
              {
                sym_col.push_back(col[k]);
                for (unsigned int i = 0; i < 3; ++i)
                  sym_normal.push_back(normal[3 * k + i]);
                sym_area.push_back(area[k]);
              }
            else
              asym_pair.push_back(k);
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
  }

  void
  PairGraph::reinit_vector(
    dealii::LinearAlgebra::distributed::Vector<double> &v,
    const unsigned int                                  n_components) const
  {
    v.reinit(partitioner_for(n_components));
  }
} // namespace alesph
