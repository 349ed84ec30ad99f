#include <deal.II/base/symmetric_tensor.h>

#include <alesph/base/exceptions.h>
#include <alesph/base/tensor_ops.h>
#include <alesph/operators/plastic_remap.h>

#include <algorithm>
#include <cmath>

namespace alesph
{
  namespace tensor
  {
    namespace
    {
      /** f(A) = Q f(Lambda) Q^T of a symmetric 3x3 @p A. */
      template <typename Function>
      void
      symmetric_function(const double *A, const Function &f, double *out)
      {
        dealii::SymmetricTensor<2, 3> S;
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = i; j < 3; ++j)
            S[i][j] = 0.5 * (A[3 * i + j] + A[3 * j + i]);
        const auto eig = dealii::eigenvectors(
          S, dealii::SymmetricTensorEigenvectorMethod::ql_implicit_shifts);
        for (unsigned int i = 0; i < 9; ++i)
          out[i] = 0.;
        for (unsigned int k = 0; k < 3; ++k)
          {
            const double fk = f(eig[k].first);
            const auto  &q  = eig[k].second;
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = 0; j < 3; ++j)
                out[3 * i + j] += fk * q[i] * q[j];
          }
      }
    } // namespace

    void
    symmetric_log(const double *A, double *L)
    {
      symmetric_function(
        A, [](const double x) { return std::log(x); }, L);
    }

    void
    symmetric_exp(const double *S, double *E)
    {
      symmetric_function(
        S, [](const double x) { return std::exp(x); }, E);
    }
  } // namespace tensor

  namespace
  {
    /** The leading principal minors of the symmetric part of @p A (row-major)
     * are positive. */
    bool
    symmetric_positive_definite(const double *A)
    {
      const double a01 = 0.5 * (A[1] + A[3]), a02 = 0.5 * (A[2] + A[6]),
                   a12 = 0.5 * (A[5] + A[7]);
      const double m2  = A[0] * A[4] - a01 * a01;
      const double m3  = A[0] * (A[4] * A[8] - a12 * a12) -
                        a01 * (a01 * A[8] - a12 * a02) +
                        a02 * (a01 * a12 - A[4] * a02);
      return A[0] > 0. && m2 > 0. && m3 > 0.;
    }
  } // namespace

  PlasticRemap::Kind
  PlasticRemap::parse(const std::string &name)
  {
    if (name == "plastic_metric")
      return Kind::plastic_metric;
    if (name == "elastic_strain")
      return Kind::elastic_strain;
    if (name == "logarithmic")
      return Kind::logarithmic;
    throw InputError("I - ALE motion/Plastic remap",
                     name,
                     "plastic_metric | elastic_strain | logarithmic");
  }

  PlasticRemap::Increment
  PlasticRemap::parse_increment(const std::string &name)
  {
    if (name == "centred")
      return Increment::centred;
    if (name == "upwind")
      return Increment::upwind;
    throw InputError("I - ALE motion/Plastic remap gradient",
                     name,
                     "centred | upwind");
  }

  void
  PlasticRemap::values(const double                  *F,
                       const HenckyPlasticity::State &p,
                       double                        *v) const
  {
    switch (kind)
      {
        case Kind::elastic_strain: // b_e = F C_p^{-1} F^T
          tensor::congruence(F, p.Cp_inv, v);
          break;
        case Kind::logarithmic:
          tensor::symmetric_log(p.Cp_inv, v);
          break;
        case Kind::plastic_metric:
          for (unsigned int i = 0; i < 9; ++i)
            v[i] = p.Cp_inv[i];
          break;
      }
    v[9] = p.eps_p;
  }

  bool
  PlasticRemap::correct(const double            *F,
                        double                  *d,
                        HenckyPlasticity::State &p) const
  {
    bool full = true;
    switch (kind)
      {
        case Kind::elastic_strain:
          {
            // b_e^{n+1} = F C_p^{-1,int} F^T + d, then C_p^{-1} = F^{-1}
            // b_e F^{-T}
            double b[9], Finv[9];
            tensor::congruence(F, p.Cp_inv, b);
            for (unsigned int i = 0; i < 9; ++i)
              b[i] += d[i];
            tensor::invert(F, Finv);
            tensor::congruence(Finv, b, p.Cp_inv);
            break;
          }
        case Kind::logarithmic:
          {
            // exp(ln C^int + d) with d symmetric and trace-free
            double L[9];
            tensor::symmetric_log(p.Cp_inv, L);
            const double tr = (d[0] + d[4] + d[8]) / 3.;
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = 0; j < 3; ++j)
                L[3 * i + j] +=
                  0.5 * (d[3 * i + j] + d[3 * j + i]) - (i == j ? tr : 0.);
            tensor::symmetric_exp(L, p.Cp_inv);
            break;
          }
        case Kind::plastic_metric:
          {
            // C^int + d, which a centred difference can carry out of the
            // positive definite cone where the plastic state varies by
            // O(1) over a node spacing and d is a sizeable part of it
            // (coining under the tool's edge with the solved motion): then
            // the increment is halved until the result is positive
            // definite (the return mapping takes the logarithm of its
            // eigenvalues). Never acts where the full increment keeps
            // C_p^{-1} positive definite.
            double C0[9];
            for (unsigned int i = 0; i < 9; ++i)
              C0[i] = p.Cp_inv[i];
            double theta = 1.;
            for (unsigned int k = 0; k < 30; ++k, theta *= 0.5)
              {
                for (unsigned int i = 0; i < 9; ++i)
                  p.Cp_inv[i] = C0[i] + theta * d[i];
                if (symmetric_positive_definite(p.Cp_inv))
                  break;
              }
            if (theta < 1.)
              {
                full = false;
                if (!symmetric_positive_definite(p.Cp_inv))
                  for (unsigned int i = 0; i < 9; ++i)
                    p.Cp_inv[i] = C0[i];
                d[9] *= theta;
              }
            break;
          }
      }
    p.eps_p = std::max(p.eps_p + d[9], 0.);
    for (unsigned int i = 0; i < 3; ++i) // keep it symmetric
      for (unsigned int j = i + 1; j < 3; ++j)
        p.Cp_inv[3 * i + j] = p.Cp_inv[3 * j + i] =
          0.5 * (p.Cp_inv[3 * i + j] + p.Cp_inv[3 * j + i]);
    // det C_p^{-1} = 1 (plastic incompressibility, which a linear
    // combination of unimodular tensors loses at O(dt^2))
    const double det = tensor::det(p.Cp_inv);
    if (det > 0.)
      {
        const double scale = std::cbrt(1. / det);
        for (unsigned int i = 0; i < 9; ++i)
          p.Cp_inv[i] *= scale;
      }
    return full;
  }
} // namespace alesph
