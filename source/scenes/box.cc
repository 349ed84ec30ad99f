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
        s.add("Initial deformation",
              initial_deformation,
              "1, 0, 0, 0, 1, 0, 0, 0, 1",
              "A homogeneous initial deformation F_0 [-], nine "
              "comma-separated numbers, row-major (F_0,11, F_0,12, ..., "
              "F_0,33), det F_0 > 0: the box starts at x = F_0 X with "
              "F(X, 0) = F_0 (the identity: undeformed).",
              Patterns::List(Patterns::Double(), 9, 9),
              Range(),
              "nine comma-separated numbers");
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
        const std::vector<double> &F   = initial_deformation;
        const double               det = F[0] * (F[4] * F[8] - F[5] * F[7]) -
                           F[1] * (F[3] * F[8] - F[5] * F[6]) +
                           F[2] * (F[3] * F[7] - F[4] * F[6]);
        if (!(det > 0.))
          {
            std::ostringstream value;
            for (unsigned int i = 0; i < 9; ++i)
              value << (i ? ", " : "") << F[i];
            throw InputError("E - Box/Initial deformation",
                             value.str(),
                             "nine numbers whose matrix has det F_0 > 0");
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
        bool identity = true;
        for (unsigned int i = 0; i < 9; ++i)
          identity =
            identity && initial_deformation[i] == (i % 4 == 0 ? 1. : 0.);
        if (!identity) // x = F_0 X, F = F_0
          {
            const std::vector<double> F0 = initial_deformation;
            s.initial_position           = [F0](const Point<3> &X) {
              Point<3> x;
              for (unsigned int i = 0; i < 3; ++i)
                for (unsigned int j = 0; j < 3; ++j)
                  x[i] += F0[3 * i + j] * X[j];
              return x;
            };
            s.initial_deformation = [F0](const Point<3> &, double *F) {
              for (unsigned int i = 0; i < 9; ++i)
                F[i] = F0[i];
            };
          }
        Point<3> c = 0.5 * (lower + upper);
        s.probes.push_back(scene_tools::probe("corner", upper, c, 2));
        return s;
      }

      SceneSize
      size(const RunParameters &) const override
      {
        return scene_tools::box_size(lower, upper, particles);
      }

    private:
      Point<3>                                            lower, upper;
      std::array<unsigned int, 3>                         particles;
      std::string                                         initial_velocity;
      std::vector<double>                                 initial_deformation;
      std::array<scene_tools::FaceConditionParameters, 6> faces;
    };

    ALESPH_REGISTER_SCENE(Box, "box", "a generic box, subsection E - Box");
  } // namespace
} // namespace alesph
