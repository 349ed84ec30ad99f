#pragma once

#include <alesph/discretisation/pair_graph.h>
#include <alesph/scenes/scene.h>

#include <algorithm>
#include <vector>

namespace alesph
{
  /**
   * The scene's probes (monitors.csv, `probe_<name>_*`): each follows the
   * body's particle nearest to its referential point (dummy particles
   * excluded), its displacement Phi - X and its accumulated (unwrapped)
   * rotation about the probe's axis. The owner rank of that particle
   * holds its local index.
   */
  class Probes
  {
  public:
    /** Find each probe's particle. @p is_dummy flags owned nodes. */
    void
    reinit(const std::vector<Probe> &probes,
           const PairGraph          &graph,
           const std::vector<char>  &is_dummy);

    /** Accumulate the twist from the current positions (@p x: 3 values
     * per owned node, @p stride apart); @p first for the initial state. */
    void
    track(const double *x, const unsigned int stride, const bool first);

    /** Per probe ux, uy, uz, twist (global: summed over ranks), the
     * displacement being x - X with X the material point of the node
     * (@p X: 3 values per owned node). */
    std::vector<double>
    values(const double      *x,
           const unsigned int stride,
           const double      *X,
           MPI_Comm           comm) const;

    /** The accumulated twist and the last directions (checkpoint). */
    std::vector<double>
    checkpoint_values() const
    {
      std::vector<double> v = twist;
      v.insert(v.end(), last_direction.begin(), last_direction.end());
      return v;
    }
    void
    restore_checkpoint_values(const std::vector<double> &v)
    {
      std::copy(v.begin(), v.begin() + twist.size(), twist.begin());
      std::copy(v.begin() + twist.size(), v.end(), last_direction.begin());
    }

    std::size_t
    size() const
    {
      return local.size();
    }
    /** Probe @p q's particle is owned by this rank. */
    bool
    owns(const unsigned int q) const
    {
      return local[q] >= 0;
    }

    /** Probe @p q's owned node (when owns(q)). */
    unsigned int
    node(const unsigned int q) const
    {
      return static_cast<unsigned int>(local[q]);
    }

    /** Referential distance from probe @p q's point to its particle. */
    double
    distance(const unsigned int q) const
    {
      return nearest[q];
    }

  private:
    const std::vector<Probe> *probes = nullptr;
    /** Local index on the owner rank, else -1. */
    std::vector<int>    local;
    std::vector<double> twist;
    std::vector<double> last_direction;
    std::vector<double> nearest;
  };
} // namespace alesph
