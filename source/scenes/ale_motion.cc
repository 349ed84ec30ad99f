#include <alesph/io/parameter_declarations.h>
#include <alesph/scenes/ale_motion.h>
#include <alesph/scenes/scene_tools.h>

#include <cmath>
#include <limits>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    /**
     * The sinusoidal material motion of (79) on the box [lo, lo + (L, H, .)]:
     * chi~ = chi - lo (coordinates shifted so that the sines vanish on the
     * faces), hence W is tangential on every face of the box. W is the exact
     * time derivative of (79); the paper's printed (80) lacks a factor 4 in
     * its second component (d/dt sin^2(2 pi t/T) = (4 pi/T) sin cos), read
     * here as a typesetting slip, since Psi must integrate W.
     */
    void
    sinusoidal_motion(Scene &s, const double beta, const double T)
    {
      // the body's bounding box (dummy particles outside it follow the same
      // smooth motion)
      Point<3> lo, hi;
      for (unsigned int c = 0; c < 3; ++c)
        {
          lo[c] = std::numeric_limits<double>::max();
          hi[c] = -std::numeric_limits<double>::max();
        }
      for (const auto &p : s.lattice.position)
        if (!s.dummy_region || !s.dummy_region(p))
          for (unsigned int c = 0; c < 3; ++c)
            {
              lo[c] = std::min(lo[c], p[c]);
              hi[c] = std::max(hi[c], p[c]);
            }
      const double L = hi[0] - lo[0], H = hi[1] - lo[1];
      const auto   shape = [=](const Point<3> &chi, double &a1, double &a2) {
        const double x = 2. * M_PI * (chi[0] - lo[0]) / L;
        const double y = 2. * M_PI * (chi[1] - lo[1]) / H;
        a1             = beta * std::sin(x) * (std::cos(y) + std::sin(y));
        a2 = beta * H / L * std::sin(y) * (std::cos(x) + std::sin(x));
      };
      s.ale_displacement = [=](const Point<3> &chi, const double t) {
        double a1, a2;
        shape(chi, a1, a2);
        const double s1 = std::sin(M_PI * t / T),
                     s2 = std::sin(2. * M_PI * t / T);
        return Tensor<1, 3>({a1 * s1 * s1, a2 * s2 * s2, 0.});
      };
      s.ale_velocity = [=](const Point<3> &chi, const double t) {
        double a1, a2;
        shape(chi, a1, a2);
        return Tensor<1, 3>({a1 * M_PI / T * std::sin(2. * M_PI * t / T),
                             a2 * 2. * M_PI / T * std::sin(4. * M_PI * t / T),
                             0.});
      };
      s.ale_n_modes = 2;
      s.ale_space   = [=](const Point<3> &chi, double *M) {
        double a1, a2;
        shape(chi, a1, a2);
        M[0] = a1;
        M[1] = M[2] = 0.;
        M[3]        = 0.;
        M[4]        = a2;
        M[5]        = 0.;
      };
      s.ale_time = [=](const double t, double *c) {
        c[0] = M_PI / T * std::sin(2. * M_PI * t / T);
        c[1] = 2. * M_PI / T * std::sin(4. * M_PI * t / T);
      };
    }
  } // namespace

  void
  AleMotion::declare_parameters(ParameterDeclarations &declarations)
  {
    ParameterDeclarations::Section s(declarations, "I - ALE motion");
    s.add("Motion",
          motion,
          "sinusoidal",
          "Material velocity W for the ale formulations: none (W = 0) | "
          "sinusoidal (paper (79)-(80) on the scene's bounding box, "
          "tangential on its faces) | expression (ours, not in the paper: "
          "Velocity below) | solved (the conservation law (41) for p_W = "
          "rho_chi W, (47f), with the stress P_W of (42)-(46) and the "
          "parameters below; W tangential on the boundary particles).",
          Patterns::Selection("none|sinusoidal|expression|solved"));
    s.add("Alpha",
          alpha,
          "1",
          "alpha of (42) for Motion = solved: weight of the F-bar part "
          "Psi_hat(F_bar F_Psi), in [0, 1].",
          Patterns::Double(0., 1.));
    s.add("Gamma",
          gamma,
          "0",
          "gamma of (42)-(43) for Motion = solved: weight of the spring "
          "energy d/4 E (ln lambda_Psi)^2, in [0, 1].",
          Patterns::Double(0., 1.));
    s.add("Zeta",
          zeta,
          "0.02",
          "zeta of (46) for Motion = solved: the fictitious shear modulus "
          "mu_hat = zeta mu, in [0, 1].",
          Patterns::Double(0., 1.));
    s.add("Volumetric weight",
          volumetric,
          "0",
          "delta of a volumetric term delta E / 2 (ln J_Psi)^2 added to the "
          "potential (42) for Motion = solved, in [0, 1]. Not in the paper "
          "(0, the default, is its potential): the isochoric (46) is "
          "scale-free and the spring (43) holds the mean stretch only, so "
          "nothing in (42) keeps J_Psi away from 0 (doc/ale_plasticity.md, "
          "\"Necking\").",
          Patterns::Double(0., 1.));
    s.add("F bar",
          f_bar,
          "identity",
          "F_bar(F) of (42) for Motion = solved: identity (F_bar_Phi = "
          "F_Psi) | axial_x | axial_y | axial_z (the selective (91): the "
          "identity with the axis' diagonal entry of F, F_33 for axial_z, "
          "the paper's; axial_x and axial_y, the same on another axis, are "
          "ours; F_bar_Phi is inverted where that entry is <= 0, which a "
          "strongly sheared or rotated material reaches) | stretch_x | "
          "stretch_y | stretch_z (ours, not in the paper: the identity with "
          "the stretch |F e_i| of the material fibre along the axis, > 0 "
          "always; = F_ii where F does not shear that fibre) | full (ours, "
          "not in the paper: F_bar = F, F_bar_Phi = F_Phi).",
          Patterns::Selection(
            "identity|axial_x|axial_y|axial_z|stretch_x|stretch_y|stretch_z|"
            "full"));
    s.add("F bar stretch limit",
          f_bar_limit,
          "0",
          "Ours, not in the paper. For F bar = axial_* or stretch_*: the "
          "largest stretch the selective F-bar takes from F (its entry "
          "min(F_ii or |F e_i|, "
          "limit)); 0 (the default): no limit, the F-bar as (91) prints it. "
          "The F-bar asks F_Psi,ii -> 1 / stretch: where the material is "
          "compressed along the axis the particles spread over more of it, "
          "where it is stretched they gather; 1 keeps the first and drops "
          "the second (coining's tool edge stretches the free surface "
          "without bound, doc/ale_plasticity.md). 0 or a number >= 1.",
          Patterns::Double(0.));
    s.add("Plastic remap",
          plastic_remap,
          "plastic_metric",
          "What the ALE remap (74) of a plastic model convects: "
          "plastic_metric (C_p^{-1} and eps_p, as (71)-(74) print it) | "
          "elastic_strain (ours, not in the paper: the elastic left "
          "Cauchy-Green tensor b_e = F C_p^{-1} F^T and eps_p; C_p^{-1} = "
          "F^{-1} b_e F^{-T} with the new F) | logarithmic (ours, not in the "
          "paper: ln C_p^{-1}, symmetric and trace-free, and eps_p; C_p^{-1} "
          "= exp of the remapped logarithm, positive definite with det 1 by "
          "construction). doc/ale_plasticity.md compares them.",
          Patterns::Selection("plastic_metric|elastic_strain|logarithmic"));
    s.add("Plastic remap split",
          plastic_remap_split,
          "corrector",
          "Where the ALE remap (74) of a plastic model acts: corrector (the "
          "paper's (73)-(74): each stage's return mapping starts from the "
          "plastic state of t^n, the last one's result is remapped, and a "
          "return at dt = 0 brings the remapped state back to the yield "
          "surface) | stages (ours, not in the paper: each stage's return "
          "starts from the state of t^n remapped over the stage's time with "
          "the material velocity of t^n, so that the trial state pairs the F "
          "of the material point now at the particle with that point's "
          "plastic state; no return after the step). doc/ale_plasticity.md "
          "compares them.",
          Patterns::Selection("corrector|stages"));
    s.add("Plastic remap gradient",
          plastic_remap_gradient,
          "centred",
          "The increment of the ALE remap (74) of a plastic model: centred "
          "(the paper's dt [grad C]^n g with the corrected gradient (72)) | "
          "upwind (ours, not in the paper: plus the pair dissipation dt "
          "sum_b |C_ab . g| / (2 Omega_a) (C_b - C_a - grad C_a . (chi_b - "
          "chi_a)), "
          "the upstream difference along g, first order and exact for "
          "linear C). doc/ale_plasticity.md (Remap candidates) measures "
          "them.",
          Patterns::Selection("centred|upwind"));
    s.add("Plastic remap energy",
          plastic_remap_energy,
          "free",
          "The stored energy of the ALE remap (74) of a plastic model: "
          "free (the paper's, the default: what the remapped state stores) "
          "| consistent (ours, not in the paper; the three plastic ALE prm "
          "files set it: after the remap each particle's deviatoric "
          "elastic stretches are scaled so that the deviatoric stored energy "
          "its convection changed over the step, the stages' work of the "
          "convected F at the fixed plastic state plus the remap's change, "
          "equals the conservative pair flux of that energy psi' H_Psi^T W, "
          "as (47d) carries J_Psi; the convection of the plastic state then "
          "makes no energy). On the Taylor bar ALE (M1-M3 to 80 us) "
          "consistent's energy balance is -0.76 / -0.53 / -0.34% of E(0) "
          "and falls with resolution where free's is +2.3 / +2.4 / +2.5% "
          "and grows (with the return's loss after the remap booked, "
          "remap_return_loss), and its plastic dissipation is within 1.2% of "
          "the total Lagrangian one; necking's neck radius and coining's "
          "probe move by under 0.4%; it costs 15% of the Taylor bar run. "
          "consistent needs Plastic remap split = corrector and Model = "
          "hencky_plasticity or thermo_plasticity (their deviatoric part is "
          "the same Hencky energy). doc/ale_plasticity.md (The "
          "energy-consistent remap) measures it.",
          Patterns::Selection("free|consistent"));
    s.add("Volumetric convection energy",
          volumetric_convection_energy,
          "free",
          "The volumetric stored energy kappa / 2 (ln J)^2 that the "
          "convection of F through the fixed particles changes ((47b)-(47d): "
          "the column volumetric_convection_work): free (the paper's: what "
          "the stages leave) | consistent (ours, not in the paper; with "
          "Plastic remap energy = consistent and Model = hencky_plasticity: "
          "after the step each particle's F_Phi is scaled isotropically, "
          "which changes J and leaves the deviatoric elastic stretches, so "
          "that the volumetric energy its convection changed equals the "
          "conservative pair flux of that energy at t^n, as the deviatoric "
          "correction does; at most 1e-3 of ln J per step). "
          "doc/ale_plasticity.md (The volumetric correction) measures it.",
          Patterns::Selection("free|consistent"));
    s.add("Stabilisation speeds",
          stabilisation_speeds,
          "physical",
          "Wave speeds of the upwinding (67)-(68) of (41) for Motion = "
          "solved: physical (the material's referential speeds, as the "
          "printed (68) reads) | fictitious (ours, not in the paper: those "
          "of the potential (42): "
          "rho c_s^2 = zeta mu, rho c_p^2 = 4/3 zeta mu + gamma E / 6).",
          Patterns::Selection("physical|fictitious"));
    s.add("Spring stretch",
          spring_stretch,
          "node",
          "The stretch lambda and direction N_ab of the spring term of (50) "
          "for Motion = solved: node (the paper's stretch, lambda_Psi^2 = "
          "F_Psi : F_Psi / 3 of (43) at both nodes, averaged; along the "
          "referential pair direction of the kernel gradient its derivation "
          "starts from, where (50) prints the material one, the two equal "
          "under a uniform stretch; resists a change of the mean stretch "
          "only) | pair (ours, not in the paper: the pair's own stretch "
          "|X_b - X_a| / |chi_b - chi_a| of the material points X = Psi at "
          "the two nodes, along the material direction N_ab = (X_b - X_a) / "
          "|X_b - X_a| that (50) prints; "
          "ln(lambda) / lambda grows without bound as two nodes' material "
          "points approach, so the material map cannot fold). "
          "doc/ale_plasticity.md compares them.",
          Patterns::Selection("node|pair"));
    s.add("Amplitude",
          beta,
          "0.02",
          "beta of (79) [m], >= 0.",
          Patterns::Double(),
          non_negative());
    s.add("Period",
          period,
          "0.1",
          "T of (79) [s], > 0.",
          Patterns::Double(),
          positive());
    s.add("Velocity",
          velocity,
          "0; 0; 0",
          "W [m/s] for Motion = expression, and the initial W (at t = 0) "
          "of p_W = rho_chi W for Motion = solved: three muParser "
          "expressions in x, y, z (referential position) and t. Its normal "
          "component is removed on the boundary particles (W tangential, "
          "Algorithm 1 step 9), so give a W that is tangential there for a "
          "smooth motion.",
          Patterns::Anything());
  }

  void
  AleMotion::apply(Scene &s) const
  {
    if (motion == "none" || (motion == "solved" && velocity == "0; 0; 0"))
      {
        // W = 0 (none), or W from p_W, which the solver integrates from
        // p_W = 0 (solved)
        s.ale_velocity = [](const Point<3> &, const double) {
          return Tensor<1, 3>();
        };
        return;
      }
    if (motion == "sinusoidal")
      sinusoidal_motion(s, beta, period);
    else
      {
        // expression: W(chi, t); solved: the initial W(chi, 0) of p_W
        auto w = scene_tools::parse_vector_function("I - ALE motion/Velocity",
                                                    velocity,
                                                    true,
                                                    s.lattice.position);
        s.ale_velocity = [w](const Point<3> &chi, const double t) {
          w->set_time(t);
          return Tensor<1, 3>(
            {w->value(chi, 0), w->value(chi, 1), w->value(chi, 2)});
        };
      }
  }
} // namespace alesph
