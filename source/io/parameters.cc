#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>

#include <alesph/base/exceptions.h>
#include <alesph/io/parameter_declarations.h>
#include <alesph/io/parameters.h>
#include <alesph/scenes/ale_motion.h>
#include <alesph/scenes/scene.h>

#include <cctype>
#include <sstream>

namespace alesph
{
  using namespace dealii;

  void
  RunParameters::declare_parameters(ParameterDeclarations &declarations)
  {
    {
      ParameterDeclarations::Section s(declarations, "A - Scene");
      std::string                    names;
      for (const auto &name : scene_registry::names())
        names += (names.empty() ? "" : "|") + name;
      s.add("Scene",
            scene,
            "twisting_column",
            "The scene to run: " + scene_registry::documentation(),
            Patterns::Selection(names));
      s.add("Resolution",
            resolution,
            "M1",
            "Particle count of the paper's scenes: the columns M1 = 625, "
            "M2 = 1715, M3 = 3969 particles, and finer than the paper M4 = "
            "12337, M5 = 28033; the quarter Taylor bar and the stretching bar "
            "1530, 3692, 7371 (the paper's 1560, 3744, 7280), and finer "
            "than the paper M4 = 12876, M5 = 20567; coining M1-M3 only.",
            Patterns::Selection("M1|M2|M3|M4|M5"));
      s.add("Gravity",
            gravity,
            "0, 0, 0",
            "Gravitational acceleration g [m/s^2], three comma-separated "
            "numbers: a body force rho_X g on every scene (the manufactured "
            "scene has its own).",
            Patterns::List(Patterns::Double(), 3, 3),
            Range(),
            "three comma-separated numbers");
      s.add("Probes",
            probe_points,
            "",
            "Probes in addition to the scene's own, followed in monitors.csv "
            "(columns probe_NAME_ux, _uy, _uz, _twist): \"NAME: x, y, z\" "
            "items separated by ';', each a referential point [m] in the body "
            "(the particle nearest to it is followed; a point farther than "
            "one particle spacing from every particle is refused). The twist "
            "is measured about the axis of the scene's first probe (the z "
            "axis through the origin if it has none). Empty: none.",
            Patterns::Anything());
    }
    {
      ParameterDeclarations::Section s(declarations, "B - Material");
      s.add("Model",
            material,
            "neo_hookean",
            "Constitutive model: neo_hookean (paper (85), "
            "isothermal) | mie_gruneisen (thermo-elastic (81)-(84): "
            "entropy, temperature and heat conduction are "
            "modelled) | hencky_plasticity (Hencky von Mises "
            "elasto-plasticity of §5 with the Johnson-Cook yield "
            "stress (24), isothermal at the reference temperature) | "
            "thermo_plasticity (the same with heat: Hencky's deviatoric "
            "part, the volumetric and thermal parts of mie_gruneisen, the "
            "plastic dissipation as the heat source of (47e) and the "
            "temperature in Johnson-Cook (25); doc/ale_plasticity.md).",
            Patterns::Selection(
              "neo_hookean|mie_gruneisen|hencky_plasticity|thermo_plasticity"));
      s.add("Density",
            density,
            "1100",
            "Material density rho_X [kg/m^3], > 0.",
            Patterns::Double(),
            positive());
      s.add("Young's modulus",
            young,
            "17e6",
            "Young's modulus E [Pa], > 0.",
            Patterns::Double(),
            positive());
      s.add("Poisson's ratio",
            poisson,
            "0.45",
            "Poisson's ratio nu [-], in (-1, 0.5).",
            Patterns::Double(),
            Range{[](const double x) { return x > -1. && x < 0.5; },
                  "a number in the open interval (-1, 0.5)"});
      s.add("Thermal conductivity",
            conductivity,
            "10",
            "h of Fourier's law (16) [W/(m K)], >= 0 (mie_gruneisen, "
            "thermo_plasticity).",
            Patterns::Double(),
            non_negative());
      s.add(
        "Specific heat",
        specific_heat,
        "1",
        "C_v per unit mass [J/(kg K)], > 0 (mie_gruneisen, thermo_plasticity).",
        Patterns::Double(),
        positive());
      s.add("Thermal expansion",
            expansion,
            "2.223e-4",
            "Linear thermal expansion alpha [1/K] (mie_gruneisen, "
            "thermo_plasticity); "
            "Gamma_0 = 3 kappa alpha / (rho C_v).",
            Patterns::Double());
      s.add("Reference temperature",
            theta_R,
            "293.15",
            "theta_R [K], > 0: the stress-free temperature of "
            "mie_gruneisen and thermo_plasticity, also their initial "
            "temperature; the temperature of the isothermal "
            "hencky_plasticity. Below the melting temperature for the "
            "plastic models.",
            Patterns::Double(),
            positive());
      s.add("Mie-Gruneisen q",
            mg_q,
            "1",
            "Exponent q of (84) [-], in [0, 1].",
            Patterns::Double(),
            Range{[](const double x) { return x >= 0. && x <= 1.; },
                  "a number in [0, 1]"});
      s.add("Yield stress",
            yield_stress,
            "0.4e9",
            "Initial yield stress tau_y^0 of (24) [Pa], > 0 "
            "(hencky_plasticity).",
            Patterns::Double(),
            positive());
      s.add("Hardening modulus",
            hardening_modulus,
            "0.1e9",
            "H of (24) [Pa], >= 0 (hencky_plasticity).",
            Patterns::Double(),
            non_negative());
      s.add("Hardening exponent",
            hardening_exponent,
            "1",
            "N of (24) [-], > 0; N = 1 with C = 0 is the linear "
            "hardening law (26).",
            Patterns::Double(),
            positive());
      s.add("Strain rate coefficient",
            rate_coefficient,
            "0",
            "C of (24) [-], >= 0.",
            Patterns::Double(),
            non_negative());
      s.add("Reference strain rate",
            reference_rate,
            "1",
            "epsilon_0 rate of (24) [1/s], > 0.",
            Patterns::Double(),
            positive());
      s.add("Softening exponent",
            softening_exponent,
            "1",
            "M of (24) [-], > 0.",
            Patterns::Double(),
            positive());
      s.add("Transition temperature",
            transition_temperature,
            "293.15",
            "theta_transition of (25) [K], > 0: no thermal softening at "
            "or below it.",
            Patterns::Double(),
            positive());
      s.add("Melting temperature",
            melting_temperature,
            "1356",
            "theta_melting of (25) [K], > the transition "
            "temperature.",
            Patterns::Double(),
            positive());
    }
    {
      ParameterDeclarations::Section s(declarations, "C - Discretisation");
      s.add("Method",
            method,
            "sph",
            "Spatial discretisation, the builder of the pair graph: sph "
            "(corrected SPH particles on the scene's lattice, (49)) | fv "
            "(the vertex-centred finite volume comparison method, the "
            "paper's ref. [26]: the median dual of a hexahedral mesh; on a "
            "box its vertices are the same lattice points, a cylinder is "
            "meshed with as many rings and the same layers, with pair "
            "vectors corrected to linear exactness; Kernel, h over dx and "
            "Correction do not apply; doc/fv.md).",
            Patterns::Selection("sph|fv"));
      s.add("Formulation",
            formulation,
            "total_lagrangian",
            "total_lagrangian: the ALE system with W = 0 (paper §4.1 "
            "with c = 0), unknowns p and F | ale: the complete ALE "
            "system (47a)-(47e) with the prescribed motion of "
            "subsection I, unknowns p, F_Phi, F_Psi, J_Psi | "
            "ale_without_J: J_Psi = det F_Psi instead of (47d) | "
            "ale_without_F_J: F_Psi = I, J_Psi = 1 (the reduced "
            "systems of the paper's Fig. 3) | classical_total_lagrangian: "
            "the classical displacement-based total Lagrangian SPH (the "
            "paper's CTLF, ref. [86], a comparison method), unknowns x and "
            "p, F the corrected gradient of the current positions, no "
            "upwinding (Stabilisation factor and Reconstruction do not "
            "apply); isothermal models and Method = sph only "
            "(doc/ctlf.md) | velocity_shifting: the total Lagrangian "
            "form with velocity perturbation (19) of §4.1, F_Psi = I (not "
            "carried), W = -F^-1 c with the shifting velocity c of "
            "Shifting law, unknowns p, F, the mass per referential volume "
            "(19c) (as J_Psi rho_X) and the position (19e); I - ALE motion "
            "is not read (doc/forms.md) | updated_reference: the updated "
            "reference Lagrangian form (20) of §4.2, W = 0, F_Psi = "
            "F_bar_Psi a history field (not evolved; F_bar_Psi = I, "
            "ours, the only F bar law built, the paper leaving it open: "
            "the total Lagrangian system to round-off), J_Psi = det "
            "F_bar_Psi (not evolved), the flux "
            "P H_bar_Psi, unknowns p, F_Phi | eulerian: the Eulerian form "
            "(22) of §4.3, the particles fixed (chi = x, F_Phi = I, "
            "neither evolved), F_Psi = F^-1 by (47c), the mass J_Psi rho_X "
            "by (47d), W = -F^-1 v; ours: every face of the scene must be "
            "clamped or roller, or an inflow/outflow face whose "
            "dummy-particle layer carries the exact state of the "
            "material at x and t (v, F_Psi = F^-1, J_Psi = 1/J, theta; "
            "the scenes with a known motion, translation_patch and "
            "manufactured); no free surface; elastic models only "
            "(doc/forms.md).",
            Patterns::Selection("total_lagrangian|ale|ale_without_J|"
                                "ale_without_F_J|classical_total_lagrangian|"
                                "velocity_shifting|updated_reference|"
                                "eulerian"));
      s.add("Shifting law",
            shifting_law,
            "fickian",
            "Ours, not in the paper (whose §4.1 leaves c open): the "
            "shifting velocity c of Formulation = velocity_shifting. none: "
            "c = 0 (the total Lagrangian system, bit for bit) | fickian: "
            "the concentration-gradient shift of SPH particle shifting "
            "(Lind, Xu, Stansby & Rogers, J. Comput. Phys. 231 (2012) "
            "1499; the velocity scaling of the diffusion coefficient after "
            "Skillen et al., CMAME 265 (2013) 163): the particles move "
            "with v - c (19e), down the concentration gradient relative to "
            "the material, c_a = A h |v_a| (grad C_a - F_a^-T grad C_a^0), "
            "grad C_a = sum_b Omega_b grad W(x_a - x_b) over the pairs at "
            "the current positions, grad C_a^0 the same on the referential "
            "lattice, frozen over each step's three stages, W = -F^-1 c "
            "tangential on the faces (doc/forms.md). Method = sph only.",
            Patterns::Selection("none|fickian"));
      s.add("Shifting coefficient",
            shifting_coefficient,
            "0.01",
            "Ours: A of Shifting law = fickian [-], >= 0 (0: c = 0). "
            "Small, because the form has no F_Psi to take the shift: F is "
            "strained by -grad c, which puts energy in (the Taylor bar "
            "stops for energy growth with A = 1, and with A >= 0.03 and "
            "Shifting velocity scale = maximum; doc/forms.md).",
            Patterns::Double(),
            non_negative());
      s.add("Shifting velocity scale",
            shifting_scale,
            "local",
            "Ours: the speed U that replaces |v_a| in Shifting law = "
            "fickian, c_a = A h U (...): local (U = |v_a|, the velocity "
            "scaling of Skillen et al. 2013) | maximum (U = the largest "
            "|v| over the body at t^n, as the delta+-SPH shift of Sun et "
            "al. scales with the largest velocity; it keeps shifting where "
            "the material has stopped).",
            Patterns::Selection("local|maximum"));
      s.add("Reference update interval",
            reference_update_interval,
            "0",
            "Ours, not in the paper (whose §4.2 leaves the law of F_bar_Psi "
            "open; the re-referencing of its refs. [33, 37]): with "
            "Formulation = updated_reference, every this many steps the "
            "current positions become the referential configuration "
            "(chi := x, F_Phi := I, F_bar_Psi := F^-1, F and v unchanged "
            "per particle) and the pair graph (neighbours, corrections "
            "(49), volumes J_Phi Omega, pseudo-area vectors) is built "
            "again on it; 0 = never (F_bar_Psi = I: the total Lagrangian "
            "system to round-off). Method = sph, global time stepping, no "
            "checkpoints or --resume, and scenes without traction or heat "
            "flux faces (doc/forms.md).",
            Patterns::Integer(0));
      s.add("Reference update stretch",
            reference_update_stretch,
            "0",
            "Ours, not in the paper: the reference update of Reference "
            "update interval also when some particle's F_Phi stretches its "
            "neighbourhood by more than this, max(sigma_max(F_Phi), "
            "1 / sigma_min(F_Phi)) - 1 > s (sigma the singular values; the "
            "ratio of a pair's current to referential distance lies in "
            "[sigma_min, sigma_max] to first order) [-], >= 0; 0 = off. "
            "Checked after every step.",
            Patterns::Double(),
            non_negative());
      s.add("Kernel",
            kernel,
            "wendland_c2",
            "SPH kernel with support 2h: wendland_c2 | cubic_spline.",
            Patterns::Selection("wendland_c2|cubic_spline"));
      s.add("h over dx",
            h_over_dx,
            "1.3",
            "Smoothing length over particle spacing [-], > 0.",
            Patterns::Double(),
            positive());
      s.add("Correction",
            correction,
            "mixed",
            "Kernel correction: mixed (kernel + gradient, zero- and "
            "first-order complete) | gradient | none.",
            Patterns::Selection("mixed|gradient|none"));
      s.add("Boundary-consistent pairs",
            boundary_consistent,
            "false",
            "Ours, not in the paper (whose pairs are the corrected "
            "kernel's (49)): replace the kernel pseudo-area vectors by the "
            "closest "
            "antisymmetric ones that keep linear exactness and put "
            "the whole discrete boundary area on the boundary "
            "particles (a least-squares correction at set-up, see "
            "doc/ale.md). Needed for second order next to faces "
            "that carry tractions (Dirichlet faces). With Method = fv "
            "not read (a warning): the median-dual pairs are so already.",
            Patterns::Bool());
      s.add("Reconstruction",
            reconstruction,
            "linear",
            "Velocity jump fed to the upwind stabilisation (65)-(66): "
            "linear (linear reconstruction of v at the pair midpoint, "
            "as in the paper's ref. [44]) | linear_limited (ours, not in "
            "the paper: the same, "
            "limited pair by pair so that every pair dissipates, "
            "(64) >= 0 by construction, at the price of more "
            "dissipation) | constant (ours: first order, v_b - v_a).",
            Patterns::Selection("linear|linear_limited|constant"));
      s.add("Stabilisation factor",
            stabilisation,
            "1",
            "Scaling of the stabilisation matrix S_ab of (66) [-], "
            ">= 0; 0 switches upwinding off.",
            Patterns::Double(),
            non_negative());
    }
    {
      ParameterDeclarations::Section s(declarations, "D - Time");
      s.add("End time",
            end_time,
            "0.1",
            "Final time [s], > 0.",
            Patterns::Double(),
            positive());
      s.add("CFL",
            cfl,
            "0.9",
            "alpha_CFL of (70) [-], in (0, 1.5]; h is the smallest "
            "referential neighbour distance |chi_b - chi_a| (fixed with the "
            "pairs; the current distances do not enter), the speed the "
            "largest c_p / sigma_min(F) (ALE: (c_p + |F W|) / "
            "sigma_min(F_Phi)) over the particles (doc/ale.md, \"CFL\").",
            Patterns::Double(),
            Range{[](const double x) { return x > 0. && x <= 1.5; },
                  "a number in (0, 1.5]"});
      s.add("Angular momentum projection",
            projection,
            "false",
            "Project the internal forces of every RK stage so that "
            "linear and angular momentum are conserved exactly "
            "(paper (75)-(78)), in the total Lagrangian and the ale "
            "formulations alike (see doc/ale.md); the work of the "
            "correction is the monitor projection_work. Only for bodies "
            "with no essential boundary condition.",
            Patterns::Bool());
      s.add("Material motion CFL",
            material_motion_cfl,
            "false",
            "Ours, not in the paper (whose (70) bounds the physical waves "
            "only): with I - ALE motion/Motion = solved, the time step also "
            "bounds the waves of the material motion (47f), c_hat_p / "
            "(sqrt(J_Psi) sigma_min(F_Psi)) per node with c_hat_p^2 = (4/3 "
            "zeta mu + gamma E / 6 + delta E) / rho (doc/ale_plasticity.md, "
            "\"The material motion's speed in the CFL\"). With Time "
            "stepping = multirate it is bounded always (doc/multirate.md).",
            Patterns::Bool());
      s.add("Step level statistics",
            step_levels,
            "false",
            "Ours, not in the paper (a diagnostic for multirate time "
            "stepping): monitor each particle's own stable step dt_a = "
            "alpha_CFL h_a / c_a of (70), with h_a its smallest referential "
            "pair distance, as three more monitors.csv columns: "
            "stable_step_min (min_a dt_a), step_levels (how many power-of-"
            "two levels dt_a / min dt_a spans) and multirate_ideal_gain "
            "(N / sum_a 2^-l_a, l_a = floor(log2(dt_a / min dt_a)): the "
            "particle-step cost of the global step over that of ideal "
            "power-of-two levels; doc/performance.md).",
            Patterns::Bool());
      s.add("Time stepping",
            time_stepping,
            "global",
            "Ours, not in the paper (whose (69)-(70) take one global step): "
            "global, every particle takes the step (70); multirate, each "
            "particle steps at the power-of-two fraction of a macro step "
            "that its own stable step allows (its speed and its neighbours' "
            "over its smallest pair distance), the SSP-RK3 (69) per level, "
            "the particles of coarser levels linearly extrapolated for the "
            "finer ones, and the pair impulses across levels refluxed so "
            "that linear momentum stays exact (doc/multirate.md). Total "
            "Lagrangian SPH (and FV with CFL <= 0.45) and ALE with I - ALE "
            "motion/Motion = solved (its material pair forces and J_Psi "
            "flux refluxed too, the plastic remap once per level step), "
            "isothermal or with heat (the entropy (47e) per level step, its "
            "pair rates refluxed); the scene's body force, tractions, heat "
            "flux faces and entropy sources act on each node at its own "
            "level's stages. Not with the angular momentum projection, "
            "prescribed-strain layers or dummy particles, for now.",
            Patterns::Selection("global|multirate"));
      s.add("Multirate levels",
            multirate_levels,
            "4",
            "Ours (with Time stepping = multirate): the deepest level L; the "
            "finest particles step at 2^-L of the macro step. The macro step "
            "and the number of levels used are chosen at every step to "
            "minimise the particle-stage count.",
            Patterns::Integer(1, 12));
      s.add("Multirate partition",
            multirate_partition,
            "levels",
            "Ours, not in the paper (with Time stepping = multirate on more "
            "than one rank): levels, the particles are shared among the "
            "ranks so that each level's particles are, as far as the cuts "
            "of the background cells along a Morton curve allow: every "
            "rank runs every level's stages, so the critical path of a "
            "macro step is sum_l 2^l max_r n_{l,r}; the run is "
            "repartitioned (the particles and their state moved to their "
            "new ranks) when the levels have changed so that another cut "
            "shortens that path by 10% or more, checked every 16 macro "
            "steps (doc/multirate.md, \"The partition\"). count, the "
            "equal-count partition of the global step, kept throughout. "
            "The results agree with those of one rank to round-off either "
            "way.",
            Patterns::Selection("levels|count"));
      s.add("Maximum steps",
            max_steps,
            "0",
            "Stop after this many steps; 0 = no limit.",
            Patterns::Integer(0));
    }
    {
      ParameterDeclarations::Section s(declarations, "G - Output");
      s.add("Directory",
            output_directory,
            "alesph-output",
            "Output directory (created if missing).",
            Patterns::Anything());
      s.add("Output interval",
            output_interval,
            "0.01",
            "Simulated time between particle outputs (VTU or HDF5, "
            "G - Output/Format) [s], > 0.",
            Patterns::Double(),
            positive());
      s.add("Write VTU",
            write_vtu,
            "true",
            "Write the particle fields at every output interval, in "
            "G - Output/Format (the name is older than the hdf5 format: "
            "false turns off both).",
            Patterns::Bool());
      s.add("Format",
            output_format,
            "vtu",
            "File format of the particle output (ours, not from the paper): "
            "vtu = one VTU per rank and output time, a PVTU joining them "
            "and the series solution.pvd; hdf5 = one HDF5 file "
            "solution_NNNN.h5 per output time written by all ranks "
            "together (collective MPI-IO through deal.II's HDF5 wrappers: "
            "datasets nodes, cells and one per field, the layout of "
            "deal.II's write_hdf5_parallel), and the series solution.xdmf, "
            "which ParaView opens and scripts/read_hdf5.py reads. The same "
            "fields in both.",
            Patterns::Selection("vtu|hdf5"));
      s.add("Monitor interval",
            monitor_interval,
            "1",
            "Steps between rows of monitors.csv.",
            Patterns::Integer(1));
      s.add(
        "Progress interval",
        progress_interval,
        "2",
        "Wall-clock seconds between progress lines [s] (a line is also printed "
        "at every tenth of the end time), >= 0; 0 = every step.",
        Patterns::Double(),
        non_negative());
    }
    {
      ParameterDeclarations::Section s(declarations, "H - Stability");
      s.add("Energy growth tolerance",
            energy_tolerance,
            "0.05",
            "Ours, not in the paper (a guard). Stop when the total "
            "energy, net of the external work "
            "where that is tracked (monitor external_work), exceeds "
            "its initial value by this fraction of the larger of "
            "E(0) and the work put in [-], > 0.",
            Patterns::Double(),
            positive());
      s.add("Time step collapse fraction",
            dt_collapse_fraction,
            "1e-9",
            "Ours, not in the paper (a guard). Stop when the time step (70) "
            "falls below this fraction of the first step [-], in (0, 1).",
            Patterns::Double(),
            Range{[](const double x) { return x > 0. && x < 1.; },
                  "a number in the open interval (0, 1)"});
      s.add("Clumping fraction",
            clumping_fraction,
            "1e-3",
            "Ours, not in the paper (a guard). Stop when some pair of "
            "neighbours comes closer than this "
            "fraction of its referential distance, |x_b - x_a| < f "
            "|chi_b - chi_a| (particle clumping) [-], in [0, 1); 0 = off. "
            "Checked at every step; the run's smallest ratio is printed at "
            "its end. The Taylor bar (total Lagrangian), whose particles at "
            "the wall's edge flatten most of the benchmarks, comes to 0.0198 "
            "(M1) and 0.0101 (M3) by 80 us; the ratio falls with the "
            "spacing there, so finer runs may need a smaller fraction.",
            Patterns::Double(),
            Range{[](const double x) { return x >= 0. && x < 1.; },
                  "a number in [0, 1)"});
    }
    {
      ParameterDeclarations::Section s(declarations, "J - Checkpoint");
      s.add("Interval",
            checkpoint_interval,
            "0",
            "Simulated time between checkpoints [s], >= 0; 0 = none. "
            "A checkpoint is also written when the run receives SIGTERM "
            "or SIGINT; alesph FILE.prm --resume continues from the "
            "newest one.",
            Patterns::Double(),
            non_negative());
      s.add("Wall-clock interval",
            checkpoint_wall_interval,
            "0",
            "Wall-clock time between checkpoints [s], >= 0; 0 = none.",
            Patterns::Double(),
            non_negative());
      s.add("Keep",
            checkpoint_keep,
            "2",
            "How many checkpoints to keep in the output directory; the "
            "oldest are removed.",
            Patterns::Integer(1));
    }
  }

  void
  RunParameters::check() const
  {
    if (is_plastic() && !(melting_temperature > transition_temperature))
      {
        std::ostringstream value, transition;
        value << melting_temperature;
        transition << transition_temperature;
        throw InputError("B - Material/Melting temperature",
                         value.str(),
                         "a temperature above B - Material/Transition "
                         "temperature (" +
                           transition.str() + " K)");
      }
    if (is_plastic() && !(theta_R < melting_temperature))
      {
        // above theta_melting (25) makes the yield stress zero: a fluid,
        // which the Hencky solid does not model
        std::ostringstream value, melting;
        value << theta_R;
        melting << melting_temperature;
        throw InputError("B - Material/Reference temperature",
                         value.str(),
                         "a temperature below B - Material/Melting "
                         "temperature (" +
                           melting.str() +
                           " K) with a plastic model (the Johnson-Cook yield "
                           "stress (24)-(25) vanishes at melting)");
      }
    if (ale_motion && ale_motion->is_solved())
      {
        if (ale_motion->f_bar_limit != 0. &&
            (ale_motion->f_bar_limit < 1. ||
             (ale_motion->f_bar.rfind("axial_", 0) != 0 &&
              ale_motion->f_bar.rfind("stretch_", 0) != 0)))
          throw InputError("I - ALE motion/F bar stretch limit",
                           Utilities::to_string(ale_motion->f_bar_limit),
                           "0 (no limit) or a number >= 1, with I - ALE "
                           "motion/F bar = axial_* or stretch_* (F bar = " +
                             ale_motion->f_bar + ")");
        if (!uses_ale_motion())
          throw InputError("I - ALE motion/Motion",
                           ale_motion->motion,
                           "none, sinusoidal or expression (ignored) with "
                           "C - Discretisation/Formulation = " +
                             formulation +
                             "; a solved material motion needs "
                             "Formulation = ale");
        if (formulation != "ale")
          throw InputError("C - Discretisation/Formulation",
                           formulation,
                           "ale with I - ALE motion/Motion = solved (the "
                           "material stress (45) needs F_Psi of (47c) and "
                           "J_Psi of (47d))");
      }
    if (is_plastic() && uses_ale_motion() &&
        ale_motion->plastic_remap_energy == "consistent")
      {
        if (ale_motion->plastic_remap_split != "corrector")
          throw InputError("I - ALE motion/Plastic remap energy",
                           ale_motion->plastic_remap_energy,
                           "free with I - ALE motion/Plastic remap split = " +
                             ale_motion->plastic_remap_split +
                             " (consistent, ours, corrects the "
                             "corrector (74) after the step: Plastic remap "
                             "split = corrector)");
      }
    if (is_plastic() && uses_ale_motion() &&
        ale_motion->volumetric_convection_energy == "consistent")
      {
        if (ale_motion->plastic_remap_energy != "consistent")
          throw InputError("I - ALE motion/Volumetric convection energy",
                           ale_motion->volumetric_convection_energy,
                           "free with I - ALE motion/Plastic remap energy = " +
                             ale_motion->plastic_remap_energy +
                             " (the volumetric correction completes the "
                             "deviatoric one: Plastic remap energy = "
                             "consistent)");
        if (material != "hencky_plasticity")
          throw InputError("I - ALE motion/Volumetric convection energy",
                           ale_motion->volumetric_convection_energy,
                           "free with B - Material/Model = " + material +
                             " (the correction solves for J in the Hencky "
                             "volumetric energy kappa / 2 (ln J)^2: Model = "
                             "hencky_plasticity)");
      }
    if (is_velocity_shifting() && method != "sph" && shifting_law == "fickian")
      throw InputError("C - Discretisation/Shifting law",
                       shifting_law,
                       "none with C - Discretisation/Method = " + method +
                         " (the Fickian law evaluates the SPH kernel at the "
                         "particles' current positions; the FV dual has no "
                         "kernel)");
    if (is_velocity_shifting() && projection)
      throw InputError("D - Time/Angular momentum projection",
                       "true",
                       "false with C - Discretisation/Formulation = "
                       "velocity_shifting (the projection's stage positions "
                       "(75) assume the particles move with v; here they "
                       "move with v - c, and mass flows between them)");
    if (is_plastic() && is_eulerian())
      throw InputError("C - Discretisation/Formulation",
                       formulation,
                       "total_lagrangian, ale, velocity_shifting or "
                       "updated_reference with B - Material/Model = " +
                         material +
                         " (the plastic state of the Eulerian form is not "
                         "built; doc/forms.md)");
    if (updates_reference())
      {
        const auto [which, value] = reference_update_setting();
        const auto refuse         = [&](const std::string &why) {
          throw InputError(which, value, "0 (no reference update) " + why);
        };
        if (!is_updated_reference())
          refuse("with C - Discretisation/Formulation = " + formulation +
                 " (the reference update belongs to the updated reference "
                 "form (20), Formulation = updated_reference)");
        if (method != "sph")
          refuse("with C - Discretisation/Method = " + method +
                 " (the update builds an SPH pair graph on the current "
                 "positions; the FV dual mesh is not rebuilt)");
        if (time_stepping != "global")
          refuse("with D - Time/Time stepping = " + time_stepping);
        if (checkpoint_interval > 0. || checkpoint_wall_interval > 0.)
          refuse("with J - Checkpoint/Interval or Wall-clock interval "
                 "> 0 (a checkpoint does not hold the updated referential "
                 "configuration: not built)");
      }
    if (is_eulerian() && projection)
      throw InputError("D - Time/Angular momentum projection",
                       "true",
                       "false with C - Discretisation/Formulation = "
                       "eulerian (the particles do not move: the "
                       "projection's stage positions (75) assume they move "
                       "with v)");
    if (is_plastic() && uses_ale_motion() && formulation != "ale")
      throw InputError("C - Discretisation/Formulation",
                       formulation,
                       "ale or total_lagrangian with B - Material/Model = " +
                         material +
                         " (the plastic remap (74) uses J_Psi of (47d))");
    if (is_classical() && is_thermal())
      throw InputError("B - Material/Model",
                       material,
                       "neo_hookean or hencky_plasticity with "
                       "C - Discretisation/Formulation = "
                       "classical_total_lagrangian (the classical "
                       "comparison method is built isothermal: no entropy "
                       "law (47e), no heat flux)");
    if (is_classical() && method != "sph")
      throw InputError("C - Discretisation/Formulation",
                       formulation,
                       "total_lagrangian or ale with C - Discretisation/"
                       "Method = " +
                         method +
                         " (the classical displacement-based form is an "
                         "SPH comparison method, the paper's CTLF; the FV "
                         "comparison method is the Godunov one)");
    if (output_directory.empty())
      throw InputError("G - Output/Directory", "", "a non-empty path");
    parse_probe_points(probe_points); // InputError if malformed
  }

  namespace
  {
    /** Every scene model and the ALE motion, declared and bound. */
    struct Components
    {
      std::map<std::string, std::shared_ptr<SceneModel>> scene_models;
      std::shared_ptr<AleMotion>                         ale_motion;

      Components(ParameterDeclarations &declarations)
          : ale_motion(std::make_shared<AleMotion>())
      {
        for (const auto &name : scene_registry::names())
          {
            std::shared_ptr<SceneModel> model = scene_registry::create(name);
            declarations.set_owner("scene:" + name);
            model->declare_parameters(declarations);
            scene_models[name] = model;
          }
        declarations.set_owner("");
        ale_motion->declare_parameters(declarations);
      }

      /** Hand them, as parsed, to @p parameters. */
      void
      give_to(RunParameters &parameters) const
      {
        parameters.scene_models.clear();
        for (const auto &m : scene_models)
          parameters.scene_models[m.first] = m.second;
        parameters.ale_motion = ale_motion;
      }
    };

    /** The last component of @p path ("Sub/Face x-/Velocity" -> "Velocity")
     * and the path of its subsection. */
    std::pair<std::string, std::string>
    split_path(const std::string &path)
    {
      const auto slash = path.rfind('/');
      return {path.substr(0, slash), path.substr(slash + 1)};
    }

    /**
     * Why the run does not read entry @p path (set away from its default),
     * or "" when it does (issue 24, item 5). The rules follow the code that
     * reads each entry: Material::from_parameters(), the scenes' create(),
     * AleMotion, make_scene(), the graph builders, the time loop.
     */
    std::string
    unused_reason(const RunParameters         &p,
                  const ParameterDeclarations &declarations,
                  const std::string           &path)
    {
      const auto [section, name] = split_path(path);
      // a scene's own entry, while another scene runs
      const auto owners = declarations.owners(path);
      if (!owners.empty() && owners.count("") == 0 &&
          owners.count("scene:" + p.scene) == 0)
        {
          std::string names;
          for (const auto &o : owners)
            names += (names.empty() ? "" : ", ") + o.substr(6);
          return "it belongs to the scene" +
                 std::string(owners.size() > 1 ? "s " : " ") + names +
                 ", and A - Scene/Scene = " + p.scene;
        }
      // a face's value for a condition it does not have
      if (section.find("/Face ") != std::string::npos)
        {
          const auto value = [&](const std::string &n) {
            return p.values.at(section + "/" + n);
          };
          if (name == "Velocity" && value("Condition") != "velocity")
            return "it is read with Condition = velocity, and this face has "
                   "Condition = " +
                   value("Condition");
          if (name == "Traction" && value("Condition") != "traction")
            return "it is read with Condition = traction, and this face has "
                   "Condition = " +
                   value("Condition");
          if (name == "Heat flux" && value("Thermal condition") != "heat_flux")
            return "it is read with Thermal condition = heat_flux, and this "
                   "face has Thermal condition = " +
                   value("Thermal condition");
          if (name == "Temperature" &&
              value("Thermal condition") != "temperature")
            return "it is read with Thermal condition = temperature, and "
                   "this face has Thermal condition = " +
                   value("Thermal condition");
          return "";
        }
      if (section == "B - Material")
        {
          // the manufactured solution builds its Mie-Gruneisen model from
          // the thermal entries in every run; the translation patch reads
          // the reference temperature
          const bool manufactured = p.scene == "manufactured";
          if ((name == "Thermal conductivity" || name == "Specific heat" ||
               name == "Thermal expansion" || name == "Mie-Gruneisen q") &&
              !p.is_thermal() && !manufactured)
            return "it is read by the thermal models (mie_gruneisen, "
                   "thermo_plasticity), and B - Material/Model = " +
                   p.material;
          if (name == "Reference temperature" && !p.is_thermal() &&
              !p.is_plastic() && !manufactured &&
              p.scene != "translation_patch")
            return "it is read by the thermal and plastic models, and "
                   "B - Material/Model = " +
                   p.material;
          if ((name == "Yield stress" || name == "Hardening modulus" ||
               name == "Hardening exponent" ||
               name == "Strain rate coefficient" ||
               name == "Reference strain rate" ||
               name == "Softening exponent" ||
               name == "Transition temperature" ||
               name == "Melting temperature") &&
              !p.is_plastic())
            return "it is read by the plastic models (hencky_plasticity, "
                   "thermo_plasticity), and B - Material/Model = " +
                   p.material;
          return "";
        }
      if ((path == "C - Discretisation/Shifting law" ||
           path == "C - Discretisation/Shifting coefficient" ||
           path == "C - Discretisation/Shifting velocity scale") &&
          !p.is_velocity_shifting())
        return "it is read with C - Discretisation/Formulation = "
               "velocity_shifting, and Formulation = " +
               p.formulation;
      if ((path == "C - Discretisation/Shifting coefficient" ||
           path == "C - Discretisation/Shifting velocity scale") &&
          p.shifting_law != "fickian")
        return "it is read with C - Discretisation/Shifting law = fickian, "
               "and Shifting law = " +
               p.shifting_law;
      if (section == "C - Discretisation" && p.method == "fv" &&
          (name == "Kernel" || name == "h over dx" || name == "Correction"))
        return "the SPH kernel's entries do not apply to "
               "C - Discretisation/Method = fv (median-dual pair vectors)";
      if (path == "C - Discretisation/Boundary-consistent pairs" &&
          p.method == "fv")
        // (accepted, so that an SPH prm file that asks for them runs
        // with Method = fv too: what they ask for holds already)
        return "the FV median-dual pair vectors of C - Discretisation/"
               "Method = fv are antisymmetric and linearly exact already";
      if (section == "I - ALE motion" && p.ale_motion)
        {
          if (!p.uses_ale_motion())
            // (Motion = none is the documented way to turn the section
            // off for the total Lagrangian twin of an ALE prm file)
            return name == "Motion" ?
                     "" :
                     "the ALE motion is not read with C - Discretisation/"
                     "Formulation = " +
                       p.formulation;
          const std::string &motion = p.ale_motion->motion;
          if (name == "Plastic remap" || name == "Plastic remap split" ||
              name == "Plastic remap gradient" ||
              name == "Plastic remap energy" ||
              name == "Volumetric convection energy")
            return p.is_plastic() ?
                     "" :
                     "the plastic remap (74) is read by the plastic models, "
                     "and B - Material/Model = " +
                       p.material;
          const bool solved_only =
            name == "Alpha" || name == "Gamma" || name == "Zeta" ||
            name == "Volumetric weight" || name == "F bar" ||
            name == "F bar stretch limit" || name == "Stabilisation speeds" ||
            name == "Spring stretch";
          if (solved_only && motion != "solved")
            return "it is read with Motion = solved, and I - ALE "
                   "motion/Motion = " +
                   motion;
          if ((name == "Amplitude" || name == "Period") &&
              motion != "sinusoidal")
            return "it is read with Motion = sinusoidal, and I - ALE "
                   "motion/Motion = " +
                   motion;
          if (name == "Velocity" && motion != "expression" &&
              motion != "solved")
            return "it is read with Motion = expression or solved, and "
                   "I - ALE motion/Motion = " +
                   motion;
          return "";
        }
      if (path == "D - Time/Material motion CFL" &&
          !(p.is_ale() && p.ale_motion && p.ale_motion->is_solved()))
        return "it is read with I - ALE motion/Motion = solved";
      if ((path == "G - Output/Output interval" ||
           path == "G - Output/Format") &&
          !p.write_vtu)
        return "it is read with G - Output/Write VTU = true";
      return "";
    }
  } // namespace

  namespace
  {
    std::string
    print(const ParameterHandler &prm)
    {
      std::ostringstream out;
      prm.print_parameters(out, ParameterHandler::PRM);
      return out.str();
    }

  } // namespace

  RunParameters::RunParameters()
  {
    ParameterHandler      prm;
    ParameterDeclarations declarations(prm);
    declare_parameters(declarations);
    const Components components(declarations);
    components.give_to(*this);
    used_parameters = print(prm);
    values          = declarations.values();
  }

  const std::string &
  RunParameters::value(const std::string &path) const
  {
    const auto v = values.find(path);
    if (v == values.end())
      throw InputError(path, "", "a declared parameter");
    return v->second;
  }

  RunParameters
  parse_parameters(const std::string              &prm_text,
                   const std::vector<std::string> &sets,
                   const std::string              &source)
  {
    RunParameters         parameters;
    ParameterHandler      prm;
    ParameterDeclarations declarations(prm);
    parameters.declare_parameters(declarations);
    const Components components(declarations);

    if (!prm_text.empty())
      {
        std::istringstream in(prm_text);
        declarations.parse_input(in, source);
      }
    for (const auto &s : sets)
      set_parameter_from_string(declarations, s);

    declarations.check();
    components.give_to(parameters);
    parameters.check();
    // the prescribed ALE motion means nothing to a total Lagrangian run: a
    // value given for it is a mistake (the formulation, or the motion),
    // unless the run says Motion = none, which turns the section off (the
    // total Lagrangian twin of an ALE prm file: --set Formulation =
    // total_lagrangian --set Motion = none)
    const bool motion_off =
      parameters.ale_motion && parameters.ale_motion->motion == "none";
    if (!parameters.uses_ale_motion() && !motion_off)
      for (const auto &path : declarations.changed())
        if (path.rfind("I - ALE motion/", 0) == 0)
          throw InputError(path,
                           declarations.values().at(path),
                           "its default (" + declarations.default_value(path) +
                             ") with C - Discretisation/Formulation = " +
                             parameters.formulation +
                             ": the ALE motion is used by the ale "
                             "formulations only (velocity_shifting takes "
                             "its W from C - Discretisation/Shifting "
                             "law, updated_reference has W = 0, eulerian "
                             "W = -F^-1 v)");
    // the classical form has no upwinding: a stabilisation entry set for it
    // would silently do nothing
    if (parameters.is_classical())
      for (const auto &path : declarations.changed())
        if ((path == "C - Discretisation/Stabilisation factor" &&
             parameters.stabilisation != 0.) ||
            path == "C - Discretisation/Reconstruction")
          throw InputError(
            path,
            declarations.values().at(path),
            "its default (" + declarations.default_value(path) + ")" +
              (path == "C - Discretisation/Reconstruction" ? "" : " or 0") +
              " with C - Discretisation/Formulation = "
              "classical_total_lagrangian: the classical form "
              "has no upwinding stabilisation (54a), so the "
              "entry is not used");
    for (const auto &m : components.scene_models)
      m.second->check();
    parameters.used_parameters = print(prm);
    parameters.values          = declarations.values();
    parameters.warnings.clear();
    for (const auto &path : declarations.changed())
      if (const std::string why = unused_reason(parameters, declarations, path);
          !why.empty())
        parameters.warnings.push_back("parameter '" + path + "' = '" +
                                      parameters.values.at(path) +
                                      "' is not read: " + why);
    return parameters;
  }

  std::vector<std::pair<std::string, Point<3>>>
  parse_probe_points(const std::string &text)
  {
    std::vector<std::pair<std::string, Point<3>>> probes;
    const std::string allowed = "\"NAME: x, y, z\" items separated by ';' "
                                "(NAME of letters, digits and '_', each "
                                "once; x, y, z numbers [m]), or nothing";
    for (const std::string &item_text : Utilities::split_string_list(text, ';'))
      {
        const std::string item  = Utilities::trim(item_text);
        const auto        colon = item.find(':');
        if (colon == std::string::npos)
          throw InputError("A - Scene/Probes", text, allowed);
        const std::string name = Utilities::trim(item.substr(0, colon));
        bool              good = !name.empty();
        for (const char c : name)
          good =
            good && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
        const std::vector<std::string> xyz =
          Utilities::split_string_list(item.substr(colon + 1), ',');
        good = good && xyz.size() == 3;
        Point<3> p;
        for (unsigned int i = 0; good && i < 3; ++i)
          {
            good = Patterns::Double().match(xyz[i]);
            if (good)
              p[i] = Utilities::string_to_double(xyz[i]);
          }
        for (const auto &other : probes)
          good = good && other.first != name;
        if (!good)
          throw InputError("A - Scene/Probes", text, allowed);
        probes.emplace_back(name, p);
      }
    return probes;
  }

  std::string
  default_parameters()
  {
    return RunParameters().used_parameters;
  }

  void
  set_parameter_from_string(ParameterDeclarations &declarations,
                            const std::string     &assignment)
  {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos)
      throw InputError("--set", assignment, "\"Subsection/Name=value\"");
    declarations.set(Utilities::trim(assignment.substr(0, eq)),
                     Utilities::trim(assignment.substr(eq + 1)));
  }
  std::pair<std::string, std::string>
  RunParameters::reference_update_setting() const
  {
    if (reference_update_interval > 0)
      return {"C - Discretisation/Reference update interval",
              std::to_string(reference_update_interval)};
    return {"C - Discretisation/Reference update stretch",
            number_text(reference_update_stretch)};
  }
} // namespace alesph
