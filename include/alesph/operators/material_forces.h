#pragma once

#include <alesph/discretisation/pair_graph.h>
#include <alesph/state/field_layout.h>

#include <cmath>

namespace alesph
{
  /**
   * The constants of the material force (50), (54b), (67)-(68) of the solved
   * ALE motion (41).
   */
  struct MaterialMotionCoefficients
  {
    /** gamma E of the spring term of (50) [Pa]. */
    double spring = 0;
    /** Wave speeds of the upwinding (68) [m/s]. */
    double c_p = 0;
    double c_s = 0;
    /** The stabilisation factor (as for (66)). */
    double factor = 1;
    /** The spring's stretch: the pair's own, |X_b - X_a| / |chi_b -
     * chi_a| along N_ab = (X_b - X_a) / |X_b - X_a| (true), or the nodes'
     * lambda_Psi along the referential direction (false). */
    bool pair_spring = false;
  };

  namespace pair_loops
  {
    /**
     * Material forces T_W^a of (47f) at owned nodes, (50) with the
     * stabilisation of (54b), (67)-(68):
     *
     *   T_W^ab = 1/2 (P_hat_W^a C_ab - P_hat_W^b C_ba)
     *            + gamma E A_ab (ln lambda / lambda)^Ave N_ab
     *            + S_W^ab (W_b - W_a),
     *   S_W^ab = 1/2 rho_chi^Ave ||C|| [c_p N (x) N + c_s (I - N (x) N)],
     *
     * with N_ab = (chi_b - chi_a) / |chi_b - chi_a| the referential pair
     * direction and ||C|| the norm of the symmetric pair vector
     * C = (C_ab - C_ba) / 2 (as in (66)).
     *
     * The spring term, derived as the paper's text says (its (50) prints
     * the result only): with a skew-symmetric pair vector C_ab = -C_ba =
     * ||C|| N and the dominant stretch of F_Psi along N (F_Psi N ~ lambda N),
     * the pair divergence 1/2 (P^a C_ab - P^b C_ba) of the spring stress
     * P_spr = gamma E ln(lambda) / (2 lambda^2) F_Psi of (45) is
     * gamma E (||C|| / 2) (ln(lambda) / lambda)^Ave N_ab, so A_ab = ||C||/2
     * and the factor is the pair average of the two nodes'
     * ln(lambda_Psi) / lambda_Psi, lambda_Psi^2 = F_Psi : F_Psi / 3 (43). A
     * compressed pair (lambda < 1) pushes its nodes apart.
     *
     * With @p coefficients.pair_spring the stretch is the pair's own,
     * lambda_ab = |X_b - X_a| / |chi_b - chi_a| of the nodes' material
     * points X = Psi (MaterialLayout::position), and the direction the
     * material N_ab = (X_b - X_a) / |X_b - X_a| of (50): the force of the
     * pair energy (d/4) E (ln lambda_ab)^2, a spring between the two nodes
     * that, unlike the nodes' mean stretch, resists the folding of the
     * material map in one direction (ln(lambda) / lambda -> -inf as
     * lambda_ab -> 0). It equals the node form where F_Psi is a uniform
     * isotropic stretch.
     *
     * The upwinding acts on the plain difference W_b - W_a as (67) prints
     * it (no reconstruction: the material motion is a smoothing, and its
     * first-order dissipation is what keeps it smooth).
     *
     * @p material: MaterialLayout per node (ghosts included); @p nodes: the
     * node vector with W at offset @p w_offset, stride @p node_stride.
     * Writes @p force (3 per owned node, overwritten). Returns this rank's
     * share of the dissipation of the material motion,
     * sum over pairs of (W_b - W_a) . D_W^ab >= 0.
     */
    inline double
    material_forces(const PairGraph                  &graph,
                    const double                     *material,
                    const double                     *nodes,
                    const unsigned int                node_stride,
                    const unsigned int                w_offset,
                    const MaterialMotionCoefficients &coefficients,
                    double                           *force)
    {
      using M              = MaterialLayout;
      const unsigned int n = graph.n_owned;
      for (unsigned int i = 0; i < 3 * n; ++i)
        force[i] = 0.;
      const double *chi         = graph.chi.data();
      const double  half_gE     = 0.5 * coefficients.spring;
      const double  s0          = 0.5 * 0.5 * coefficients.factor; // rho^Ave
      const double  cs          = coefficients.c_s;
      const double  cpcs        = coefficients.c_p - coefficients.c_s;
      double        dissipation = 0.;
      for (unsigned int a = 0; a < n; ++a)
        {
          const double *ma = material + M::size * a;
          const double *Wa = nodes + node_stride * a + w_offset;
          const double *xa = chi + 3 * a;
          for (unsigned int k = graph.row_start[a]; k < graph.row_start[a + 1];
               ++k)
            {
              const unsigned int b   = graph.col[k];
              const double      *mb  = material + M::size * b;
              const double      *Wb  = nodes + node_stride * b + w_offset;
              const double      *xb  = chi + 3 * b;
              const double      *cab = &graph.c_ab[3 * k];
              const double      *cba = &graph.c_ba[3 * k];
              const double      *Pa  = ma + M::stress;
              const double      *Pb  = mb + M::stress;
              double             f[3];
              for (unsigned int i = 0; i < 3; ++i)
                f[i] = 0.5 * (Pa[3 * i] * cab[0] + Pa[3 * i + 1] * cab[1] +
                              Pa[3 * i + 2] * cab[2] - Pb[3 * i] * cba[0] -
                              Pb[3 * i + 1] * cba[1] - Pb[3 * i + 2] * cba[2]);
              double       N[3] = {xb[0] - xa[0], xb[1] - xa[1], xb[2] - xa[2]};
              const double inv_d =
                1. / std::sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
              for (unsigned int i = 0; i < 3; ++i)
                N[i] *= inv_d;
              const double area = graph.area[k];
              // spring: gamma E (||C|| / 2) (ln lambda / lambda)^Ave N
              double spring =
                half_gE * area * 0.5 * (ma[M::spring] + mb[M::spring]);
              double Ns[3] = {N[0], N[1], N[2]};
              if (coefficients.pair_spring)
                {
                  // the pair's stretch and material direction
                  const double *Xa = ma + M::position;
                  const double *Xb = mb + M::position;
                  double d[3] = {Xb[0] - Xa[0], Xb[1] - Xa[1], Xb[2] - Xa[2]};
                  const double l =
                    std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
                  const double lambda = l * inv_d;
                  spring = half_gE * area * std::log(lambda) / lambda;
                  for (unsigned int i = 0; i < 3; ++i)
                    Ns[i] = d[i] / l;
                }
              // upwinding (67)-(68) on W_b - W_a
              const double s = s0 * (ma[M::density] + mb[M::density]) * area;
              const double dW[3] = {Wb[0] - Wa[0],
                                    Wb[1] - Wa[1],
                                    Wb[2] - Wa[2]};
              const double ndW   = N[0] * dW[0] + N[1] * dW[1] + N[2] * dW[2];
              double       d_ab  = 0.;
              for (unsigned int i = 0; i < 3; ++i)
                {
                  const double D = s * (cs * dW[i] + cpcs * ndW * N[i]);
                  f[i] += spring * Ns[i] + D;
                  d_ab += dW[i] * D;
                }
              dissipation += (b < n) ? d_ab : 0.5 * d_ab;
              for (unsigned int i = 0; i < 3; ++i)
                force[3 * a + i] += f[i];
              if (b < n)
                for (unsigned int i = 0; i < 3; ++i)
                  force[3 * b + i] -= f[i];
            }
        }
      return dissipation;
    }
  } // namespace pair_loops
} // namespace alesph
