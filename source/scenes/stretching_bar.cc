#include <alesph/base/exceptions.h>
#include <alesph/scenes/scene_tools.h>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    /**
     * §11.6, Table 6, the rapid stretching of a bar (necking): the Taylor
     * bar's quarter (R = 3.2 mm, L = 32.4 mm, the same M1-M3 particles,
     * 1560 / 3744 / 7280 in the paper) with "the initial velocity field of
     * the bar inverted, causing it to stretch on both sides". The paper
     * gives no velocity in the text (Fig. 13b only); the reading used here,
     * stated:
     * - the face z = 0, the Taylor bar's wall, is the mid-plane of a full
     *   bar of length 2 L, a roller (symmetry plane);
     * - the initial velocity is the Taylor bar's with its sign inverted,
     *   +V_0 e_z (uniform, V_0 = 227 m/s by default): the two halves of the
     *   full bar move apart at V_0 and the mid-plane holds, so the bar
     *   stretches on both sides of it and the neck forms there;
     * - `Stretching profile = linear` gives instead v_z = V_0 z / L (a bar
     *   stretched uniformly from the start).
     * The material (Johnson-Cook with heat, theta(0) = 573.15 K) comes from
     * B - Material (prm/stretching_bar.prm sets Table 6). Probes: "neck" at
     * (R, 0, 0) (neck radius R + u_x) and "top" at (0, 0, L) (the half
     * bar's elongation u_z).
     */
    class StretchingBar : public SceneModel
    {
    public:
      void
      declare_parameters(ParameterDeclarations &declarations) override
      {
        ParameterDeclarations::Section s(declarations, "A - Scene");
        s.add("Stretching velocity",
              velocity,
              "227",
              "V_0 of the stretching bar [m/s], > 0: the speed at which each "
              "half of the full bar moves away from its mid-plane z = 0.",
              Patterns::Double(),
              positive());
        s.add("Stretching profile",
              profile,
              "uniform",
              "Initial velocity of the stretching bar (the paper gives no "
              "field, only the Taylor bar's \"inverted\"): uniform (+V_0 "
              "e_z, our reading of that: the mid-plane holds and the neck "
              "forms there) | linear (ours, not in the paper: V_0 z / L e_z, "
              "a uniform stretch rate).",
              Patterns::Selection("uniform|linear"));
      }

      Scene
      create(const RunParameters &prm) const override
      {
        Scene        s;
        const double R = scene_tools::copper_bar_radius;
        const double L = scene_tools::copper_bar_length;
        s.lattice      = scene_tools::copper_bar(prm.resolution);
        s.faces.assign(5, FaceCondition());
        s.faces[1].type     = FaceCondition::Type::roller; // mid-plane z = 0
        s.faces[3].type     = FaceCondition::Type::roller; // symmetry x = 0
        s.faces[4].type     = FaceCondition::Type::roller; // symmetry y = 0
        const double V0     = velocity;
        const bool   linear = profile == "linear";
        s.initial_velocity  = [V0, L, linear](const Point<3> &X) {
          return Tensor<1, 3>({0., 0., linear ? V0 * X[2] / L : V0});
        };
        s.probes.push_back(
          scene_tools::probe("top", Point<3>(0, 0, L), Point<3>(0, 0, 0), 2));
        s.probes.push_back(
          scene_tools::probe("neck", Point<3>(R, 0, 0), Point<3>(0, 0, 0), 2));
        return s;
      }

    private:
      double      velocity;
      std::string profile;
    };

    ALESPH_REGISTER_SCENE(StretchingBar,
                          "stretching_bar",
                          "§11.6: the quarter copper bar stretched on both "
                          "sides of its mid-plane z = 0 (necking), material "
                          "from B - Material, prm/stretching_bar.prm sets "
                          "Table 6; Resolution, Stretching velocity, "
                          "Stretching profile");
  } // namespace
} // namespace alesph
