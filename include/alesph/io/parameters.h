#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <array>
#include <string>
#include <vector>

namespace alesph
{
  /** Condition imposed strongly on the particles of one boundary face. */
  struct FaceConditionParameters
  {
    /** free | clamped | roller | velocity */
    std::string type = "free";
    /** Three muParser expressions in x, y, z, t (referential position), for
     * type = velocity. */
    std::string velocity = "0; 0; 0";
    /** insulated | temperature (thermal scenes only). */
    std::string thermal = "insulated";
    /** Prescribed temperature [K] for thermal = temperature. */
    double temperature = 293.15;
  };

  /**
   * Every run parameter, in lettered subsections (step-69 style) so a prm
   * file reads in order. declare() documents each with its unit and default;
   * parse() reads them back and validates: bad input throws InputError
   * naming the parameter, the value and what is allowed.
   */
  struct RunParameters
  {
    // A - Scene
    std::string scene      = "twisting_column";
    std::string resolution = "M1";
    double      omega0     = 105.;
    /** Gravitational acceleration g: body force rho_X g per unit material
     * volume, any scene [m/s^2]. */
    dealii::Point<3> gravity{0., 0., 0.};
    /** Taylor bar: speed at which the bar hits the wall [m/s]. */
    double impact_velocity = 227.;
    /** manufactured scene: where its Dirichlet data live, dummy_particles
     * (a band of exterior particles) | face_particles (one-sided). */
    std::string manufactured_boundary = "dummy_particles";

    // B - Material
    std::string material      = "neo_hookean";
    double      density       = 1100.;
    double      young         = 17.e6;
    double      poisson       = 0.45;
    double      conductivity  = 10.;
    double      specific_heat = 1.;
    double      expansion     = 2.223e-4;
    double      theta_R       = 293.15;
    double      mg_q          = 1.;
    // Hencky von Mises plasticity, Johnson-Cook hardening (24)-(26)
    double yield_stress           = 0.4e9;
    double hardening_modulus      = 0.1e9;
    double hardening_exponent     = 1.;
    double rate_coefficient       = 0.;
    double reference_rate         = 1.;
    double softening_exponent     = 1.;
    double transition_temperature = 293.15;
    double melting_temperature    = 1356.;

    // C - Discretisation
    std::string formulation         = "total_lagrangian";
    std::string kernel              = "wendland_c2";
    double      h_over_dx           = 1.3;
    std::string correction          = "mixed";
    std::string reconstruction      = "linear";
    bool        boundary_consistent = false;
    double      stabilisation       = 1.;

    // D - Time
    double       end_time   = 0.1;
    double       cfl        = 0.9;
    bool         projection = false;
    unsigned int max_steps  = 0;

    // E - Box
    dealii::Point<3>                       box_lower{-0.5, 0., -0.5};
    dealii::Point<3>                       box_upper{0.5, 6., 0.5};
    std::array<unsigned int, 3>            box_particles{{5, 25, 5}};
    std::string                            initial_velocity = "0; 0; 0";
    std::array<FaceConditionParameters, 6> box_faces;

    // F - Cylinder
    double                                 cyl_radius  = 0.0032;
    double                                 cyl_height  = 0.0324;
    unsigned int                           cyl_radial  = 4;
    unsigned int                           cyl_axial   = 21;
    bool                                   cyl_quarter = true;
    std::array<FaceConditionParameters, 5> cyl_faces;

    // G - Output
    std::string  output_directory  = "alesph-output";
    double       output_interval   = 0.01;
    unsigned int monitor_interval  = 1;
    bool         write_vtu         = true;
    double       progress_interval = 2.;

    // H - Stability
    double energy_tolerance = 0.05;

    // I - ALE motion
    std::string ale_motion   = "sinusoidal";
    double      ale_beta     = 0.02;
    double      ale_period   = 0.1;
    std::string ale_velocity = "0; 0; 0";

    /** The formulation: W = 0 (total Lagrangian) or prescribed ALE motion. */
    bool
    is_ale() const
    {
      return formulation != "total_lagrangian";
    }
    /** Hencky von Mises elasto-plasticity (isothermal). */
    bool
    is_plastic() const
    {
      return material == "hencky_plasticity";
    }
    /** Thermal effects (entropy, temperature, conduction) are modelled. */
    bool
    is_thermal() const
    {
      return material == "mie_gruneisen";
    }

    static void
    declare(dealii::ParameterHandler &prm);

    /** Read from @p prm and validate. */
    void
    parse(dealii::ParameterHandler &prm);

    /** The column resolutions M1/M2/M3 of §11.3-11.4 as particles per axis. */
    static std::array<unsigned int, 3>
    column_particles(const std::string &resolution);
    /** Radial rings and axial layers of the quarter Taylor bar (§11.5) at
     * M1 | M2 | M3 (close to the paper's 1560 / 3744 / 7280 particles). */
    static std::array<unsigned int, 2>
    taylor_bar_particles(const std::string &resolution);
  };

  /**
   * Apply "Subsection/Sub/Name=value" to @p prm (the --set option).
   * Throws InputError for a malformed assignment or unknown parameter.
   */
  void
  set_parameter_from_string(dealii::ParameterHandler &prm,
                            const std::string        &assignment);
} // namespace alesph
