#include <alesph/scenes/scene_tools.h>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    /**
     * §11.1, Table 1: the 1 x 6 x 1 m column (cross-section 1 m^2, length
     * H = 6 m, as in §11.3-11.4), all faces free, uniform v0 = [3, 4, 0] m/s:
     * a rigid translation that the ALE motion must not disturb (discrete
     * geometric conservation). No parameters of its own.
     */
    class TranslationPatch : public SceneModel
    {
    public:
      void
      declare_parameters(ParameterDeclarations &) override
      {
      }

      Scene
      create(const RunParameters &prm) const override
      {
        Scene s;
        s.lattice = scene_tools::column(prm.resolution, 0.);
        s.faces.assign(6, FaceCondition());
        s.initial_velocity = [](const Point<3> &) {
          return Tensor<1, 3>({3., 4., 0.});
        };
        const double theta_R = prm.theta_R;
        s.exact              = [theta_R](const Point<3> &,
                            double,
                            double *v,
                            double *P,
                            double &theta) {
          v[0] = 3.;
          v[1] = 4.;
          v[2] = 0.;
          for (unsigned int i = 0; i < 9; ++i)
            P[i] = 0.;
          theta = theta_R;
        };
        s.probes.push_back(scene_tools::probe(
          "tip", Point<3>(0.5, 6., 0.5), Point<3>(0, 0, 0), 1));
        return s;
      }
    };

    ALESPH_REGISTER_SCENE(TranslationPatch,
                          "translation_patch",
                          "§11.1: the column in rigid translation, v0 = [3, 4, "
                          "0] m/s; Resolution");
  } // namespace
} // namespace alesph
