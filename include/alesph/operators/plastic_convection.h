#pragma once

#include <alesph/discretisation/pair_graph.h>
#include <alesph/discretisation/row_exchange.h>
#include <alesph/operators/boundary_conditions.h>
#include <alesph/operators/plastic_remap.h>
#include <alesph/physics/hencky_plasticity.h>
#include <alesph/physics/thermo_plasticity.h>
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
                      const bool                    in_stages,
                      const bool                    energy_consistent = false,
                      const bool volumetric_consistent                = false)
        : remap(kind)
        , increment_kind(increment)
        , in_stages(in_stages)
        , consistent(energy_consistent)
        , volumetric(energy_consistent && volumetric_consistent)
    {
    }

    /** Plastic remap energy = consistent (ours, not in the paper): the
     * corrector (74) is followed by the correction of the stored energy
     * that start_step(), add_stage_work() and convect() describe. */
    bool
    energy_consistent() const
    {
      return consistent;
    }

    /** Volumetric convection energy = consistent (ours, with Plastic remap
     * energy = consistent): convect() also scales each particle's F_Phi
     * isotropically, see there. */
    bool
    volumetric_consistent() const
    {
      return volumetric;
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
     * this rank's change of the stored (Hencky) energy of @p model.
     *
     * With Plastic remap energy = consistent (ours) every owned particle
     * but the dummies then has its deviatoric elastic stretches scaled
     * (HenckyPlasticity::scale_elastic_deviator) so that the deviatoric
     * stored energy its convection changed over the step, the stages'
     * work at the fixed plastic state plus this remap's change, is the
     * flux dt T_a: the convection of the plastic state through the
     * particles then moves deviatoric energy between them and makes none,
     * as the exact convection does. Where the target is negative the
     * deviator is removed (the rest is not reached).
     *
     * With Volumetric convection energy = consistent (ours) each such
     * particle's F_Phi (and F) is then scaled by s, J by s^3, so that the
     * volumetric energy kappa / 2 (ln J)^2 its convection changed, the
     * stages' volumetric work plus the scaling's change, is the flux dt
     * T^vol_a of that energy at t^n (start_step()); ln J keeps its sign
     * (the root of the energy on the particle's side of J = 1), a negative
     * target gives J = 1, and one step changes ln J by at most 1e-3
     * (what is not reached: last_volumetric_unreached()). The deviatoric
     * elastic stretches do not change (b_e goes to s^2 b_e). The energy it
     * adds: last_volumetric_correction(). Needs F_Phi of @p fields and
     * rederiving the state after it. */
    double
    convect(const double              dt,
            const PairGraph          &graph,
            const BoundaryConditions &boundary,
            const HenckyPlasticity   &model,
            State                    &fields);

    /**
     * Plastic remap energy = consistent, at t^n (after gradients()): the
     * deviatoric stored energy psi' = mu dev(ln V_e) : dev(ln V_e) (per
     * unit material volume, at F^n and the plastic state of t^n; the part
     * of the Hencky energy that C_p^{-1} sets) of every owned particle,
     * ghosted, and its conservative pair flux, the flux of the J_Psi
     * equation (47d) carrying psi' as (47e) carries the entropy (the
     * stored-energy flux psi' H_Psi^T W of the energy conservation law
     * behind (9)): T_a = sum_b 1/2 (psi'_a g_a . C_ab - psi'_b g_b .
     * C_ba), g = H_Psi^T W, which sums to zero over the body (W . N = 0 on
     * its faces). Zeroes the stage work. Collective.
     */
    void
    start_step(const PairGraph          &graph,
               const BoundaryConditions &boundary,
               const HenckyPlasticity   &model,
               State                    &fields);

    /**
     * Plastic remap energy = consistent, at each stage (after its right
     * hand side): add @p weight_dt times the deviatoric power of the
     * stage's convection of F at the fixed plastic state of the particle,
     * psi' dJ_Psi/dt Omega + Omega J_Psi dev(tau) : A F_Phi^{-1},
     * A = grad v_hat - grad v - F grad W (what (47b)-(47c) change F by
     * beyond the material's deformation grad v F_Psi^{-1}: the referential
     * rate of F is (grad v_hat - F grad W) F_Psi^{-1}). With Q = P H_Psi =
     * P_chi - p_X (x) g: J_Psi P : A F_Psi^{-1} = Q : A, tau = P F^T =
     * Q F_Phi^T / J_Psi; the pressure part (tr tau / 3) tr(A F_Phi^{-1})
     * J_Psi is left out (the volumetric energy depends on F alone, which
     * the remap does not touch). With @p density rho_X. @p thermo, the
     * thermo-plastic model whose deviatoric part @p model is (nullptr for
     * Hencky plasticity), gives the volumetric energy of the volumetric
     * column at the particle's entropy (last_volumetric_work()).
     * Multirate: @p nodes, the level's nodes (the others are not
     * visited); with @p thermo, @p graph is then the level's restricted
     * graph (MultirateLevels::all), over which the entropy flux is summed.
     */
    void
    add_stage_work(const double                     weight_dt,
                   const PairGraph                 &graph,
                   const BoundaryConditions        &boundary,
                   const HenckyPlasticity          &model,
                   const double                     density,
                   const State                     &fields,
                   const ThermoPlasticity          *thermo = nullptr,
                   const std::vector<unsigned int> *nodes  = nullptr);

    /** The stored energy the last convect() added by its correction
     * (Plastic remap energy = consistent; this rank) [J]. */
    double
    last_correction() const
    {
      return correction;
    }
    /** The deviatoric stored energy the last step's convection of the
     * plastic state made on this rank, sum_a of the stages' work and the
     * remap's change with the correction [J] (sum_a dt T_a, zero up to
     * round-off, where every target is reached), and the sum of the
     * stages' |work| that scales it. */
    double
    last_convection_residual() const
    {
      return residual;
    }
    double
    last_convection_work() const
    {
      return work_scale;
    }
    /** The volumetric stored energy the stages' convection of F made over
     * the last step on this rank [J]: sum_a of psi_vol dJ_Psi/dt Omega +
     * Omega J_Psi (tr tau / 3) tr(A F_Phi^{-1}), psi_vol = kappa / 2 (ln
     * J)^2; with thermo-plasticity the volumetric and thermal part, with
     * the energy the convection of the entropy (47e) makes: (e_v - theta
     * eta_X) Omega dJ_Psi/dt + Omega J_Psi (tr tau / 3) tr(A F_Phi^{-1})
     * + theta T^eta_a, e_v = ThermoPlasticity::volumetric_energy(J, eta_X)
     * and T^eta_a the convective entropy flux of (47e) at the stage. The
     * exact convection makes none; the remap cannot act on it
     * (J_e = det F), so with the deviatoric part made conservative it is
     * what the convection still adds to the energy balance. */
    double
    last_volumetric_work() const
    {
      return volumetric_work;
    }
    /** The stored energy the volumetric scaling of the last convect() added
     * on this rank [J] (Volumetric convection energy = consistent). */
    double
    last_volumetric_correction() const
    {
      return volumetric_correction;
    }
    /** The volumetric energy the last step's convection of F made on this
     * rank with the scaling, less the flux, over the particles whose target
     * was reached: sum_a (stages' work + the scaling's change - dt
     * T^vol_a), zero up to round-off. */
    double
    last_volumetric_residual() const
    {
      return volumetric_residual;
    }
    /** The energy the last step's scaling could not remove on this rank
     * (targets below zero, where J = 1 is taken) [J]. */
    double
    last_volumetric_unreached() const
    {
      return volumetric_unreached;
    }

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

    /**
     * Multirate time stepping (ours, not in the paper; doc/multirate.md):
     * (72) at the start of a level's step for its owned @p nodes only, over
     * the level's restricted pair graph @p restricted (time/multirate.h:
     * every pair of those nodes). The values of the graph's touched nodes
     * (the level's rows and their owned neighbours) go into
     * fields.plastic_ghosted (ghosts exchanged: collective), the gradients
     * into @p scratch (30 per owned node, resized), then into
     * fields.plastic_gradient for @p nodes; the other nodes' gradients
     * keep the values of their own level's step. Centred increments only
     * (the upwind one reads the neighbours' values of the step's start).
     */
    void
    level_gradients(const PairGraph                 &restricted,
                    const std::vector<unsigned int> &nodes,
                    State                           &fields,
                    std::vector<double>             &scratch,
                    RowExchange                     *exchange = nullptr) const;

    /** Multirate: the corrector (74) of convect() over @p dt for the owned
     * @p nodes (a level's, at the end of its step), Plastic remap energy =
     * free; returns this rank's change of their stored energy. */
    double
    convect_nodes(const double                     dt,
                  const std::vector<unsigned int> &nodes,
                  const PairGraph                 &graph,
                  const BoundaryConditions        &boundary,
                  const HenckyPlasticity          &model,
                  State                           &fields);
    /**
     * Multirate with Plastic remap energy = consistent (ours,
     * doc/multirate.md, "The consistent remap energy"), at the start of
     * level l's step of length @p h (after level_gradients()): psi' of
     * the touched nodes of @p all (the level's pairs; a coarser
     * neighbour's at its extrapolated F and the plastic state of its own
     * step's start), ghosted (collective), then the flux T_a of
     * start_step() over @p all for the level's @p nodes, and over @p up
     * (their pairs with finer nodes) the estimate h T_a^up of those pairs
     * that the finer steps' impulse replaces at the step's end; the
     * coarser neighbours @p coarser (owned, of every coarser level) get h
     * times their flux over @p all, the impulse of their pairs with this
     * level's nodes (refluxed as the pair forces are). Zeroes the stage
     * work of @p nodes.
     */
    void
    level_start_step(const double                                  h,
                     const PairGraph                              &all,
                     const PairGraph                              &up,
                     const std::vector<unsigned int>              &nodes,
                     const std::vector<std::vector<unsigned int>> &coarser,
                     const BoundaryConditions                     &boundary,
                     const HenckyPlasticity                       &model,
                     State                                        &fields,
                     RowExchange *exchange = nullptr);
    /** Multirate, consistent: start a macro step on @p graph (zeroes the
     * flux impulses, the correction and the volumetric work). */
    void
    multirate_start(const PairGraph &graph);
    /** Multirate, consistent: the corrections of the macro step so far,
     * the stored energy the flux impulses moved (their sum over this
     * rank's particles; the sum over the body is zero up to round-off,
     * tests/conservation) and the sum of their magnitudes. */
    double
    multirate_correction() const
    {
      return step_correction;
    }
    double
    multirate_flux_sum() const
    {
      return flux_sum;
    }
    double
    multirate_flux_magnitude() const
    {
      return flux_magnitude;
    }
    /** Drop the pair flux T_a in the multirate corrections (a test's
     * switch: the energy balance then moves, tests/conservation). */
    void
    set_multirate_flux(const bool on)
    {
      use_flux = on;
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

    /** Volumetric convection energy = consistent, for owned particle @p a
     * of referential mass measure @p w_a (Omega J_Psi): scale F_Phi (and
     * F) isotropically so that the volumetric energy kappa / 2 (ln J)^2 the
     * convection of F left at a (its stages' work_vol plus the scaling's
     * change) is @p impulse, the flux's over the step; ln J keeps its
     * sign and changes by at most max_volumetric_step. Books the
     * correction, the residual and what is not reached. Shared by
     * convect() and the multirate levels' remaps. */
    void
    correct_volumetric(const unsigned int      a,
                       const double            impulse,
                       const double            w_a,
                       const HenckyPlasticity &model,
                       State                  &fields);

    /** Volumetric convection energy = consistent: the largest change of
     * ln J the scaling makes in one step. */
    static constexpr double max_volumetric_step = 1e-3;
    PlasticRemap            remap;
    PlasticRemap::Increment increment_kind = PlasticRemap::Increment::centred;
    bool                    in_stages      = false;
    bool                    consistent     = false;
    bool                    volumetric     = false;
    /** Plastic remap energy = consistent: psi^n (ghosted), the flux T_a of
     * start_step() and the stage work of add_stage_work() per owned
     * particle, and the last correction [J]. */
    State::Vector       psi;
    std::vector<double> flux, work;
    /** With thermo-plasticity: the stage's convective entropy flux of
     * (47e) per owned particle (add_stage_work()). */
    std::vector<double> entropy_flux;
    /** Volumetric convection energy = consistent: psi_vol^n (ghosted), its
     * pair flux T^vol_a and the stages' volumetric work per owned
     * particle, the last scaling's energy and residual. */
    State::Vector       psi_vol;
    std::vector<double> flux_vol, work_vol;
    double              volumetric_correction = 0., volumetric_residual = 0.,
           volumetric_unreached = 0.;
    double correction = 0., residual = 0., work_scale = 0.;
    double volumetric_work = 0.;
    /** Plastic remap split = stages: the increments of t^n (10 per owned
     * particle), which particles have one, and the stage's base states. */
    std::vector<double>                  stage_increment;
    std::vector<char>                    stage_active;
    std::vector<HenckyPlasticity::State> base;
    unsigned long                        limited = 0;
    /** Multirate, consistent: per owned node, the estimate h T^up of its
     * pairs with finer nodes and the impulse the finer steps gave them
     * (level_start_step()), a scratch of the pair loops; the macro step's
     * correction, flux impulses' sum and magnitude; the test's switch. */
    std::vector<double>       flux_up, flux_fine, flux_scratch;
    std::vector<char>         flux_mark;
    std::vector<unsigned int> flux_list;
    double step_correction = 0., flux_sum = 0., flux_magnitude = 0.;
    bool   use_flux = true;
    /** The flux T_a of the half-list pairs of @p graph's rows into
     * @p out (the rows' and their owned neighbours' entries; zeroed
     * first), with psi' of psi. */
    void
    pair_flux(const PairGraph     &graph,
              const State         &fields,
              const State::Vector &energy,
              double              *out) const;
    /** The same for the volumetric energy (Volumetric convection energy =
     * consistent). */
    std::vector<double> flux_vol_up, flux_vol_fine;
  };
} // namespace alesph
