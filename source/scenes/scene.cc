#include <deal.II/base/function_parser.h>

#include <alesph/base/exceptions.h>
#include <alesph/physics/mie_gruneisen.h>
#include <alesph/scenes/manufactured.h>
#include <alesph/scenes/scene.h>

#include <cmath>
#include <limits>

namespace alesph
{
  using namespace dealii;

  bool
  Scene::has_essential_conditions() const
  {
    for (const auto &f : faces)
      if (f.type != FaceCondition::Type::free)
        return true;
    return static_cast<bool>(dirichlet_velocity);
  }

  bool
  Scene::has_prescribed_velocity() const
  {
    for (const auto &f : faces)
      if (f.type == FaceCondition::Type::velocity)
        return true;
    return static_cast<bool>(dirichlet_velocity);
  }

  namespace
  {
    /** A vector-valued Function<3> from a callable v(X, t, out[3]). */
    class LambdaVectorFunction : public Function<3>
    {
    public:
      explicit LambdaVectorFunction(
        std::function<void(const Point<3> &, double, double *)> f)
          : Function<3>(3)
          , f(std::move(f))
      {
      }
      double
      value(const Point<3> &p, const unsigned int component) const override
      {
        double v[3];
        f(p, this->get_time(), v);
        return v[component];
      }

    private:
      std::function<void(const Point<3> &, double, double *)> f;
    };

    std::shared_ptr<FunctionParser<3>>
    parse_vector_function(const std::string &parameter,
                          const std::string &expressions,
                          const bool         time_dependent)
    {
      auto f = std::make_shared<FunctionParser<3>>(3);
      try
        {
          f->initialize(time_dependent ? "x,y,z,t" : "x,y,z",
                        expressions,
                        std::map<std::string, double>{{"pi", M_PI}},
                        time_dependent);
        }
      catch (...)
        {
          throw InputError(parameter,
                           expressions,
                           "three muParser expressions in x, y, z" +
                             std::string(time_dependent ? ", t" : "") +
                             " separated by ';'");
        }
      return f;
    }

    std::vector<FaceCondition>
    make_faces(const std::string              &section,
               const std::vector<std::string> &names,
               const FaceConditionParameters  *params,
               const unsigned int              n)
    {
      std::vector<FaceCondition> faces(n);
      for (unsigned int f = 0; f < n; ++f)
        {
          const auto &p = params[f];
          if (p.type == "free")
            faces[f].type = FaceCondition::Type::free;
          else if (p.type == "clamped")
            faces[f].type = FaceCondition::Type::clamped;
          else if (p.type == "roller")
            faces[f].type = FaceCondition::Type::roller;
          else
            {
              faces[f].type     = FaceCondition::Type::velocity;
              faces[f].velocity = parse_vector_function(
                section + "/Face " + names[f] + "/Velocity", p.velocity, true);
            }
          faces[f].prescribed_temperature = p.thermal == "temperature";
          faces[f].temperature            = p.temperature;
        }
      return faces;
    }

    Probe
    probe(const std::string &name,
          const Point<3>    &p,
          const Point<3>    &axis_point,
          const unsigned int axis)
    {
      Probe pr;
      pr.name                 = name;
      pr.point                = p;
      pr.axis_point           = axis_point;
      pr.axis_direction[axis] = 1.;
      return pr;
    }
  } // namespace

  namespace
  {
    /**
     * The sinusoidal material motion of (79) on the box [lo, lo + (L, H, .)]:
     * chi~ = chi - lo (coordinates shifted so that the sines vanish on the
     * faces), hence W is tangential on every face of the box. W is the exact
     * time derivative of (79); the paper's printed (80) lacks a factor 4 in
     * its second component (d/dt sin^2(2 pi t/T) = (4 pi/T) sin cos), read
     * here as a typesetting slip, since Psi must integrate W.
     */
    void
    sinusoidal_motion(Scene &s, const double beta, const double T)
    {
      // the body's bounding box (dummy particles outside it follow the same
      // smooth motion)
      Point<3> lo, hi;
      for (unsigned int c = 0; c < 3; ++c)
        {
          lo[c] = std::numeric_limits<double>::max();
          hi[c] = -std::numeric_limits<double>::max();
        }
      for (const auto &p : s.lattice.position)
        if (!s.dummy_region || !s.dummy_region(p))
          for (unsigned int c = 0; c < 3; ++c)
            {
              lo[c] = std::min(lo[c], p[c]);
              hi[c] = std::max(hi[c], p[c]);
            }
      const double L = hi[0] - lo[0], H = hi[1] - lo[1];
      const auto   shape = [=](const Point<3> &chi, double &a1, double &a2) {
        const double x = 2. * M_PI * (chi[0] - lo[0]) / L;
        const double y = 2. * M_PI * (chi[1] - lo[1]) / H;
        a1             = beta * std::sin(x) * (std::cos(y) + std::sin(y));
        a2 = beta * H / L * std::sin(y) * (std::cos(x) + std::sin(x));
      };
      s.ale_displacement = [=](const Point<3> &chi, const double t) {
        double a1, a2;
        shape(chi, a1, a2);
        const double s1 = std::sin(M_PI * t / T),
                     s2 = std::sin(2. * M_PI * t / T);
        return Tensor<1, 3>({a1 * s1 * s1, a2 * s2 * s2, 0.});
      };
      s.ale_velocity = [=](const Point<3> &chi, const double t) {
        double a1, a2;
        shape(chi, a1, a2);
        return Tensor<1, 3>({a1 * M_PI / T * std::sin(2. * M_PI * t / T),
                             a2 * 2. * M_PI / T * std::sin(4. * M_PI * t / T),
                             0.});
      };
      s.ale_n_modes = 2;
      s.ale_space   = [=](const Point<3> &chi, double *M) {
        double a1, a2;
        shape(chi, a1, a2);
        M[0] = a1;
        M[1] = M[2] = 0.;
        M[3]        = 0.;
        M[4]        = a2;
        M[5]        = 0.;
      };
      s.ale_time = [=](const double t, double *c) {
        c[0] = M_PI / T * std::sin(2. * M_PI * t / T);
        c[1] = 2. * M_PI / T * std::sin(4. * M_PI * t / T);
      };
    }
  } // namespace

  Scene
  make_scene(const RunParameters &prm)
  {
    Scene s;
    s.name = prm.scene;
    if (prm.scene == "twisting_column")
      {
        // §11.4, Table 4: column 1 x 6 x 1 m, cross-section centred on the Y
        // axis, Y = 0 clamped, v0 = omega(Y) x X with
        // omega = [0, Omega_0 sin(pi Y / (2 L)), 0], L = 6 m. (The printed
        // (90) shows only the angular velocity; this is the standard set-up
        // of the authors' codes, see shared/reference.)
        const auto n = RunParameters::column_particles(prm.resolution);
        s.lattice    = Lattice::box(Point<3>(-0.5, 0., -0.5),
                                 Point<3>(0.5, 6., 0.5),
                                 n.data());
        s.faces.assign(6, FaceCondition());
        s.faces[2].type    = FaceCondition::Type::clamped;
        const double w0    = prm.omega0;
        const double L     = 6.;
        s.initial_velocity = [w0, L](const Point<3> &X) {
          const double w = w0 * std::sin(M_PI * X[1] / (2. * L));
          // [0, w, 0] x [X, Y, Z] = [w Z, 0, -w X]
          return Tensor<1, 3>({w * X[2], 0., -w * X[0]});
        };
        s.probes.push_back(
          probe("A", Point<3>(0.5, 6., 0.5), Point<3>(0, 0, 0), 1));
        s.probes.push_back(
          probe("B", Point<3>(-0.5, 6., -0.5), Point<3>(0, 0, 0), 1));
      }
    else if (prm.scene == "rotating_column")
      {
        // §11.3, Table 3, as read here: the same 1 x 6 x 1 m column, free in
        // space, centred at the origin (Y in [-3, 3]) so that it spins about
        // its own centroid, v0 = omega_0 x X with omega_0 = Omega_0 [0, 0, 1]
        // (89). All faces traction-free. The probe X = [0.5, 3, 0.5] of
        // Fig. 7(d) is then a corner of the top face.
        const auto n = RunParameters::column_particles(prm.resolution);
        s.lattice    = Lattice::box(Point<3>(-0.5, -3., -0.5),
                                 Point<3>(0.5, 3., 0.5),
                                 n.data());
        s.faces.assign(6, FaceCondition());
        const double w0    = prm.omega0;
        s.initial_velocity = [w0](const Point<3> &X) {
          // [0, 0, w] x [X, Y, Z] = [-w Y, w X, 0]
          return Tensor<1, 3>({-w0 * X[1], w0 * X[0], 0.});
        };
        s.probes.push_back(
          probe("P", Point<3>(0.5, 3., 0.5), Point<3>(0, 0, 0), 2));
      }
    else if (prm.scene == "translation_patch")
      {
        // §11.1, Table 1: the 1 x 6 x 1 m column (cross-section 1 m^2,
        // length H = 6 m, as in §11.3-11.4), all faces free, uniform
        // v0 = [3, 4, 0] m/s: a rigid translation that the ALE motion must
        // not disturb (discrete geometric conservation).
        const auto n = RunParameters::column_particles(prm.resolution);
        s.lattice    = Lattice::box(Point<3>(-0.5, 0., -0.5),
                                 Point<3>(0.5, 6., 0.5),
                                 n.data());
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
        s.probes.push_back(
          probe("tip", Point<3>(0.5, 6., 0.5), Point<3>(0, 0, 0), 1));
      }
    else if (prm.scene == "taylor_bar")
      {
        // §11.5, Table 5: copper bar, L = 32.4 mm, r = 3.2 mm, hitting a
        // rigid frictionless wall at z = 0 with V_0 = 227 m/s; a quarter
        // (x, y >= 0) with rollers on the symmetry planes and on the wall
        // face (v_z = 0 there from t = 0: the impact).
        const double R = 3.2e-3, L = 32.4e-3;
        const auto   n = RunParameters::taylor_bar_particles(prm.resolution);
        s.lattice      = Lattice::cylinder(R, L, n[0], n[1], true);
        s.faces.assign(5, FaceCondition());
        s.faces[1].type    = FaceCondition::Type::roller; // the wall
        s.faces[3].type    = FaceCondition::Type::roller; // symmetry x = 0
        s.faces[4].type    = FaceCondition::Type::roller; // symmetry y = 0
        const double V0    = prm.impact_velocity;
        s.initial_velocity = [V0](const Point<3> &) {
          return Tensor<1, 3>({0., 0., -V0});
        };
        // the foot's radius is R + u_x(foot), the length L + u_z(top)
        s.probes.push_back(
          probe("top", Point<3>(0, 0, L), Point<3>(0, 0, 0), 2));
        s.probes.push_back(
          probe("foot", Point<3>(R, 0, 0), Point<3>(0, 0, 0), 2));
      }
    else if (prm.scene == "manufactured")
      {
        // §11.2, Table 2: unit cube, exact Dirichlet data for v, F (and
        // theta), sources that make the mapping (86) exact for the nonlinear
        // model (see ManufacturedSolution). The data live either on a band
        // of dummy particles outside the cube, two kernel supports wide (the
        // cube's particles then have complete neighbourhoods, and so do the
        // dummies they see, whose gradients enter the reconstruction and the
        // heat flux), or on the face particles themselves (one-sided
        // neighbourhoods next to the faces).
        const bool dummies = prm.manufactured_boundary == "dummy_particles";
        s.lattice          = Lattice::box(Point<3>(0, 0, 0),
                                 Point<3>(1, 1, 1),
                                 prm.box_particles.data());
        if (dummies)
          {
            const double dx = s.lattice.dx;
            // two supports (4 h, h = h/dx times the largest spacing dx)
            // in every direction, at that direction's own spacing
            unsigned int n[3];
            Point<3>     lo, hi;
            for (unsigned int i = 0; i < 3; ++i)
              {
                const double       dxi = 1. / (prm.box_particles[i] - 1);
                const unsigned int k   = static_cast<unsigned int>(
                  std::ceil(4. * prm.h_over_dx * dx / dxi - 1e-9));
                n[i]  = prm.box_particles[i] + 2 * k;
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
        auto ms = std::make_shared<ManufacturedSolution>(material);
        s.faces.assign(6, FaceCondition());
        for (auto &f : s.faces)
          if (!dummies)
            {
              f.type     = FaceCondition::Type::velocity;
              f.velocity = std::make_shared<LambdaVectorFunction>(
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
        const double layer = prm.boundary_consistent ?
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
        s.error_region = [](const Point<3> &X) {
          for (unsigned int i = 0; i < 3; ++i)
            if (X[i] < 0.25 - 1e-9 || X[i] > 0.75 + 1e-9)
              return false;
          return true;
        };
        s.probes.push_back(
          probe("corner", Point<3>(1, 1, 1), Point<3>(0, 0, 0), 2));
      }
    else if (prm.scene == "box")
      {
        s.lattice =
          Lattice::box(prm.box_lower, prm.box_upper, prm.box_particles.data());
        s.faces            = make_faces("E - Box",
                             {"x-", "x+", "y-", "y+", "z-", "z+"},
                             prm.box_faces.data(),
                             6);
        auto v0            = parse_vector_function("E - Box/Initial velocity",
                                        prm.initial_velocity,
                                        false);
        s.initial_velocity = [v0](const Point<3> &X) {
          return Tensor<1, 3>(
            {v0->value(X, 0), v0->value(X, 1), v0->value(X, 2)});
        };
        Point<3> c = 0.5 * (prm.box_lower + prm.box_upper);
        s.probes.push_back(probe("corner", prm.box_upper, c, 2));
      }
    else if (prm.scene == "cylinder")
      {
        s.lattice = Lattice::cylinder(prm.cyl_radius,
                                      prm.cyl_height,
                                      prm.cyl_radial,
                                      prm.cyl_axial,
                                      prm.cyl_quarter);
        s.faces =
          make_faces("F - Cylinder",
                     {"lateral", "bottom", "top", "symmetry x", "symmetry y"},
                     prm.cyl_faces.data(),
                     prm.cyl_quarter ? 5 : 3);
        auto v0            = parse_vector_function("E - Box/Initial velocity",
                                        prm.initial_velocity,
                                        false);
        s.initial_velocity = [v0](const Point<3> &X) {
          return Tensor<1, 3>(
            {v0->value(X, 0), v0->value(X, 1), v0->value(X, 2)});
        };
        s.probes.push_back(
          probe("top", Point<3>(0, 0, prm.cyl_height), Point<3>(0, 0, 0), 2));
        s.probes.push_back(
          probe("foot", Point<3>(prm.cyl_radius, 0, 0), Point<3>(0, 0, 0), 2));
      }

    // gravity: f_X = rho_X g per unit material volume
    if (prm.gravity.norm() > 0.)
      {
        if (s.body_force)
          throw InputError("A - Scene/Gravity",
                           "nonzero",
                           "0, 0, 0 for the manufactured scene, whose body "
                           "force is part of its exact solution");
        const double   rho = prm.density;
        const Point<3> g   = prm.gravity;
        s.body_force       = [rho, g](const Point<3> &, double, double *f) {
          for (unsigned int i = 0; i < 3; ++i)
            f[i] = rho * g[i];
        };
      }

    // the prescribed ALE motion (used by the ale formulations only)
    if (prm.ale_motion == "sinusoidal")
      sinusoidal_motion(s, prm.ale_beta, prm.ale_period);
    else
      {
        auto w         = parse_vector_function("I - ALE motion/Velocity",
                                       prm.ale_velocity,
                                       true);
        s.ale_velocity = [w](const Point<3> &chi, const double t) {
          w->set_time(t);
          return Tensor<1, 3>(
            {w->value(chi, 0), w->value(chi, 1), w->value(chi, 2)});
        };
      }
    return s;
  }
} // namespace alesph
