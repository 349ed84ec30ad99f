#include <deal.II/base/exceptions.h>
#include <deal.II/base/patterns.h>

#include <alesph/base/exceptions.h>
#include <alesph/io/parameters.h>

#include <cctype>
#include <sstream>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    const char *box_face_names[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
    const char *cyl_face_names[5] = {"lateral",
                                     "bottom",
                                     "top",
                                     "symmetry x",
                                     "symmetry y"};

    void
    declare_face(ParameterHandler &prm, const std::string &name)
    {
      prm.enter_subsection("Face " + name);
      prm.declare_entry("Condition",
                        "free",
                        Patterns::Anything(),
                        "Strong condition on the particles of this face: "
                        "free (traction-free) | clamped (v = 0) | roller "
                        "(zero normal velocity) | velocity (prescribed).");
      prm.declare_entry("Velocity",
                        "0; 0; 0",
                        Patterns::Anything(),
                        "Prescribed velocity [m/s] for Condition = velocity: "
                        "three muParser expressions in x, y, z (referential "
                        "position) and t, separated by ';'.");
      prm.declare_entry("Thermal condition",
                        "insulated",
                        Patterns::Anything(),
                        "Thermal scenes: insulated (no heat flux) | "
                        "temperature (prescribed, strong).");
      prm.declare_entry("Temperature",
                        "293.15",
                        Patterns::Double(),
                        "Prescribed temperature [K] for Thermal condition = "
                        "temperature, > 0.");
      prm.leave_subsection();
    }

    void
    parse_face(ParameterHandler        &prm,
               const std::string       &section,
               const std::string       &name,
               FaceConditionParameters &face)
    {
      prm.enter_subsection("Face " + name);
      face.type        = prm.get("Condition");
      face.velocity    = prm.get("Velocity");
      face.thermal     = prm.get("Thermal condition");
      face.temperature = prm.get_double("Temperature");
      prm.leave_subsection();
      if (face.thermal != "insulated" && face.thermal != "temperature")
        throw InputError(section + "/Face " + name + "/Thermal condition",
                         face.thermal,
                         "insulated | temperature");
      if (!(face.temperature > 0.))
        throw InputError(section + "/Face " + name + "/Temperature",
                         std::to_string(face.temperature),
                         "a number > 0");
      if (face.type != "free" && face.type != "clamped" &&
          face.type != "roller" && face.type != "velocity")
        throw InputError(section + "/Face " + name + "/Condition",
                         face.type,
                         "free | clamped | roller | velocity");
    }

    void
    require_positive(const std::string &name, const double value)
    {
      if (!(value > 0.))
        {
          std::ostringstream s;
          s << value;
          throw InputError(name, s.str(), "a number > 0");
        }
    }

    void
    require_one_of(const std::string              &name,
                   const std::string              &value,
                   const std::vector<std::string> &allowed)
    {
      for (const auto &a : allowed)
        if (value == a)
          return;
      std::string list;
      for (const auto &a : allowed)
        list += (list.empty() ? "" : " | ") + a;
      throw InputError(name, value, list);
    }

    Point<3>
    parse_point(const std::string &name, const std::string &text)
    {
      const auto parts = Utilities::split_string_list(text, ',');
      if (parts.size() != 3)
        throw InputError(name, text, "three comma-separated numbers");
      Point<3> p;
      for (unsigned int i = 0; i < 3; ++i)
        {
          try
            {
              p[i] = Utilities::string_to_double(parts[i]);
            }
          catch (...)
            {
              throw InputError(name, text, "three comma-separated numbers");
            }
        }
      return p;
    }
  } // namespace

  std::array<unsigned int, 2>
  RunParameters::taylor_bar_particles(const std::string &resolution)
  {
    // about equal radial and axial spacing, R / n_r = L / (n_a - 1) with
    // L / R = 10.125
    if (resolution == "M1")
      return {{5, 51}};
    if (resolution == "M2")
      return {{7, 71}};
    if (resolution == "M3")
      return {{9, 91}};
    throw InputError("A - Scene/Resolution", resolution, "M1 | M2 | M3");
  }

  std::array<unsigned int, 3>
  RunParameters::column_particles(const std::string &resolution)
  {
    // 625 = 5 x 25 x 5, 1715 = 7 x 35 x 7, 3969 = 9 x 49 x 9 (vertex lattices
    // with particles on the surface; M1 and M3 have equal spacing in all
    // directions, 0.25 m and 0.125 m).
    if (resolution == "M1")
      return {{5, 25, 5}};
    if (resolution == "M2")
      return {{7, 35, 7}};
    if (resolution == "M3")
      return {{9, 49, 9}};
    throw InputError("A - Scene/Resolution", resolution, "M1 | M2 | M3");
  }

  void
  RunParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("A - Scene");
    prm.declare_entry("Scene",
                      "twisting_column",
                      Patterns::Anything(),
                      "twisting_column (paper §11.4) | rotating_column "
                      "(§11.3) | translation_patch (§11.1) | taylor_bar "
                      "(§11.5, quarter bar hitting a rigid wall, material from "
                      "B - Material, prm/taylor_bar.prm sets Table 5; "
                      "Resolution M1-M3, Impact velocity) | manufactured "
                      "(§11.2, unit cube, lattice from E - Box/Particles per "
                      "direction) | box (generic "
                      "box, subsection E) | cylinder (generic cylinder, "
                      "subsection F).");
    prm.declare_entry("Resolution",
                      "M1",
                      Patterns::Anything(),
                      "Particle count of the column scenes: M1 = 625, "
                      "M2 = 1715, M3 = 3969 particles.");
    prm.declare_entry("Angular velocity",
                      "105",
                      Patterns::Double(),
                      "Omega_0 of the column scenes [rad/s].");
    prm.declare_entry("Gravity",
                      "0, 0, 0",
                      Patterns::Anything(),
                      "Gravitational acceleration g [m/s^2], three "
                      "comma-separated numbers: a body force rho_X g on every "
                      "scene (the manufactured scene has its own).");
    prm.declare_entry("Impact velocity",
                      "227",
                      Patterns::Double(),
                      "V_0 of the Taylor bar [m/s], > 0.");
    prm.declare_entry(
      "Manufactured boundary",
      "dummy_particles",
      Patterns::Anything(),
      "Where the manufactured scene's exact Dirichlet data live: "
      "dummy_particles (a band of two kernel supports of exterior particles "
      "carries them, so the cube's particles have complete neighbourhoods) "
      "| face_particles (the particles on the faces carry them and their "
      "neighbours see one-sided neighbourhoods; use with C - "
      "Discretisation/Boundary-consistent pairs = true).");
    prm.leave_subsection();

    prm.enter_subsection("B - Material");
    prm.declare_entry("Model",
                      "neo_hookean",
                      Patterns::Anything(),
                      "Constitutive model: neo_hookean (paper (85), "
                      "isothermal) | mie_gruneisen (thermo-elastic (81)-(84): "
                      "entropy, temperature and heat conduction are "
                      "modelled) | hencky_plasticity (Hencky von Mises "
                      "elasto-plasticity of §5 with the Johnson-Cook yield "
                      "stress (24), isothermal at the reference temperature; "
                      "total Lagrangian only).");
    prm.declare_entry("Density",
                      "1100",
                      Patterns::Double(),
                      "Material density rho_X [kg/m^3], > 0.");
    prm.declare_entry("Young's modulus",
                      "17e6",
                      Patterns::Double(),
                      "Young's modulus E [Pa], > 0.");
    prm.declare_entry("Poisson's ratio",
                      "0.45",
                      Patterns::Double(),
                      "Poisson's ratio nu [-], in (-1, 0.5).");
    prm.declare_entry(
      "Thermal conductivity",
      "10",
      Patterns::Double(),
      "h of Fourier's law (16) [W/(m K)], >= 0 (mie_gruneisen).");
    prm.declare_entry("Specific heat",
                      "1",
                      Patterns::Double(),
                      "C_v per unit mass [J/(kg K)], > 0 (mie_gruneisen).");
    prm.declare_entry("Thermal expansion",
                      "2.223e-4",
                      Patterns::Double(),
                      "Linear thermal expansion alpha [1/K] (mie_gruneisen); "
                      "Gamma_0 = 3 kappa alpha / (rho C_v).");
    prm.declare_entry("Reference temperature",
                      "293.15",
                      Patterns::Double(),
                      "theta_R [K], > 0 (mie_gruneisen); also the initial "
                      "temperature.");
    prm.declare_entry("Mie-Gruneisen q",
                      "1",
                      Patterns::Double(),
                      "Exponent q of (84) [-], in [0, 1].");
    prm.declare_entry("Yield stress",
                      "0.4e9",
                      Patterns::Double(),
                      "Initial yield stress tau_y^0 of (24) [Pa], > 0 "
                      "(hencky_plasticity).");
    prm.declare_entry("Hardening modulus",
                      "0.1e9",
                      Patterns::Double(),
                      "H of (24) [Pa], >= 0 (hencky_plasticity).");
    prm.declare_entry("Hardening exponent",
                      "1",
                      Patterns::Double(),
                      "N of (24) [-], > 0; N = 1 with C = 0 is the linear "
                      "hardening law (26).");
    prm.declare_entry("Strain rate coefficient",
                      "0",
                      Patterns::Double(),
                      "C of (24) [-], >= 0.");
    prm.declare_entry("Reference strain rate",
                      "1",
                      Patterns::Double(),
                      "epsilon_0 rate of (24) [1/s], > 0.");
    prm.declare_entry("Softening exponent",
                      "1",
                      Patterns::Double(),
                      "M of (24) [-], > 0.");
    prm.declare_entry("Transition temperature",
                      "293.15",
                      Patterns::Double(),
                      "theta_transition of (25) [K]: no thermal softening at "
                      "or below it.");
    prm.declare_entry("Melting temperature",
                      "1356",
                      Patterns::Double(),
                      "theta_melting of (25) [K], > the transition "
                      "temperature.");
    prm.leave_subsection();

    prm.enter_subsection("C - Discretisation");
    prm.declare_entry("Formulation",
                      "total_lagrangian",
                      Patterns::Anything(),
                      "total_lagrangian: the ALE system with W = 0 (paper §4.1 "
                      "with c = 0), unknowns p and F | ale: the complete ALE "
                      "system (47a)-(47e) with the prescribed motion of "
                      "subsection I, unknowns p, F_Phi, F_Psi, J_Psi | "
                      "ale_without_J: J_Psi = det F_Psi instead of (47d) | "
                      "ale_without_F_J: F_Psi = I, J_Psi = 1 (the reduced "
                      "systems of the paper's Fig. 3).");
    prm.declare_entry(
      "Kernel",
      "wendland_c2",
      Patterns::Anything(),
      "SPH kernel with support 2h: wendland_c2 | cubic_spline.");
    prm.declare_entry("h over dx",
                      "1.3",
                      Patterns::Double(),
                      "Smoothing length over particle spacing [-], > 0.");
    prm.declare_entry("Correction",
                      "mixed",
                      Patterns::Anything(),
                      "Kernel correction: mixed (kernel + gradient, zero- and "
                      "first-order complete) | gradient | none.");
    prm.declare_entry("Boundary-consistent pairs",
                      "false",
                      Patterns::Bool(),
                      "Replace the kernel pseudo-area vectors by the closest "
                      "antisymmetric ones that keep linear exactness and put "
                      "the whole discrete boundary area on the boundary "
                      "particles (a least-squares correction at set-up, see "
                      "doc/ale.md). Needed for second order next to faces "
                      "that carry tractions (Dirichlet faces).");
    prm.declare_entry(
      "Reconstruction",
      "linear",
      Patterns::Anything(),
      "Velocity jump fed to the upwind stabilisation (65)-(66): "
      "linear (linear reconstruction of v at the pair midpoint, "
      "as in the paper's ref. [44]) | linear_limited (the same, "
      "limited pair by pair so that every pair dissipates, "
      "(64) >= 0 by construction, at the price of more "
      "dissipation) | constant (first order, v_b - v_a).");
    prm.declare_entry("Stabilisation factor",
                      "1",
                      Patterns::Double(),
                      "Scaling of the stabilisation matrix S_ab of (66) [-], "
                      ">= 0; 0 switches upwinding off.");
    prm.leave_subsection();

    prm.enter_subsection("D - Time");
    prm.declare_entry("End time",
                      "0.1",
                      Patterns::Double(),
                      "Final time [s], > 0.");
    prm.declare_entry("CFL",
                      "0.9",
                      Patterns::Double(),
                      "alpha_CFL of (70) [-], in (0, 1.5]; h is the smallest "
                      "neighbour distance in the current configuration.");
    prm.declare_entry("Angular momentum projection",
                      "false",
                      Patterns::Bool(),
                      "Project the internal forces of every RK stage so that "
                      "linear and angular momentum are conserved exactly "
                      "(paper (75)-(78)); with an ale formulation the same "
                      "least-squares projection acts on the momenta at the "
                      "end of the step (see doc/ale.md). Only for bodies with "
                      "no essential boundary condition.");
    prm.declare_entry("Maximum steps",
                      "0",
                      Patterns::Integer(0),
                      "Stop after this many steps; 0 = no limit.");
    prm.leave_subsection();

    prm.enter_subsection("E - Box");
    prm.declare_entry("Lower corner",
                      "-0.5, 0, -0.5",
                      Patterns::Anything(),
                      "Lower corner of the box [m].");
    prm.declare_entry("Upper corner",
                      "0.5, 6, 0.5",
                      Patterns::Anything(),
                      "Upper corner of the box [m].");
    prm.declare_entry("Particles per direction",
                      "5, 25, 5",
                      Patterns::List(Patterns::Integer(2), 3, 3),
                      "Particles along x, y, z (a vertex lattice, >= 2 each).");
    prm.declare_entry(
      "Initial velocity",
      "0; 0; 0",
      Patterns::Anything(),
      "Initial velocity [m/s] of the box and cylinder scenes: "
      "three muParser expressions in x, y, z separated by ';'.");
    for (const auto *f : box_face_names)
      declare_face(prm, f);
    prm.leave_subsection();

    prm.enter_subsection("F - Cylinder");
    prm.declare_entry("Radius", "0.0032", Patterns::Double(), "Radius [m].");
    prm.declare_entry("Height",
                      "0.0324",
                      Patterns::Double(),
                      "Height [m], axis along z from z = 0.");
    prm.declare_entry("Radial particles",
                      "4",
                      Patterns::Integer(1),
                      "Rings from the axis to the surface.");
    prm.declare_entry("Axial particles",
                      "21",
                      Patterns::Integer(2),
                      "Layers along the axis.");
    prm.declare_entry("Quarter",
                      "true",
                      Patterns::Bool(),
                      "Model the quarter x, y >= 0 with symmetry planes.");
    for (const auto *f : cyl_face_names)
      declare_face(prm, f);
    prm.leave_subsection();

    prm.enter_subsection("G - Output");
    prm.declare_entry("Directory",
                      "alesph-output",
                      Patterns::Anything(),
                      "Output directory (created if missing).");
    prm.declare_entry("Output interval",
                      "0.01",
                      Patterns::Double(),
                      "Simulated time between VTU outputs [s], > 0.");
    prm.declare_entry("Write VTU",
                      "true",
                      Patterns::Bool(),
                      "Write particle fields as VTU/PVTU with a .pvd series.");
    prm.declare_entry("Monitor interval",
                      "1",
                      Patterns::Integer(1),
                      "Steps between rows of monitors.csv.");
    prm.declare_entry(
      "Progress interval",
      "2",
      Patterns::Double(),
      "Wall-clock seconds between progress lines [s] (a line is also printed "
      "at every tenth of the end time); 0 = every step.");
    prm.leave_subsection();

    prm.enter_subsection("H - Stability");
    prm.declare_entry("Energy growth tolerance",
                      "0.05",
                      Patterns::Double(),
                      "Stop when the total energy, net of the external work "
                      "where that is tracked (monitor external_work), exceeds "
                      "its initial value by this fraction of the larger of "
                      "E(0) and the work put in [-], > 0.");
    prm.leave_subsection();

    prm.enter_subsection("I - ALE motion");
    prm.declare_entry("Motion",
                      "sinusoidal",
                      Patterns::Anything(),
                      "Prescribed material velocity W for the ale "
                      "formulations: sinusoidal (paper (79)-(80) on the "
                      "scene's bounding box, tangential on its faces) | "
                      "expression (Velocity below).");
    prm.declare_entry("Amplitude",
                      "0.02",
                      Patterns::Double(),
                      "beta of (79) [m], >= 0.");
    prm.declare_entry("Period",
                      "0.1",
                      Patterns::Double(),
                      "T of (79) [s], > 0.");
    prm.declare_entry("Velocity",
                      "0; 0; 0",
                      Patterns::Anything(),
                      "W [m/s] for Motion = expression: three muParser "
                      "expressions in x, y, z (referential position) and t. "
                      "Its normal component is removed on the boundary "
                      "particles (W tangential, Algorithm 1 step 9), so give "
                      "a W that is tangential there for a smooth motion.");
    prm.leave_subsection();
  }

  void
  RunParameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("A - Scene");
    scene                 = prm.get("Scene");
    resolution            = prm.get("Resolution");
    omega0                = prm.get_double("Angular velocity");
    impact_velocity       = prm.get_double("Impact velocity");
    gravity = parse_point("A - Scene/Gravity", prm.get("Gravity"));
    manufactured_boundary = prm.get("Manufactured boundary");
    prm.leave_subsection();
    require_one_of("A - Scene/Manufactured boundary",
                   manufactured_boundary,
                   {"dummy_particles", "face_particles"});
    require_one_of("A - Scene/Scene",
                   scene,
                   {"twisting_column",
                    "rotating_column",
                    "translation_patch",
                    "taylor_bar",
                    "manufactured",
                    "box",
                    "cylinder"});
    if (scene == "taylor_bar")
      {
        taylor_bar_particles(resolution); // validates
        require_positive("A - Scene/Impact velocity", impact_velocity);
      }
    if (scene == "twisting_column" || scene == "rotating_column" ||
        scene == "translation_patch")
      column_particles(resolution); // validates

    prm.enter_subsection("B - Material");
    material               = prm.get("Model");
    density                = prm.get_double("Density");
    young                  = prm.get_double("Young's modulus");
    poisson                = prm.get_double("Poisson's ratio");
    conductivity           = prm.get_double("Thermal conductivity");
    specific_heat          = prm.get_double("Specific heat");
    expansion              = prm.get_double("Thermal expansion");
    theta_R                = prm.get_double("Reference temperature");
    mg_q                   = prm.get_double("Mie-Gruneisen q");
    yield_stress           = prm.get_double("Yield stress");
    hardening_modulus      = prm.get_double("Hardening modulus");
    hardening_exponent     = prm.get_double("Hardening exponent");
    rate_coefficient       = prm.get_double("Strain rate coefficient");
    reference_rate         = prm.get_double("Reference strain rate");
    softening_exponent     = prm.get_double("Softening exponent");
    transition_temperature = prm.get_double("Transition temperature");
    melting_temperature    = prm.get_double("Melting temperature");
    prm.leave_subsection();
    require_one_of("B - Material/Model",
                   material,
                   {"neo_hookean", "mie_gruneisen", "hencky_plasticity"});
    if (material == "hencky_plasticity")
      {
        require_positive("B - Material/Yield stress", yield_stress);
        if (!(hardening_modulus >= 0.))
          throw InputError("B - Material/Hardening modulus",
                           std::to_string(hardening_modulus),
                           "a number >= 0");
        require_positive("B - Material/Hardening exponent", hardening_exponent);
        if (!(rate_coefficient >= 0.))
          throw InputError("B - Material/Strain rate coefficient",
                           std::to_string(rate_coefficient),
                           "a number >= 0");
        require_positive("B - Material/Reference strain rate", reference_rate);
        require_positive("B - Material/Softening exponent", softening_exponent);
        if (!(melting_temperature > transition_temperature))
          throw InputError("B - Material/Melting temperature",
                           std::to_string(melting_temperature),
                           "a temperature above B - Material/Transition "
                           "temperature (" +
                             std::to_string(transition_temperature) + " K)");
      }
    if (material == "mie_gruneisen")
      {
        if (!(conductivity >= 0.))
          throw InputError("B - Material/Thermal conductivity",
                           std::to_string(conductivity),
                           "a number >= 0");
        require_positive("B - Material/Specific heat", specific_heat);
        require_positive("B - Material/Reference temperature", theta_R);
        if (!(mg_q >= 0. && mg_q <= 1.))
          throw InputError("B - Material/Mie-Gruneisen q",
                           std::to_string(mg_q),
                           "a number in [0, 1]");
      }
    require_positive("B - Material/Density", density);
    require_positive("B - Material/Young's modulus", young);
    if (!(poisson > -1. && poisson < 0.5))
      {
        std::ostringstream s;
        s << poisson;
        throw InputError("B - Material/Poisson's ratio",
                         s.str(),
                         "a number in the open interval (-1, 0.5)");
      }

    prm.enter_subsection("C - Discretisation");
    formulation         = prm.get("Formulation");
    kernel              = prm.get("Kernel");
    h_over_dx           = prm.get_double("h over dx");
    correction          = prm.get("Correction");
    reconstruction      = prm.get("Reconstruction");
    boundary_consistent = prm.get_bool("Boundary-consistent pairs");
    stabilisation       = prm.get_double("Stabilisation factor");
    prm.leave_subsection();
    require_one_of(
      "C - Discretisation/Formulation",
      formulation,
      {"total_lagrangian", "ale", "ale_without_J", "ale_without_F_J"});
    if (is_plastic() && is_ale())
      throw InputError("C - Discretisation/Formulation",
                       formulation,
                       "total_lagrangian with B - Material/Model = "
                       "hencky_plasticity (the ALE convection (74) of the "
                       "plastic variables is not built yet)");
    require_one_of("C - Discretisation/Kernel",
                   kernel,
                   {"wendland_c2", "cubic_spline"});
    require_positive("C - Discretisation/h over dx", h_over_dx);
    require_one_of("C - Discretisation/Correction",
                   correction,
                   {"mixed", "gradient", "none"});
    require_one_of("C - Discretisation/Reconstruction",
                   reconstruction,
                   {"linear_limited", "linear", "constant"});
    if (!(stabilisation >= 0.))
      throw InputError("C - Discretisation/Stabilisation factor",
                       std::to_string(stabilisation),
                       "a number >= 0");

    prm.enter_subsection("D - Time");
    end_time   = prm.get_double("End time");
    cfl        = prm.get_double("CFL");
    projection = prm.get_bool("Angular momentum projection");
    max_steps  = prm.get_integer("Maximum steps");
    prm.leave_subsection();
    require_positive("D - Time/End time", end_time);
    if (!(cfl > 0. && cfl <= 1.5))
      throw InputError("D - Time/CFL",
                       std::to_string(cfl),
                       "a number in (0, 1.5]");

    prm.enter_subsection("E - Box");
    box_lower = parse_point("E - Box/Lower corner", prm.get("Lower corner"));
    box_upper = parse_point("E - Box/Upper corner", prm.get("Upper corner"));
    {
      const auto parts =
        Utilities::split_string_list(prm.get("Particles per direction"), ',');
      for (unsigned int i = 0; i < 3; ++i)
        box_particles[i] = Utilities::string_to_int(parts[i]);
    }
    initial_velocity = prm.get("Initial velocity");
    for (unsigned int f = 0; f < 6; ++f)
      parse_face(prm, "E - Box", box_face_names[f], box_faces[f]);
    prm.leave_subsection();
    for (unsigned int i = 0; i < 3; ++i)
      if (!(box_upper[i] > box_lower[i]))
        throw InputError("E - Box/Upper corner",
                         std::to_string(box_upper[i]),
                         "each coordinate larger than the lower corner's");

    prm.enter_subsection("F - Cylinder");
    cyl_radius  = prm.get_double("Radius");
    cyl_height  = prm.get_double("Height");
    cyl_radial  = prm.get_integer("Radial particles");
    cyl_axial   = prm.get_integer("Axial particles");
    cyl_quarter = prm.get_bool("Quarter");
    for (unsigned int f = 0; f < 5; ++f)
      parse_face(prm, "F - Cylinder", cyl_face_names[f], cyl_faces[f]);
    prm.leave_subsection();
    if (scene == "cylinder")
      {
        require_positive("F - Cylinder/Radius", cyl_radius);
        require_positive("F - Cylinder/Height", cyl_height);
      }

    prm.enter_subsection("G - Output");
    output_directory  = prm.get("Directory");
    output_interval   = prm.get_double("Output interval");
    write_vtu         = prm.get_bool("Write VTU");
    monitor_interval  = prm.get_integer("Monitor interval");
    progress_interval = prm.get_double("Progress interval");
    prm.leave_subsection();
    require_positive("G - Output/Output interval", output_interval);
    if (output_directory.empty())
      throw InputError("G - Output/Directory", "", "a non-empty path");

    prm.enter_subsection("H - Stability");
    energy_tolerance = prm.get_double("Energy growth tolerance");
    prm.leave_subsection();
    require_positive("H - Stability/Energy growth tolerance", energy_tolerance);

    prm.enter_subsection("I - ALE motion");
    ale_motion   = prm.get("Motion");
    ale_beta     = prm.get_double("Amplitude");
    ale_period   = prm.get_double("Period");
    ale_velocity = prm.get("Velocity");
    prm.leave_subsection();
    require_one_of("I - ALE motion/Motion",
                   ale_motion,
                   {"sinusoidal", "expression"});
    if (!(ale_beta >= 0.))
      throw InputError("I - ALE motion/Amplitude",
                       std::to_string(ale_beta),
                       "a number >= 0");
    require_positive("I - ALE motion/Period", ale_period);
  }

  void
  set_parameter_from_string(ParameterHandler  &prm,
                            const std::string &assignment)
  {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos)
      throw InputError("--set", assignment, "\"Subsection/Name=value\"");
    const std::string        path  = assignment.substr(0, eq);
    const std::string        value = assignment.substr(eq + 1);
    std::vector<std::string> parts;
    {
      std::string::size_type start = 0, slash;
      while ((slash = path.find('/', start)) != std::string::npos)
        {
          parts.push_back(path.substr(start, slash - start));
          start = slash + 1;
        }
      parts.push_back(path.substr(start));
    }
    for (unsigned int i = 0; i + 1 < parts.size(); ++i)
      prm.enter_subsection(parts[i]);
    try
      {
        prm.set(parts.back(), value);
      }
    catch (const ParameterHandler::ExcEntryUndeclared &)
      {
        for (unsigned int i = 0; i + 1 < parts.size(); ++i)
          prm.leave_subsection();
        throw InputError(path,
                         value,
                         "a declared parameter (see --print-parameters)");
      }
    catch (const ExceptionBase &e)
      {
        for (unsigned int i = 0; i + 1 < parts.size(); ++i)
          prm.leave_subsection();
        // deal.II's message ends "... does not match the given pattern
        // <[description]>": name what is allowed from it
        const std::string text = e.what();
        // the description may nest <...> (List of <[Integer ...]> ...):
        // its end is the '>' that closes the '<' after "pattern"
        const auto  begin = text.find("pattern <");
        std::size_t end   = std::string::npos;
        if (begin != std::string::npos)
          {
            for (std::size_t i = begin + 9, depth = 1; i < text.size(); ++i)
              {
                if (text[i] == '<')
                  ++depth;
                else if (text[i] == '>' && --depth == 0)
                  {
                    end = i;
                    break;
                  }
              }
          }
        std::string allowed =
          "a value matching the parameter's pattern (see --print-parameters)";
        if (end != std::string::npos && end > begin + 9)
          {
            // one line, single spaces
            allowed.clear();
            for (const char c : text.substr(begin + 9, end - begin - 9))
              if (!std::isspace(static_cast<unsigned char>(c)))
                allowed += c;
              else if (!allowed.empty() && allowed.back() != ' ')
                allowed += ' ';
          }
        throw InputError(path, value, allowed);
      }
    for (unsigned int i = 0; i + 1 < parts.size(); ++i)
      prm.leave_subsection();
  }
} // namespace alesph
