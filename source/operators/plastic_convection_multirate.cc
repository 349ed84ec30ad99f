#include <alesph/operators/gradient.h>
#include <alesph/operators/plastic_convection.h>

#include <algorithm>

// The plastic remap (71)-(74) of a multirate level's step (ours, not in the
// paper: D - Time/Time stepping = multirate, doc/multirate.md): the
// gradients (72) at the start of the level's step and the corrector (74) at
// its end, for the level's particles only, with the level's step.

namespace alesph
{
  void
  PlasticConvection::level_gradients(const PairGraph &restricted,
                                     const std::vector<unsigned int> &nodes,
                                     State                           &fields,
                                     std::vector<double> &scratch) const
  {
    Assert(restricted.row_subset, dealii::ExcInternalError());
    Assert(increment_kind == PlasticRemap::Increment::centred,
           dealii::ExcNotImplemented());
    double *v = fields.plastic_ghosted.begin();
    for (const unsigned int a : restricted.touched)
      remap.values(&fields.F[9 * a], fields.plastic[a], &v[10 * a]);
    fields.plastic_ghosted.update_ghost_values();
    scratch.resize(30 * std::size_t(restricted.n_owned));
    pair_loops::gradient_gather<1, 10, 10>(
      restricted, v, 10, {{0u}}, {{{scratch.data(), 30}}});
    for (const unsigned int a : nodes)
      std::copy_n(&scratch[30 * std::size_t(a)],
                  30,
                  &fields.plastic_gradient[30 * std::size_t(a)]);
  }

  double
  PlasticConvection::convect_nodes(const double                     dt,
                                   const std::vector<unsigned int> &nodes,
                                   const PairGraph                 &graph,
                                   const BoundaryConditions        &boundary,
                                   const HenckyPlasticity          &model,
                                   State                           &fields)
  {
    // convect()'s corrector (74) with the free remap energy, node by node
    Assert(!consistent, dealii::ExcNotImplemented());
    double remap_energy = 0.;
    for (const unsigned int a : nodes)
      {
        if (boundary.is_dummy(a))
          continue;
        double d[10];
        if (!increment(a, dt, graph, fields, d))
          continue;
        auto         &p   = fields.plastic[a];
        const double *F   = &fields.F[9 * a];
        const double  w_a = graph.volume[a] * fields.J_psi[a];
        remap_energy -= w_a * model.energy(F, p);
        if (!remap.correct(F, d, p))
          ++limited;
        remap_energy += w_a * model.energy(F, p);
      }
    return remap_energy;
  }
} // namespace alesph
