#pragma once

#include <alesph/physics/hencky_plasticity.h>

#include <string>

namespace alesph
{
  /**
   * The ALE remap (71)-(74) of the plastic state: what a particle fixed in
   * the referential configuration convects while the material flows
   * through it, as a choice behind one interface (I - ALE motion/Plastic
   * remap). The Solver gathers the corrected gradient (72) of values() at
   * t^n and hands each particle the increment d = dt [grad values]^n g
   * (g = F_Psi^{-1} W at t^n+1) that correct() adds to the state of the
   * return mapping's predictor C_p^{-1,int}, eps_p^int.
   *
   * The choices:
   * - plastic_metric (the paper, (74) as printed): C_p^{-1} itself. Its
   *   entries reach 10-100 where the material has flowed (the Taylor bar's
   *   wall), while the elastic strains are 1e-3: a centred remap's relative
   *   error of 1e-3 is an elastic strain error of the size of the elastic
   *   strain. A centred increment may leave the positive definite cone; it
   *   is then halved until it does not (counted).
   * - elastic_strain (ours): b_e = F C_p^{-1} F^T with the F of t^n+1.
   *   That F is the deformation of the material point that arrives at the
   *   particle, so it carries the convection of F already, and the remap
   *   adds the convection of F to b_e a second time (doc/ale_plasticity.md
   *   measures what it does).
   * - logarithmic (ours): L = ln C_p^{-1}, symmetric and trace-free (det
   *   C_p^{-1} = 1), whose entries are O(1) where those of C_p^{-1} are
   *   O(100), and whose increment is the first-order change of the elastic
   *   logarithmic strain; C_p^{-1} = exp(L + d_L) is symmetric positive
   *   definite with det 1 by construction (the trace of d_L, O(round-off)
   *   from the gradient, is removed), so no safeguard acts.
   *
   * eps_p is convected alike in all three and kept >= 0 (a centred remap
   * can undershoot; Johnson-Cook needs eps_p^N).
   *
   * The increment (I - ALE motion/Plastic remap gradient) is the paper's
   * centred one, d = dt [grad C]^n g with the corrected gradient (72), or
   * (upwind; ours, not in the paper) that plus the pair dissipation
   * dt sum_b |C_ab . g| / (2 Omega_a) (C_b - C_a - grad C_a . (chi_b -
   * chi_a)) along g, which turns the centred difference into the upstream
   * one (upstream: the neighbours b with C_ab . g > 0, the side of chi_a +
   * dt g where C^{n+1} comes from; on a uniform lattice the donor-cell
   * difference), first order, and exact for linear C (the linear part is
   * taken off the jump, which matters next to faces, where sum_b |C_ab .
   * g| (chi_b - chi_a) != 0). doc/ale_plasticity.md ("Remap candidates")
   * measures it on the Taylor bar.
   */
  class PlasticRemap
  {
  public:
    enum class Kind
    {
      plastic_metric,
      elastic_strain,
      logarithmic
    };

    /** The choice named by I - ALE motion/Plastic remap. */
    static Kind
    parse(const std::string &name);

    /** The remap increment: centred (the paper's) or upwind (ours). */
    enum class Increment
    {
      centred,
      upwind
    };

    /** The choice named by I - ALE motion/Plastic remap gradient. */
    static Increment
    parse_increment(const std::string &name);

    /** The values a particle convects (10: 9 of a 3x3 row-major tensor,
     * then eps_p) at deformation @p F. */
    static constexpr unsigned int n_values = 10;

    explicit PlasticRemap(const Kind kind = Kind::plastic_metric)
        : kind(kind)
    {
    }

    Kind
    choice() const
    {
      return kind;
    }

    /** The convected values of @p state at deformation @p F into @p v. */
    void
    values(const double                  *F,
           const HenckyPlasticity::State &state,
           double                        *v) const;

    /** Add the increment @p d (n_values) to @p state at the deformation
     * @p F of t^n+1. Returns false where the increment had to be shortened
     * to keep C_p^{-1} positive definite (plastic_metric only). */
    bool
    correct(const double *F, double *d, HenckyPlasticity::State &state) const;

  private:
    Kind kind;
  };

  namespace tensor
  {
    /** ln A of a symmetric positive definite 3x3 @p A (row-major) into
     * @p L, by its eigen-decomposition. */
    void
    symmetric_log(const double *A, double *L);
    /** exp S of a symmetric 3x3 @p S (row-major) into @p E. */
    void
    symmetric_exp(const double *S, double *E);
  } // namespace tensor
} // namespace alesph
