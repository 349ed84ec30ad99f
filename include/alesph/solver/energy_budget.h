#pragma once

#include <deal.II/base/mpi.h>

#include <alesph/discretisation/pair_graph.h>
#include <alesph/operators/boundary_conditions.h>
#include <alesph/scenes/scene.h>
#include <alesph/state/state.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace alesph
{
  /**
   * Where the energy of a run goes: the numerical dissipation (64) of the
   * upwinding (RK-weighted rate and its time integral), the plastic
   * dissipation, and the external work of prescribed velocities (support
   * reactions) and body forces, so that
   * E + D_num + D_plastic - W_ext = E(0). Saved and restored with the RK
   * base state.
   */
  class EnergyBudget
  {
  public:
    /** How the energy-growth check sees the body: closed (E <= E(0)),
     * work_tracked (E - W_ext <= E(0)), or unchecked. */
    enum class Accounting
    {
      closed,
      work_tracked,
      unchecked
    };

    /** Energy enters through prescribed velocities, body forces, face
     * tractions, temperatures, heat fluxes, strains and sources: W_ext is
     * tracked (work_tracked) where the inputs are mechanical only, in
     * every formulation; the energy balance and its check are off
     * (unchecked) where heat, prescribed strains or dummy particles put in
     * energy that W_ext does not count (unchecked_reason() says which). */
    void
    classify(const Scene &scene, const bool thermal);

    /** Why the balance is not closed (empty where it is). */
    const std::string &
    unchecked_reason() const
    {
      return reason;
    }

    Accounting
    accounting() const
    {
      return mode;
    }

    /**
     * Power of the support reactions and body forces at the stage state:
     * sum over driven nodes of v . R with the reaction R = d(m v_D)/dt - f
     * (the rate of the node's momentum the condition imposes less the
     * force of the stage), plus @p body_power = sum over nodes of v . f
     * (body forces, face tractions); needs the forces of that stage.
     *
     * Total Lagrangian: m = rho Omega is constant, R = m dv_D/dt - f.
     * ALE: the node's momentum is Omega J_Psi rho v (the p_chi of (47a)),
     * so R = rho (Omega J_Psi dv_D/dt + (Omega dJ_Psi/dt) v_D) - f with
     * Omega dJ_Psi/dt from (47d) (@p mass_rate: the integrated rate of
     * J_Psi per node, as State::rate_J_psi; nullptr where J_Psi does not
     * change) and v_D at the node's material point Psi (Algorithm 1 step
     * 9 imposes it there). The energy identity of the semi-discrete ALE
     * system has the node's kinetic energy Omega J_Psi rho |v|^2 / 2, whose
     * rate is v . d(Omega p_chi)/dt - rho |v|^2 Omega dJ_Psi / 2 dt: the
     * condition's share of it is v . R.
     *
     * dv_D/dt by a central difference of the prescribed data (one-sided,
     * second order, before t = eps: the data need not exist for t < 0),
     * eps = 1e-7 @p time_scale.
     */
    double
    external_power(const State              &state,
                   const BoundaryConditions &boundary,
                   const PairGraph          &graph,
                   const double              rho,
                   const double              t,
                   const double              time_scale,
                   const double              body_power,
                   const double             *mass_rate = nullptr,
                   const unsigned char      *level     = nullptr,
                   const unsigned int        only      = 0) const;

    /** Record stage @p stage's local dissipation rate and external power. */
    void
    set_stage(const unsigned int stage,
              const double       dissipation,
              const double       power)
    {
      stage_dissipation[stage] = dissipation;
      stage_power[stage]       = power;
    }

    /** Record stage @p stage's power of the angular momentum projection's
     * force correction (local; MomentumProjection::project_stage_forces())
     * (a run with the projection). */
    void
    set_stage_projection(const unsigned int stage, const double power)
    {
      projection_on           = true;
      stage_projection[stage] = power;
    }
    /** The work of the angular momentum projection's force correction
     * since t = 0 [J]: it keeps the momenta exact and changes the energy by
     * what no pair force does (+2.5% of E(0) by 0.2 s on the rotating
     * column, +7.7% with the ALE motion); in the balance like W_ext. */
    double
    projection_work() const
    {
      return projection;
    }

    /** Sum the stages over ranks with the integrator's weights and
     * accumulate over the step @p dt. */
    void
    finish_step(const double dt, const double *weights, MPI_Comm comm);
    /** finish_step() of a multirate macro step @p dt (multirate_step.cc):
     * the local numerical dissipation and external work already integrated
     * over its levels' steps; sums them over ranks. */
    void
    finish_macro_step(const double dt,
                      const double dissipation,
                      const double work,
                      MPI_Comm     comm);

    /** Add work done on the body outside the stages (global) [J]: the
     * kinetic energy the essential conditions remove (or add) at t = 0,
     * when they are first imposed on the initial velocity (the Taylor
     * bar's wall layer). */
    void
    add_external_work(const double w)
    {
      work += w;
      max_work = std::max(max_work, std::abs(work));
    }
    /** Add the stored-energy change of a plastic remap (74) (global) [J]. */
    void
    add_remap_energy(const double e)
    {
      remap += e;
    }
    double
    remap_energy() const
    {
      return remap;
    }
    /** Add the part of a remap's stored-energy change (global) [J] that
     * the stored-energy correction of Plastic remap energy = consistent
     * made (in remap_energy() too). */
    void
    add_remap_correction(const double e)
    {
      remap_correction += e;
    }
    double
    plastic_remap_correction() const
    {
      return remap_correction;
    }
    /** Add the volumetric stored energy the convection of F made in a step
     * (global) [J] (PlasticConvection::last_volumetric_work()). */
    void
    add_volumetric_convection(const double e)
    {
      volumetric_convection += e;
    }
    double
    volumetric_convection_work() const
    {
      return volumetric_convection;
    }
    /** The stored energy the volumetric correction of I - ALE
     * motion/Volumetric convection energy = consistent (ours) added, since
     * t = 0 [J]. */
    void
    add_volumetric_correction(const double e)
    {
      volumetric_correction += e;
    }
    double
    volumetric_convection_correction() const
    {
      return volumetric_correction;
    }
    /** Add the material motion's upwinding dissipation of a step (global,
     * RK-weighted) [J]. */
    void
    add_material_dissipation(const double d)
    {
      material += d;
    }
    double
    material_dissipation() const
    {
      return material;
    }
    /** Add the plastic dissipation of a step (global) [J]: the return
     * mapping's (73) of the stages. */
    void
    add_plastic_dissipation(const double d)
    {
      plastic += d;
    }
    /** Record that @p d of the plastic dissipation added last (global)
     * [J] came from the return at dt = 0 after a plastic remap (74) (the
     * corrector's return: the remapped state outside the yield surface is
     * brought back to it). It is the material's flow that the paper's
     * predictor-corrector splits off: with the remap in the stages
     * (Plastic remap split = stages) the stage returns dissipate it and
     * the total is the same to 0.2% (doc/ale_plasticity.md). */
    void
    add_remap_dissipation(const double d)
    {
      remap_dissipation += d;
    }
    double
    plastic_remap_dissipation() const
    {
      return remap_dissipation;
    }
    /** Add the stored energy a return at dt = 0 (after the remap (74),
     * or after the heating) removed beyond the plastic dissipation it
     * booked (global) [J] (ours, not in the paper). Such a return starts
     * from a stored state, the remapped one, not from a trial state of the
     * stages: its energy drop is tau_bar_trial Delta gamma - 3/2 mu
     * Delta gamma^2 + 3 mu Delta gamma^2 = tau_bar Delta gamma + 3/2 mu
     * Delta gamma^2 per unit material volume (radial return), of which
     * tau_bar Delta gamma is the material's dissipation (73) and the rest
     * the energy of the remapped state's excess over the yield surface: a
     * splitting error of the predictor-corrector (73)-(74), O(dt) over a
     * run (doc/ale_plasticity.md, "The return after the remap"). It is in
     * the balance, apart from the plastic dissipation. */
    void
    add_return_loss(const double e)
    {
      return_loss += e;
    }
    double
    remap_return_loss() const
    {
      return return_loss;
    }

    /**
     * The energy balance E + D_num + D_plastic + D_return - W_ext -
     * W_projection - E(0) (D_return: remap_return_loss()) at
     * total energy @p total [J], zero up to the discretisation error of
     * the energy the scheme does not conserve by construction (the time
     * integration, the plastic remap). With heat (@p thermal) the plastic
     * dissipation is in E already, as heat (Algorithm 1 step 11), and is
     * not added. Meaningful where accounting() is not unchecked.
     */
    double
    balance(const double total) const
    {
      return total + accumulated - work - projection - initial_energy +
             return_loss + (thermal_model ? 0. : plastic);
    }

    void
    save();
    void
    restore();

    double
    dissipation_rate() const
    {
      return rate;
    }
    double
    accumulated_dissipation() const
    {
      return accumulated;
    }
    double
    plastic_dissipation() const
    {
      return plastic;
    }
    double
    external_work() const
    {
      return work;
    }
    /** The energy the last step exchanged, |Delta W_ext| + Delta D_num +
     * Delta D_plastic + |Delta W_projection| [J]: the growth check allows
     * the balance the time
     * integration error of one step, at most this (the
     * first step of a face set in motion from rest is off by some percent
     * of its work at CFL 0.9, 0.1% at CFL 0.1). */
    double
    last_step_exchange() const
    {
      return step_exchange;
    }
    /** The largest |W_ext| so far (the scale of the growth check). */
    double
    max_external_work() const
    {
      return max_work;
    }

    /** The accumulated quantities, for a checkpoint, and back. */
    std::vector<double>
    checkpoint_values() const
    {
      return {rate,
              accumulated,
              plastic,
              work,
              max_work,
              initial_energy,
              remap,
              material,
              remap_dissipation,
              projection,
              remap_correction,
              volumetric_convection,
              volumetric_correction,
              return_loss};
    }
    void
    restore_checkpoint_values(const std::vector<double> &v)
    {
      rate           = v.at(0);
      accumulated    = v.at(1);
      plastic        = v.at(2);
      work           = v.at(3);
      max_work       = v.at(4);
      initial_energy = v.at(5);
      remap          = v.at(6);
      material       = v.at(7);
      // (checkpoints of before the remap's dissipation was booked apart)
      remap_dissipation     = v.size() > 8 ? v.at(8) : 0.;
      projection            = v.size() > 9 ? v.at(9) : 0.;
      remap_correction      = v.size() > 10 ? v.at(10) : 0.;
      volumetric_convection = v.size() > 11 ? v.at(11) : 0.;
      volumetric_correction = v.size() > 12 ? v.at(12) : 0.;
      return_loss           = v.size() > 13 ? v.at(13) : 0.;
    }

    /** Total energy at t = 0 [J]. */
    double initial_energy = 0;

  private:
    Accounting  mode = Accounting::closed;
    std::string reason;
    double      stage_dissipation[3]  = {0, 0, 0};
    double      stage_power[3]        = {0, 0, 0};
    double      rate                  = 0;
    double      accumulated           = 0;
    double      plastic               = 0;
    double      remap                 = 0;
    double      remap_dissipation     = 0;
    double      remap_correction      = 0;
    double      volumetric_convection = 0;
    double      volumetric_correction = 0;
    double      return_loss           = 0;
    double      projection            = 0;
    bool        projection_on         = false;
    double      stage_projection[3]   = {0, 0, 0};
    bool        thermal_model         = false;
    double      step_exchange         = 0;
    double      material              = 0;
    double      work                  = 0;
    double      max_work              = 0;
    // at the start of the step
    double accumulated0 = 0, plastic0 = 0, work0 = 0, max_work0 = 0;
    double remap0 = 0, material0 = 0, remap_dissipation0 = 0;
    double remap_correction0 = 0, volumetric_convection0 = 0;
    double volumetric_correction0 = 0, return_loss0 = 0;
    double projection0 = 0;
  };
} // namespace alesph
