#pragma once

#include <alesph/discretisation/pair_graph.h>

#include <vector>

namespace alesph
{
  /**
   * The levels of multirate time stepping (ours, not in the paper, whose
   * (69)-(70) take one global step; doc/multirate.md). A macro step H is
   * split into power-of-two levels: a particle of level l takes SSP-RK3
   * steps (69) of H / 2^l. Each pair belongs to the finer of its two
   * particles' levels: its impulse is integrated at that level's steps, and
   * the coarser particle receives exactly the negative of it (the refluxing
   * of Berger and Colella, J. Comput. Phys. 82 (1989), for pair forces), so
   * that linear momentum stays exact to round-off.
   *
   * The lists here are rebuilt only when the particles' levels change.
   */
  struct MultirateLevels
  {
    /** Levels in use this macro step (1: the global step). */
    unsigned int n_levels = 1;
    /** The macro step H. */
    double macro_step = 0;
    /** Level of every node, owned and ghost (0: the macro step). */
    std::vector<unsigned char> level;
    /** The owned nodes of each level. */
    std::vector<std::vector<unsigned int>> nodes;
    /** Owned nodes of a coarser level l' < l next to a node of level l
     * (owned or ghost), by l': lower[l][l'], the particles extrapolated in
     * time for level l's stages. */
    std::vector<std::vector<std::vector<unsigned int>>> lower;
    /** Owned nodes of a level finer than l. */
    std::vector<std::vector<unsigned int>> finer;
    /** For level l: the pairs with a node of level l (all[l]), and those
     * whose other node is finer (up[l]), as lean pair graphs (the force
     * loop's lists, the same pair order as the full graph). */
    std::vector<PairGraph> all, up;
    /** How many times the lists were rebuilt (what depends on them, such
     * as the material pair geometry of all and up, is rebuilt with them). */
    unsigned long generation = 0;

    /**
     * Assign levels from each owned node's stable step @p dt (in
     * @p level_scratch: a ghosted vector of one value per node, used to
     * exchange the levels), at most @p max_level, the macro step and number
     * of levels minimising the particle-stage count per unit time plus an
     * overhead per level; @p remaining caps the macro step (the end time).
     * Rebuilds the lists when a level changed. Collective.
     */
    void
    assign(const PairGraph                                    &graph,
           const std::vector<double>                          &dt,
           const unsigned int                                  max_level,
           const double                                        remaining,
           dealii::LinearAlgebra::distributed::Vector<double> &level_scratch);

  private:
    void
    rebuild(const PairGraph &graph);
  };

  /**
   * Into the graphs @p out, in one pass over @p graph: the pairs (a, b) of
   * the force loop's lists (a owned, b owned or ghost) that
   * @p route(a, b, t) sends to them (it writes the indices into @p out of
   * the graphs that keep the pair, each at most once, into t[0..] and
   * returns how many, at most 4), each graph's pairs in @p graph's order,
   * with the node data the force loop and the half-list gradient read (chi,
   * volumes): lean graphs (PairGraph::has_full_list() false) whose loops
   * visit only the rows with pairs and those with @p keep_row(i, a) for
   * graph i (whose nodes need their sums: an empty row still scales a
   * gradient). Where @p graph holds the pair vectors of the half list
   * (PairGraph::has_pair_vectors(): ALE), the kept pairs of that list too
   * (col, c_ab, c_ba, area: what the material force loop (50) reads), in
   * its order.
   */
  template <typename Route, typename KeepRow>
  void
  restrict_pairs(const PairGraph                &graph,
                 const std::vector<PairGraph *> &out,
                 const Route                    &route,
                 const KeepRow                  &keep_row)
  {
    const bool         half_list = graph.has_pair_vectors();
    const unsigned int n         = graph.n_owned;
    // (into the graphs of @p out, whose arrays keep their capacity between
    // rebuilds)
    for (PairGraph *r : out)
      {
        if (r->chi.size() != graph.chi.size())
          {
            r->comm        = graph.comm;
            r->n_owned     = graph.n_owned;
            r->n_ghost     = graph.n_ghost;
            r->chi         = graph.chi;
            r->volume      = graph.volume;
            r->h           = graph.h;
            r->dx          = graph.dx;
            r->n_global    = graph.n_global;
            r->partitioner = graph.partitioner;
          }
        for (auto *v : {&r->sym_row_start,
                        &r->asym_row_start,
                        &r->sym_col,
                        &r->asym_col,
                        &r->asym_pair,
                        &r->rows,
                        &r->touched,
                        &r->row_start,
                        &r->col})
          v->clear();
        for (auto *v : {&r->c_ab,
                        &r->c_ba,
                        &r->area,
                        &r->sym_normal,
                        &r->sym_area,
                        &r->asym_c_ab,
                        &r->asym_c_ba,
                        &r->asym_normal,
                        &r->asym_area})
          v->clear();
        r->sym_row_start.push_back(0);
        r->asym_row_start.push_back(0);
        if (half_list)
          r->row_start.push_back(0);
      }
    unsigned int t[4];
    for (unsigned int a = 0; a < n; ++a)
      {
        if (half_list)
          {
            for (unsigned int k = graph.row_start[a];
                 k < graph.row_start[a + 1];
                 ++k)
              for (unsigned int q = 0, m = route(a, graph.col[k], t); q < m;
                   ++q)
                {
                  PairGraph &r = *out[t[q]];
                  r.col.push_back(graph.col[k]);
                  for (unsigned int i = 0; i < 3; ++i)
                    {
                      r.c_ab.push_back(graph.c_ab[3 * std::size_t(k) + i]);
                      r.c_ba.push_back(graph.c_ba[3 * std::size_t(k) + i]);
                    }
                  r.area.push_back(graph.area[k]);
                }
            for (PairGraph *r : out)
              r->row_start.push_back(r->col.size());
          }
        for (unsigned int p = graph.sym_row_start[a];
             p < graph.sym_row_start[a + 1];
             ++p)
          for (unsigned int q = 0, m = route(a, graph.sym_col[p], t); q < m;
               ++q)
            {
              PairGraph &r = *out[t[q]];
              r.sym_col.push_back(graph.sym_col[p]);
              for (unsigned int i = 0; i < 3; ++i)
                r.sym_normal.push_back(graph.sym_normal[3 * p + i]);
              r.sym_area.push_back(graph.sym_area[p]);
            }
        for (unsigned int p = graph.asym_row_start[a];
             p < graph.asym_row_start[a + 1];
             ++p)
          for (unsigned int q = 0, m = route(a, graph.asym_col[p], t); q < m;
               ++q)
            {
              PairGraph &r = *out[t[q]];
              r.asym_col.push_back(graph.asym_col[p]);
              r.asym_pair.push_back(graph.asym_pair[p]);
              for (unsigned int i = 0; i < 3; ++i)
                {
                  r.asym_c_ab.push_back(graph.asym_c_ab[3 * p + i]);
                  r.asym_c_ba.push_back(graph.asym_c_ba[3 * p + i]);
                  r.asym_normal.push_back(graph.asym_normal[3 * p + i]);
                }
              r.asym_area.push_back(graph.asym_area[p]);
            }
        for (unsigned int i = 0; i < out.size(); ++i)
          {
            PairGraph &r = *out[i];
            r.sym_row_start.push_back(r.sym_col.size());
            r.asym_row_start.push_back(r.asym_col.size());
            if (keep_row(i, a) || r.sym_row_start[a + 1] > r.sym_row_start[a] ||
                r.asym_row_start[a + 1] > r.asym_row_start[a])
              r.rows.push_back(a);
          }
      }
    // the nodes the loops write: the rows and their owned neighbours
    std::vector<unsigned char> written(n, 0);
    for (PairGraph *r : out)
      {
        std::fill(written.begin(), written.end(), 0);
        for (const unsigned int a : r->rows)
          written[a] = 1;
        for (const unsigned int b : r->sym_col)
          if (b < n)
            written[b] = 1;
        for (const unsigned int b : r->asym_col)
          if (b < n)
            written[b] = 1;
        for (unsigned int a = 0; a < n; ++a)
          if (written[a])
            r->touched.push_back(a);
        r->row_subset = true;
      }
  }
} // namespace alesph
