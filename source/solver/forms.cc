#include <alesph/base/exceptions.h>
#include <alesph/base/tensor_ops.h>
#include <alesph/solver/solver.h>

#include <string>

// The forms of paper §4 beyond the velocity-shifting one (shifting.cc):
// what the Eulerian form (22) accepts as a scene, its initial state and
// its inflow/outflow state (doc/forms.md). The
// updated reference (20) and Eulerian (22) forms themselves are branches
// of the ALE stage (stage.cc, Formulation::Variant).

namespace alesph
{
  void
  Solver::check_eulerian_scene() const
  {
    // (22): chi = x, the particle set is fixed. The material may flow
    // through it where no mass crosses the boundary (v . n = 0: clamped or
    // roller faces), or where the scene prescribes the full state of the
    // material that enters (ours: the inflow/outflow layer of
    // Scene::exact_material_point, a Dirichlet layer carrying v, F_Psi,
    // J_Psi and theta at the material point of x at t). Nothing follows a
    // free surface leaving the set.
    const std::string form_name = "C - Discretisation/Formulation = eulerian";
    const bool        thermal   = form.thermal;
    const bool        inflow_state =
      the_scene.exact_material_point && the_scene.dirichlet_region &&
      the_scene.dirichlet_velocity && the_scene.dirichlet_deformation &&
      (!thermal || the_scene.dirichlet_temperature);
    // a face is an inflow/outflow face when every lattice point on it lies
    // in that layer
    const auto in_layer = [&](const unsigned int f) {
      if (!inflow_state)
        return false;
      for (unsigned int i = 0; i < the_scene.lattice.size(); ++i)
        if ((the_scene.lattice.faces[i] & (1u << f)) &&
            !the_scene.dirichlet_region(the_scene.lattice.position[i]))
          return false;
      return true;
    };
    const std::string allowed =
      "clamped or roller with " + form_name +
      " (the particles are fixed, chi = x: every face must hold the "
      "material in, v . n = 0, or carry the full state of the material "
      "that enters, which only the verification scenes with a known "
      "motion provide (ours: translation_patch, manufactured); a free or "
      "traction face would let the surface leave the particle set, a "
      "velocity or contact face lets material in or out with a state that "
      "is not carried)";
    for (unsigned int f = 0; f < the_scene.faces.size(); ++f)
      {
        const FaceCondition &face = the_scene.faces[f];
        const bool           wall = face.type == FaceCondition::Type::clamped ||
                          face.type == FaceCondition::Type::roller;
        if ((wall && !face.traction) || in_layer(f))
          continue;
        const std::string value =
          face.traction                              ? "traction" :
          face.type == FaceCondition::Type::free     ? "free" :
          face.type == FaceCondition::Type::velocity ? "velocity" :
          face.type == FaceCondition::Type::contact  ? "contact" :
                                                       "a load on a wall";
        if (!face.name.empty())
          throw InputError(face.name, value, allowed);
        throw InputError("A - Scene/Scene",
                         the_scene.name,
                         "a scene whose every face is clamped or roller, "
                         "or an inflow/outflow face with the exact state "
                         "(ours: translation_patch, manufactured), with " +
                           form_name + " (face " + std::to_string(f) + " of " +
                           the_scene.name + " is " + value +
                           ": the material could leave the fixed particle "
                           "set; the generic box, A - Scene/Scene = box, "
                           "with the Condition of all six faces roller or "
                           "clamped qualifies)");
      }
    if (inflow_state)
      return; // the layer and the initial state come from the exact motion
    const auto refuse = [&](const std::string &what) {
      throw InputError("A - Scene/Scene",
                       the_scene.name,
                       "a scene without " + what + " with " + form_name +
                         " (the particles start and stay at chi = x, "
                         "F_Phi = I; the generic box with clamped or roller "
                         "faces qualifies, and the scenes with an "
                         "inflow/outflow state, ours: translation_patch, "
                         "manufactured)");
    };
    if (the_scene.dummy_region)
      refuse("dummy particles (their prescribed state is that of material "
             "points, which flow through them here)");
    if (the_scene.dirichlet_deformation)
      refuse("a prescribed-strain layer (it sets F_Phi)");
    if (the_scene.initial_position || the_scene.initial_deformation)
      refuse("an initial position or deformation (E - Box/Initial "
             "deformation: F(X, 0) would be F_Psi^-1, which is not built)");
  }

  double
  Solver::eulerian_exact_state(const unsigned int a,
                               const double       time,
                               const bool         initial)
  {
    // (22) with a known motion: the particle sits at x = chi_a; the
    // material there is X = phi^{-1}(x, t), strained by F(X, t), so
    // F_Psi = F^{-1} and J_Psi = J^{-1} (F_Phi = I)
    const double  *chi = &pair_graph.chi[3 * a];
    const Point<3> X =
      the_scene.exact_material_point(Point<3>(chi[0], chi[1], chi[2]), time);
    for (unsigned int i = 0; i < 3; ++i)
      fields.material_position[3 * a + i] = X[i];
    double F[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    if (initial && the_scene.initial_deformation)
      the_scene.initial_deformation(X, F);
    else if (!initial)
      the_scene.dirichlet_deformation(X, time, F);
    const double J = tensor::det(F);
    tensor::invert(F, &fields.F_psi[9 * a]);
    fields.J_psi[a] = 1. / J;
    return J;
  }
} // namespace alesph
