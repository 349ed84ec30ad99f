#include <alesph/base/tensor_ops.h>
#include <alesph/scenes/manufactured.h>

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
} // namespace alesph
