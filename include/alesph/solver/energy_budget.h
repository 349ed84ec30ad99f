#pragma once

#include <deal.II/base/mpi.h>

#include <alesph/discretisation/pair_graph.h>
#include <alesph/operators/boundary_conditions.h>
#include <alesph/scenes/scene.h>
#include <alesph/state/state.h>

#include <algorithm>
#include <cmath>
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

    /** Energy enters through prescribed velocities, body forces,
     * temperatures, strains and sources: the growth check compares
     * E - W_ext with E(0) where W_ext is tracked (total Lagrangian,
     * mechanical inputs only) and is off otherwise. */
    void
    classify(const Scene &scene, const bool ale, const bool thermal);

    Accounting
    accounting() const
    {
      return mode;
    }

    /**
     * Power of the support reactions and body forces at the stage state
     * (total Lagrangian): sum over driven nodes of v . (m dv_D/dt - T - f)
     * plus @p body_power = sum over nodes of v . f; needs the forces of
     * that stage. dv_D/dt by a central difference of the prescribed data
     * (one-sided, second order, before t = eps: the data need not exist
     * for t < 0), eps = 1e-7 @p time_scale.
     */
    double
    external_power(const State              &state,
                   const BoundaryConditions &boundary,
                   const PairGraph          &graph,
                   const double              rho,
                   const double              t,
                   const double              time_scale,
                   const double              body_power) const;

    /** Record stage @p stage's local dissipation rate and external power. */
    void
    set_stage(const unsigned int stage,
              const double       dissipation,
              const double       power)
    {
      stage_dissipation[stage] = dissipation;
      stage_power[stage]       = power;
    }

    /** Sum the stages over ranks with the integrator's weights and
     * accumulate over the step @p dt. */
    void
    finish_step(const double dt, const double *weights, MPI_Comm comm);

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
    /** Add the plastic dissipation of a step (global) [J]. */
    void
    add_plastic_dissipation(const double d)
    {
      plastic += d;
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
              material};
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
    }

    /** Total energy at t = 0 [J]. */
    double initial_energy = 0;

  private:
    Accounting mode                 = Accounting::closed;
    double     stage_dissipation[3] = {0, 0, 0};
    double     stage_power[3]       = {0, 0, 0};
    double     rate                 = 0;
    double     accumulated          = 0;
    double     plastic              = 0;
    double     remap                = 0;
    double     material             = 0;
    double     work                 = 0;
    double     max_work             = 0;
    // at the start of the step
    double accumulated0 = 0, plastic0 = 0, work0 = 0, max_work0 = 0;
    double remap0 = 0, material0 = 0;
  };
} // namespace alesph
