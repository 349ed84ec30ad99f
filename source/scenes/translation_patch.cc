#include <alesph/scenes/scene_tools.h>

#include <cmath>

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
        if (prm.is_eulerian())
          {
            // The Eulerian form (22) (ours, doc/forms.md): the particles
            // are fixed, so the column is a window of an unbounded body in
            // the same translation, and its faces are inflow/outflow faces.
            // A band of dummy particles outside it, two kernel supports
            // wide at the column's spacing, carries the exact state of the
            // material there (v0, F = I, theta_R at X = x - v0 t); the
            // column's particles are all computed.
            const auto   np     = scene_tools::column_particles(prm.resolution);
            const double dx     = s.lattice.dx;
            const double lo0[3] = {-0.5, 0., -0.5}, hi0[3] = {0.5, 6., 0.5};
            unsigned int n[3];
            Point<3>     lo, hi;
            for (unsigned int i = 0; i < 3; ++i)
              {
                // two supports (4 h, h = h/dx times the largest spacing)
                // at this direction's own spacing
                const double dxi = (hi0[i] - lo0[i]) / (np[i] - 1);
                // (FV: two layers, as the manufactured scene's)
                const unsigned int k =
                  prm.method == "fv" ? 2u :
                                       static_cast<unsigned int>(std::ceil(
                                         4. * prm.h_over_dx * dx / dxi - 1e-9));
                n[i]  = np[i] + 2 * k;
                lo[i] = lo0[i] - k * dxi;
                hi[i] = hi0[i] + k * dxi;
              }
            s.lattice      = Lattice::box(lo, hi, n);
            s.lattice.dx   = dx;
            s.dummy_region = [](const Point<3> &X) {
              return std::abs(X[0]) > 0.5 + 1e-9 ||
                     std::abs(X[2]) > 0.5 + 1e-9 || X[1] < -1e-9 ||
                     X[1] > 6. + 1e-9;
            };
            s.dirichlet_region   = s.dummy_region;
            s.dirichlet_velocity = [](const Point<3> &, double, double *v) {
              v[0] = 3.;
              v[1] = 4.;
              v[2] = 0.;
            };
            s.dirichlet_deformation = [](const Point<3> &, double, double *F) {
              for (unsigned int i = 0; i < 9; ++i)
                F[i] = i % 4 == 0 ? 1. : 0.;
            };
            if (prm.is_thermal())
              s.dirichlet_temperature = [theta_R](const Point<3> &, double) {
                return theta_R;
              };
            s.exact_material_point = [](const Point<3> &x, const double t) {
              return Point<3>(x[0] - 3. * t, x[1] - 4. * t, x[2]);
            };
          }
        s.exact = [theta_R](const Point<3> &,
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
