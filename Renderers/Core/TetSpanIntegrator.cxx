// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanIntegrator.h"

#include <algorithm>
#include <cmath>

namespace tetspan
{

namespace
{
// 5-point Gauss-Legendre on [0, 1].
constexpr double GLNodes[5] = { 0.04691007703066800, 0.23076534494715845, 0.5,
  0.76923465505284155, 0.95308992296933200 };
constexpr double GLWeights[5] = { 0.11846344252809454, 0.23931433524968324, 0.28444444444444444,
  0.23931433524968324, 0.11846344252809454 };
constexpr double MaxOpticalDepth = 60.0;
constexpr double MaxPieceGrowth = 0.5;

inline void Composite(RayAccumulator& acc, const double c[3], double transmittance)
{
  acc.R += acc.T * c[0];
  acc.G += acc.T * c[1];
  acc.B += acc.T * c[2];
  acc.T *= transmittance;
}
}

SegmentIntegrator::SegmentIntegrator(
  const TransferFunction& tf, SamplingMode mode, double sampleDistance)
  : TF(tf)
  , Mode(mode)
  , SampleDistance(sampleDistance > 0.0 ? sampleDistance : 1.0)
{
}

double SegmentIntegrator::GaussianIntegral(double a, double b)
{
  a = std::max(a, 0.0);
  // The slope of the optical depth is at most max(tau0, tau1) * l = max(a, a + 2b).
  const double slope = std::max(a, a + 2.0 * b);
  if (slope <= ThinPieceSlope)
  {
    double j, transmittance;
    ThinPiece(a, b, j, transmittance);
    return j;
  }
  const double total = a + b; // optical depth at u = 1
  if (std::fabs(b) <= 1e-12 * a)
  {
    return OneMinusExpNeg(a) / a;
  }
  // Integrate only where the optical depth is below MaxOpticalDepth.
  double uEnd = 1.0;
  if (total > MaxOpticalDepth)
  {
    // Solve b u^2 + a u = MaxOpticalDepth for the smallest positive root (stable form).
    const double disc = a * a + 4.0 * b * MaxOpticalDepth;
    const double root = 2.0 * MaxOpticalDepth / (a + std::sqrt(std::max(disc, 0.0)));
    uEnd = std::min(1.0, std::max(root, 0.0));
  }
  const double growth = slope * uEnd;
  // 5-point Gauss-Legendre (exact to degree 9) on pieces over which the optical depth grows by
  // at most MaxPieceGrowth keeps the error near 1e-12.
  const int pieces =
    std::max(1, std::min(4096, static_cast<int>(std::ceil(growth / MaxPieceGrowth))));
  const double h = uEnd / pieces;
  double sum = 0.0;
  for (int p = 0; p < pieces; ++p)
  {
    const double u0 = p * h;
    double part = 0.0;
    for (int k = 0; k < 5; ++k)
    {
      const double u = u0 + GLNodes[k] * h;
      part += GLWeights[k] * ExpNeg(a * u + b * u * u);
    }
    sum += part * h;
  }
  return sum;
}

void SegmentIntegrator::IntegrateLinearPiece(const double c0[3], const double c1[3], double tau0,
  double tau1, double length, double color[3], double& transmittance)
{
  tau0 = std::max(tau0, 0.0);
  tau1 = std::max(tau1, 0.0);
  const double a = tau0 * length;
  const double b = 0.5 * (tau1 - tau0) * length;
  const double depth = a + b;
  if (depth <= 0.0)
  {
    color[0] = color[1] = color[2] = 0.0;
    transmittance = 1.0;
    return;
  }
  transmittance = ExpNeg(depth);
  const double j = GaussianIntegral(a, b);
  for (int i = 0; i < 3; ++i)
  {
    // c0 - c1 e^-T + (c1 - c0) J, written so that equal colours give c (1 - e^-T) exactly.
    color[i] = c0[i] * (1.0 - j) + c1[i] * (j - transmittance);
  }
}

void SegmentIntegrator::IntegrateThinSplit(const TransferFunction::Node& n,
  const TransferFunction::Slope& d, double ds0, double ds, double tau0, double tau1,
  double length, RayAccumulator& acc) const
{
  // Each sub-piece is linear in tau and colour between exact points of the piece, and its optical
  // depth grows by at most the piece's slope / pieces <= ThinPieceSlope.
  const double slope = std::max(tau0, tau1) * length;
  const int pieces = std::max(1, static_cast<int>(std::ceil(slope / ThinPieceSlope)));
  const double l = length / pieces;
  double tauA = tau0, dsA = ds0;
  for (int k = 1; k <= pieces; ++k)
  {
    const double u = static_cast<double>(k) / pieces;
    const double tauB = k == pieces ? tau1 : tau0 + (tau1 - tau0) * u;
    const double dsB = k == pieces ? ds0 + ds : ds0 + ds * u;
    CompositeThinPiece(n, d, dsA, dsB - dsA, tauA * l, 0.5 * (tauB - tauA) * l, acc);
    tauA = tauB;
    dsA = dsB;
  }
}

int SegmentIntegrator::IntegrateExact(
  double s0, double s1, double length, RayAccumulator& acc) const
{
  const auto& nodes = this->TF.GetNodes();
  const double sLo = std::min(s0, s1);
  const double sHi = std::max(s0, s1);
  const int n = static_cast<int>(nodes.size());
  const int below = this->TF.FindInterval(sLo);
  // Node scalars strictly inside (sLo, sHi) split the segment.
  const int first = below + 1;
  int last = first;
  while (last < n && nodes[last].S < sHi)
  {
    ++last;
  }
  const double ds = s1 - s0;
  int pieces = 0;
  auto integratePiece = [&](int interval, double sa, double sb, double pieceLength) {
    double v0[4], v1[4];
    this->TF.EvaluateInInterval(interval, sa, v0);
    this->TF.EvaluateInInterval(interval, sb, v1);
    double c[3], trans;
    IntegrateLinearPiece(v0, v1, v0[3], v1[3], pieceLength, c, trans);
    Composite(acc, c, trans);
    ++pieces;
  };
  if (ds == 0.0 || last == first)
  {
    // The usual case: no node inside, the whole segment lies in sLo's interval.
    integratePiece(below, s0, s1, length);
    return pieces;
  }
  auto piece = [&](double u0, double u1) {
    if (u1 <= u0)
    {
      return;
    }
    const double sa = s0 + ds * u0, sb = s0 + ds * u1;
    // The piece lies inside one transfer-function interval: find it from the midpoint and
    // evaluate both ends on that linear piece, so a jump is never smeared.
    integratePiece(this->TF.FindInterval(0.5 * (sa + sb)), sa, sb, length * (u1 - u0));
  };
  // Walk the breakpoints in ray order.
  double uPrev = 0.0;
  if (ds > 0.0)
  {
    for (int k = first; k < last; ++k)
    {
      const double u = (nodes[k].S - s0) / ds;
      piece(uPrev, u);
      uPrev = u;
    }
  }
  else
  {
    for (int k = last - 1; k >= first; --k)
    {
      const double u = (nodes[k].S - s0) / ds;
      piece(uPrev, u);
      uPrev = u;
    }
  }
  piece(uPrev, 1.0);
  return pieces;
}

int SegmentIntegrator::IntegrateEquidistant(
  double s0, double s1, double t0, double t1, RayAccumulator& acc) const
{
  const double length = t1 - t0;
  const double dt = this->SampleDistance;
  // Samples at (k + 1/2) dt in [t0, t1), each standing for a slab of length dt.
  const double k = std::ceil(t0 / dt - 0.5);
  // More than 2^24 samples in one cell, or sample positions beyond double's integers (where
  // t + dt rounds to t): the samples would take minutes or never end, and the integral they
  // converge to is the exact one.
  if (!(length < 16777216.0 * dt) || !(std::fabs(k) < 4503599627370496.0))
  {
    return this->IntegrateExact(s0, s1, length, acc);
  }
  int count = 0;
  for (double t = (k + 0.5) * dt; t < t1; t += dt)
  {
    const double s = s0 + (s1 - s0) * ((t - t0) / length);
    double v[4];
    this->TF.Evaluate(s, v);
    ++count;
    if (v[3] > 0.0)
    {
      const double alpha = OneMinusExpNeg(v[3] * dt);
      const double c[3] = { v[0] * alpha, v[1] * alpha, v[2] * alpha };
      Composite(acc, c, 1.0 - alpha);
    }
  }
  return count;
}

} // namespace tetspan
