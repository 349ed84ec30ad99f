#include <alesph/scenes/scene_tools.h>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    /**
     * §11.3, Table 3, as read here: the same 1 x 6 x 1 m column, free in
     * space, centred at the origin (Y in [-3, 3]) so that it spins about its
     * own centroid, v0 = omega_0 x X with omega_0 = Omega_0 [0, 0, 1] (89).
     * All faces traction-free. The probe X = [0.5, 3, 0.5] of Fig. 7(d) is
     * then a corner of the top face.
     */
    class RotatingColumn : public SceneModel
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
        s.lattice = scene_tools::column(prm.resolution, -3.);
        s.faces.assign(6, FaceCondition());
        const double w0    = omega0;
        s.initial_velocity = [w0](const Point<3> &X) {
          // [0, 0, w] x [X, Y, Z] = [-w Y, w X, 0]
          return Tensor<1, 3>({-w0 * X[1], w0 * X[0], 0.});
        };
        s.probes.push_back(scene_tools::probe(
          "P", Point<3>(0.5, 3., 0.5), Point<3>(0, 0, 0), 2));
        return s;
      }

    private:
      double omega0;
    };

    ALESPH_REGISTER_SCENE(RotatingColumn,
                          "rotating_column",
                          "§11.3: the column free in space, spinning about its "
                          "centroid; Resolution, Angular velocity");
  } // namespace
} // namespace alesph
