#include <alesph/base/tensor_ops.h>
#include <alesph/scenes/manufactured.h>
#include <alesph/scenes/scene_tools.h>

#include <cmath>

namespace alesph
{
  using dealii::Point;

  ManufacturedSolution::ManufacturedSolution(const MieGruneisen &material,
                                             const double        U0,
                                             const double        A,
                                             const double        B,
                                             const double        C)
      : m(material)
      , U0(U0)
      , A(A)
      , B(B)
      , C(C)
      , w(0.5 * std::sqrt(3.) * material.pressure_wave_speed() * M_PI)
  {
  }

  namespace
  {
    struct Trig
    {
      double s[3], c[3];
      explicit Trig(const Point<3> &X)
      {
        for (unsigned int i = 0; i < 3; ++i)
          {
            s[i] = std::sin(0.5 * M_PI * X[i]);
            c[i] = std::cos(0.5 * M_PI * X[i]);
          }
      }
    };

    // fourth-order central difference of f along direction d at X
    template <typename Function>
    double
    d4(const Function    &f,
       const Point<3>    &X,
       const unsigned int d,
       const double       h)
    {
      Point<3> p1 = X, p2 = X, m1 = X, m2 = X;
      p1[d] += h;
      p2[d] += 2 * h;
      m1[d] -= h;
      m2[d] -= 2 * h;
      return (-f(p2) + 8. * f(p1) - 8. * f(m1) + f(m2)) / (12. * h);
    }
  } // namespace

  dealii::Tensor<1, 3>
  ManufacturedSolution::displacement(const Point<3> &X, const double t) const
  {
    const Trig   g(X);
    const double a = U0 * std::cos(w * t);
    return dealii::Tensor<1, 3>({a * A * g.s[0] * g.c[1] * g.c[2],
                                 a * B * g.c[0] * g.s[1] * g.c[2],
                                 a * C * g.c[0] * g.c[1] * g.s[2]});
  }

  Point<3>
  ManufacturedSolution::material_point(const Point<3> &x, const double t) const
  {
    Point<3> X = x;
    for (unsigned int k = 0; k < 50; ++k)
      {
        const Point<3> next = x - displacement(X, t);
        const double   d    = (next - X).norm();
        X                   = next;
        if (d <= 1e-17 * (1. + x.norm()))
          break;
      }
    return X;
  }

  void
  ManufacturedSolution::velocity(const Point<3> &X,
                                 const double    t,
                                 double         *v) const
  {
    const Trig   g(X);
    const double a = -U0 * w * std::sin(w * t);
    v[0]           = a * A * g.s[0] * g.c[1] * g.c[2];
    v[1]           = a * B * g.c[0] * g.s[1] * g.c[2];
    v[2]           = a * C * g.c[0] * g.c[1] * g.s[2];
  }

  void
  ManufacturedSolution::deformation_gradient(const Point<3> &X,
                                             const double    t,
                                             double         *F) const
  {
    const Trig   g(X);
    const double a    = U0 * std::cos(w * t) * 0.5 * M_PI;
    const double K[3] = {A, B, C};
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        {
          // u_i = K_i * prod_k (k == i ? s_k : c_k); d u_i / d X_j
          double prod = K[i];
          for (unsigned int k = 0; k < 3; ++k)
            {
              if (k == j)
                prod *= (k == i) ? g.c[k] : -g.s[k];
              else
                prod *= (k == i) ? g.s[k] : g.c[k];
            }
          F[3 * i + j] = (i == j ? 1. : 0.) + a * prod;
        }
  }

  double
  ManufacturedSolution::temperature(const Point<3> &X, const double t) const
  {
    const Trig   g(X);
    const double div_u = 0.5 * M_PI * (A + B + C) * g.c[0] * g.c[1] * g.c[2];
    return m.theta_R * (1. - m.gamma0 * U0 * std::cos(w * t) * div_u);
  }

  double
  ManufacturedSolution::entropy(const Point<3> &X, const double t) const
  {
    double F[9];
    deformation_gradient(X, t, F);
    return m.entropy(tensor::det(F), temperature(X, t));
  }

  void
  ManufacturedSolution::stress(const Point<3> &X,
                               const double    t,
                               double         *P) const
  {
    double F[9], theta;
    deformation_gradient(X, t, F);
    m.stress(F, entropy(X, t), P, theta);
  }

  void
  ManufacturedSolution::heat_flux(const Point<3> &X,
                                  const double    t,
                                  double         *Q) const
  {
    // GRAD theta in closed form: theta = theta_R (1 - k c1 c2 c3)
    const Trig   g(X);
    const double k =
      m.theta_R * m.gamma0 * U0 * std::cos(w * t) * 0.5 * M_PI * (A + B + C);
    const double grad[3] = {k * 0.5 * M_PI * g.s[0] * g.c[1] * g.c[2],
                            k * 0.5 * M_PI * g.c[0] * g.s[1] * g.c[2],
                            k * 0.5 * M_PI * g.c[0] * g.c[1] * g.s[2]};
    double       F[9], H[9];
    deformation_gradient(X, t, F);
    tensor::cofactor(F, H);
    const double J = tensor::det(F);
    double       y[3];
    tensor::vmult(H, grad, y);
    for (unsigned int i = 0; i < 3; ++i)
      {
        Q[i] = 0;
        for (unsigned int j = 0; j < 3; ++j)
          Q[i] += H[3 * j + i] * y[j];
        Q[i] *= -m.conductivity / J;
      }
  }

  void
  ManufacturedSolution::body_force(const Point<3> &X,
                                   const double    t,
                                   double         *f) const
  {
    // rho dv/dt = -rho U0 omega^2 cos(omega t) u(X)
    const Trig   g(X);
    const double a    = -m.rho * U0 * w * w * std::cos(w * t);
    const double u[3] = {A * g.s[0] * g.c[1] * g.c[2],
                         B * g.c[0] * g.s[1] * g.c[2],
                         C * g.c[0] * g.c[1] * g.s[2]};
    // DIV P by fourth-order central differences, one stress evaluation per
    // stencil point for all nine components
    const double h         = 1e-3;
    const double coef[4]   = {-1., 8., -8., 1.};
    const double offset[4] = {2., 1., -1., -2.};
    double       div[3]    = {0, 0, 0};
    for (unsigned int J = 0; J < 3; ++J)
      for (unsigned int k = 0; k < 4; ++k)
        {
          Point<3> Y = X;
          Y[J] += offset[k] * h;
          double P[9];
          stress(Y, t, P);
          for (unsigned int i = 0; i < 3; ++i)
            div[i] += coef[k] * P[3 * i + J] / (12. * h);
        }
    for (unsigned int i = 0; i < 3; ++i)
      f[i] = a * u[i] - div[i];
  }

  double
  ManufacturedSolution::entropy_source(const Point<3> &X, const double t) const
  {
    const double h   = 1e-3;
    double       div = 0;
    for (unsigned int J = 0; J < 3; ++J)
      div += d4(
        [&](const Point<3> &Y) {
          double Q[3];
          heat_flux(Y, t, Q);
          return Q[J];
        },
        X,
        J,
        h);
    const double dt      = 1e-3 / w;
    const double deta_dt = (-entropy(X, t + 2 * dt) + 8. * entropy(X, t + dt) -
                            8. * entropy(X, t - dt) + entropy(X, t - 2 * dt)) /
                           (12. * dt);
    return temperature(X, t) * deta_dt + div;
  }

  namespace
  {
    using namespace dealii;

    /**
     * §11.2, Table 2: the unit cube with the exact solution above, its
     * Dirichlet data on dummy particles or on the face particles
     * (A - Scene/Manufactured boundary), lattice from E - Box/Particles per
     * direction.
     */
    class Manufactured : public SceneModel
    {
    public:
      void
      declare_parameters(ParameterDeclarations &declarations) override
      {
        scene_tools::declare_box_particles(declarations, particles);
        ParameterDeclarations::Section s(declarations, "A - Scene");
        s.add("Manufactured boundary",
              boundary,
              "dummy_particles",
              "Where the manufactured scene's exact Dirichlet data live: "
              "dummy_particles (ours, not in the paper: a band of two "
              "kernel supports of exterior "
              "particles carries them, so the cube's particles have complete "
              "neighbourhoods) | face_particles (the particles on the faces "
              "carry them and their neighbours see one-sided neighbourhoods; "
              "use with C - Discretisation/Boundary-consistent pairs = "
              "true).",
              Patterns::Selection("dummy_particles|face_particles"));
        s.add("Manufactured amplitude",
              amplitude,
              "5e-4",
              "U0 of the mapping (86) [m] (ours: the paper's Table 2 has "
              "5e-4, the default). Larger values let the material move "
              "through the particles by up to 2 U0, which the Eulerian "
              "form (C - Discretisation/Formulation = eulerian) needs to "
              "exercise its convective fluxes (doc/forms.md). Up to 0.02: "
              "at 0.03 the initial internal energy of prm/manufactured.prm "
              "is not finite (not investigated).",
              Patterns::Double(),
              Range{[](const double x) { return x > 0. && x <= 0.02; },
                    "a value in (0, 0.02]"});
      }

      Scene
      create(const RunParameters &prm) const override
      {
        Scene s;
        // §11.2, Table 2: unit cube, exact Dirichlet data for v, F (and
        // theta), sources that make the mapping (86) exact for the nonlinear
        // model (see ManufacturedSolution). The data live either on a band
        // of dummy particles outside the cube, two kernel supports wide (the
        // cube's particles then have complete neighbourhoods, and so do the
        // dummies they see, whose gradients enter the reconstruction and the
        // heat flux), or on the face particles themselves (one-sided
        // neighbourhoods next to the faces).
        const bool dummies = boundary == "dummy_particles";
        s.lattice =
          Lattice::box(Point<3>(0, 0, 0), Point<3>(1, 1, 1), particles.data());
        if (dummies)
          {
            const double dx = s.lattice.dx;
            // two supports (4 h, h = h/dx times the largest spacing dx)
            // in every direction, at that direction's own spacing
            unsigned int n[3];
            Point<3>     lo, hi;
            for (unsigned int i = 0; i < 3; ++i)
              {
                const double dxi = 1. / (particles[i] - 1);
                // the FV pairs are the mesh edges: two layers give the first
                // one (whose gradients the reconstruction reads) a complete
                // neighbourhood
                const unsigned int k =
                  prm.method == "fv" ? 2u :
                                       static_cast<unsigned int>(std::ceil(
                                         4. * prm.h_over_dx * dx / dxi - 1e-9));
                n[i]  = particles[i] + 2 * k;
                lo[i] = -(k * dxi);
                hi[i] = 1. + k * dxi;
              }
            s.lattice      = Lattice::box(lo, hi, n);
            s.lattice.dx   = dx;
            s.dummy_region = [](const Point<3> &X) {
              for (unsigned int i = 0; i < 3; ++i)
                if (X[i] < -1e-9 || X[i] > 1. + 1e-9)
                  return true;
              return false;
            };
          }
        const MieGruneisen material =
          MieGruneisen::from_parameters(prm.density,
                                        prm.young,
                                        prm.poisson,
                                        prm.specific_heat,
                                        prm.is_thermal() ? prm.expansion : 0.,
                                        prm.theta_R,
                                        prm.conductivity,
                                        prm.mg_q);
        auto ms = std::make_shared<ManufacturedSolution>(material, amplitude);
        s.faces.assign(6, FaceCondition());
        for (auto &f : s.faces)
          if (!dummies)
            {
              f.type     = FaceCondition::Type::velocity;
              f.velocity = std::make_shared<scene_tools::LambdaVectorFunction>(
                [ms](const Point<3> &X, const double t, double *v) {
                  ms->velocity(X, t, v);
                });
              f.prescribed_temperature = true;
              f.temperature_function = [ms](const Point<3> &X, const double t) {
                return ms->temperature(X, t);
              };
            }
        s.initial_velocity = [ms](const Point<3> &X) {
          double v[3];
          ms->velocity(X, 0., v);
          return Tensor<1, 3>({v[0], v[1], v[2]});
        };
        s.initial_deformation = [ms](const Point<3> &X, double *F) {
          ms->deformation_gradient(X, 0., F);
        };
        s.initial_temperature = [ms](const Point<3> &X) {
          return ms->temperature(X, 0.);
        };
        s.initial_position = [ms](const Point<3> &X) {
          return X + ms->displacement(X, 0.);
        };
        s.body_force = [ms](const Point<3> &X, const double t, double *f) {
          ms->body_force(X, t, f);
        };
        // exact data on the faces; with the kernel pseudo-area vectors also
        // on a layer of two supports, where they spread the boundary area
        // (the FV median dual keeps it on the face nodes, doc/fv.md)
        const double layer = prm.boundary_consistent || prm.method == "fv" ?
                               0.25 * s.lattice.dx :
                               4. * prm.h_over_dx * s.lattice.dx * (1. + 1e-9);
        if (dummies)
          s.dirichlet_region = s.dummy_region;
        else
          s.dirichlet_region = [layer](const Point<3> &X) {
            for (unsigned int i = 0; i < 3; ++i)
              if (X[i] < layer || X[i] > 1. - layer)
                return true;
            return false;
          };
        s.dirichlet_velocity = [ms](const Point<3> &X,
                                    const double    t,
                                    double *v) { ms->velocity(X, t, v); };
        s.dirichlet_deformation =
          [ms](const Point<3> &X, const double t, double *F) {
            ms->deformation_gradient(X, t, F);
          };
        if (prm.is_thermal())
          s.dirichlet_temperature = [ms](const Point<3> &X, const double t) {
            return ms->temperature(X, t);
          };
        if (prm.is_thermal())
          s.entropy_source = [ms](const Point<3> &X, const double t) {
            return ms->entropy_source(X, t);
          };
        s.exact = [ms](const Point<3> &X,
                       const double    t,
                       double         *v,
                       double         *P,
                       double         &theta) {
          ms->velocity(X, t, v);
          ms->stress(X, t, P);
          theta = ms->temperature(X, t);
        };
        // the Eulerian form's inflow/outflow state (ours): the material
        // point at x
        s.exact_material_point = [ms](const Point<3> &x, const double t) {
          return ms->material_point(x, t);
        };
        s.error_region = [](const Point<3> &X) {
          for (unsigned int i = 0; i < 3; ++i)
            if (X[i] < 0.25 - 1e-9 || X[i] > 0.75 + 1e-9)
              return false;
          return true;
        };
        s.probes.push_back(scene_tools::probe(
          "corner", Point<3>(1, 1, 1), Point<3>(0, 0, 0), 2));
        return s;
      }

      SceneSize
      size(const RunParameters &) const override
      {
        // the cube, without its dummy band (at most 2x the count)
        return scene_tools::box_size(Point<3>(0, 0, 0),
                                     Point<3>(1, 1, 1),
                                     particles);
      }

    private:
      std::array<unsigned int, 3> particles;
      std::string                 boundary;
      double                      amplitude = 5e-4;
    };

    ALESPH_REGISTER_SCENE(Manufactured,
                          "manufactured",
                          "§11.2: the unit cube with a manufactured "
                          "solution, lattice from E - Box/Particles per "
                          "direction; Manufactured boundary");
  } // namespace
} // namespace alesph
