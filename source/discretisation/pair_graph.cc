#include <alesph/discretisation/pair_graph.h>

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

    const auto &owned = partitioner->locally_owned_range();
    const auto &ghost = partitioner->ghost_indices();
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
    auto p = std::make_shared<const dealii::Utilities::MPI::Partitioner>(
      owned_c, ghost_c, comm);
    component_partitioners[n_components] = p;
    return p;
  }

  void
  PairGraph::reinit_vector(dealii::LinearAlgebra::distributed::Vector<double> &v,
                           const unsigned int n_components) const
  {
    v.reinit(partitioner_for(n_components));
  }
} // namespace alesph
