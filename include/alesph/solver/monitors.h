#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace alesph
{
  /** Global quantities of one monitor row (see README, monitors.csv). */
  struct Monitors
  {
    double       time            = 0;
    unsigned int step            = 0;
    double       dt              = 0;
    double       kinetic_energy  = 0;
    double       internal_energy = 0;
    double       total_energy    = 0;
    /** Rate (64) of numerical dissipation, RK3-weighted mean over the last
     * step [W]. */
    double numerical_dissipation = 0;
    /** Ballistic energy (31): K + sum J_Psi E - theta_R sum eta_chi [J]. */
    double ballistic_energy = 0;
    /** Time integral of the above since t = 0 [J]. */
    double accumulated_numerical_dissipation = 0;
    /** Whether the run tracks its energy balance: external_work and
     * energy_balance are written only then (EnergyBudget::classify(): not
     * where prescribed temperatures, strains or dummy particles put in
     * energy that is not counted). */
    bool energy_tracked = true;
    /** Work done on the body since t = 0 by the prescribed velocities
     * (support reactions), body forces, tractions, heat fluxes and entropy
     * sources [J]. */
    double external_work = 0;
    /** Accumulated plastic dissipation sum_a Omega_a J_Psi tau_bar Delta
     * gamma of the return mapping (73) [J] (0 for elastic models), with
     * ALE that of the return after the remap too (its share:
     * plastic_dissipation_after_remap). */
    double plastic_dissipation = 0;
    /** E + D_num + D_plastic + D_return - W_ext - W_projection - E(0) [J],
     * D_plastic only without heat (EnergyBudget::balance()). */
    double energy_balance      = 0;
    double linear_momentum[3]  = {0, 0, 0};
    double angular_momentum[3] = {0, 0, 0};
    /** Per probe: ux, uy, uz, twist. */
    std::vector<double> probes;
    /** Scenes with an exact solution: relative L2 errors of v, P, theta. */
    std::vector<double> errors;
    /** Formulation-specific columns after the errors, in the order of
     * Solver::extra_monitor_names(): ALE plasticity: plastic_remap_energy
     * (the change of stored energy the remap (74) made, accumulated [J])
     * and plastic_dissipation_after_remap (the share of
     * plastic_dissipation of the return after the remap, accumulated [J]),
     * remap_return_loss (what that return removed beyond its dissipation:
     * EnergyBudget::add_return_loss(), in the balance [J]),
     * with Plastic remap energy = consistent also plastic_remap_correction
     * (the part of plastic_remap_energy its correction made [J]) and
     * volumetric_convection_work (the volumetric stored energy the
     * convection of F made, accumulated [J]: what the convection still adds
     * to energy_balance);
     * solved ALE motion: material_motion_dissipation (what the upwinding
     * (67) of (41) took from the material motion, accumulated [J]; not
     * part of the physical energy); plasticity: min_neighbour_distance_ratio
     * (the particle regularity: smallest |x_b - x_a| / |chi_b - chi_a| over
     * the neighbour pairs at the start of the last step); thermo-plasticity:
     * max_temperature (the hottest particle [K]); with the angular
     * momentum projection: projection_work (EnergyBudget::
     * projection_work() [J]). */
    std::vector<double> extra;
  };

  /** monitors.csv: header and one row per monitor interval, rank 0 only. */
  class MonitorWriter
  {
  public:
    /** The header line (without its newline) that open() writes for these
     * columns. */
    static std::string
    header(const std::vector<std::string> &probe_names,
           const bool                      with_errors         = false,
           const bool                      with_region_errors  = false,
           const std::vector<std::string> &extra_names         = {},
           const bool                      with_energy_balance = true);

    /** Create @p filename with the header line @p header_line. */
    void
    open(const std::string &filename, const std::string &header_line);

    void
    open(const std::string              &filename,
         const std::vector<std::string> &probe_names,
         const bool                      with_errors         = false,
         const bool                      with_region_errors  = false,
         const std::vector<std::string> &extra_names         = {},
         const bool                      with_energy_balance = true);

    /** What cut_back() dropped. */
    struct Cut
    {
      /** Rows of a step after the checkpoint's. */
      unsigned int after = 0;
      /** Incomplete rows: another number of fields than the header, a field
       * that is not a number, or a last line without its newline. */
      unsigned int torn = 0;
      /** The step of the last row kept (0 if none). */
      unsigned long last_step = 0;
    };

    /**
     * Cut @p filename back for a resume from the checkpoint of step
     * @p step: keep its header and the complete rows of steps up to
     * @p step, drop the others (a killed run may have written later rows,
     * and a torn last one). The file is rewritten atomically, and only when
     * something is dropped. @p expected_header is the header this run
     * writes (header()); empty: the file's own.
     *
     * @throws InputError naming "--resume" and @p filename if the file is
     * missing or its header is not @p expected_header (a foreign file);
     * OutputError if it cannot be rewritten.
     */
    static Cut
    cut_back(const std::string &filename,
             const std::string &expected_header,
             const unsigned int step);

    /** Continue @p filename after a restart: cut_back() with the file's
     * own header (Solver::resume() has cut it already with this run's
     * header), then append. */
    void
    resume(const std::string &filename, const unsigned int step);
    void
    write(const Monitors &m);
    bool
    is_open() const
    {
      return file != nullptr;
    }
    ~MonitorWriter();

    static std::vector<std::string>
    probe_quantities()
    {
      return {"ux", "uy", "uz", "twist"};
    }

  private:
    std::FILE  *file = nullptr;
    std::string path; ///< the file's name, for messages
  };
} // namespace alesph
