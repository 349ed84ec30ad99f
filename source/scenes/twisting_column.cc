#include <alesph/scenes/scene_tools.h>

#include <cmath>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    /**
     * §11.4, Table 4: column 1 x 6 x 1 m, cross-section centred on the Y
     * axis, Y = 0 clamped, v0 = omega(Y) x X with
     * omega = [0, Omega_0 sin(pi Y / (2 L)), 0], L = 6 m. (The printed (90)
     * shows only the angular velocity; this is the standard set-up of the
     * authors' codes, see shared/reference.)
     */
    class TwistingColumn : public SceneModel
    {
    public:
      void
      declare_parameters(ParameterDeclarations &declarations) override
      {
        scene_tools::declare_angular_velocity(declarations, omega0);
      }

      Scene
      create(const RunParameters &prm) const override
      {
        Scene s;
        s.lattice = scene_tools::column(prm.resolution, 0.);
        s.faces.assign(6, FaceCondition());
        s.faces[2].type    = FaceCondition::Type::clamped;
        const double w0    = omega0;
        const double L     = 6.;
        s.initial_velocity = [w0, L](const Point<3> &X) {
          const double w = w0 * std::sin(M_PI * X[1] / (2. * L));
          // [0, w, 0] x [X, Y, Z] = [w Z, 0, -w X]
          return Tensor<1, 3>({w * X[2], 0., -w * X[0]});
        };
        s.probes.push_back(scene_tools::probe(
          "A", Point<3>(0.5, 6., 0.5), Point<3>(0, 0, 0), 1));
        s.probes.push_back(scene_tools::probe(
          "B", Point<3>(-0.5, 6., -0.5), Point<3>(0, 0, 0), 1));
        return s;
      }

    private:
      double omega0;
    };

    ALESPH_REGISTER_SCENE(
      TwistingColumn,
      "twisting_column",
      "paper §11.4: the 1 x 6 x 1 m column clamped at y = 0, "
      "twisted by its initial velocity; Resolution, Angular "
      "velocity");
  } // namespace
} // namespace alesph
