#pragma once

/**
 * @file Small dense tensor algebra on row-major 3x3 arrays (double[9]) used
 * inside the per-particle and per-pair kernels, where dealii::Tensor would
 * force copies in and out of the structure-of-arrays storage.
 *
 * Index convention: A[3*i + j] = A_ij.
 */

#include <cmath>

namespace alesph
{
  namespace tensor
  {
    inline double
    det(const double *A)
    {
      return A[0] * (A[4] * A[8] - A[5] * A[7]) -
             A[1] * (A[3] * A[8] - A[5] * A[6]) +
             A[2] * (A[3] * A[7] - A[4] * A[6]);
    }

    /**
     * Cofactor H = (1/2) F x F (paper (3)), i.e. H = J F^{-T}, computed
     * without division so it stays defined for singular F.
     */
    inline void
    cofactor(const double *F, double *H)
    {
      H[0] = F[4] * F[8] - F[5] * F[7];
      H[1] = F[5] * F[6] - F[3] * F[8];
      H[2] = F[3] * F[7] - F[4] * F[6];
      H[3] = F[2] * F[7] - F[1] * F[8];
      H[4] = F[0] * F[8] - F[2] * F[6];
      H[5] = F[1] * F[6] - F[0] * F[7];
      H[6] = F[1] * F[5] - F[2] * F[4];
      H[7] = F[2] * F[3] - F[0] * F[5];
      H[8] = F[0] * F[4] - F[1] * F[3];
    }

    /** C = A B */
    inline void
    mult(const double *A, const double *B, double *C)
    {
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          C[3 * i + j] =
            A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
    }

    /** C = A B A^T */
    inline void
    congruence(const double *A, const double *B, double *C)
    {
      double AB[9];
      mult(A, B, AB);
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          C[3 * i + j] = AB[3 * i] * A[3 * j] + AB[3 * i + 1] * A[3 * j + 1] +
                         AB[3 * i + 2] * A[3 * j + 2];
    }

    /** y = A x */
    inline void
    vmult(const double *A, const double *x, double *y)
    {
      for (unsigned int i = 0; i < 3; ++i)
        y[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
    }

    /** Inverse via the cofactor, returns the determinant. */
    inline double
    invert(const double *A, double *Ainv)
    {
      double H[9];
      cofactor(A, H);
      const double J = A[0] * H[0] + A[1] * H[1] + A[2] * H[2];
      const double s = 1. / J;
      // A^{-1} = H^T / J
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          Ainv[3 * i + j] = H[3 * j + i] * s;
      return J;
    }

    inline double
    ddot(const double *A, const double *B)
    {
      double s = 0;
      for (unsigned int i = 0; i < 9; ++i)
        s += A[i] * B[i];
      return s;
    }

    inline void
    cross(const double *a, const double *b, double *c)
    {
      c[0] = a[1] * b[2] - a[2] * b[1];
      c[1] = a[2] * b[0] - a[0] * b[2];
      c[2] = a[0] * b[1] - a[1] * b[0];
    }
  } // namespace tensor
} // namespace alesph
