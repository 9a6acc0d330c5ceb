// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanExp.h
 * @brief exp(-x) and 1 - exp(-x) for optical depths x (>= 0 up to rounding), inlined.
 *
 * Every ray-cell step evaluates one of them, and per-cell optical depths are almost always
 * small: there Taylor polynomials (8 terms below 1/32, 12 below 1/4, in Estrin form for short
 * dependency chains) replace calls to glibc's expm1/exp, which were a third of a MidPoint
 * render. 1 - exp(-x) below 1/4 has a relative error below 1e-16 without cancellation; from 1/4
 * to 40 (opaque transfer functions: half of the LOX Post's steps) exp(-x) is reduced to
 * 2^-k exp(-r), |r| <= ln2 / 2, and a Taylor polynomial (below 1e-15 relative; the same
 * operations in Melting Cells' four-lane copy); from 40 on it is 1. exp(-x) below 0.1
 * has a relative error below 3e-15. NaN stays NaN; +inf gives 1 and 0.
 */
#ifndef TetSpanExp_h
#define TetSpanExp_h

#include "TetSpanInline.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace tetspan
{

/// Below this optical depth the series is used.
constexpr double ExpSeriesLimit = 0.25;

/// The series' coefficients (-1)^k / (k+1)!, k = 0..11 (also Melting Cells' four-lane copy).
constexpr double OneMinusExpNegTerms[12] = { 1.0, -1.0 / 2, 1.0 / 6, -1.0 / 24, 1.0 / 120,
  -1.0 / 720, 1.0 / 5040, -1.0 / 40320, 1.0 / 362880, -1.0 / 3628800, 1.0 / 39916800,
  -1.0 / 479001600 };

/// 1 - exp(-x) for |x| <= ExpSeriesLimit: x * sum_{k=0}^{11} (-1)^k x^k / (k+1)! (the
/// truncation is below x^13 / 13! = 1e-17 x there).
inline double OneMinusExpNegSeries(double x)
{
  const double* a = OneMinusExpNegTerms;
  const double a0 = a[0], a1 = a[1], a2 = a[2], a3 = a[3], a4 = a[4], a5 = a[5], a6 = a[6],
               a7 = a[7], a8 = a[8], a9 = a[9], a10 = a[10], a11 = a[11];
  const double x2 = x * x, x4 = x2 * x2, x8 = x4 * x4;
  const double p0 = (a0 + a1 * x) + (a2 + a3 * x) * x2;
  const double p1 = (a4 + a5 * x) + (a6 + a7 * x) * x2;
  const double p2 = (a8 + a9 * x) + (a10 + a11 * x) * x2;
  return x * ((p0 + p1 * x4) + p2 * x8);
}

/// Below this optical depth (most cells) eight terms of the series suffice.
constexpr double ExpShortSeriesLimit = 1.0 / 32;

/// 1 - exp(-x) for |x| <= ExpShortSeriesLimit: x * sum_{k=0}^{7} (-1)^k x^k / (k+1)! (the
/// truncation is below x^9 / 9! = 3e-18 x there).
inline double OneMinusExpNegShortSeries(double x)
{
  const double* a = OneMinusExpNegTerms;
  const double a0 = a[0], a1 = a[1], a2 = a[2], a3 = a[3], a4 = a[4], a5 = a[5], a6 = a[6],
               a7 = a[7];
  const double x2 = x * x, x4 = x2 * x2;
  const double p0 = (a0 + a1 * x) + (a2 + a3 * x) * x2;
  const double p1 = (a4 + a5 * x) + (a6 + a7 * x) * x2;
  return x * (p0 + p1 * x4);
}

#if defined(__GNUC__)
/// Two doubles as one SSE2 register (every x86-64 has it; other targets get their vectors).
typedef double DoublePair __attribute__((vector_size(16)));
#endif

/// A constant in every lane of T (double, or DoublePair: one vector constant, not a broadcast at
/// every use).
template <class T>
TETSPAN_STEP_INLINE T Splat(double v)
{
  return v;
}
#if defined(__GNUC__)
template <>
TETSPAN_STEP_INLINE DoublePair Splat<DoublePair>(double v)
{
  return DoublePair{ v, v };
}
#endif
#if defined(__AVX2__)
/// On four lanes: only the AVX2 kernel files (TetSpanCpu.h) are compiled where this is defined.
template <>
TETSPAN_STEP_INLINE __m256d Splat<__m256d>(double v)
{
  return _mm256_set1_pd(v);
}
#endif
#if defined(__AVX512F__)
/// On eight lanes: only the AVX-512 kernel file is compiled where this is defined.
template <>
TETSPAN_STEP_INLINE __m512d Splat<__m512d>(double v)
{
  return _mm512_set1_pd(v);
}
#endif

/// exp(-x) for |x| <= 0.1 (the Exact integrator's quadrature nodes): Taylor to x^8, relative
/// error below 0.1^9 / 9! = 3e-15. T is double or DoublePair (each lane gets the double's
/// result bit for bit: the same operations in the same order).
template <class T>
TETSPAN_STEP_INLINE T ExpNegSmall(T x)
{
  const T a1 = Splat<T>(1.0), a2 = Splat<T>(1.0 / 2), a3 = Splat<T>(-1.0 / 6),
          a4 = Splat<T>(1.0 / 24), a5 = Splat<T>(-1.0 / 120), a6 = Splat<T>(1.0 / 720),
          a7 = Splat<T>(-1.0 / 5040), a8 = Splat<T>(1.0 / 40320);
  const T x2 = x * x, x4 = x2 * x2;
  return ((a1 - x) + (a2 + a3 * x) * x2) + ((a4 + a5 * x) + (a6 + a7 * x) * x2 + a8 * x4) * x4;
}

/// From this optical depth on, 1 - exp(-x) rounds to 1 (exp(-40) = 4e-18 < 2^-54).
constexpr double ExpOpaqueLimit = 40.0;

/// ln 2 in two parts (the first with trailing zero bits, so k * ExpLn2Hi is exact for k < 2^11),
/// and 1 / ln 2: the range reduction x = k ln 2 + r.
constexpr double ExpLn2Hi = 6.93147180369123816490e-01;
constexpr double ExpLn2Lo = 1.90821492927058770002e-10;
constexpr double ExpInvLn2 = 1.44269504088896338700e+00;

/// Taylor coefficients of exp(-r), (-1)^k / k!, k = 0..13 (also Melting Cells' four-lane copy).
constexpr double ExpNegTerms[14] = { 1.0, -1.0, 1.0 / 2, -1.0 / 6, 1.0 / 24, -1.0 / 120,
  1.0 / 720, -1.0 / 5040, 1.0 / 40320, -1.0 / 362880, 1.0 / 3628800, -1.0 / 39916800,
  1.0 / 479001600, -1.0 / 6227020800.0 };

/// exp(-r) - 1 for |r| <= ln2 / 2 (up to rounding): r times the Taylor polynomial of
/// (exp(-r) - 1) / r to r^12, in Estrin form (the truncation is below 0.35^14 / 14! = 4e-18).
inline double ExpNegMinusOneReduced(double r)
{
  const double* a = ExpNegTerms;
  const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const double q0 = (a[1] + a[2] * r) + (a[3] + a[4] * r) * r2;
  const double q1 = (a[5] + a[6] * r) + (a[7] + a[8] * r) * r2;
  const double q2 = (a[9] + a[10] * r) + (a[11] + a[12] * r) * r2;
  return r * ((q0 + q1 * r4) + (q2 + a[13] * r4) * r8);
}

/// 1 - exp(-x) for ExpSeriesLimit < x < ExpOpaqueLimit: exp(-x) = 2^-k exp(-r) with
/// k = round(x / ln 2) (at most 58, so s = 2^-k is a normal number built from its exponent bits)
/// and r = x - k ln 2 in two steps (Cody and Waite); then 1 - exp(-x) = (1 - s) - s (exp(-r) - 1),
/// where 1 - s is exact and the rounding of the small second term hardly shows.
inline double OneMinusExpNegReduced(double x)
{
  const int k = static_cast<int>(x * ExpInvLn2 + 0.5);
  const double dk = static_cast<double>(k);
  const double r = (x - dk * ExpLn2Hi) - dk * ExpLn2Lo;
  const uint64_t bits = static_cast<uint64_t>(1023 - k) << 52;
  double scale;
  std::memcpy(&scale, &bits, sizeof(scale));
  return (1.0 - scale) - scale * ExpNegMinusOneReduced(r);
}

/// 1 - exp(-x) (the opacity of optical depth x).
inline double OneMinusExpNeg(double x)
{
  const double ax = std::fabs(x);
  if (ax <= ExpShortSeriesLimit)
  {
    return OneMinusExpNegShortSeries(x);
  }
  if (ax <= ExpSeriesLimit)
  {
    return OneMinusExpNegSeries(x);
  }
  if (x > 0.0 && x < ExpOpaqueLimit)
  {
    return OneMinusExpNegReduced(x);
  }
  return x >= ExpOpaqueLimit ? 1.0 : 1.0 - std::exp(-x); // NaN stays NaN
}

/// exp(-x) (the transmittance of optical depth x); no cancellation to avoid here, only the call.
inline double ExpNeg(double x)
{
  return std::fabs(x) <= 0.1 ? ExpNegSmall(x) : std::exp(-x);
}

} // namespace tetspan

#endif
