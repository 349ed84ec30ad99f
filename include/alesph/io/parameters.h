#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <array>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace alesph
{
  class ParameterDeclarations;
  class SceneModel;
  class AleMotion;

  /**
   * The parameters of one run, in lettered subsections (step-69 style) so a
   * prm file reads in order. Each entry is declared once, in
   * declare_parameters() (source/io/parameters.cc), with its default, unit,
   * documentation and pattern, bound to the member it sets; the scenes and
   * the ALE motion declare their own (source/scenes/). Build one with
   * parse_parameters(); a default-constructed object holds the defaults.
   */
  struct RunParameters
  {
    /** The defaults of every parameter (the same as parse_parameters("")). */
    RunParameters();

    // A - Scene
    /** Name of a registered scene (scene_registry). */
    std::string scene;
    /** M1 | M2 | M3 (the paper's scenes; M4 | M5 for the column and copper
     * bar scenes, ours): the particle count. */
    std::string resolution;
    /** Gravitational acceleration g: body force rho_X g per unit material
     * volume, any scene [m/s^2]. */
    dealii::Point<3> gravity;
    /** Extra probes, "NAME: x, y, z; ..." (parse_probe_points()). */
    std::string probe_points;

    // B - Material
    std::string material;
    double      density;
    double      young;
    double      poisson;
    double      conductivity;
    double      specific_heat;
    double      expansion;
    double      theta_R;
    double      mg_q;
    // Hencky von Mises plasticity, Johnson-Cook hardening (24)-(26)
    double yield_stress;
    double hardening_modulus;
    double hardening_exponent;
    double rate_coefficient;
    double reference_rate;
    double softening_exponent;
    double transition_temperature;
    double melting_temperature;

    // C - Discretisation
    /** sph | fv: which builder makes the pair graph (doc/fv.md). */
    std::string method;
    std::string formulation;
    std::string kernel;
    double      h_over_dx;
    std::string correction;
    std::string reconstruction;
    bool        boundary_consistent;
    double      stabilisation;
    /** Ours (doc/forms.md): none | fickian, the shifting velocity c of the
     * velocity-shifting form (19) (C - Discretisation/Shifting law). */
    std::string shifting_law = "fickian";
    /** Ours: A of the Fickian law c = A h |v| (grad C - F^-T grad C_0)
     * [-] (C - Discretisation/Shifting coefficient). */
    double shifting_coefficient = 0.01;
    /** Ours: local | maximum, the speed U of the Fickian law, |v_a| or
     * the body's largest |v| (C - Discretisation/Shifting velocity
     * scale). */
    std::string shifting_scale = "local";
    /** Ours (doc/forms.md): the updated reference form's reference update
     * every this many steps; 0: none (C - Discretisation/Reference update
     * interval). */
    unsigned int reference_update_interval = 0;
    /** Ours: the update when the largest stretch of F_Phi,
     * max(sigma_max, 1 / sigma_min) - 1, exceeds this; 0: none
     * (C - Discretisation/Reference update stretch). */
    double reference_update_stretch = 0.;
    /** Either reference update law is on. */
    bool
    updates_reference() const
    {
      return reference_update_interval > 0 || reference_update_stretch > 0.;
    }
    /** The reference update law that is on (the interval, else the
     * stretch): its parameter's path and its value, as an InputError
     * names them. */
    std::pair<std::string, std::string>
    reference_update_setting() const;

    // D - Time
    double       end_time;
    double       cfl;
    bool         projection;
    unsigned int max_steps;
    /** Ours (a diagnostic for multirate stepping, issue 22): monitor the
     * particles' own stable steps (D - Time/Step level statistics). */
    bool step_levels = false;
    /** Ours: the solved motion's waves (47f) in the time step too
     * (D - Time/Material motion CFL). */
    bool material_motion_cfl = false;
    /** Ours (issue 22): global | multirate (D - Time/Time stepping). */
    std::string time_stepping = "global";
    /** Ours: the deepest multirate level, steps down to 2^-L of the
     * macro step (D - Time/Multirate levels). */
    unsigned int multirate_levels = 4;
    /** Ours: how multirate runs on several ranks share the particles,
     * levels | count (D - Time/Multirate partition). */
    std::string multirate_partition = "levels";

    // G - Output
    std::string  output_directory;
    double       output_interval;
    unsigned int monitor_interval;
    /** Whether particle output is written at all (in output_format). */
    bool write_vtu;
    /** vtu | hdf5: the particle output's file format. */
    std::string output_format;
    double      progress_interval;

    // H - Stability
    double energy_tolerance;
    /** The guard stops a run whose time step falls below this fraction of
     * the first one. */
    double dt_collapse_fraction;
    /** The guard stops a run where a pair of neighbours comes closer than
     * this fraction of its referential distance; 0: off. */
    double clumping_fraction;

    // J - Checkpoint
    /** Simulated time between checkpoints [s]; 0: none. */
    double checkpoint_interval;
    /** Wall-clock time between checkpoints [s]; 0: none. */
    double checkpoint_wall_interval;
    /** How many checkpoints to keep (the oldest are removed). */
    unsigned int checkpoint_keep;

    /** Every registered scene with its own parameters as parsed, by name;
     * make_scene() builds the one named in scene. */
    std::map<std::string, std::shared_ptr<const SceneModel>> scene_models;
    /** The prescribed material motion of the ALE formulations
     * (I - ALE motion). */
    std::shared_ptr<const AleMotion> ale_motion;

    /** Every parameter of this run as a parameter file (deal.II PRM
     * format), as parsed; the application writes it to parameters.prm. */
    std::string used_parameters;
    /** Every entry's value as text, by full path "Subsection/Name". */
    std::map<std::string, std::string> values;
    /** One line per parameter set away from its default that this run does
     * not read (the model, motion, method or scene has no use for it):
     * parse_parameters() finds them, the application prints them at start
     * ("alesph: warning: ..."). */
    std::vector<std::string> warnings;

    /** The value of entry @p path ("Subsection/Name") as text, e.g. a
     * scene's own parameter; InputError if there is no such entry. */
    const std::string &
    value(const std::string &path) const;

    /** The formulation: W = 0 (total Lagrangian, Godunov or classical) or
     * prescribed ALE motion. */
    bool
    is_ale() const
    {
      return formulation != "total_lagrangian" && !is_classical();
    }
    /** The velocity-shifting form (19) of the ALE system (paper §4.1):
     * F_Psi = I, W = -F^-1 c with c from the shifting law
     * (doc/forms.md). An ALE formulation (is_ale()) that does not read
     * the prescribed or solved motion of I - ALE motion. */
    bool
    is_velocity_shifting() const
    {
      return formulation == "velocity_shifting";
    }
    /** The updated reference Lagrangian form (20) of §4.2: W = 0,
     * F_Psi = F_bar_Psi a history field, J_Psi = det F_bar_Psi
     * (doc/forms.md). */
    bool
    is_updated_reference() const
    {
      return formulation == "updated_reference";
    }
    /** The Eulerian form (22) of §4.3: v_hat = 0, F_Phi = I, chi = x,
     * W = -F^-1 v (doc/forms.md). */
    bool
    is_eulerian() const
    {
      return formulation == "eulerian";
    }
    /** One of the forms of §4 (19), (20), (22): an ALE formulation whose
     * W follows from the form, not from I - ALE motion. */
    bool
    is_section4_form() const
    {
      return is_velocity_shifting() || is_updated_reference() || is_eulerian();
    }
    /** An ALE formulation whose W is that of I - ALE motion (prescribed or
     * solved): ale, ale_without_J, ale_without_F_J. */
    bool
    uses_ale_motion() const
    {
      return is_ale() && !is_section4_form();
    }
    /** The classical displacement-based total Lagrangian SPH (the paper's
     * CTLF, ref. [86]): F from the positions, no upwinding (doc/ctlf.md). */
    bool
    is_classical() const
    {
      return formulation == "classical_total_lagrangian";
    }
    /** Hencky von Mises elasto-plasticity (isothermal or with heat). */
    bool
    is_plastic() const
    {
      return material == "hencky_plasticity" || material == "thermo_plasticity";
    }
    /** Thermal effects (entropy, temperature, conduction) are modelled. */
    bool
    is_thermal() const
    {
      return material == "mie_gruneisen" || material == "thermo_plasticity";
    }

    /** Declare the general entries (A - Scene/Scene, B, C, D, G, H), bound
     * to the members of this object. */
    void
    declare_parameters(ParameterDeclarations &declarations);

    /** The checks that involve more than one entry: InputError. */
    void
    check() const;
  };

  /**
   * The probes of A - Scene/Probes, "NAME: x, y, z" items separated by ';'
   * (empty: none), as names and referential points. InputError naming
   * A - Scene/Probes for a malformed item, a bad name (letters, digits,
   * '_') or a name given twice.
   */
  std::vector<std::pair<std::string, dealii::Point<3>>>
  parse_probe_points(const std::string &text);

  /**
   * The one way from input to parameters: parse @p prm_text (a parameter
   * file's content, may be empty), then apply @p sets
   * ("Subsection/Name=value" each, the --set option), then validate. Any
   * bad input throws InputError naming the parameter (full path), the
   * value and what is allowed; @p source names the text in those messages
   * (the file name).
   */
  RunParameters
  parse_parameters(const std::string              &prm_text,
                   const std::vector<std::string> &sets   = {},
                   const std::string              &source = "input");

  /** Every parameter with its documentation and default (deal.II PRM
   * format), what --print-parameters prints. */
  std::string
  default_parameters();

  /**
   * Apply "Subsection/Sub/Name=value" (the --set option). Throws InputError
   * for a malformed assignment, an unknown parameter or a value that does
   * not match the parameter's pattern.
   */
  void
  set_parameter_from_string(ParameterDeclarations &declarations,
                            const std::string     &assignment);
} // namespace alesph
