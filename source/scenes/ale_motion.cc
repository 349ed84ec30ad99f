#include <alesph/io/parameter_declarations.h>
#include <alesph/scenes/ale_motion.h>
#include <alesph/scenes/scene_tools.h>

#include <cmath>
#include <limits>

namespace alesph
{
  using namespace dealii;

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

  void
  AleMotion::declare_parameters(ParameterDeclarations &declarations)
  {
    ParameterDeclarations::Section s(declarations, "I - ALE motion");
    s.add("Motion",
          motion,
          "sinusoidal",
          "Prescribed material velocity W for the ale formulations: "
          "sinusoidal (paper (79)-(80) on the scene's bounding box, "
          "tangential on its faces) | expression (Velocity below).",
          Patterns::Selection("sinusoidal|expression"));
    s.add("Amplitude",
          beta,
          "0.02",
          "beta of (79) [m], >= 0.",
          Patterns::Double(),
          non_negative());
    s.add("Period",
          period,
          "0.1",
          "T of (79) [s], > 0.",
          Patterns::Double(),
          positive());
    s.add("Velocity",
          velocity,
          "0; 0; 0",
          "W [m/s] for Motion = expression: three muParser expressions in x, "
          "y, z (referential position) and t. Its normal component is "
          "removed on the boundary particles (W tangential, Algorithm 1 step "
          "9), so give a W that is tangential there for a smooth motion.",
          Patterns::Anything());
  }

  void
  AleMotion::apply(Scene &s) const
  {
    if (motion == "sinusoidal")
      sinusoidal_motion(s, beta, period);
    else
      {
        auto w = scene_tools::parse_vector_function("I - ALE motion/Velocity",
                                                    velocity,
                                                    true,
                                                    s.lattice.position);
        s.ale_velocity = [w](const Point<3> &chi, const double t) {
          w->set_time(t);
          return Tensor<1, 3>(
            {w->value(chi, 0), w->value(chi, 1), w->value(chi, 2)});
        };
      }
  }
} // namespace alesph
