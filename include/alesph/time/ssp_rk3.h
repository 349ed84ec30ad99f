#pragma once

namespace alesph
{
  /**
   * The three-stage strong-stability-preserving Runge-Kutta scheme of (69),
   * written as convex combinations: stage s sets
   * U <- a[s] U^n + b[s] (U + dt R(U)),
   * with (a, b) = (0, 1), (3/4, 1/4), (1/3, 2/3). After stage s the state
   * approximates time t^n + c[s] dt, c = (1, 1/2, 1): the time at which
   * strong boundary conditions of that stage are evaluated. The weights of
   * the stage right-hand sides in the final update are (1/6, 1/6, 2/3).
   */
  struct SspRk3
  {
    static constexpr unsigned int n_stages  = 3;
    static constexpr double       a[3]      = {0., 0.75, 1. / 3.};
    static constexpr double       b[3]      = {1., 0.25, 2. / 3.};
    static constexpr double       c[3]      = {1., 0.5, 1.};
    static constexpr double       weight[3] = {1. / 6., 1. / 6., 2. / 3.};

    /**
     * The stage positions of (75) for the angular momentum projection,
     * component @p i: with v* and v** the velocities after stages 1 and 2,
     * X^n = x^n - dt v^n, X* = x^n + dt/6 (v* - v^n) and
     * X** = x^n + dt/6 (v^n + v* + 4 v**) make the angular momentum of a
     * free body after the whole step equal to that before it when each
     * stage's forces have zero moment about them (derivation in
     * doc/architecture.md, "Angular momentum projection").
     */
    static double
    projection_position(const unsigned int stage,
                        const double       dt,
                        const double       x0,
                        const double       v_n,
                        const double       v_1,
                        const double       v_2)
    {
      if (stage == 0)
        return x0 - dt * v_n;
      else if (stage == 1)
        return x0 + dt / 6. * (v_1 - v_n);
      return x0 + dt / 6. * (v_n + v_1 + 4. * v_2);
    }

    /** One stage update of n values: u = a u0 + b (u + dt r). */
    static void
    update(const unsigned int stage,
           const double       dt,
           const unsigned int n,
           const double      *u0,
           const double      *r,
           double            *u)
    {
      const double as = a[stage], bs = b[stage];
      for (unsigned int i = 0; i < n; ++i)
        u[i] = as * u0[i] + bs * (u[i] + dt * r[i]);
    }
  };
} // namespace alesph
