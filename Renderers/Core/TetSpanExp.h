// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanExp.h
 * @brief exp(-x) and 1 - exp(-x) for optical depths x (>= 0 up to rounding), inlined.
 *
 * Every ray-cell step evaluates one of them; glibc's expm1 alone was a third of a MidPoint
 * render. Per-cell optical depths are almost always small, so below 1/4 a Taylor polynomial
 * (evaluated in Estrin form for a short dependency chain) gives 1 - exp(-x) to a relative error
 * below 1e-16 without cancellation; above it the library's exp is used (at most 4 ulp lost to
 * the subtraction there). NaN stays NaN; +inf gives 1 and 0.
 */
#ifndef TetSpanExp_h
#define TetSpanExp_h

#include <cmath>

namespace tetspan
{

/// Below this optical depth the series is used.
constexpr double ExpSeriesLimit = 0.25;

/// 1 - exp(-x) for |x| <= ExpSeriesLimit: x * sum_{k=0}^{11} (-1)^k x^k / (k+1)! (the
/// truncation is below x^13 / 13! = 1e-17 x there).
inline double OneMinusExpNegSeries(double x)
{
  constexpr double a0 = 1.0, a1 = -1.0 / 2, a2 = 1.0 / 6, a3 = -1.0 / 24, a4 = 1.0 / 120,
                   a5 = -1.0 / 720, a6 = 1.0 / 5040, a7 = -1.0 / 40320, a8 = 1.0 / 362880,
                   a9 = -1.0 / 3628800, a10 = 1.0 / 39916800, a11 = -1.0 / 479001600;
  const double x2 = x * x, x4 = x2 * x2, x8 = x4 * x4;
  const double p0 = (a0 + a1 * x) + (a2 + a3 * x) * x2;
  const double p1 = (a4 + a5 * x) + (a6 + a7 * x) * x2;
  const double p2 = (a8 + a9 * x) + (a10 + a11 * x) * x2;
  return x * ((p0 + p1 * x4) + p2 * x8);
}

/// 1 - exp(-x) (the opacity of optical depth x).
inline double OneMinusExpNeg(double x)
{
  return std::fabs(x) <= ExpSeriesLimit ? OneMinusExpNegSeries(x) : 1.0 - std::exp(-x);
}

/// exp(-x) (the transmittance of optical depth x).
inline double ExpNeg(double x)
{
  return std::fabs(x) <= ExpSeriesLimit ? 1.0 - OneMinusExpNegSeries(x) : std::exp(-x);
}

} // namespace tetspan

#endif
