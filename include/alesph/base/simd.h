#pragma once

#include <cmath>
#include <cstddef>

#if defined(__AVX__)
#  include <immintrin.h>
#endif

/** Inlined into the pair loops whatever the compiler's size heuristics say
 * (a call per pair costs more than the pair's arithmetic). */
#define ALESPH_PAIR_INLINE inline __attribute__((always_inline))

namespace alesph
{
  /**
   * Four doubles side by side for the pair loops (GCC / Clang vector
   * extensions; without AVX the compiler splits them). Each lane does the
   * arithmetic of one pair in the order the scalar code does it, so a lane's
   * result is the scalar result: the compiler fuses the same multiply-adds
   * in both (checked bit for bit on the force loop). The functions are
   * overloaded for double, so that one template serves both.
   *
   * The neighbours' data are brought into the lanes by 4 x 4 transposes of
   * contiguous loads: on this project's machines the hardware gathers
   * (vgatherqpd) were twice as slow as the scalar loop.
   */
  namespace simd
  {
    constexpr unsigned int width = 4;
    using vdouble = double __attribute__((vector_size(width * sizeof(double))));

    /** The lanes from @p p[0 .. width - 1]. */
    ALESPH_PAIR_INLINE vdouble
    load(const double *p)
    {
      vdouble x;
      __builtin_memcpy(&x, p, sizeof(x));
      return x;
    }

    /** The lanes into @p out[0 .. width - 1]. */
    ALESPH_PAIR_INLINE void
    store(const vdouble x, double *out)
    {
      __builtin_memcpy(out, &x, sizeof(x));
    }

    ALESPH_PAIR_INLINE vdouble
    broadcast(const double x)
    {
      const double p[width] = {x, x, x, x};
      return load(p);
    }

    /** @p x as the type of @p like (double or vdouble). */
    ALESPH_PAIR_INLINE double
    constant_like(const double &, const double x)
    {
      return x;
    }

    ALESPH_PAIR_INLINE vdouble
    constant_like(const vdouble &, const double x)
    {
      return broadcast(x);
    }

    ALESPH_PAIR_INLINE double
    sqrt(const double x)
    {
      return std::sqrt(x);
    }

    ALESPH_PAIR_INLINE vdouble
    sqrt(const vdouble x)
    {
#if defined(__AVX__)
      return _mm256_sqrt_pd(x);
#else
      double p[width];
      for (unsigned int l = 0; l < width; ++l)
        p[l] = std::sqrt(x[l]);
      return load(p);
#endif
    }

    ALESPH_PAIR_INLINE double
    log(const double x)
    {
      return std::log(x);
    }

    /** std::log lane by lane (the bits of the scalar call). */
    ALESPH_PAIR_INLINE vdouble
    log(const vdouble x)
    {
      double p[width];
      for (unsigned int l = 0; l < width; ++l)
        p[l] = std::log(x[l]);
      return load(p);
    }

    ALESPH_PAIR_INLINE double
    abs(const double x)
    {
      return std::abs(x);
    }

    ALESPH_PAIR_INLINE vdouble
    abs(const vdouble x)
    {
#if defined(__AVX__)
      return _mm256_andnot_pd(_mm256_set1_pd(-0.), x);
#else
      double p[width];
      for (unsigned int l = 0; l < width; ++l)
        p[l] = std::abs(x[l]);
      return load(p);
#endif
    }

    /** @p a > @p b ? @p x : @p y, lane by lane. */
    ALESPH_PAIR_INLINE double
    select_greater(const double a,
                   const double b,
                   const double x,
                   const double y)
    {
      return a > b ? x : y;
    }

    ALESPH_PAIR_INLINE vdouble
    select_greater(const vdouble a,
                   const vdouble b,
                   const vdouble x,
                   const vdouble y)
    {
      return a > b ? x : y;
    }

    /** Lane l of @p out[i]: @p p[l][i], i < N, one value at a time. */
    template <unsigned int N>
    ALESPH_PAIR_INLINE void
    gather(const double *const *p, vdouble *out)
    {
      for (unsigned int i = 0; i < N; ++i)
        {
          const double v[width] = {p[0][i], p[1][i], p[2][i], p[3][i]};
          out[i]                = load(v);
        }
    }

    /** gather() by 4 x 4 transposes of the lanes' contiguous values (the
     * last N % 4 one at a time). Reads @p p[l][0 .. N - 1] only. */
    template <unsigned int N>
    ALESPH_PAIR_INLINE void
    gather_transpose(const double *const *p, vdouble *out)
    {
#if defined(__AVX__)
      static_assert(width == 4, "4 x 4 transposes");
      constexpr unsigned int N4 = N - N % 4;
      for (unsigned int i = 0; i < N4; i += 4)
        {
          const __m256d r0 = _mm256_loadu_pd(p[0] + i);
          const __m256d r1 = _mm256_loadu_pd(p[1] + i);
          const __m256d r2 = _mm256_loadu_pd(p[2] + i);
          const __m256d r3 = _mm256_loadu_pd(p[3] + i);
          const __m256d t0 = _mm256_unpacklo_pd(r0, r1);
          const __m256d t1 = _mm256_unpackhi_pd(r0, r1);
          const __m256d t2 = _mm256_unpacklo_pd(r2, r3);
          const __m256d t3 = _mm256_unpackhi_pd(r2, r3);
          out[i]           = _mm256_permute2f128_pd(t0, t2, 0x20);
          out[i + 1]       = _mm256_permute2f128_pd(t1, t3, 0x20);
          out[i + 2]       = _mm256_permute2f128_pd(t0, t2, 0x31);
          out[i + 3]       = _mm256_permute2f128_pd(t1, t3, 0x31);
        }
      for (unsigned int i = N4; i < N; ++i)
        {
          const double v[width] = {p[0][i], p[1][i], p[2][i], p[3][i]};
          out[i]                = load(v);
        }
#else
      gather<N>(p, out);
#endif
    }

    /** gather<3>() that also reads @p p[l][3] (which must exist), by one
     * 4 x 4 transpose. */
    ALESPH_PAIR_INLINE void
    gather3_overread(const double *const *p, vdouble *out)
    {
#if defined(__AVX__)
      vdouble o[4];
      gather_transpose<4>(p, o);
      for (unsigned int i = 0; i < 3; ++i)
        out[i] = o[i];
#else
      gather<3>(p, out);
#endif
    }
  } // namespace simd
} // namespace alesph
