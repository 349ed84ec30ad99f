#pragma once

#include <alesph/discretisation/pair_graph.h>
#include <alesph/operators/boundary_conditions.h>
#include <alesph/operators/plastic_remap.h>
#include <alesph/physics/hencky_plasticity.h>
#include <alesph/state/state.h>

#include <vector>

namespace alesph
{
  /**
   * The ALE remap of the plastic state, Algorithm 1 step 12 and (71)-(74),
   * as a part of its own (issue 21, item 7): what a particle fixed in the
   * referential configuration convects while the material flows through
   * it. It holds the choices (I - ALE motion/Plastic remap: what is
   * convected, PlasticRemap; Plastic remap gradient: the paper's centred
   * increment or the upwind one; Plastic remap split: after the step, the
   * paper's predictor-corrector, or inside the stages) and the counter of
   * shortened remaps; Solver calls it and books the stored energy each call
   * changes (the column plastic_remap_energy).
   *
   * A step with the paper's split: gradients() at t^n, the stages, then
   * convect() with the W of t^n+1. With the split in the stages:
   * gradients() and prepare_stages() at t^n, set_stage_base() before each
   * stage's return, which starts from stage_base() instead of the plastic
   * state of t^n.
   */
  class PlasticConvection
  {
  public:
    PlasticConvection() = default;

    PlasticConvection(const PlasticRemap::Kind      kind,
                      const PlasticRemap::Increment increment,
                      const bool                    in_stages)
        : remap(kind)
        , increment_kind(increment)
        , in_stages(in_stages)
    {
    }

    /** The remap splits into the stages (Plastic remap split = stages). */
    bool
    split_in_stages() const
    {
      return in_stages;
    }

    /** (72): the corrected gradients of the convected values (PlasticRemap)
     * of the plastic state of @p fields at t^n, into
     * fields.plastic_gradient (the values, ghosted, into
     * fields.plastic_ghosted). Collective. */
    void
    gradients(const PairGraph &graph, State &fields) const;

    /** The corrector (74) over @p dt with the W, F_Psi and J_Psi of
     * @p fields (t^n+1) on every owned particle but the dummies: C^{n+1} =
     * C^int + dt [grad C]^n g, g = F_Psi^{-1} W (the material velocity
     * seen from the fixed particle), and the choice's safeguards. Returns
     * this rank's change of the stored (Hencky) energy of @p model. */
    double
    convect(const double              dt,
            const PairGraph          &graph,
            const BoundaryConditions &boundary,
            const HenckyPlasticity   &model,
            State                    &fields);

    /** Plastic remap split = stages: the increments over @p dt at t^n;
     * returns this rank's change of the stored energy they would make at
     * F^n. */
    double
    prepare_stages(const double              dt,
                   const PairGraph          &graph,
                   const BoundaryConditions &boundary,
                   const HenckyPlasticity   &model,
                   const State              &fields);

    /** Plastic remap split = stages: the base of each owned particle's
     * return, the plastic state of t^n remapped over @p fraction of the
     * step (the increment is linear in it). */
    void
    set_stage_base(const double fraction, const State &fields);

    /** The base state set_stage_base() left for owned particle @p a. */
    const HenckyPlasticity::State &
    stage_base(const unsigned int a) const
    {
      return base[a];
    }

    /** How many remaps on this rank were shortened to keep C_p^{-1}
     * positive definite (plastic_metric only); kept by the checkpoint. */
    unsigned long
    n_limited() const
    {
      return limited;
    }
    void
    set_n_limited(const unsigned long n)
    {
      limited = n;
    }

  private:
    /** The increment dt [grad C]^n g of owned particle @p a at the W,
     * F_Psi, J_Psi of @p fields into @p d (10); false where g = 0. */
    bool
    increment(const unsigned int a,
              const double       dt,
              const PairGraph   &graph,
              const State       &fields,
              double            *d) const;

    PlasticRemap            remap;
    PlasticRemap::Increment increment_kind = PlasticRemap::Increment::centred;
    bool                    in_stages      = false;
    /** Plastic remap split = stages: the increments of t^n (10 per owned
     * particle), which particles have one, and the stage's base states. */
    std::vector<double>                  stage_increment;
    std::vector<char>                    stage_active;
    std::vector<HenckyPlasticity::State> base;
    unsigned long                        limited = 0;
  };
} // namespace alesph
