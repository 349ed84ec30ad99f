#include <deal.II/base/mpi.h>

#include <alesph/time/multirate.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace alesph
{
  using namespace dealii;

  void
  MultirateLevels::assign(
    const PairGraph                                    &graph,
    const std::vector<double>                          &dt,
    const unsigned int                                  max_level,
    const double                                        remaining,
    dealii::LinearAlgebra::distributed::Vector<double> &level_scratch)
  {
    const unsigned int n     = graph.n_owned;
    double             local = std::numeric_limits<double>::max();
    for (unsigned int a = 0; a < n; ++a)
      local = std::min(local, dt[a]);
    const double dt_min = Utilities::MPI::min(local, graph.comm);
    // k_a = floor(log2(dt_a / dt_min)): the histogram of the octaves
    constexpr unsigned int        n_octaves = 41;
    std::array<double, n_octaves> count{};
    std::vector<unsigned char>    octave(n);
    for (unsigned int a = 0; a < n; ++a)
      {
        const double r = std::log2(dt[a] / dt_min);
        octave[a]      = static_cast<unsigned char>(std::clamp(
          static_cast<int>(std::floor(r + 1e-12)), 0, int(n_octaves) - 1));
        count[octave[a]] += 1.;
      }
    Utilities::MPI::sum(ArrayView<const double>(count.data(), n_octaves),
                        graph.comm,
                        ArrayView<double>(count.data(), n_octaves));
    double total = 0.;
    for (const double c : count)
      total += c;
    // the particle-stage count per unit time of macro step 2^L dt_min: node
    // a steps at 2^-max(L - k_a, 0) of it; each level's stages also cost an
    // overhead of about 3% of a particle's stage per particle (the loops
    // over the rows and the force and gradient arrays)
    constexpr double overhead  = 0.03;
    unsigned int     best      = 0;
    double           best_cost = std::numeric_limits<double>::max();
    for (unsigned int L = 0; L <= max_level; ++L)
      {
        double c = 0.;
        for (unsigned int k = 0; k < n_octaves; ++k)
          c += count[k] * std::ldexp(1., int(L) - int(std::min(L, k)));
        c += overhead * total * (std::ldexp(1., int(L) + 1) - 1.);
        c = std::ldexp(c, -int(L));
        if (c < best_cost * (1. - 1e-9))
          {
            best_cost = c;
            best      = L;
          }
      }
    macro_step = std::min(std::ldexp(dt_min, int(best)), remaining);
    n_levels   = best + 1;
    std::vector<unsigned char> new_level(graph.n_total());
    for (unsigned int a = 0; a < n; ++a)
      new_level[a] =
        static_cast<unsigned char>(best > octave[a] ? best - octave[a] : 0u);
    for (unsigned int a = 0; a < n; ++a)
      level_scratch.local_element(a) = new_level[a];
    level_scratch.update_ghost_values();
    for (unsigned int a = n; a < graph.n_total(); ++a)
      new_level[a] =
        static_cast<unsigned char>(level_scratch.local_element(a) + 0.5);
    if (new_level != level || nodes.size() != n_levels)
      {
        level = std::move(new_level);
        rebuild(graph);
      }
  }

  void
  MultirateLevels::rebuild(const PairGraph &graph)
  {
    const unsigned int n = graph.n_owned;
    ++generation;
    nodes.assign(n_levels, {});
    finer.assign(n_levels, {});
    lower.assign(n_levels, {});
    all.resize(n_levels);
    up.resize(n_levels);
    for (unsigned int a = 0; a < n; ++a)
      {
        nodes[level[a]].push_back(a);
        for (unsigned int l = 0; l < level[a]; ++l)
          finer[l].push_back(a);
      }
    // the coarser neighbours of each level (both ends of the half list)
    std::vector<std::vector<unsigned char>> next_to(
      n_levels, std::vector<unsigned char>(n, 0));
    const auto mark = [&](const unsigned int a, const unsigned int b) {
      if (a < n && level[a] < level[b])
        next_to[level[b]][a] = 1;
      if (b < n && level[b] < level[a])
        next_to[level[a]][b] = 1;
    };
    for_each_half_pair(graph, mark);
    for (unsigned int l = 0; l < n_levels; ++l)
      {
        lower[l].assign(l, {});
        for (unsigned int a = 0; a < n; ++a)
          if (next_to[l][a])
            lower[l][level[a]].push_back(a);
      }
    // all[l]: the pairs with a node of level l; up[l]: those whose other
    // node is finer, in one pass (graph i < L is all[i], L + i is up[i];
    // each keeps the rows of its level: up[l] zeroes force_up at every
    // node of the level)
    const unsigned int       L = n_levels;
    std::vector<PairGraph *> out(2 * L);
    for (unsigned int l = 0; l < L; ++l)
      {
        out[l]     = &all[l];
        out[L + l] = &up[l];
      }
    restrict_pairs(
      graph,
      out,
      [&](const unsigned int a, const unsigned int b, unsigned int *t) {
        const unsigned int la = level[a], lb = level[b];
        t[0] = la;
        if (la == lb)
          return 1u;
        t[1] = lb;
        t[2] = L + std::min(la, lb);
        return 3u;
      },
      [&](const unsigned int i, const unsigned int a) {
        return level[a] == i % L;
      });
  }
} // namespace alesph
