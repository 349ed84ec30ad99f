#include <alesph/base/exceptions.h>
#include <alesph/solver/solver.h>

#include <string>

// The forms of paper §4 beyond the velocity-shifting one (shifting.cc):
// what the Eulerian form (22) accepts as a scene (doc/forms.md). The
// updated reference (20) and Eulerian (22) forms themselves are branches
// of the ALE stage (stage.cc, Formulation::Variant).

namespace alesph
{
  void
  Solver::check_eulerian_scene() const
  {
    // (22): chi = x, the particle set is fixed. The material may flow
    // through it only where no mass crosses the boundary (v . n = 0 on
    // every face: clamped or roller), since nothing here carries the
    // state of material entering the set (F_Psi, J_Psi, eta of an inflow
    // face) or follows a free surface leaving it.
    const std::string form_name = "C - Discretisation/Formulation = eulerian";
    const std::string allowed =
      "clamped or roller with " + form_name +
      " (the particles are fixed, chi = x: every face must hold the "
      "material in, v . n = 0; a free or traction face would let the "
      "surface leave the particle set, a velocity or contact face lets "
      "material in or out with a state that is not carried)";
    for (unsigned int f = 0; f < the_scene.faces.size(); ++f)
      {
        const FaceCondition &face = the_scene.faces[f];
        const bool           wall = face.type == FaceCondition::Type::clamped ||
                          face.type == FaceCondition::Type::roller;
        if (wall && !face.traction)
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
                         "a scene whose every face is clamped or roller "
                         "with " +
                           form_name + " (face " + std::to_string(f) + " of " +
                           the_scene.name + " is " + value +
                           ": the material could leave the fixed particle "
                           "set; the generic box, A - Scene/Scene = box, "
                           "with the Condition of all six faces roller or "
                           "clamped qualifies)");
      }
    const auto refuse = [&](const std::string &what) {
      throw InputError("A - Scene/Scene",
                       the_scene.name,
                       "a scene without " + what + " with " + form_name +
                         " (the particles start and stay at chi = x, "
                         "F_Phi = I; the generic box with clamped or roller "
                         "faces qualifies)");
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
} // namespace alesph
