// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TestCoreTransferFunctionModel.cxx
 * @brief ModelTransferFunction on analytic sources (tolerance honoured at points the fit never
 * saw, fewest nodes where the minimum is known, jumps located to one ulp, exact channels kept,
 * quantized sources), and TransferFunction's values outside the node range.
 */
#include "TetSpanTestChecks.h"
#include "TetSpanTransferFunction.h"
#include "TetSpanTransferFunctionModel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace tetspan;

namespace
{
/// The largest error per channel of the model against the source at `count` random scalars of
/// [lo, hi] and at the model's own node scalars (both sides of each).
void MeasureAtRandom(const TransferFunctionModel& model, const TransferFunctionSource& source,
  double lo, double hi, int count, double error[4])
{
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> xs;
  for (int i = 0; i < count; ++i)
  {
    xs.push_back(u(rng));
  }
  for (const auto& n : model.Nodes)
  {
    xs.push_back(n.S);
    xs.push_back(std::nextafter(n.S, -HUGE_VAL));
  }
  std::fill(error, error + 4, 0.0);
  for (const double x : xs)
  {
    if (!(x >= lo && x <= hi))
    {
      continue;
    }
    double m[4], f[4];
    EvaluateTransferFunctionModel(model, x, m);
    source(x, f);
    for (int c = 0; c < 4; ++c)
    {
      error[c] = std::max(error[c], std::fabs(m[c] - std::max(f[c], 0.0)));
    }
  }
}

double MaxOf(const double e[4])
{
  return std::max({ e[0], e[1], e[2], e[3] });
}

/// A smooth source in every channel: the tolerance holds at random points, the reported error
/// is within the tolerance and is what random points find (up to the sampling between them),
/// and fewer nodes come with a looser tolerance.
void TestSmoothTolerance()
{
  const TransferFunctionSource source = [](double x, double v[4]) {
    v[0] = x * x;
    v[1] = 0.5 + 0.4 * std::sin(7.0 * x);
    v[2] = std::exp(-8.0 * (x - 0.4) * (x - 0.4));
    v[3] = 3.0 * std::sqrt(x + 0.01);
  };
  size_t previousNodes = 0;
  for (const double tol : { 1.0 / 8192, 1.0 / 1024, 1.0 / 128 })
  {
    TransferFunctionModelSettings s;
    s.Lo = 0.0;
    s.Hi = 1.0;
    s.Tolerance = tol;
    s.FullScale[3] = 3.0 * (std::sqrt(1.01) - 0.1); // the opacity's value range
    const TransferFunctionModel m = ModelTransferFunction(source, s);
    double e[4];
    MeasureAtRandom(m, source, 0.0, 1.0, 200000, e);
    double relative = 0.0;
    for (int c = 0; c < 4; ++c)
    {
      relative = std::max(relative, e[c] / s.FullScale[c]);
    }
    std::printf("smooth, tolerance 1/%g: %zu nodes, reported error %.3g of full scale, at random "
                "points %.3g; %lld evaluations, %lld samples, %d fits\n",
      1.0 / tol, m.Nodes.size(), m.Error, relative, static_cast<long long>(m.Evaluations),
      static_cast<long long>(m.Samples), m.Fits);
    TETSPAN_CHECK(m.Jumps == 0);
    TETSPAN_CHECK(m.Error <= tol);
    TETSPAN_CHECK(relative <= tol);
    // The check points are the midpoints of the sample intervals, which the refinement made
    // small: the error between them grows by little (the random points find at most 2% more).
    TETSPAN_CHECK(relative <= 1.02 * m.Error);
    TETSPAN_CHECK(previousNodes == 0 || m.Nodes.size() < previousNodes);
    previousNodes = m.Nodes.size();
  }
}

/// f = x^2 over [0, 1]: a line within eps of a parabola x^2 spans at most sqrt(8 eps) (the
/// Chebyshev line of x^2 over an interval of length w is off by w^2 / 8), so any model has at
/// least ceil(1 / sqrt(8 eps)) + 1 nodes. The fit needs at most one more than that bound (its
/// first node starts on the parabola's band, and it keeps 1/32 of eps for the samples).
void TestParabolaNearMinimum()
{
  const TransferFunctionSource source = [](double x, double v[4]) {
    v[0] = x * x;
    v[1] = v[2] = v[3] = 0.0;
  };
  for (const double tol : { 1.0 / 256, 1.0 / 1024, 1.0 / 4096, 1.0 / 16384 })
  {
    TransferFunctionModelSettings s;
    s.Tolerance = tol;
    const TransferFunctionModel m = ModelTransferFunction(source, s);
    const size_t bound = static_cast<size_t>(std::ceil(1.0 / std::sqrt(8.0 * tol))) + 1;
    std::printf("parabola, tolerance 1/%g: %zu nodes, lower bound %zu\n", 1.0 / tol,
      m.Nodes.size(), bound);
    TETSPAN_CHECK(m.Nodes.size() >= bound);
    TETSPAN_CHECK(m.Nodes.size() <= bound + 1);
    TETSPAN_CHECK(m.Error <= tol);
  }
}

/// A piecewise-linear source with five pieces meeting at sharp kinks needs exactly six nodes
/// (each kink turns by far more than the tolerance); given the kinks as breakpoints, the nodes
/// are the kinks and the model is exact.
void TestPiecewiseLinearFewest()
{
  const double xs[6] = { 0.0, 0.17, 0.4, 0.55, 0.81, 1.0 };
  const double ys[6] = { 0.1, 0.9, 0.2, 0.6, 0.05, 0.7 };
  const TransferFunctionSource source = [&](double x, double v[4]) {
    int i = 0;
    while (i < 4 && x > xs[i + 1])
    {
      ++i;
    }
    const double u = (x - xs[i]) / (xs[i + 1] - xs[i]);
    v[0] = ys[i] + u * (ys[i + 1] - ys[i]);
    v[1] = 1.0 - v[0];
    v[2] = 0.5 * v[0];
    v[3] = 2.0 * v[0];
  };
  for (const bool breakpoints : { false, true })
  {
    TransferFunctionModelSettings s;
    s.FullScale[3] = 2.0 * (0.9 - 0.05);
    if (breakpoints)
    {
      s.Breakpoints.assign(xs, xs + 6);
    }
    const TransferFunctionModel m = ModelTransferFunction(source, s);
    std::printf("5 linear pieces%s: %zu nodes, error %.3g\n",
      breakpoints ? ", kinks given" : "", m.Nodes.size(), m.Error);
    TETSPAN_CHECK(m.Nodes.size() == 6);
    TETSPAN_CHECK(m.Error <= s.Tolerance);
    if (breakpoints)
    {
      bool atKinks = m.Nodes.size() == 6;
      for (size_t i = 0; atKinks && i < 6; ++i)
      {
        atKinks = m.Nodes[i].S == xs[i];
      }
      TETSPAN_CHECK(atKinks);
      TETSPAN_CHECK(m.Error <= 1e-12);
    }
  }
}

/// Jumps at scalars no sample grid holds: each is located between two adjacent doubles by
/// bisection and becomes a node pair at the upper one; a piecewise-constant source with two
/// jumps takes 6 nodes (two per constant piece). Left- and right-continuous jumps both keep the
/// source's value at every double.
void TestJumps()
{
  const double j1 = 1.0 / 3.14159265358979, j2 = std::sqrt(0.5);
  const TransferFunctionSource source = [&](double x, double v[4]) {
    // Left-continuous at j1 (the lower value at j1 itself), right-continuous at j2.
    const double level = x <= j1 ? 0.2 : (x < j2 ? 0.9 : 0.4);
    v[0] = v[1] = v[2] = level;
    v[3] = 1.0 - level;
  };
  TransferFunctionModelSettings s;
  const TransferFunctionModel m = ModelTransferFunction(source, s);
  std::printf("two jumps: %zu nodes, %lld jumps, error %.3g, %lld evaluations\n",
    m.Nodes.size(), static_cast<long long>(m.Jumps), m.Error,
    static_cast<long long>(m.Evaluations));
  TETSPAN_CHECK(m.Nodes.size() == 6);
  TETSPAN_CHECK(m.Jumps == 2);
  TETSPAN_CHECK(m.Error == 0.0);
  if (m.Nodes.size() == 6)
  {
    TETSPAN_CHECK(m.Nodes[1].S == m.Nodes[2].S && m.Nodes[3].S == m.Nodes[4].S);
    TETSPAN_CHECK(m.Nodes[1].S == std::nextafter(j1, 2.0));
    TETSPAN_CHECK(m.Nodes[3].S == j2);
  }
  int wrong = 0;
  for (const double x : { j1, std::nextafter(j1, 2.0), std::nextafter(j2, 0.0), j2 })
  {
    double mv[4], fv[4];
    EvaluateTransferFunctionModel(m, x, mv);
    source(x, fv);
    wrong += mv[0] != fv[0] || mv[3] != fv[3];
  }
  TETSPAN_CHECK(wrong == 0);
}

/// Exact channels keep their nodes and values: opacity linear between its own nodes beside a
/// fitted smooth colour. The opacity is exact at every scalar, its nodes are all nodes of the
/// model, and the colour stays within the tolerance.
void TestExactChannels()
{
  const std::vector<double> ox = { 0.0, 0.25, 0.3, 0.9, 1.0 };
  const std::vector<double> oy = { 0.0, 0.8, 0.1, 0.5, 1.0 };
  const TransferFunctionSource source = [&](double x, double v[4]) {
    size_t i = 0;
    while (i + 2 < ox.size() && x > ox[i + 1])
    {
      ++i;
    }
    const double u = (x - ox[i]) / (ox[i + 1] - ox[i]);
    v[0] = 0.5 + 0.5 * std::cos(5.0 * x);
    v[1] = x;
    v[2] = 1.0 - x * x;
    v[3] = (1.0 - u) * oy[i] + u * oy[i + 1];
  };
  TransferFunctionModelSettings s;
  s.Exact[3] = true;
  s.ExactNodes = ox;
  const TransferFunctionModel m = ModelTransferFunction(source, s);
  double e[4];
  MeasureAtRandom(m, source, 0.0, 1.0, 100000, e);
  size_t kept = 0;
  for (const double x : ox)
  {
    kept += std::any_of(m.Nodes.begin(), m.Nodes.end(),
      [x](const TransferFunctionModel::Node& n) { return n.S == x; });
  }
  std::printf("exact opacity beside a fitted colour: %zu nodes (%zu of %zu opacity nodes kept), "
              "colour error %.3g, opacity error %.3g\n",
    m.Nodes.size(), kept, ox.size(), std::max({ e[0], e[1], e[2] }), e[3]);
  TETSPAN_CHECK(kept == ox.size());
  TETSPAN_CHECK(e[3] <= 1e-15);
  TETSPAN_CHECK(std::max({ e[0], e[1], e[2] }) <= s.Tolerance);
  TETSPAN_CHECK(m.Error <= s.Tolerance);
  // All channels exact: the nodes are the exact nodes, the error 0.
  TransferFunctionModelSettings all = s;
  std::fill(all.Exact, all.Exact + 4, true);
  const TransferFunctionSource linear = [&](double x, double v[4]) {
    source(x, v);
    v[0] = v[1] = v[2] = v[3];
  };
  const TransferFunctionModel exact = ModelTransferFunction(linear, all);
  MeasureAtRandom(exact, linear, 0.0, 1.0, 100000, e);
  std::printf("all channels exact: %zu nodes, error %.3g, at random points %.3g\n",
    exact.Nodes.size(), exact.Error, MaxOf(e));
  TETSPAN_CHECK(exact.Nodes.size() == ox.size());
  TETSPAN_CHECK(exact.Error == 0.0);
  TETSPAN_CHECK(MaxOf(e) <= 1e-15);
}

/// A source quantized to 8 bits (as VTK's Lab/CIEDE2000 colours are): with its resolution
/// given, the steps are not jumps, and the model is within the tolerance plus 1.5 steps (it
/// passes through the middle of the steps).
void TestQuantizedSource()
{
  const TransferFunctionSource source = [](double x, double v[4]) {
    v[0] = std::round(255.0 * (0.5 + 0.5 * std::sin(4.0 * x))) / 255.0;
    v[1] = std::round(255.0 * x) / 255.0;
    v[2] = std::round(255.0 * x * x) / 255.0;
    v[3] = x;
  };
  TransferFunctionModelSettings s;
  for (int c = 0; c < 3; ++c)
  {
    s.Resolution[c] = 1.0 / 255;
  }
  const TransferFunctionModel m = ModelTransferFunction(source, s);
  double e[4];
  MeasureAtRandom(m, source, 0.0, 1.0, 100000, e);
  const double allowed = s.Tolerance + 1.5 / 255;
  std::printf("8-bit source: %zu nodes, %lld jumps, error %.3g (allowed %.3g), at random "
              "points %.3g\n",
    m.Nodes.size(), static_cast<long long>(m.Jumps), m.Error, allowed, MaxOf(e));
  TETSPAN_CHECK(m.Jumps == 0);
  TETSPAN_CHECK(m.Error <= allowed);
  TETSPAN_CHECK(MaxOf(e) <= allowed);
  TETSPAN_CHECK(m.Nodes.size() < 40);
}

/// Bad settings: no crash, no NaN; a degenerate range gives one node.
void TestBadSettings()
{
  const TransferFunctionSource source = [](double x, double v[4]) {
    v[0] = x;
    v[1] = NAN;
    v[2] = -1.0;
    v[3] = x > 0.5 ? INFINITY : 0.3;
  };
  TransferFunctionModelSettings s;
  s.Tolerance = NAN;
  s.FullScale[0] = -2.0;
  const TransferFunctionModel m = ModelTransferFunction(source, s);
  bool finite = !m.Nodes.empty();
  for (const auto& n : m.Nodes)
  {
    for (const double v : n.Value)
    {
      finite = finite && std::isfinite(v) && v >= 0.0;
    }
  }
  TETSPAN_CHECK(finite);
  TETSPAN_CHECK(std::isfinite(m.Error));
  TransferFunctionModelSettings point;
  point.Lo = point.Hi = 0.25;
  TETSPAN_CHECK(ModelTransferFunction(source, point).Nodes.size() == 1);
  TransferFunctionModelSettings infinite;
  infinite.Hi = INFINITY;
  TETSPAN_CHECK(ModelTransferFunction(source, infinite).Nodes.empty());
}

/// TransferFunction's sides: each holds its end node's colour and tau or takes its own values,
/// separately; at the last node's scalar the above side holds; NaN has the NaN colour and tau 0.
void TestRangeEnds()
{
  TransferFunction tf;
  tf.AddNode(1.0, 0.1, 0.2, 0.3, 2.0);
  tf.AddNode(2.0, 0.4, 0.5, 0.6, 4.0);
  tf.Finalize();
  TETSPAN_CHECK(tf.GetClamping());
  TransferFunction::RangeEnd below, above;
  below.HoldColor = false;
  below.Color[0] = 0.7;
  below.Color[1] = 0.8;
  below.Color[2] = 0.9;
  above.HoldTau = false;
  above.Tau = 6.0;
  tf.SetBelowRange(below);
  tf.SetAboveRange(above);
  tf.SetNanColor(1.0, 1.0, 0.0);
  TETSPAN_CHECK(!tf.GetClamping());
  TETSPAN_CHECK(tf.GetMaxTau() == 6.0);
  double v[4];
  tf.Evaluate(0.5, v);
  TETSPAN_CHECK(v[0] == 0.7 && v[1] == 0.8 && v[2] == 0.9 && v[3] == 2.0);
  tf.Evaluate(1.0, v);
  TETSPAN_CHECK(v[0] == 0.1 && v[3] == 2.0);
  tf.Evaluate(2.0, v);
  TETSPAN_CHECK(v[0] == 0.4 && v[1] == 0.5 && v[2] == 0.6 && v[3] == 6.0);
  tf.Evaluate(7.0, v);
  TETSPAN_CHECK(v[0] == 0.4 && v[3] == 6.0);
  tf.EvaluateInInterval(-1, 0.0, v);
  TETSPAN_CHECK(v[0] == 0.7 && v[3] == 2.0);
  tf.EvaluateInInterval(1, 3.0, v);
  TETSPAN_CHECK(v[2] == 0.6 && v[3] == 6.0);
  tf.Evaluate(NAN, v);
  TETSPAN_CHECK(v[0] == 1.0 && v[1] == 1.0 && v[2] == 0.0 && v[3] == 0.0);
  TETSPAN_CHECK(tf.EvaluateTau(NAN) == 0.0);
  tf.SetClamping(false);
  tf.Evaluate(0.0, v);
  TETSPAN_CHECK(v[0] == 0.0 && v[3] == 0.0);
  TETSPAN_CHECK(tf.GetMaxTau() == 4.0);
  // A transparent side of a transparent function: nothing to render.
  TransferFunction clear;
  clear.AddNode(0.0, 1.0, 1.0, 1.0, 0.0);
  clear.Finalize();
  TransferFunction::RangeEnd dark;
  dark.HoldTau = false;
  clear.SetAboveRange(dark);
  TETSPAN_CHECK(clear.IsFullyTransparent());
  dark.Tau = -3.0; // negative taus are zero
  clear.SetBelowRange(dark);
  TETSPAN_CHECK(clear.IsFullyTransparent());
  clear.SetModelError(NAN);
  TETSPAN_CHECK(clear.GetModelError() == 0.0);
  clear.SetModelError(0.25);
  clear.Clear();
  TETSPAN_CHECK(clear.GetModelError() == 0.0);
}
} // namespace

int main()
{
  TestSmoothTolerance();
  TestParabolaNearMinimum();
  TestPiecewiseLinearFewest();
  TestJumps();
  TestExactChannels();
  TestQuantizedSource();
  TestBadSettings();
  TestRangeEnds();
  return tetspan_test::TestResult("TestCoreTransferFunctionModel");
}
