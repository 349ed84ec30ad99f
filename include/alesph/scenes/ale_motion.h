#pragma once

#include <alesph/scenes/scene.h>

#include <string>

namespace alesph
{
  class ParameterDeclarations;

  /**
   * The prescribed material velocity W of the ALE formulations, the same
   * component for every scene (subsection I - ALE motion): the sinusoidal
   * motion (79)-(80) on the scene's bounding box, or muParser expressions.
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

    /** sinusoidal | expression */
    std::string motion;
    /** beta of (79) [m] */
    double beta;
    /** T of (79) [s] */
    double period;
    /** W [m/s] for motion = expression, three expressions in x, y, z, t. */
    std::string velocity;
  };
} // namespace alesph
