#pragma once

#include <cmath>
#include <string>

namespace alesph
{
  /**
   * Radial SPH kernels with compact support 2h in three dimensions,
   * normalised so that their integral over R^3 is one.
   *
   * The kernel is not virtual: the builder evaluates it only at set-up, but
   * a plain switch keeps it cheap and copyable.
   */
  class Kernel
  {
  public:
    enum class Type
    {
      wendland_c2,
      cubic_spline
    };

    Kernel(const Type type, const double h)
        : type(type)
        , h(h)
    {
    }

    static Type
    parse(const std::string &name);

    static std::string
    names()
    {
      return "wendland_c2|cubic_spline";
    }

    /** Support radius: W(r) = 0 for r >= support_radius(). */
    double
    support_radius() const
    {
      return 2. * h;
    }

    /** W(r) */
    double
    value(const double r) const
    {
      const double q = r / h;
      if (q >= 2.)
        return 0.;
      switch (type)
        {
          case Type::wendland_c2:
            {
              const double a = 1. - 0.5 * q;
              return 21. / (16. * M_PI * h * h * h) * a * a * a * a *
                     (2. * q + 1.);
            }
          case Type::cubic_spline:
            {
              const double s = 1. / (M_PI * h * h * h);
              if (q < 1.)
                return s * (1. - 1.5 * q * q + 0.75 * q * q * q);
              const double a = 2. - q;
              return s * 0.25 * a * a * a;
            }
        }
      return 0.;
    }

    /** dW/dr */
    double
    derivative(const double r) const
    {
      const double q = r / h;
      if (q >= 2.)
        return 0.;
      switch (type)
        {
          case Type::wendland_c2:
            {
              const double a = 1. - 0.5 * q;
              return -5. * 21. / (16. * M_PI * h * h * h * h) * q * a * a * a;
            }
          case Type::cubic_spline:
            {
              const double s = 1. / (M_PI * h * h * h * h);
              if (q < 1.)
                return s * (-3. * q + 2.25 * q * q);
              const double a = 2. - q;
              return -s * 0.75 * a * a;
            }
        }
      return 0.;
    }

    /**
     * W(r) and dW/dr / r together, with the same arithmetic as value() and
     * derivative() (bit-identical results), for the set-up loops that need
     * both; r > 0.
     */
    void
    value_and_gradient_factor(const double r,
                              double      &w,
                              double      &dw_over_r) const
    {
      const double q = r / h;
      if (q >= 2.)
        {
          w = dw_over_r = 0.;
          return;
        }
      switch (type)
        {
          case Type::wendland_c2:
            {
              const double a = 1. - 0.5 * q;
              w =
                21. / (16. * M_PI * h * h * h) * a * a * a * a * (2. * q + 1.);
              dw_over_r =
                (-5. * 21. / (16. * M_PI * h * h * h * h) * q * a * a * a) / r;
              return;
            }
          case Type::cubic_spline:
            {
              w         = value(r);
              dw_over_r = derivative(r) / r;
              return;
            }
        }
      w = dw_over_r = 0.;
    }

    Type   type;
    double h;
  };

  inline Kernel::Type
  Kernel::parse(const std::string &name)
  {
    if (name == "wendland_c2")
      return Type::wendland_c2;
    if (name == "cubic_spline")
      return Type::cubic_spline;
    return Type::wendland_c2; // callers validate with names() first
  }
} // namespace alesph
