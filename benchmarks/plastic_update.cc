// Micro-benchmark of the Hencky von Mises return mapping (73a)-(73b),
// HenckyPlasticity::stress, against the neo-Hookean stress (85) of the same
// copper (Table 5) as the elastic reference cost.
//
//   alesph_plastic_update [SAMPLES] [REPEATS] [DUMP_FILE]
//
// The samples are a mix like the Taylor bar's (fractions of SAMPLES):
// - 40% elastic from the virgin state: F = R (I + 1e-3 noise), R a rotation;
// - 20% elastic unloading from a plastic state: C_p^{-1} from a plastic step
//   at F_1, then F = R (0.99 F_1 + 0.01 I);
// - 30% plastic: half a large step from the virgin state, F = I + 0.15 noise
//   (det F > 0.5); half continued loading from a plastic state at F_1,
//   F = F_1 + 0.02 (F_1 - I) (a small trial step, as in a time step);
// - 10% near identity: F = I exactly, F = I + 1e-12 noise, F a rotation.
// Prints, per group and for the mix, the return mappings per second, the
// neo-Hookean stresses per second on the same F and their ratio. With
// DUMP_FILE, writes for every sample its group, the input (F, C_p^{-1},
// eps_p), the output (P, C_p^{-1}, eps_p) and the stored energy at F with the
// input state: 40 numbers a line, %.17g, to compare builds or check against
// a reference in higher precision.

#include <alesph/base/tensor_ops.h>
#include <alesph/physics/hencky_plasticity.h>
#include <alesph/physics/neo_hookean.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <vector>

using namespace alesph;

namespace
{
  struct Sample
  {
    double                  F[9];
    HenckyPlasticity::State old;
  };

  void
  rotation(std::mt19937 &gen, double *Q)
  {
    std::uniform_real_distribution<double> u(-3.1, 3.1);
    const double                           a = u(gen), b = u(gen), c = u(gen);
    const double                           R1[9] = {
                                std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
    const double R2[9] = {
      1, 0, 0, 0, std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b)};
    const double R3[9] = {
      std::cos(c), 0, std::sin(c), 0, 1, 0, -std::sin(c), 0, std::cos(c)};
    double R12[9];
    tensor::mult(R1, R2, R12);
    tensor::mult(R12, R3, Q);
  }

  void
  perturbed_identity(std::mt19937 &gen, const double amplitude, double *F)
  {
    std::uniform_real_distribution<double> u(-amplitude, amplitude);
    for (unsigned int i = 0; i < 9; ++i)
      F[i] = (i % 4 == 0 ? 1. : 0.) + u(gen);
  }

  /** A plastic state: the state after a plastic step at a random F. */
  HenckyPlasticity::State
  plastic_state(const HenckyPlasticity &m, std::mt19937 &gen, double *F1)
  {
    HenckyPlasticity::State s0, s1;
    double                  P[9];
    do
      perturbed_identity(gen, 0.15, F1);
    while (tensor::det(F1) < 0.5);
    m.stress(F1, s0, 1e-7, 293.15, s1, P);
    return s1;
  }

  std::vector<Sample>
  make_group(const HenckyPlasticity &m,
             std::mt19937           &gen,
             const unsigned int      group,
             const unsigned int      n)
  {
    std::vector<Sample> s(n);
    for (unsigned int k = 0; k < n; ++k)
      {
        double Q[9], G[9], F1[9];
        switch (group)
          {
            case 0: // elastic, virgin
              rotation(gen, Q);
              perturbed_identity(gen, 1e-3, G);
              tensor::mult(Q, G, s[k].F);
              break;
            case 1: // elastic unloading from a plastic state
              s[k].old = plastic_state(m, gen, F1);
              rotation(gen, Q);
              for (unsigned int i = 0; i < 9; ++i)
                G[i] = 0.99 * F1[i] + (i % 4 == 0 ? 0.01 : 0.);
              tensor::mult(Q, G, s[k].F);
              break;
            case 2:      // plastic
              if (k % 2) // continued loading: a small trial step
                {
                  s[k].old = plastic_state(m, gen, F1);
                  for (unsigned int i = 0; i < 9; ++i)
                    s[k].F[i] = F1[i] + 0.02 * (F1[i] - (i % 4 == 0));
                }
              else // a large step from the virgin state
                do
                  perturbed_identity(gen, 0.15, s[k].F);
                while (tensor::det(s[k].F) < 0.5);
              break;
            default: // near identity
              if (k % 3 == 0)
                perturbed_identity(gen, 0., s[k].F);
              else if (k % 3 == 1)
                perturbed_identity(gen, 1e-12, s[k].F);
              else
                rotation(gen, s[k].F);
          }
      }
    return s;
  }

  double
  seconds_since(const std::chrono::steady_clock::time_point t0)
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
      .count();
  }
} // namespace

int
main(int argc, char **argv)
{
  const unsigned int n       = argc > 1 ? std::stoi(argv[1]) : 20000;
  const unsigned int repeats = argc > 2 ? std::stoi(argv[2]) : 50;
  const std::string  dump    = argc > 3 ? argv[3] : "";

  // Table 5: copper, linear hardening (26)
  JohnsonCook hardening;
  hardening.tau_y0 = 0.4e9;
  hardening.H      = 0.1e9;
  const HenckyPlasticity m =
    HenckyPlasticity::from_young_poisson(8930., 117e9, 0.35, hardening);
  const NeoHookean elastic = NeoHookean::from_young_poisson(8930., 117e9, 0.35);

  std::mt19937 gen(2024);
  const char  *names[] = {"elastic", "unloading", "plastic", "near_identity"};
  const double share[] = {0.4, 0.2, 0.3, 0.1};
  std::vector<std::vector<Sample>> groups;
  std::vector<Sample>              mix;
  for (unsigned int g = 0; g < 4; ++g)
    {
      groups.push_back(make_group(m, gen, g, share[g] * n));
      mix.insert(mix.end(), groups.back().begin(), groups.back().end());
    }
  std::shuffle(mix.begin(), mix.end(), gen);

  std::vector<HenckyPlasticity::State> updated(mix.size());
  std::vector<double>                  P(9 * mix.size());
  double                               checksum = 0;
  std::printf("group,samples,plastic_share,returns_per_s,neo_hookean_per_s,"
              "ratio\n");
  for (unsigned int g = 0; g <= 4; ++g)
    {
      const std::vector<Sample> &s       = g < 4 ? groups[g] : mix;
      unsigned int               plastic = 0;
      for (unsigned int k = 0; k < s.size(); ++k)
        {
          HenckyPlasticity::Update info;
          m.stress(
            s[k].F, s[k].old, 1e-7, 293.15, updated[k], &P[9 * k], &info);
          plastic += info.delta_gamma > 0.;
        }
      // best of three timings of REPEATS sweeps each
      double t_plastic = 1e300, t_elastic = 1e300;
      for (unsigned int trial = 0; trial < 3; ++trial)
        {
          auto t0 = std::chrono::steady_clock::now();
          for (unsigned int r = 0; r < repeats; ++r)
            for (unsigned int k = 0; k < s.size(); ++k)
              checksum +=
                m.stress(s[k].F, s[k].old, 1e-7, 293.15, updated[k], &P[9 * k]);
          t_plastic = std::min(t_plastic, seconds_since(t0));
          t0        = std::chrono::steady_clock::now();
          for (unsigned int r = 0; r < repeats; ++r)
            for (unsigned int k = 0; k < s.size(); ++k)
              checksum += elastic.stress(s[k].F, &P[9 * k]);
          t_elastic = std::min(t_elastic, seconds_since(t0));
        }
      const double calls = double(repeats) * s.size();
      std::printf("%s,%zu,%.3f,%.4g,%.4g,%.3f\n",
                  g < 4 ? names[g] : "mix",
                  s.size(),
                  double(plastic) / s.size(),
                  calls / t_plastic,
                  calls / t_elastic,
                  t_plastic / t_elastic);
    }
  if (!dump.empty())
    {
      FILE *f = std::fopen(dump.c_str(), "w");
      for (unsigned int g = 0; g < 4; ++g)
        for (const Sample &s : groups[g])
          {
            HenckyPlasticity::State u;
            double                  Q[9];
            m.stress(s.F, s.old, 1e-7, 293.15, u, Q);
            std::fprintf(f, "%u", g);
            for (unsigned int i = 0; i < 9; ++i)
              std::fprintf(f, " %.17g", s.F[i]);
            for (unsigned int i = 0; i < 9; ++i)
              std::fprintf(f, " %.17g", s.old.Cp_inv[i]);
            std::fprintf(f, " %.17g", s.old.eps_p);
            for (unsigned int i = 0; i < 9; ++i)
              std::fprintf(f, " %.17g", Q[i]);
            for (unsigned int i = 0; i < 9; ++i)
              std::fprintf(f, " %.17g", u.Cp_inv[i]);
            std::fprintf(f, " %.17g %.17g\n", u.eps_p, m.energy(s.F, s.old));
          }
      std::fclose(f);
    }
  std::cerr << "checksum " << checksum << std::endl;
}
