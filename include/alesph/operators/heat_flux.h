#pragma once

#include <alesph/base/tensor_ops.h>

namespace alesph
{
  namespace pair_loops
  {
    /**
     * Fourier's law (16) in the referential description at owned nodes:
     * Q_chi = -h J_Phi^{-1} H_Phi^T H_Phi grad_chi theta, from F_Phi (9 per
     * node) and grad theta (3 per node) into 3 values per node at @p out
     * (stride @p out_stride).
     */
    inline void
    heat_flux(const unsigned int n,
              const double       conductivity,
              const double      *F_phi,
              const double      *grad_theta,
              double            *out,
              const unsigned int out_stride)
    {
      const double h = conductivity;
      for (unsigned int a = 0; a < n; ++a)
        {
          double H[9];
          tensor::cofactor(&F_phi[9 * a], H);
          const double  Jphi = tensor::det(&F_phi[9 * a]);
          const double *gt   = &grad_theta[3 * a];
          double        y[3], Q[3] = {0, 0, 0};
          tensor::vmult(H, gt, y); // H grad theta
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int j = 0; j < 3; ++j)
              Q[i] += H[3 * j + i] * y[j]; // H^T (H grad theta)
          double *o = out + out_stride * a;
          for (unsigned int i = 0; i < 3; ++i)
            o[i] = -h / Jphi * Q[i];
        }
    }
  } // namespace pair_loops
} // namespace alesph
