#include <alesph/base/exceptions.h>
#include <alesph/scenes/scene_tools.h>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    /**
     * §11.5, Table 5: copper bar, L = 32.4 mm, r = 3.2 mm, hitting a rigid
     * frictionless wall at z = 0 with V_0 = 227 m/s; a quarter (x, y >= 0)
     * with rollers on the symmetry planes and on the wall face (v_z = 0 there
     * from t = 0: the impact). The material comes from B - Material
     * (prm/taylor_bar.prm sets Table 5).
     */
    class TaylorBar : public SceneModel
    {
    public:
      void
      declare_parameters(ParameterDeclarations &declarations) override
      {
        ParameterDeclarations::Section s(declarations, "A - Scene");
        s.add("Impact velocity",
              impact_velocity,
              "227",
              "V_0 of the Taylor bar [m/s], > 0.",
              Patterns::Double(),
              positive());
        s.add("Wall",
              wall,
              "roller",
              "The rigid wall at z = 0: roller (bilateral, frictionless: "
              "v_z = 0 on the wall face at all times, the paper's "
              "\"(frictionless) roller support\") | contact (ours, not in "
              "the paper: unilateral, "
              "frictionless: the particles of the wall face may leave it, "
              "and their v_z is removed only while they touch it and move "
              "into it).",
              Patterns::Selection("roller|contact"));
      }

      Scene
      create(const RunParameters &prm) const override
      {
        Scene        s;
        const double R = scene_tools::copper_bar_radius;
        const double L = scene_tools::copper_bar_length;
        s.lattice      = scene_tools::copper_bar(prm.resolution);
        s.faces.assign(5, FaceCondition());
        s.faces[1].type    = wall == "contact" ? // the wall
                            FaceCondition::Type::contact :
                               FaceCondition::Type::roller;
        s.faces[3].type    = FaceCondition::Type::roller; // symmetry x = 0
        s.faces[4].type    = FaceCondition::Type::roller; // symmetry y = 0
        const double V0    = impact_velocity;
        s.initial_velocity = [V0](const Point<3> &) {
          return Tensor<1, 3>({0., 0., -V0});
        };
        // the foot's radius is R + u_x(foot), the length L + u_z(top)
        s.probes.push_back(
          scene_tools::probe("top", Point<3>(0, 0, L), Point<3>(0, 0, 0), 2));
        s.probes.push_back(
          scene_tools::probe("foot", Point<3>(R, 0, 0), Point<3>(0, 0, 0), 2));
        return s;
      }

    private:
      double      impact_velocity;
      std::string wall;
    };

    ALESPH_REGISTER_SCENE(TaylorBar,
                          "taylor_bar",
                          "§11.5: the quarter copper bar hitting a rigid "
                          "wall, material from B - Material, "
                          "prm/taylor_bar.prm sets Table 5; Resolution, "
                          "Impact velocity");
  } // namespace
} // namespace alesph
