// SPDX-License-Identifier: BSD-3-Clause
// The integrators against independent references: the inlined exp / 1 - exp series against libm
// over the whole range of optical depths, the Gaussian integral J(A, B) against fine Simpson
// quadrature, a constant-colour piece against c (1 - e^-T), whole Exact segments that cross
// transfer-function nodes and a jump against fine Equidistant sampling, and segments that cross
// many nodes (both directions, jumps, thick pieces, outside the node range, and those integrated
// by parts over a linear opacity ramp) against fine quadrature of the emission-absorption
// integral in long double; runs of segments integrated as a batch (IntegrateSegments) against
// the same segments one by one.
#include "TetSpanIntegrator.h"
#include "TetSpanTestChecks.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <vector>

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

/// A node as a test hands it to TransferFunction::AddNode, in ascending order (a jump: the lower
/// side's node, then the upper side's at the same scalar).
struct TestNode
{
  double S, R, G, B, Tau;
};

TransferFunction MakeFunction(const std::vector<TestNode>& nodes, bool clamping)
{
  TransferFunction tf;
  for (const TestNode& n : nodes)
  {
    tf.AddNode(n.S, n.R, n.G, n.B, n.Tau);
  }
  tf.SetClamping(clamping);
  tf.Finalize();
  return tf;
}

/// n-point Gauss-Legendre on [0, 1] in long double: the roots of P_n by Newton's method from
/// Chebyshev guesses, weights 1 / ((1 - x^2) P_n'(x)^2) (halved for the unit interval).
struct GaussRule
{
  std::vector<long double> X, W;
  explicit GaussRule(int n)
  {
    const long double pi = 3.141592653589793238462643383279502884L;
    for (int i = 0; i < n; ++i)
    {
      long double x = std::cos(pi * (i + 0.75L) / (n + 0.5L)), dp = 1.0L;
      for (int it = 0; it < 100; ++it)
      {
        long double p0 = 1.0L, p1 = x; // P_0, P_1; the recurrence up to P_n
        for (int k = 2; k <= n; ++k)
        {
          const long double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (x * p1 - p0) / (x * x - 1.0L);
        const long double dx = p1 / dp;
        x -= dx;
        if (std::fabs(dx) < 1e-19L)
        {
          break;
        }
      }
      this->X.push_back(0.5L * (1.0L - x));
      this->W.push_back(1.0L / ((1.0L - x * x) * dp * dp));
    }
  }
};

/// The kinds of piece the integrator chooses between (ThinPieceSlope, MaxThinSplits), told by the
/// reference from its own piece: thin, split into thin ones, thick with constant tau, thick.
enum PieceKind
{
  Thin,
  Split,
  ThickConstant,
  ThickLinear
};

/**
 * The reference: the segment (s0 -> s1 over `length`) composited onto acc, computed on its own
 * in long double. It splits the segment at the distinct node scalars strictly inside it, takes
 * each piece's channels linear between the nodes of its interval (outside the node range the
 * values tf gives there, constant on each side), integrates c tau exp(-D) over the piece by
 * quadrature with the optical depth D in closed form (not by parts through J as the integrator
 * does), and composites the pieces in ray order. Returns the number of pieces; kinds[] counts
 * them by PieceKind.
 */
int ReferenceSegment(const std::vector<TestNode>& nodes, const TransferFunction& tf, double s0,
  double s1, double length, long double acc[4], int kinds[4])
{
  static const GaussRule rule(10);
  const double lo = std::min(s0, s1), hi = std::max(s0, s1);
  std::vector<double> cuts;
  for (const TestNode& n : nodes)
  {
    if (n.S > lo && n.S < hi && (cuts.empty() || cuts.back() != n.S))
    {
      cuts.push_back(n.S);
    }
  }
  if (s0 > s1)
  {
    std::reverse(cuts.begin(), cuts.end());
  }
  cuts.insert(cuts.begin(), s0);
  cuts.push_back(s1);
  const long double ds = static_cast<long double>(s1) - s0;
  for (size_t p = 0; p + 1 < cuts.size(); ++p)
  {
    const long double sa = cuts[p], sb = cuts[p + 1];
    const long double lp = ds == 0.0L ? length : length * ((sb - sa) / ds);
    // The piece's interval from its midpoint: no node lies strictly inside the piece.
    const long double sm = 0.5L * (sa + sb);
    std::array<long double, 4> va, vb; // r, g, b, tau at sa and at sb
    if (sm < nodes.front().S || sm >= nodes.back().S)
    {
      double v[4];
      tf.Evaluate(static_cast<double>(sm), v);
      va = vb = { v[0], v[1], v[2], v[3] };
    }
    else
    {
      size_t i = 0;
      while (nodes[i + 1].S <= sm)
      {
        ++i;
      }
      const TestNode& a = nodes[i];
      const TestNode& b = nodes[i + 1];
      auto lerp = [&](long double s) -> std::array<long double, 4> {
        const long double w = (s - a.S) / (static_cast<long double>(b.S) - a.S);
        return { a.R + w * (static_cast<long double>(b.R) - a.R),
          a.G + w * (static_cast<long double>(b.G) - a.G),
          a.B + w * (static_cast<long double>(b.B) - a.B),
          a.Tau + w * (static_cast<long double>(b.Tau) - a.Tau) };
      };
      va = lerp(sa);
      vb = lerp(sb);
    }
    const long double slope = std::max(va[3], vb[3]) * lp;
    const bool constant = va[3] == vb[3];
    ++kinds[slope <= ThinPieceSlope ? Thin
        : slope <= ThinPieceSlope * MaxThinSplits ? Split
        : constant ? ThickConstant
                   : ThickLinear];
    // Along the piece, x in [0, lp]: channels linear, D(x) = tau_a x + (tau_b - tau_a) x^2 / 2lp.
    auto depth = [&](long double x) { return va[3] * x + (vb[3] - va[3]) * x * x / (2.0L * lp); };
    // 10-point Gauss-Legendre on sub-pieces over which the optical depth grows by at most 1/4:
    // its error there is below 1e-30, far under long double's rounding.
    const int parts = std::max(1, static_cast<int>(std::ceil(slope / 0.25L)));
    long double c[3] = { 0.0L, 0.0L, 0.0L };
    for (int q = 0; q < parts; ++q)
    {
      const long double x0 = lp * q / parts, h = lp / parts;
      for (size_t g = 0; g < rule.X.size(); ++g)
      {
        const long double x = x0 + h * rule.X[g], u = x / lp;
        const long double w =
          h * rule.W[g] * (va[3] + u * (vb[3] - va[3])) * std::exp(-depth(x));
        for (int k = 0; k < 3; ++k)
        {
          c[k] += w * (va[k] + u * (vb[k] - va[k]));
        }
      }
    }
    acc[0] += acc[3] * c[0];
    acc[1] += acc[3] * c[1];
    acc[2] += acc[3] * c[2];
    acc[3] *= std::exp(-depth(lp));
  }
  return static_cast<int>(cuts.size()) - 1;
}

/// A dense, ParaView-like function on [0, 1]: 48 unevenly spaced nodes with smooth colours,
/// attenuation up to tauScale that falls to zero on stretches, and two jumps.
std::vector<TestNode> DenseNodes(double tauScale)
{
  std::vector<TestNode> nodes;
  double s = 0.0;
  for (int k = 0; k < 48; ++k)
  {
    const double tau = tauScale * std::max(0.0, std::sin(0.37 * k + 0.2));
    nodes.push_back({ s, 0.5 + 0.5 * std::sin(0.3 * k), 0.5 + 0.5 * std::cos(0.21 * k),
      0.5 + 0.45 * std::sin(0.13 * k + 1.0), tau });
    if (k == 12 || k == 30)
    {
      // A jump: the upper side's node at the same scalar.
      nodes.push_back({ s, 0.9, 0.05, 0.4, tauScale * (k == 12 ? 0.9 : 0.1) });
    }
    s += (1.0 + 0.6 * std::sin(1.7 * k)) / 47.0;
  }
  return nodes;
}

/// A deterministic stream in [0, 1).
struct Lcg
{
  uint64_t State = 0x9E3779B97F4A7C15ull;
  double Next()
  {
    this->State = this->State * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(this->State >> 11) * (1.0 / 9007199254740992.0);
  }
};

/// Integrate on segments against ReferenceSegment, behind a partly filled accumulator: the max
/// abs error over RGBT; piece counts must match the reference's.
double AgainstReference(const std::vector<TestNode>& nodes, bool clamping,
  const std::vector<std::array<double, 3>>& segments, int kinds[4], int& wrongCounts)
{
  const TransferFunction tf = MakeFunction(nodes, clamping);
  const SegmentIntegrator exact(tf, SamplingMode::Exact, 0.0);
  double worst = 0.0;
  for (const auto& sg : segments)
  {
    RayAccumulator acc;
    acc.R = 0.1;
    acc.G = 0.05;
    acc.B = 0.2;
    acc.T = 0.7;
    long double ref[4] = { acc.R, acc.G, acc.B, acc.T };
    const int pieces = exact.Integrate(sg[0], sg[1], 0.5, 0.5 + sg[2], acc);
    const int refPieces = ReferenceSegment(nodes, tf, sg[0], sg[1], sg[2], ref, kinds);
    wrongCounts += pieces != refPieces;
    const double e = std::max({ std::fabs(acc.R - static_cast<double>(ref[0])),
      std::fabs(acc.G - static_cast<double>(ref[1])),
      std::fabs(acc.B - static_cast<double>(ref[2])),
      std::fabs(acc.T - static_cast<double>(ref[3])) });
    if (!(e <= 1e-11))
    {
      std::fprintf(stderr, "segment s %.17g -> %.17g, length %.17g: error %.3g\n", sg[0], sg[1],
        sg[2], e);
    }
    worst = std::max(worst, std::isnan(e) ? HUGE_VAL : e);
  }
  return worst;
}

/// Segments for the dense function: random ones (both directions, into and out of the node
/// range, lengths from thin to thick), ones that start or end on a node or on either side of a
/// jump, constant scalars, and ones wholly outside the range.
std::vector<std::array<double, 3>> DenseSegments(const std::vector<TestNode>& nodes)
{
  std::vector<std::array<double, 3>> segments;
  Lcg rng;
  for (int k = 0; k < 600; ++k)
  {
    const double s0 = -0.15 + 1.3 * rng.Next();
    const double s1 = k % 5 == 0 ? s0 + 0.02 * (rng.Next() - 0.5) : -0.15 + 1.3 * rng.Next();
    segments.push_back({ s0, s1, std::pow(10.0, -3.0 + 3.5 * rng.Next()) });
  }
  const double jumpA = nodes[13].S, jumpB = nodes[32].S; // each the scalar of a jump
  const double node = nodes[20].S, first = nodes.front().S, last = nodes.back().S;
  for (double length : { 0.004, 0.05, 0.6 })
  {
    const std::array<double, 2> ends[] = { { jumpA, jumpB }, { jumpB, jumpA }, { jumpA, 0.1 },
      { jumpA, 0.9 }, { 0.1, jumpA }, { 0.9, jumpA }, { node, jumpB }, { jumpB, node },
      { first, last }, { last, first }, { -0.3, -0.1 }, { 1.2, 1.4 }, { 1.4, -0.3 }, { -0.2, 0.5 },
      { 0.5, 1.3 }, { -0.1, -0.1 }, { 1.1, 1.1 }, { node, node }, { jumpA, jumpA },
      { first, first }, { 0.2, 0.2 + 1e-9 } };
    for (const auto& e : ends)
    {
      segments.push_back({ e[0], e[1], length });
    }
  }
  return segments;
}

void TestMultiPieceSegments()
{
  // The reference's rule first: exact for degree 19, and e^-3x on [0, 1] to long double rounding.
  const GaussRule rule(10);
  long double poly = 0.0L, decay = 0.0L;
  for (size_t g = 0; g < rule.X.size(); ++g)
  {
    poly += rule.W[g] * std::pow(rule.X[g], 19);
    decay += rule.W[g] * std::exp(-3.0L * rule.X[g]);
  }
  TETSPAN_CHECK(std::fabs(poly - 1.0L / 20) <= 1e-18L);
  TETSPAN_CHECK(std::fabs(decay - (1.0L - std::exp(-3.0L)) / 3.0L) <= 1e-18L);
  int kinds[4] = { 0, 0, 0, 0 }, wrongCounts = 0;
  double worst = 0.0;
  for (double tauScale : { 3.0, 40.0 })
  {
    const std::vector<TestNode> nodes = DenseNodes(tauScale);
    const auto segments = DenseSegments(nodes);
    for (bool clamping : { true, false })
    {
      worst = std::max(worst, AgainstReference(nodes, clamping, segments, kinds, wrongCounts));
    }
  }
  // Few nodes and strong attenuation: thick pieces of constant tau (closed form) and of linear
  // tau (quadrature) inside multi-piece segments, next to a jump.
  const std::vector<TestNode> thick = { { 0.0, 0.2, 0.4, 0.9, 60.0 }, { 0.4, 0.9, 0.3, 0.1, 60.0 },
    { 0.4, 0.1, 0.8, 0.3, 4.0 }, { 0.7, 0.6, 0.6, 0.6, 150.0 }, { 1.0, 1.0, 0.2, 0.0, 0.0 } };
  std::vector<std::array<double, 3>> segments;
  Lcg rng;
  for (int k = 0; k < 400; ++k)
  {
    const double s0 = -0.1 + 1.2 * rng.Next(), s1 = -0.1 + 1.2 * rng.Next();
    segments.push_back({ s0, s1, 0.002 + 0.8 * rng.Next() });
  }
  for (bool clamping : { true, false })
  {
    worst = std::max(worst, AgainstReference(thick, clamping, segments, kinds, wrongCounts));
  }
  std::printf("multi-piece segments (%d thin, %d split, %d thick constant-tau, %d thick pieces): "
              "max abs error %.3g against long double quadrature; %d piece counts wrong\n",
    kinds[Thin], kinds[Split], kinds[ThickConstant], kinds[ThickLinear], worst, wrongCounts);
  TETSPAN_CHECK(kinds[Thin] > 1000 && kinds[Split] > 100 && kinds[ThickConstant] > 50 &&
    kinds[ThickLinear] > 100);
  TETSPAN_CHECK(worst <= 1e-11);
  TETSPAN_CHECK(wrongCounts == 0);
}

void TestPiecesAsSegments()
{
  // A segment that crosses nodes against the same segment cut at those nodes and integrated
  // piece by piece (each inside one interval, so Integrate's inline path), with the pieces'
  // distances computed as the walk computes them: the same decision and the same operations on
  // the same numbers, so equal (up to 1e-15 should a compiler contract multiply-adds
  // differently in the two copies). Long segments (many nodes, an odd or even number of thin
  // pieces for the lane pairs) and short ones (one node, the inline two-piece path), thin and
  // thick.
  const std::vector<TestNode> nodes = DenseNodes(20.0);
  const TransferFunction tf = MakeFunction(nodes, true);
  const SegmentIntegrator exact(tf, SamplingMode::Exact, 0.0);
  Lcg rng;
  double worst = 0.0;
  int piecesSeen[4] = { 0, 0, 0, 0 }; // segments of 1, 2, 3, 4+ pieces
  for (int k = 0; k < 1200; ++k)
  {
    const double s0 = -0.1 + 1.2 * rng.Next();
    const double s1 = k < 600 ? -0.1 + 1.2 * rng.Next() : s0 + 0.05 * (rng.Next() - 0.5);
    const double length = std::pow(10.0, (k < 600 ? -3.0 : -4.0) + 3.0 * rng.Next());
    RayAccumulator whole, cut;
    const int pieces = exact.Integrate(s0, s1, 0.0, length, whole);
    ++piecesSeen[std::min(std::max(pieces, 1), 4) - 1];
    std::vector<double> cuts = { s0 };
    for (const TestNode& n : nodes)
    {
      if (n.S > std::min(s0, s1) && n.S < std::max(s0, s1) && cuts.back() != n.S)
      {
        cuts.push_back(n.S);
      }
    }
    if (s0 > s1)
    {
      std::reverse(cuts.begin() + 1, cuts.end());
    }
    cuts.push_back(s1);
    double t = 0.0;
    for (size_t p = 0; p + 1 < cuts.size(); ++p)
    {
      const double tb = p + 2 == cuts.size() ? length : length * ((cuts[p + 1] - s0) / (s1 - s0));
      exact.Integrate(cuts[p], cuts[p + 1], t, tb, cut);
      t = tb;
    }
    worst = std::max({ worst, std::fabs(whole.R - cut.R), std::fabs(whole.G - cut.G),
      std::fabs(whole.B - cut.B), std::fabs(whole.T - cut.T) });
  }
  std::printf("multi-piece segments against their pieces integrated one by one: %.3g (segments "
              "of 1, 2, 3, 4+ pieces: %d %d %d %d)\n",
    worst, piecesSeen[0], piecesSeen[1], piecesSeen[2], piecesSeen[3]);
  TETSPAN_CHECK(worst <= 1e-15);
  TETSPAN_CHECK(piecesSeen[1] > 100 && piecesSeen[2] > 20 && piecesSeen[3] > 300);
}

/// A ParaView-like scene's function: 64 unevenly spaced colour nodes on [0, 1] (smooth colours
/// with kinks, as a fitted Viridis or Cool to Warm) over a linear opacity ramp, its tau computed
/// at each node as VTK's linear piecewise function would (rounded there).
std::vector<TestNode> RampNodes(double tau0, double tau1)
{
  std::vector<TestNode> nodes;
  const int n = 64;
  for (int k = 0; k < n; ++k)
  {
    const double s = k == n - 1 ? 1.0 : (k + 0.4 * std::sin(2.3 * k) * (k > 0)) / (n - 1);
    nodes.push_back({ s, 0.5 + 0.5 * std::sin(9.0 * s), 0.5 + 0.45 * std::cos(13.0 * s),
      std::fabs(std::sin(5.0 * s + 0.3)), tau0 + s * (tau1 - tau0) });
  }
  return nodes;
}

void TestByPartsSegments()
{
  // Segments that cross several nodes of a colour map over a linear opacity ramp, integrated
  // whole by parts (IntegrateByParts), against the long double reference that integrates them
  // piece by piece; it takes exactly the segments inside the node range that cross a node with
  // every piece thin, and Integrate takes it, bit for bit, for those that cross two or more; the
  // AVX2 kernel for its batches gives the portable kernel's results bit for bit. Then the
  // refusals: thick segments, a jump, a kink in tau.
  int kinds[4] = { 0, 0, 0, 0 }, wrongCounts = 0, byParts = 0, wrongPath = 0, thin = 0;
  int wrongLanes = 0; // results of the AVX2 kernel (where it runs) that differ from two lanes'
  bool avx2 = false;
  double worst = 0.0;
  Lcg rng;
  auto differ = [](const RayAccumulator& x, const RayAccumulator& y)
  { return x.R != y.R || x.G != y.G || x.B != y.B || x.T != y.T; };
  for (const auto& ramp : { std::array<double, 2>{ 0.0, 8.0 }, std::array<double, 2>{ 30.0, 2.0 } })
  {
    const std::vector<TestNode> nodes = RampNodes(ramp[0], ramp[1]);
    const TransferFunction tf = MakeFunction(nodes, true);
    const SegmentIntegrator exact(tf, SamplingMode::Exact, 0.0);
    const SegmentIntegrator portable(tf, SamplingMode::Exact, 0.0, false);
    avx2 = exact.UsesAvx2();
    std::vector<std::array<double, 3>> segments;
    for (int k = 0; k < 2000; ++k)
    {
      const double s0 = rng.Next(), s1 = s0 + (k % 2 ? 0.3 : 0.05) * (rng.Next() - 0.5);
      segments.push_back({ s0, s1, std::pow(10.0, -4.5 + 4.0 * rng.Next()) });
    }
    worst = std::max(worst, AgainstReference(nodes, true, segments, kinds, wrongCounts));
    for (const auto& sg : segments)
    {
      const double lo = std::min(sg[0], sg[1]), hi = std::max(sg[0], sg[1]);
      const int low = tf.FindLowInterval(lo), top = tf.FindLowInterval(hi);
      // Eligible: inside the node range, a node or more crossed, every piece thin (tau at its
      // larger end times its length); Integrate takes the path from two nodes on (one node is
      // its inline crossing).
      bool thinPieces = true;
      for (int k = low; low >= 0 && k <= top; ++k)
      {
        const double sa = std::max(lo, nodes[k].S), sb = std::min(hi, nodes[k + 1].S);
        const double tau = std::max(tf.EvaluateTau(sa), tf.EvaluateTau(sb));
        thinPieces = thinPieces && tau * sg[2] * (sb - sa) / (hi - lo) <= ThinPieceSlope;
      }
      const bool eligible = low >= 0 && top > low && thinPieces;
      const bool taken = eligible && top >= low + 2;
      thin += eligible;
      RayAccumulator whole, parts, lanes;
      whole.T = parts.T = lanes.T = 0.6;
      exact.Integrate(sg[0], sg[1], 0.0, sg[2], whole);
      portable.Integrate(sg[0], sg[1], 0.0, sg[2], lanes);
      wrongLanes += differ(whole, lanes);
      const int pieces = low >= 0 ? exact.IntegrateByParts(sg[0], sg[1], sg[2], low, parts) : -1;
      byParts += pieces >= 0;
      wrongPath += eligible != (pieces >= 0) || (taken && differ(whole, parts));
    }
  }
  std::printf("segments integrated by parts: %d of %d eligible, %d on the wrong path; max abs "
              "error %.3g against long double quadrature; %d piece counts wrong; %s: %d "
              "results differ from the portable kernel's\n",
    byParts, thin, wrongPath, worst, wrongCounts,
    avx2 ? "AVX2 kernel" : "no AVX2 kernel here", wrongLanes);
  TETSPAN_CHECK(wrongLanes == 0);
  TETSPAN_CHECK(byParts > 1000);
  TETSPAN_CHECK(wrongPath == 0);
  TETSPAN_CHECK(worst <= 1e-12);
  TETSPAN_CHECK(wrongCounts == 0);

  // Refused, with acc untouched: a jump crossed, a kink in tau crossed, thick pieces.
  std::vector<TestNode> nodes = RampNodes(0.0, 8.0);
  std::vector<TestNode> jump = nodes, kink = nodes;
  jump.insert(jump.begin() + 33, { jump[32].S, 0.9, 0.1, 0.2, jump[32].Tau });
  for (TestNode& n : kink)
  {
    n.Tau = 4.0 * std::fabs(n.S - nodes[40].S);
  }
  const double s0 = nodes[25].S + 1e-3, s1 = nodes[45].S - 1e-3;
  for (const auto* list : { &jump, &kink, &nodes })
  {
    const TransferFunction tf = MakeFunction(*list, true);
    const SegmentIntegrator exact(tf, SamplingMode::Exact, 0.0);
    RayAccumulator acc;
    const double length = list == &nodes ? 5.0 : 1e-3; // thick pieces only on the plain ramp
    TETSPAN_CHECK(exact.IntegrateByParts(s0, s1, length, tf.FindLowInterval(s0), acc) == -1);
    TETSPAN_CHECK(acc.R == 0.0 && acc.G == 0.0 && acc.B == 0.0 && acc.T == 1.0);
    // The same segment thin on the plain ramp is taken: nodes 26 to 44 crossed, 20 pieces.
    TETSPAN_CHECK(list != &nodes ||
      exact.IntegrateByParts(s0, s1, 1e-3, tf.FindLowInterval(s0), acc) == 20);
  }
}

void TestSegmentBatches()
{
  // IntegrateSegments, the deferred walk's integration, against Integrate called segment after
  // segment with the walk's termination test after each: the same accumulator to the bit, the
  // same sample count, the same number of segments taken and the same decision to stop, in
  // every mode, with the AVX2 and the portable kernel, on runs of segments of every kind (one
  // thin or thick piece, one node crossed, many, outside the node range, NaN, zero length).
  struct Case
  {
    std::vector<TestNode> Nodes;
    double Spread; ///< of a segment's scalar change
  };
  const Case cases[] = { { DenseNodes(3.0), 0.05 }, { DenseNodes(40.0), 0.2 },
    { RampNodes(0.0, 8.0), 0.03 }, { RampNodes(30.0, 2.0), 0.3 } };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  int wrong = 0, runs = 0, stopped = 0, batched = 0;
  Lcg rng;
  for (const Case& c : cases)
  {
    const TransferFunction tf = MakeFunction(c.Nodes, true);
    for (const SamplingMode mode : { SamplingMode::Exact, SamplingMode::MidPoint,
           SamplingMode::Equidistant })
    {
      for (const bool vector : { true, false })
      {
        const SegmentIntegrator integrator(tf, mode, 0.01, vector);
        for (int run = 0; run < 300; ++run)
        {
          // A ray's run of segments, continuous as a walk's (each starts where the last ended).
          const int n = 1 + run % 40;
          std::vector<RaySegment> segments;
          double s = 1.4 * rng.Next() - 0.2, t = rng.Next();
          for (int q = 0; q < n; ++q)
          {
            const double s1 = s + c.Spread * (rng.Next() - 0.5);
            const double length = q % 11 == 5 ? 0.0 : std::pow(10.0, -4.0 + 3.5 * rng.Next());
            segments.push_back({ q % 13 == 7 ? nan : s, s1, t, t + length });
            s = s1;
            t += length;
          }
          const double alpha = run % 3 == 0 ? 2.0 : 0.2 + 0.79 * rng.Next();
          RayAccumulator one, batch;
          int64_t samplesOne = 0, samplesBatch = 0;
          int takenOne = n;
          bool stopOne = false, stopBatch = false;
          for (int q = 0; q < n; ++q)
          {
            const RaySegment& g = segments[q];
            if (!std::isnan(g.S0) && !std::isnan(g.S1))
            {
              samplesOne += integrator.Integrate(g.S0, g.S1, g.T0, g.T1, one);
            }
            if (one.Alpha() >= alpha)
            {
              takenOne = q + 1;
              stopOne = true;
              break;
            }
          }
          const int takenBatch = integrator.IntegrateSegments(
            segments.data(), n, alpha, batch, samplesBatch, stopBatch);
          wrong += one.R != batch.R || one.G != batch.G || one.B != batch.B ||
            one.T != batch.T || samplesOne != samplesBatch || takenOne != takenBatch ||
            stopOne != stopBatch;
          ++runs;
          stopped += stopOne;
          batched += mode == SamplingMode::Exact && samplesOne > 0;
        }
      }
    }
  }
  std::printf("segment batches: %d of %d runs differ from Integrate segment by segment (%d "
              "stopped by the termination test)\n",
    wrong, runs, stopped);
  TETSPAN_CHECK(wrong == 0);
  TETSPAN_CHECK(stopped > runs / 4 && stopped < runs - runs / 4 && batched > 1000);
}

void TestNonFiniteScalars()
{
  // Infinite scalars (or a difference that overflows): transparent, never NaN.
  const TransferFunction tf = MakeFunction(DenseNodes(3.0), true);
  const SegmentIntegrator exact(tf, SamplingMode::Exact, 0.0);
  const double inf = HUGE_VAL;
  const double ends[][2] = { { -inf, 0.5 }, { 0.5, inf }, { inf, -inf }, { -1e308, 1e308 } };
  for (const auto& e : ends)
  {
    RayAccumulator acc;
    exact.Integrate(e[0], e[1], 0.0, 1.0, acc);
    TETSPAN_CHECK(acc.R == 0.0 && acc.G == 0.0 && acc.B == 0.0 && acc.T == 1.0);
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
  TestMultiPieceSegments();
  TestPiecesAsSegments();
  TestByPartsSegments();
  TestSegmentBatches();
  TestNonFiniteScalars();
  return tetspan_test::TestResult("TestCoreIntegrator");
}
