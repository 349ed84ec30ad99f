#include <alesph/base/exceptions.h>
#include <alesph/scenes/scene_tools.h>

#include <sstream>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    const std::vector<std::string> box_faces =
      {"x-", "x+", "y-", "y+", "z-", "z+"};

    /** A generic box: corners, lattice, initial velocity and a condition
     * on each face as parameters (subsection E - Box). */
    class Box : public SceneModel
    {
    public:
      void
      declare_parameters(ParameterDeclarations &declarations) override
      {
        scene_tools::declare_box_particles(declarations, particles);
        ParameterDeclarations::Section s(declarations, "E - Box");
        s.add("Lower corner",
              lower,
              "-0.5, 0, -0.5",
              "Lower corner of the box [m].",
              Patterns::List(Patterns::Double(), 3, 3),
              Range(),
              "three comma-separated numbers");
        s.add("Upper corner",
              upper,
              "0.5, 6, 0.5",
              "Upper corner of the box [m], each coordinate larger than the "
              "lower corner's.",
              Patterns::List(Patterns::Double(), 3, 3),
              Range(),
              "three comma-separated numbers");
        s.add("Initial velocity",
              initial_velocity,
              "0; 0; 0",
              "Initial velocity [m/s] of the box scene: three muParser "
              "expressions in x, y, z separated by ';'.",
              Patterns::Anything());
        scene_tools::declare_faces(s, box_faces, faces.data());
      }

      void
      check() const override
      {
        for (unsigned int i = 0; i < 3; ++i)
          if (!(upper[i] > lower[i]))
            {
              std::ostringstream value;
              value << upper;
              throw InputError("E - Box/Upper corner",
                               value.str(),
                               "each coordinate larger than the lower "
                               "corner's");
            }
      }

      Scene
      create(const RunParameters &prm) const override
      {
        Scene s;
        s.lattice = Lattice::box(lower, upper, particles.data());
        s.faces   = scene_tools::make_faces(
          "E - Box", box_faces, faces.data(), 6, s.lattice, prm);
        s.initial_velocity =
          scene_tools::initial_velocity("E - Box/Initial velocity",
                                        initial_velocity,
                                        s.lattice.position);
        Point<3> c = 0.5 * (lower + upper);
        s.probes.push_back(scene_tools::probe("corner", upper, c, 2));
        return s;
      }

    private:
      Point<3>                                            lower, upper;
      std::array<unsigned int, 3>                         particles;
      std::string                                         initial_velocity;
      std::array<scene_tools::FaceConditionParameters, 6> faces;
    };

    ALESPH_REGISTER_SCENE(Box, "box", "a generic box, subsection E - Box");
  } // namespace
} // namespace alesph
