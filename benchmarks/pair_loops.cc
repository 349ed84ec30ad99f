// Micro-benchmark of the stage's pair loops on a synthetic graph: a cubic
// lattice of L^3 nodes (unit spacing, jittered by 1%) whose pairs are the
// neighbours within 2.6 spacings, every pair in the symmetric list (C_ba =
// -C_ab, C = ||C|| n with n along chi_b - chi_a), 37.7 stored pairs per node
// as in the 47^3 box of alesph_throughput (at L = 47 exactly its 3 899 233).
// Random node data (v, P, grad v, the ALE upwind data). Not a physical
// state: the loops' cost does not depend on the values.
//
//   alesph_pair_loops [L] [REPEATS] [LOOP] [RECONSTRUCTION]
//
// LOOP: forces (TL force loop, node stride 15, default), forces-ale (the
// ALE one, stride 34 with the referential speeds), gradient (the TL half-
// list gradient), gradient-ale (grad v, grad v_hat, grad W over the full
// directed list, stride 34), material (the material force loop (50), (54b),
// (67) of the solved ALE motion over the half list, with the nodes' spring;
// material-none without the spring (gamma = 0, the Taylor bar's), material-
// pair with the pair spring). RECONSTRUCTION (forces): 0 linear_limited,
// 1 linear (default), 2 constant. Prints the time per stored (or directed)
// pair, best of REPEATS, and checksums of the results (to compare builds:
// a change that keeps the results prints the same digits). Compiled with
// -DALESPH_OLD_MATERIAL_FORCES and an include path that puts a0808a0's
// material_forces.h first, it drives the material loop before session 8
// (doc/performance.md, "Session 8").

#include <alesph/operators/gradient.h>
#include <alesph/operators/internal_forces.h>
#include <alesph/operators/material_forces.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

using namespace alesph;

namespace
{
  PairGraph
  lattice_graph(const int L, std::mt19937 &rng)
  {
    std::uniform_real_distribution<double> u(-1, 1);
    PairGraph                              g;
    const unsigned int                     n = L * L * L;
    g.n_owned                                = n;
    g.chi.resize(3 * n);
    g.volume.assign(n, 1.);
    for (int i = 0; i < L; ++i)
      for (int j = 0; j < L; ++j)
        for (int k = 0; k < L; ++k)
          {
            const unsigned int a = (i * L + j) * L + k;
            g.chi[3 * a]         = i + 0.01 * u(rng);
            g.chi[3 * a + 1]     = j + 0.01 * u(rng);
            g.chi[3 * a + 2]     = k + 0.01 * u(rng);
          }
    const int R = 3;
    g.sym_row_start.push_back(0);
    for (int i = 0; i < L; ++i)
      for (int j = 0; j < L; ++j)
        for (int k = 0; k < L; ++k)
          {
            const unsigned int a = (i * L + j) * L + k;
            for (int di = -R; di <= R; ++di)
              for (int dj = -R; dj <= R; ++dj)
                for (int dk = -R; dk <= R; ++dk)
                  {
                    const int ii = i + di, jj = j + dj, kk = k + dk;
                    if (ii < 0 || jj < 0 || kk < 0 || ii >= L || jj >= L ||
                        kk >= L || di * di + dj * dj + dk * dk > 2.6 * 2.6)
                      continue;
                    const unsigned int b = (ii * L + jj) * L + kk;
                    if (b <= a)
                      continue;
                    g.sym_col.push_back(b);
                    double d[3], r = 0;
                    for (int c = 0; c < 3; ++c)
                      {
                        d[c] = g.chi[3 * b + c] - g.chi[3 * a + c];
                        r += d[c] * d[c];
                      }
                    for (int c = 0; c < 3; ++c)
                      g.sym_normal.push_back(d[c] / std::sqrt(r));
                    g.sym_area.push_back(1e-3 * (1.5 + u(rng)));
                  }
            g.sym_row_start.push_back(g.sym_col.size());
          }
    g.asym_row_start.assign(n + 1, 0);
    return g;
  }

  // the full directed list of the symmetric pairs (C_ba = -C_ab)
  void
  add_full_list(PairGraph &g)
  {
    const unsigned int                                      n = g.n_owned;
    std::vector<std::vector<std::pair<unsigned int, long>>> rows(n);
    for (unsigned int a = 0; a < n; ++a)
      for (unsigned int q = g.sym_row_start[a]; q < g.sym_row_start[a + 1]; ++q)
        {
          rows[a].push_back({g.sym_col[q], long(q)});
          rows[g.sym_col[q]].push_back({a, -long(q) - 1});
        }
    g.full_row_start.push_back(0);
    for (unsigned int a = 0; a < n; ++a)
      {
        for (const auto &[b, q] : rows[a])
          {
            g.full_col.push_back(b);
            const long   p    = q >= 0 ? q : -q - 1;
            const double sign = q >= 0 ? 1. : -1.;
            for (int c = 0; c < 3; ++c)
              g.full_c.push_back(sign * g.sym_area[p] *
                                 g.sym_normal[3 * p + c]);
          }
        g.full_row_start.push_back(g.full_col.size());
      }
  }

  double
  sum_of_squares(const std::vector<double> &x)
  {
    double s = 0.;
    for (const double v : x)
      s += v * v;
    return s;
  }
} // namespace

int
main(int argc, char **argv)
{
  const int         L       = argc > 1 ? std::atoi(argv[1]) : 30;
  const int         repeats = argc > 2 ? std::atoi(argv[2]) : 10;
  const std::string loop    = argc > 3 ? argv[3] : "forces";
  const int         recon   = argc > 4 ? std::atoi(argv[4]) : 1;
  const bool        material =
    loop == "material" || loop == "material-none" || loop == "material-pair";
  if (L < 2 || repeats < 1 || recon < 0 || recon > 2 ||
      (loop != "forces" && loop != "forces-ale" && loop != "gradient" &&
       loop != "gradient-ale" && !material))
    {
      std::fprintf(stderr,
                   "usage: alesph_pair_loops [L >= 2] [REPEATS >= 1] "
                   "[forces|forces-ale|gradient|gradient-ale|material|"
                   "material-none|material-pair] "
                   "[RECONSTRUCTION 0|1|2]\n");
      return 1;
    }
  std::mt19937                           rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  PairGraph                              g = lattice_graph(L, rng);
  const unsigned int                     n = g.n_owned;
  const bool ale = loop == "forces-ale" || loop == "gradient-ale" || material;
  const unsigned int  stride = ale ? 34 : 15;
  std::vector<double> nodes(stride * n), grad(9 * n), out;
  for (unsigned int a = 0; a < n; ++a)
    {
      double *x = &nodes[stride * a];
      for (unsigned int i = 0; i < (ale ? 24u : 15u); ++i)
        x[i] = u(rng);
      if (ale) // B = F_Psi^-1 F_Psi^-T (6), w (3), rho_chi
        {
          double *B = x + 24;
          for (int i = 0; i < 3; ++i)
            B[i] = 1. + 0.1 * u(rng);
          for (int i = 3; i < 9; ++i)
            B[i] = (i < 6 ? 0.05 : 1.) * u(rng);
          B[9] = 1100. * (1. + 0.01 * u(rng));
        }
    }
  for (double &x : grad)
    x = 0.3 * u(rng);
  if (loop == "gradient-ale")
    add_full_list(g);
  // the material loop: the half list with C_ab, C_ba (C_ba = -C_ab to
  // 1e-3, as near a boundary), ||C||, and per node the MaterialLayout
  // record (P_hat_W, ln(lambda) / lambda, rho_chi, X = chi + 1% noise)
  std::vector<double>        material_data;
  MaterialMotionCoefficients motion;
#ifndef ALESPH_OLD_MATERIAL_FORCES
  pair_loops::MaterialPairGeometry material_pairs;
#endif
  if (material)
    {
      g.row_start = g.sym_row_start;
      g.col       = g.sym_col;
      for (std::size_t q = 0; q < g.sym_col.size(); ++q)
        {
          g.area.push_back(g.sym_area[q]);
          for (int c = 0; c < 3; ++c)
            {
              const double cab = g.sym_area[q] * g.sym_normal[3 * q + c];
              g.c_ab.push_back(cab);
              g.c_ba.push_back(-cab * (1. + 1e-3 * u(rng)));
            }
        }
      using M = MaterialLayout;
      material_data.resize(M::size * n);
      for (unsigned int a = 0; a < n; ++a)
        {
          double *m = &material_data[M::size * a];
          for (unsigned int i = 0; i < 9; ++i)
            m[M::stress + i] = 1e9 * u(rng);
          m[M::spring]  = 0.01 * u(rng);
          m[M::density] = 8930. * (1. + 0.01 * u(rng));
          for (unsigned int i = 0; i < 3; ++i)
            m[M::position + i] = g.chi[3 * a + i] + 0.01 * u(rng);
        }
      motion.spring      = loop == "material-none" ? 0. : 117e9;
      motion.pair_spring = loop == "material-pair";
      motion.c_p         = 4000;
      motion.c_s         = 2000;
      motion.factor      = 1;
#ifndef ALESPH_OLD_MATERIAL_FORCES
      material_pairs.reinit(g);
#endif
    }

  Stabilisation stab;
  stab.reconstruction = recon == 0 ?
                          Stabilisation::Reconstruction::linear_limited :
                        recon == 1 ? Stabilisation::Reconstruction::linear :
                                     Stabilisation::Reconstruction::constant;
  stab.rho            = 1100;
  stab.c_p            = 300;
  stab.c_s            = 100;
  stab.factor         = 1;

  double best = 1e300, dissipation = 0.;
  for (int r = 0; r < repeats; ++r)
    {
      const auto t0 = std::chrono::steady_clock::now();
      if (loop == "forces")
        {
          out.resize(3 * n);
          dissipation = pair_loops::internal_forces<15, 9, 0>(
            g, nodes.data(), 15, grad.data(), 9, stab, out.data());
        }
      else if (loop == "forces-ale")
        {
          out.resize(3 * n);
          dissipation = pair_loops::internal_forces<34, 9, 24>(
            g, nodes.data(), 34, grad.data(), 9, stab, out.data());
        }
      else if (material)
        {
          out.resize(3 * n);
          dissipation = pair_loops::material_forces(g,
#ifndef ALESPH_OLD_MATERIAL_FORCES
                                                    material_pairs,
#endif
                                                    material_data.data(),
                                                    nodes.data(),
                                                    34,
                                                    18,
                                                    motion,
                                                    out.data());
        }
      else if (loop == "gradient")
        {
          out.resize(9 * n);
          pair_loops::gradient_gather<1, 3, 15>(
            g, nodes.data(), 15, {{0u}}, {{{out.data(), 9}}});
        }
      else
        {
          out.resize(27 * n);
          pair_loops::gradient_gather<3, 3, 34>(
            g,
            nodes.data(),
            34,
            {{0u, 15u, 18u}},
            {{{out.data(), 27}, {out.data() + 9, 27}, {out.data() + 18, 27}}});
        }
      const auto t1 = std::chrono::steady_clock::now();
      best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
    }
  const double pairs =
    loop == "gradient-ale" ? g.full_col.size() : g.sym_col.size();
  std::printf("%s L=%d nodes=%u pairs=%.0f best %.3f ns/pair  "
              "dissipation %.17g  |out|^2 %.17g\n",
              loop.c_str(),
              L,
              n,
              pairs,
              1e9 * best / pairs,
              dissipation,
              sum_of_squares(out));
}
