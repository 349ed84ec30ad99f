#include <alesph/base/exceptions.h>
#include <alesph/scenes/scene_tools.h>

#include <sstream>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    /**
     * §11.7, Table 7, coining: the quarter workpiece 0.03 x 0.01 x 0.000625
     * m (x, y, z) compressed by a rigid tool moving at v_0 = V_0 [0, -1, 0]
     * (V_0 = 10 m/s) on the third of the top face X_0 of (92), 0 <= X <=
     * 0.01, Y = 0.01. Readings, stated:
     * - the tool's velocity is prescribed in full (a sticking tool) on the
     *   nodes of the top face whose material point lies in X_0 (Psi_a with
     *   ALE: nodes that the ALE motion carries along the face into or out
     *   of X_0 start or stop following the tool); the rest of the top face
     *   and the face x = 0.03 are free;
     * - x = 0 and y = 0 are symmetry planes (rollers): the quarter of a
     *   block 0.06 x 0.02 pressed from above and below;
     * - z = 0 and z = 0.000625 are rollers: the slice is in plane strain,
     *   which the probe of Fig. 26 at mid-thickness Z = 0.0003125
     *   suggests; with `Plane strain = true` (the default) every node, not
     *   only those on the two faces, keeps v_z = 0 (and W_z = 0): with the
     *   rollers alone the interior nodes of the thin slice (3-5 across it)
     *   are free to move across it, and under the tool they do;
     * - "compression to 60% of its original height": the figures' last
     *   time, 600 us, is a tool travel of 6 mm = 60% of the height
     *   (prm/coining.prm ends there).
     * Resolutions M1 | M2 | M3: spacing 0.3125, 0.2083 and 0.15625 mm (3, 4
     * and 5 particles through the thickness; 9603, 28420 and 62725
     * particles; the paper does not give its particle counts). Probe
     * "coin" at X = [0.0125, 0.01, 0.0003125] (Fig. 26).
     */
    class Coining : public SceneModel
    {
    public:
      void
      declare_parameters(ParameterDeclarations &declarations) override
      {
        ParameterDeclarations::Section s(declarations, "A - Scene");
        s.add("Tool velocity",
              tool_velocity,
              "10",
              "V_0 of the coining tool [m/s], > 0 (downwards, -y).",
              Patterns::Double(),
              positive());
        s.add("Tool width",
              tool_width,
              "0.01",
              "Extent of the coining tool along the top face from x = 0 "
              "[m], in (0, 0.03].",
              Patterns::Double(),
              Range{[](const double x) { return x > 0. && x <= 0.03; },
                    "a number in (0, 0.03]"});
        s.add("Plane strain",
              plane_strain,
              "true",
              "Coining: hold every node at v_z = 0 (W_z = 0), the slice in "
              "plane strain (ours, not in the paper, which models the "
              "0.000625 m thick quarter and says nothing of its faces z = "
              "const); false: only the rollers on its faces z = 0 and z = "
              "0.000625 (also our reading).",
              Patterns::Bool());
      }

      Scene
      create(const RunParameters &prm) const override
      {
        Scene              s;
        const double       Lx = 0.03, Ly = 0.01, Lz = 0.000625;
        const auto         n    = particles(prm.resolution);
        const unsigned int m[3] = {n[0], n[1], n[2]};
        s.lattice = Lattice::box(Point<3>(0, 0, 0), Point<3>(Lx, Ly, Lz), m);
        s.faces.assign(6, FaceCondition());
        s.faces[0].type = FaceCondition::Type::roller; // symmetry x = 0
        s.faces[2].type = FaceCondition::Type::roller; // symmetry y = 0
        s.faces[4].type = FaceCondition::Type::roller; // plane strain
        s.faces[5].type = FaceCondition::Type::roller;
        if (plane_strain)
          s.plane_strain_axis = 2;
        FaceCondition &tool = s.faces[3]; // top, y = 0.01
        tool.type           = FaceCondition::Type::velocity;
        const double V0     = tool_velocity;
        tool.velocity = std::make_shared<scene_tools::LambdaVectorFunction>(
          [V0](const Point<3> &, double, double *v) {
            v[0] = 0.;
            v[1] = -V0;
            v[2] = 0.;
          });
        // the tool's edge belongs to it (a node exactly there is pressed)
        const double w     = tool_width * (1. + 1e-12);
        tool.region        = [w](const Point<3> &X) { return X[0] <= w; };
        s.initial_velocity = [](const Point<3> &) { return Tensor<1, 3>(); };
        s.probes.push_back(scene_tools::probe(
          "coin", Point<3>(0.0125, Ly, 0.5 * Lz), Point<3>(0, 0, 0), 2));
        return s;
      }

    private:
      static std::array<unsigned int, 3>
      particles(const std::string &resolution)
      {
        if (resolution == "M1")
          return {{97, 33, 3}};
        if (resolution == "M2")
          return {{145, 49, 4}};
        if (resolution == "M3")
          return {{193, 65, 5}};
        throw InputError("A - Scene/Resolution",
                         resolution,
                         "M1 | M2 | M3 for the coining scene");
      }

      double tool_velocity;
      double tool_width;
      bool   plane_strain;
    };

    ALESPH_REGISTER_SCENE(Coining,
                          "coining",
                          "§11.7: the quarter workpiece pressed by a rigid "
                          "tool on a third of its top face, material from "
                          "B - Material, prm/coining.prm sets Table 7; "
                          "Resolution, Tool velocity, Tool width");
  } // namespace
} // namespace alesph
