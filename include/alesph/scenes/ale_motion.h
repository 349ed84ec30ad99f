#pragma once

#include <alesph/scenes/scene.h>

#include <string>

namespace alesph
{
  class ParameterDeclarations;

  /**
   * The material velocity W of the ALE formulations, the same component for
   * every scene (subsection I - ALE motion): none (W = 0), prescribed (the
   * sinusoidal motion (79)-(80) on the scene's bounding box, or muParser
   * expressions), or solved by the conservation law (41) for p_W with the
   * stress P_W of (42)-(46) and the parameters alpha, gamma, zeta and the
   * selective F-bar of (91).
   */
  class AleMotion
  {
  public:
    /** Declare I - ALE motion, bound to this object. */
    void
    declare_parameters(ParameterDeclarations &declarations);

    /** Set the ALE motion of @p scene (its lattice is built). */
    void
    apply(Scene &scene) const;

    /** none | sinusoidal | expression | solved */
    std::string motion;
    /** True for motion = solved: W from p_W by (41), (47f). */
    bool
    is_solved() const
    {
      return motion == "solved";
    }
    /** alpha of (42): weight of the F-bar part, in [0, 1]. */
    double alpha;
    /** gamma of (42)-(43): weight of the spring energy, in [0, 1]. */
    double gamma;
    /** zeta of (46): mu_hat = zeta mu, in [0, 1]. */
    double zeta;
    /** delta of the volumetric term delta E / 2 (ln J_Psi)^2 added to (42)
     * (not in the paper; 0 = the paper's potential), in [0, 1]. */
    double volumetric;
    /** The function F-bar(F) of (42): identity | axial_x | axial_y |
     * axial_z ((91) keeps F_zz, i.e. diag(1, 1, F_33)) | stretch_x |
     * stretch_y | stretch_z (the fibre stretch |F e_i| on the diagonal) |
     * full (F). */
    std::string f_bar;
    /** The wave speeds of the upwinding (67)-(68) of (41): fictitious
     * (those of the potential (42) with mu_hat and the spring) or physical
     * (the material's, as the printed (68) reads). */
    std::string stabilisation_speeds;
    /** The stretch of the spring term of (50): node (lambda_Psi of (43)
     * at the two nodes, averaged, along the referential pair direction) or
     * pair (the pair's own stretch |Psi_b - Psi_a| / |chi_b - chi_a|
     * along the material pair direction N_ab = (X_b - X_a) / |X_b - X_a|
     * that (50) prints). */
    std::string spring_stretch;
    /** What the ALE remap (74) convects: plastic_metric (C_p^{-1} and
     * eps_p, as (71)-(74) print it) or elastic_strain (b_e = F C_p^{-1}
     * F^T and eps_p, C_p^{-1} recovered from the new F). */
    std::string plastic_remap;
    /** Where the remap acts: corrector (the paper's (73)-(74): the
     * predictor's return from the plastic state of t^n, then the remap of
     * its result and a return at dt = 0) or stages (ours: each stage's
     * return starts from the state of t^n remapped over the stage's time). */
    std::string plastic_remap_split;
    /** The remap increment: centred (the paper's (72), (74)) or upwind
     * (ours: with a pair dissipation along g, PlasticRemap). */
    std::string plastic_remap_gradient;
    /** free (the paper's remap) or consistent (ours: the deviatoric
     * stored energy the convection changes made conservative). */
    std::string plastic_remap_energy;
    /** free (the paper's) or consistent (ours: with Plastic remap energy =
     * consistent, the volumetric stored energy the convection of F changes
     * made conservative too, by an isotropic scaling of F_Phi). */
    std::string volumetric_convection_energy;
    /** The largest stretch the selective F-bar (axial_*, stretch_*) takes
     * from F; 0: no limit. */
    double f_bar_limit;
    /** beta of (79) [m] */
    double beta;
    /** T of (79) [s] */
    double period;
    /** W [m/s] for motion = expression, three expressions in x, y, z, t. */
    std::string velocity;
  };
} // namespace alesph
