// SPDX-License-Identifier: BSD-3-Clause
// The integrators against independent references: the inlined exp / 1 - exp series against libm
// over the whole range of optical depths, the Gaussian integral J(A, B) against fine Simpson
// quadrature, a constant-colour piece against c (1 - e^-T), and a whole Exact segment that
// crosses transfer-function nodes and a jump against fine Equidistant sampling.
#include "TetSpanIntegrator.h"
#include "TetSpanTestChecks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

using namespace tetspan;

namespace
{
double RelativeError(double value, double reference)
{
  if (value == reference)
  {
    return 0.0;
  }
  return std::fabs(value - reference) / std::max(std::fabs(reference), 1e-300);
}

void TestExp()
{
  double worstOneMinus = 0.0, worstExp = 0.0;
  // Dense around the series limits, logarithmic down to denormals, up to full opacity.
  for (int k = 0; k <= 200000; ++k)
  {
    const double x =
      k < 100000 ? 0.6 * k / 100000.0 : std::pow(10.0, -300.0 + (k - 100000) * 3.02e-3);
    worstOneMinus = std::max(worstOneMinus, RelativeError(OneMinusExpNeg(x), -std::expm1(-x)));
    worstExp = std::max(worstExp, RelativeError(ExpNeg(x), std::exp(-x)));
  }
  // The reduced range of opaque steps, densely, against the library (and through the limit).
  double worstReduced = 0.0;
  for (int k = 0; k <= 400000; ++k)
  {
    const double x = ExpSeriesLimit + (ExpOpaqueLimit + 1.0 - ExpSeriesLimit) * k / 400000.0;
    worstReduced = std::max(worstReduced, RelativeError(OneMinusExpNeg(x), -std::expm1(-x)));
  }
  std::printf("1 - exp(-x): max relative error %.3g (%.3g from 1/4 to 41); exp(-x): %.3g\n",
    worstOneMinus, worstReduced, worstExp);
  TETSPAN_CHECK(worstOneMinus <= 1e-15);
  TETSPAN_CHECK(worstReduced <= 1e-15);
  TETSPAN_CHECK(OneMinusExpNeg(ExpOpaqueLimit) == 1.0 && OneMinusExpNeg(1e300) == 1.0);
  TETSPAN_CHECK(RelativeError(OneMinusExpNeg(-0.5), -std::expm1(0.5)) <= 1e-15);
  TETSPAN_CHECK(worstExp <= 5e-15);
  // Small negative arguments (rounding in the quadrature) take the series as well.
  TETSPAN_CHECK(RelativeError(ExpNeg(-1e-3), std::exp(1e-3)) <= 5e-15);
  TETSPAN_CHECK(OneMinusExpNeg(0.0) == 0.0);
  TETSPAN_CHECK(ExpNeg(0.0) == 1.0);
  TETSPAN_CHECK(OneMinusExpNeg(HUGE_VAL) == 1.0);
  TETSPAN_CHECK(ExpNeg(HUGE_VAL) == 0.0);
  TETSPAN_CHECK(std::isnan(OneMinusExpNeg(std::numeric_limits<double>::quiet_NaN())));
  TETSPAN_CHECK(std::isnan(ExpNeg(std::numeric_limits<double>::quiet_NaN())));
}

/// J(A, B) = int_0^1 exp(-(A u + B u^2)) du by composite Simpson on 20000 intervals.
double SimpsonJ(double a, double b)
{
  const int n = 20000;
  long double sum = 0.0L; // the reference's own rounding stays far below the tolerance
  for (int k = 0; k <= n; ++k)
  {
    const double u = static_cast<double>(k) / n;
    const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    sum += w * std::exp(-(a * u + b * u * u));
  }
  return static_cast<double>(sum / (3.0L * n));
}

void TestGaussianIntegral()
{
  const double as[] = { 0.0, 1e-9, 1e-4, 0.01, 0.05, 0.3, 1.0, 3.0, 12.0, 80.0 };
  double worst = 0.0;
  for (double a : as)
  {
    // B from -A/2 (tau falls to zero at the end) to large growth.
    const double bs[] = { -0.5 * a, -0.25 * a, 0.0, 1e-7, 0.02, 0.05, 0.5, 2.0, 20.0 };
    for (double b : bs)
    {
      const double e = std::fabs(SegmentIntegrator::GaussianIntegral(a, b) - SimpsonJ(a, b));
      if (e > 1e-11)
      {
        std::fprintf(stderr, "J(%g, %g): error %.3g\n", a, b, e);
      }
      worst = std::max(worst, e);
    }
  }
  // The thin-piece series: a dense sweep of its whole domain max(A, A + 2B) <= 0.1, edges
  // included (tau falling to zero, constant tau, tau rising from zero).
  double worstThin = 0.0;
  for (int i = 0; i <= 20; ++i)
  {
    const double a = 0.1 * i / 20;
    for (int k = 0; k <= 20; ++k)
    {
      const double b = -0.5 * a + (0.05 - (-0.5 * a)) * k / 20; // up to A + 2B = 0.1 + A
      if (std::max(a, a + 2.0 * b) > 0.1)
      {
        continue;
      }
      worstThin = std::max(
        worstThin, std::fabs(SegmentIntegrator::GaussianIntegral(a, b) - SimpsonJ(a, b)));
    }
  }
  std::printf("J(A, B), thin pieces: max abs error %.3g against Simpson\n", worstThin);
  TETSPAN_CHECK(worstThin <= 1e-12);
  std::printf("J(A, B): max abs error %.3g against Simpson\n", worst);
  TETSPAN_CHECK(worst <= 1e-11);
}

void TestConstantColourPiece()
{
  const double c[3] = { 0.2, 0.5, 0.9 };
  const double taus[][2] = { { 0.0, 0.0 }, { 0.5, 0.5 }, { 0.01, 2.0 }, { 3.0, 0.0 }, { 40, 90 } };
  for (const auto& t : taus)
  {
    double color[3], transmittance;
    SegmentIntegrator::IntegrateLinearPiece(c, c, t[0], t[1], 0.7, color, transmittance);
    const double expected = std::exp(-0.5 * (t[0] + t[1]) * 0.7);
    TETSPAN_CHECK_NEAR(transmittance, expected, 1e-15);
    for (int i = 0; i < 3; ++i)
    {
      TETSPAN_CHECK_NEAR(color[i], c[i] * (1.0 - expected), 1e-14);
    }
  }
}

void TestIntervalLookup()
{
  // Dense functions (the bucketed look-up) with nodes on bucket boundaries, s0 + b / scale: just
  // below such a node, (s - s0) * scale can round up into the node's bucket. Every query must land
  // in the interval with S_i <= s < S_i+1.
  int wrong = 0, queries = 0;
  for (int trial = 0; trial < 200; ++trial)
  {
    const int n = 16 + trial % 40;
    const double s0 = 0.013 * trial, range = 0.5 + 0.047 * trial;
    const double scale = static_cast<double>(2 * n) / range; // as Finalize buckets them
    TransferFunction tf;
    tf.AddNode(s0, 0.0, 0.0, 0.0, 1.0);
    tf.AddNode(s0 + range, 1.0, 1.0, 1.0, 2.0);
    for (int k = 1; k < n - 1; ++k)
    {
      const int b = 1 + (k * 7 + trial) % (2 * n - 2);
      tf.AddNode(s0 + static_cast<double>(b) / scale, 0.5, 0.5, 0.5, 1.5);
    }
    tf.Finalize();
    const auto& nodes = tf.GetNodes();
    for (size_t k = 0; k + 1 < nodes.size(); ++k)
    {
      const double lo = nodes[k].S, hi = nodes[k + 1].S;
      if (!(lo < hi))
      {
        continue; // a jump (two nodes at one scalar): the interval is empty
      }
      for (double q : { lo, 0.5 * (lo + hi), std::nextafter(hi, lo) })
      {
        ++queries;
        wrong += tf.FindInterval(q) != static_cast<int>(k);
      }
    }
  }
  std::printf("interval look-up: %d of %d queries wrong\n", wrong, queries);
  TETSPAN_CHECK(wrong == 0);
}

/// The ramp of TestThinSegmentsInline and TestThickSegmentsSplit: one interval.
TransferFunction OneIntervalRamp()
{
  TransferFunction tf;
  tf.AddNode(0.0, 0.1, 0.9, 0.3, 0.0);
  tf.AddNode(1.0, 0.8, 0.2, 0.6, 1.0);
  tf.Finalize();
  return tf;
}

/// Integrate's result for a segment inside one interval, composited behind transmittance 0.75,
/// against IntegrateLinearPiece composited by hand: the max abs difference over RGBT.
double AgainstLinearPiece(const TransferFunction& tf, double s0, double s1, double length)
{
  const SegmentIntegrator exact(tf, SamplingMode::Exact, 0.0);
  RayAccumulator fast;
  fast.T = 0.75;
  exact.Integrate(s0, s1, 0.25, 0.25 + length, fast);
  double v0[4], v1[4], c[3], transmittance;
  tf.Evaluate(s0, v0);
  tf.Evaluate(s1, v1);
  SegmentIntegrator::IntegrateLinearPiece(v0, v1, v0[3], v1[3], length, c, transmittance);
  return std::max({ std::fabs(fast.R - 0.75 * c[0]), std::fabs(fast.G - 0.75 * c[1]),
    std::fabs(fast.B - 0.75 * c[2]), std::fabs(fast.T - 0.75 * transmittance) });
}

void TestThinSegmentsInline()
{
  // Segments thin enough for Integrate's inline path.
  const TransferFunction tf = OneIntervalRamp();
  double worst = 0.0;
  for (int k = 0; k < 200; ++k)
  {
    worst =
      std::max(worst, AgainstLinearPiece(tf, 0.005 * k, 1.0 - 0.004 * k, 0.0005 * (k % 21)));
  }
  std::printf("thin segments: inline path against IntegrateLinearPiece %.3g\n", worst);
  TETSPAN_CHECK(worst <= 1e-15);
}

void TestThickSegmentsSplit()
{
  // Segments whose optical depth grows by up to 0.94: thin ones (ThinPiece), ones split into up
  // to MaxThinSplits thin pieces, and thicker ones (quadrature). IntegrateLinearPiece's rule is
  // within 1e-11 (TestGaussianIntegral).
  const TransferFunction tf = OneIntervalRamp();
  double worst = 0.0;
  int kinds[3] = { 0, 0, 0 };
  for (int k = 0; k < 400; ++k)
  {
    const double s0 = 0.0025 * k, s1 = 1.0 - 0.002 * k, length = 0.11 + 0.0025 * (k % 331);
    const double slope = std::max(tf.EvaluateTau(s0), tf.EvaluateTau(s1)) * length;
    ++kinds[slope <= ThinPieceSlope ? 0 : slope <= ThinPieceSlope * MaxThinSplits ? 1 : 2];
    worst = std::max(worst, AgainstLinearPiece(tf, s0, s1, length));
  }
  std::printf("thick segments (%d thin, %d split, %d by quadrature): against "
              "IntegrateLinearPiece %.3g\n",
    kinds[0], kinds[1], kinds[2], worst);
  TETSPAN_CHECK(kinds[0] > 0 && kinds[1] > 100 && kinds[2] > 0);
  TETSPAN_CHECK(worst <= 1e-11);
}

void TestExactAgainstFineSampling()
{
  // Nodes inside the segment's range, a jump at s = 0.6, and a clamped end.
  TransferFunction tf;
  tf.AddNode(0.0, 0.0, 0.0, 1.0, 0.0);
  tf.AddNode(0.3, 0.2, 0.9, 0.1, 2.5);
  tf.AddNode(0.6, 1.0, 1.0, 1.0, 0.4);
  tf.AddNode(0.6, 1.0, 0.1, 0.0, 3.0);
  tf.AddNode(0.9, 0.5, 0.0, 0.0, 1.0);
  tf.Finalize();
  const SegmentIntegrator exact(tf, SamplingMode::Exact, 0.0);
  const SegmentIntegrator fine(tf, SamplingMode::Equidistant, 2e-6);
  const double segments[][4] = { { -0.1, 1.2, 0.0, 1.3 }, { 0.95, 0.05, 2.0, 2.8 },
    { 0.4, 0.45, 0.0, 0.25 }, { 0.6, 0.6, 0.0, 0.5 } };
  for (const auto& sg : segments)
  {
    RayAccumulator a, b;
    exact.Integrate(sg[0], sg[1], sg[2], sg[3], a);
    fine.Integrate(sg[0], sg[1], sg[2], sg[3], b);
    const double e = std::max({ std::fabs(a.R - b.R), std::fabs(a.G - b.G), std::fabs(a.B - b.B),
      std::fabs(a.T - b.T) });
    std::printf("segment s %g -> %g: |Exact - fine Equidistant| = %.3g\n", sg[0], sg[1], e);
    // Midpoint-rule sampling converges as dt^2, but a node between samples costs O(dt).
    TETSPAN_CHECK(e <= 2e-5);
  }
}
}

int main()
{
  TestExp();
  TestGaussianIntegral();
  TestThinSegmentsInline();
  TestThickSegmentsSplit();
  TestIntervalLookup();
  TestConstantColourPiece();
  TestExactAgainstFineSampling();
  return tetspan_test::TestResult("TestCoreIntegrator");
}
