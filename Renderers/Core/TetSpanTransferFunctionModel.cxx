// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanTransferFunctionModel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace tetspan
{
namespace
{
/// A sample interval is resolved when the source stays within this fraction of the tolerance of
/// the chord between its ends; the fit keeps the rest of the tolerance for itself.
constexpr double ChordFraction = 1.0 / 32;
/// Fits at most (check points that are off become samples between two fits).
constexpr int MaxFits = 8;
/// Refinement depth: the halvings from the widest double range down to one ulp.
constexpr int MaxDepth = 2100;
/// The fit takes samples at least this fraction of their run's width apart.
constexpr double MinSpacing = 1e-9;
/// An exact channel jumps where it changes by more than this fraction of its full scale
/// between two adjacent doubles (a linear piece changes by a few ulps).
constexpr double ExactJumpFraction = 1e-9;

struct Sample
{
  double X;
  double F[4];
  bool Preferred = false;
  bool JumpAfter = false; ///< the source jumps between this sample and the next
};

struct Check
{
  double X;
  double F[4];
};

struct Point
{
  double A, B; ///< a line a + b t
};
using Polygon = std::vector<Point>;

/// Keeps the part of convex polygon `in` where alpha a + beta b <= gamma; false if none is left.
bool Clip(const Polygon& in, double alpha, double beta, double gamma, Polygon& out)
{
  out.clear();
  const size_t n = in.size();
  for (size_t i = 0; i < n; ++i)
  {
    const Point& p = in[i];
    const Point& q = in[(i + 1) % n];
    const double dp = alpha * p.A + beta * p.B - gamma;
    const double dq = alpha * q.A + beta * q.B - gamma;
    if (dp <= 0.0)
    {
      out.push_back(p);
    }
    if ((dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0))
    {
      const double u = dp / (dp - dq);
      out.push_back({ p.A + u * (q.A - p.A), p.B + u * (q.B - p.B) });
    }
  }
  return !out.empty();
}

/// The values a + b t of the polygon's lines at t.
std::pair<double, double> Image(const Polygon& p, double t)
{
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const Point& v : p)
  {
    const double y = v.A + v.B * t;
    lo = std::min(lo, y);
    hi = std::max(hi, y);
  }
  return { lo, hi };
}

/// The start values a of the polygon's lines that have value y at t, clamped towards `want`.
double StartThrough(const Polygon& p, double t, double y, double want)
{
  double lo = HUGE_VAL, hi = -HUGE_VAL, nearest = 0.0, nearestMiss = HUGE_VAL;
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i)
  {
    const Point& u = p[i];
    const Point& v = p[(i + 1) % n];
    const double gu = u.A + u.B * t - y, gv = v.A + v.B * t - y;
    if (gu == 0.0)
    {
      lo = std::min(lo, u.A);
      hi = std::max(hi, u.A);
    }
    if ((gu < 0.0 && gv > 0.0) || (gu > 0.0 && gv < 0.0))
    {
      const double a = u.A + gu / (gu - gv) * (v.A - u.A);
      lo = std::min(lo, a);
      hi = std::max(hi, a);
    }
    if (std::fabs(gu) < nearestMiss)
    {
      nearestMiss = std::fabs(gu);
      nearest = u.A;
    }
  }
  if (!(lo <= hi))
  {
    return nearest; // rounding put y just outside the polygon's image: its closest line
  }
  return std::min(std::max(want, lo), hi);
}

/// One segment of the sleeve fit: from sample Start to sample End, with every channel's lines.
struct Segment
{
  int Start = 0, End = 0;
  Polygon Lines[4];
  int Preferred = -1; ///< the last preferred sample strictly inside, with its lines
  Polygon PreferredLines[4];
};

class Modeller
{
public:
  Modeller(const TransferFunctionSource& source, const TransferFunctionModelSettings& s)
    : Source(source)
    , Settings(s)
  {
    const double tol = s.Tolerance >= MinimumTransferFunctionTolerance
      ? s.Tolerance
      : MinimumTransferFunctionTolerance;
    for (int c = 0; c < 4; ++c)
    {
      const double scale =
        s.FullScale[c] > 0.0 && std::isfinite(s.FullScale[c]) ? s.FullScale[c] : 1.0;
      const double res =
        s.Resolution[c] > 0.0 && std::isfinite(s.Resolution[c]) ? s.Resolution[c] : 0.0;
      this->Scale[c] = scale;
      this->Exact[c] = s.Exact[c];
      // A line within tol + res / 2 of samples that are res / 2 from what they round and a
      // step from their neighbours is within tol + 1.5 res of the staircase.
      this->EpsCheck[c] = tol * scale + 1.5 * res;
      this->EpsFit[c] = (1.0 - ChordFraction) * tol * scale + 0.5 * res;
      this->Resolve[c] = ChordFraction * tol * scale + res;
      this->JumpSize[c] = s.Exact[c] ? ExactJumpFraction * scale : this->Resolve[c];
      if (!s.Exact[c])
      {
        this->Fitted.push_back(c);
      }
    }
  }

  TransferFunctionModel Run();

private:
  void Evaluate(double x, double f[4])
  {
    double v[4] = { 0.0, 0.0, 0.0, 0.0 };
    this->Source(x, v);
    ++this->Evaluations;
    for (int c = 0; c < 4; ++c)
    {
      f[c] = std::isfinite(v[c]) && v[c] > 0.0 ? v[c] : 0.0;
    }
  }

  void InitialSamples();
  void Refine(const Sample& a, const Sample& b, std::vector<Sample>& out, int depth);
  void Fit(TransferFunctionModel& model);
  void FitRun(int i0, int i1, std::vector<TransferFunctionModel::Node>& nodes);
  Segment Extend(int start, int last, const double startLo[4], const double startHi[4]) const;
  std::vector<Check> Measure(TransferFunctionModel& model);
  void Promote(const std::vector<Check>& off);

  const TransferFunctionSource& Source;
  const TransferFunctionModelSettings& Settings;
  double Scale[4], EpsCheck[4], EpsFit[4], Resolve[4], JumpSize[4];
  bool Exact[4];
  std::vector<int> Fitted;
  std::vector<Sample> Samples;
  std::vector<Sample> RunSamples; ///< the samples of the run being fitted
  std::vector<Check> Checks;
  int64_t Evaluations = 0;
  double RunWidth = 1.0; // the current run's width: t = (x - segment start) / RunWidth
};

void Modeller::InitialSamples()
{
  const TransferFunctionModelSettings& s = this->Settings;
  const double lo = s.Lo, hi = s.Hi;
  std::vector<double> preferred;
  for (const auto* list : { &s.Breakpoints, &s.ExactNodes })
  {
    for (const double x : *list)
    {
      if (x >= lo && x <= hi)
      {
        preferred.push_back(x);
      }
    }
  }
  std::sort(preferred.begin(), preferred.end());
  preferred.erase(std::unique(preferred.begin(), preferred.end()), preferred.end());
  std::vector<double> xs = preferred;
  const int n = std::max(1, s.Samples);
  for (int i = 0; i <= n; ++i)
  {
    // Both ends exactly, the grid between.
    xs.push_back(i == 0 ? lo : (i == n ? hi : lo + (hi - lo) * (static_cast<double>(i) / n)));
  }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::vector<Sample> coarse(xs.size());
  for (size_t i = 0; i < xs.size(); ++i)
  {
    coarse[i].X = xs[i];
    coarse[i].Preferred = std::binary_search(preferred.begin(), preferred.end(), xs[i]);
    this->Evaluate(xs[i], coarse[i].F);
  }
  this->Samples.clear();
  for (size_t i = 0; i < coarse.size(); ++i)
  {
    this->Samples.push_back(coarse[i]);
    if (i + 1 < coarse.size())
    {
      this->Refine(coarse[i], coarse[i + 1], this->Samples, 0);
    }
  }
}

void Modeller::Refine(const Sample& a, const Sample& b, std::vector<Sample>& out, int depth)
{
  const double m = 0.5 * a.X + 0.5 * b.X;
  if (!(m > a.X && m < b.X))
  {
    // Adjacent doubles: a change here is a jump (out.back() is a).
    for (int c = 0; c < 4; ++c)
    {
      if (std::fabs(b.F[c] - a.F[c]) > this->JumpSize[c])
      {
        out.back().JumpAfter = true;
      }
    }
    return;
  }
  Sample mid;
  mid.X = m;
  this->Evaluate(m, mid.F);
  bool resolved = true;
  for (int c = 0; c < 4; ++c)
  {
    resolved = resolved && std::fabs(mid.F[c] - 0.5 * (a.F[c] + b.F[c])) <= this->Resolve[c];
  }
  if (resolved || depth >= MaxDepth || this->Evaluations >= this->Settings.MaxEvaluations)
  {
    this->Checks.push_back({ m, { mid.F[0], mid.F[1], mid.F[2], mid.F[3] } });
    return;
  }
  this->Refine(a, mid, out, depth + 1);
  out.push_back(mid);
  this->Refine(mid, b, out, depth + 1);
}

Segment Modeller::Extend(
  int start, int last, const double startLo[4], const double startHi[4]) const
{
  Segment seg;
  seg.Start = start;
  seg.End = start;
  if (start >= last)
  {
    return seg;
  }
  const Sample* smp = this->RunSamples.data();
  const double x0 = smp[start].X, w = this->RunWidth;
  // The first sample bounds the slopes: a parallelogram of lines per channel.
  {
    const Sample& s1 = smp[start + 1];
    const double t = (s1.X - x0) / w;
    for (const int c : this->Fitted)
    {
      const double lo = std::max(s1.F[c] - this->EpsFit[c], 0.0), hi = s1.F[c] + this->EpsFit[c];
      const double a0 = startLo[c], a1 = startHi[c];
      seg.Lines[c] = { { a0, (lo - a0) / t }, { a1, (lo - a1) / t }, { a1, (hi - a1) / t },
        { a0, (hi - a0) / t } };
    }
    seg.End = start + 1;
  }
  Polygon clipped[4], scratch;
  for (int k = start + 2; k <= last; ++k)
  {
    const Sample& sk = smp[k];
    const double t = (sk.X - x0) / w;
    bool feasible = true;
    for (const int c : this->Fitted)
    {
      const double lo = std::max(sk.F[c] - this->EpsFit[c], 0.0), hi = sk.F[c] + this->EpsFit[c];
      // a + t b <= hi and a + t b >= lo.
      if (!Clip(seg.Lines[c], 1.0, t, hi, scratch) || !Clip(scratch, -1.0, -t, -lo, clipped[c]))
      {
        feasible = false;
        break;
      }
    }
    if (!feasible)
    {
      break;
    }
    if (smp[seg.End].Preferred && seg.End > start)
    {
      // The sample before k was a breakpoint: remember its lines, a possible end.
      seg.Preferred = seg.End;
      for (const int c : this->Fitted)
      {
        seg.PreferredLines[c] = seg.Lines[c];
      }
    }
    for (const int c : this->Fitted)
    {
      seg.Lines[c].swap(clipped[c]);
    }
    seg.End = k;
  }
  return seg;
}

void Modeller::FitRun(int i0, int i1, std::vector<TransferFunctionModel::Node>& nodes)
{
  const Sample* all = this->Samples.data();
  this->RunWidth = i1 > i0 ? all[i1].X - all[i0].X : 1.0;
  // The samples the fit takes: those at least MinSpacing of the run's width apart (closer ones,
  // at breakpoints' neighbouring doubles or next to a jump, have the same values to within the
  // source's slope over that distance, and would make the lines' slopes overflow); always the
  // run's ends.
  this->RunSamples.clear();
  const double minGap = MinSpacing * this->RunWidth;
  for (int k = i0; k <= i1; ++k)
  {
    if (!this->RunSamples.empty() && all[k].X - this->RunSamples.back().X < minGap)
    {
      if (k != i1)
      {
        continue;
      }
      if (this->RunSamples.size() > 1)
      {
        this->RunSamples.pop_back(); // the run's last sample replaces the one just before it
      }
    }
    this->RunSamples.push_back(all[k]);
  }
  const Sample* smp = this->RunSamples.data();
  const int last = static_cast<int>(this->RunSamples.size()) - 1;
  std::vector<Segment> segments;
  double lo[4] = { 0, 0, 0, 0 }, hi[4] = { 0, 0, 0, 0 };
  for (const int c : this->Fitted)
  {
    lo[c] = std::max(smp[0].F[c] - this->EpsFit[c], 0.0);
    hi[c] = smp[0].F[c] + this->EpsFit[c];
  }
  auto endValues = [&](const Polygon* lines, int start, int end, double* elo, double* ehi) {
    const double t = (smp[end].X - smp[start].X) / this->RunWidth;
    for (const int c : this->Fitted)
    {
      const auto range = Image(lines[c], t);
      elo[c] = range.first;
      ehi[c] = range.second;
    }
  };
  int start = 0;
  while (start < last)
  {
    Segment seg = this->Extend(start, last, lo, hi);
    if (seg.End < last && seg.Preferred > start && seg.Preferred < seg.End)
    {
      // Ending at the breakpoint instead costs nothing when the next segment from there
      // reaches at least as far as the next one from the farthest end.
      double plo[4], phi[4], elo[4], ehi[4];
      endValues(seg.PreferredLines, start, seg.Preferred, plo, phi);
      endValues(seg.Lines, start, seg.End, elo, ehi);
      if (this->Extend(seg.Preferred, last, plo, phi).End >=
        this->Extend(seg.End, last, elo, ehi).End)
      {
        seg.End = seg.Preferred;
        for (const int c : this->Fitted)
        {
          seg.Lines[c].swap(seg.PreferredLines[c]);
        }
      }
    }
    endValues(seg.Lines, start, seg.End, lo, hi);
    start = seg.End;
    segments.push_back(std::move(seg));
  }
  // Node values back to front: each closest to the source within what its neighbours allow.
  const size_t numVertices = segments.size() + 1;
  std::vector<int> vertex(numVertices);
  std::vector<std::array<double, 4>> value(numVertices);
  vertex[0] = 0;
  for (size_t j = 0; j < segments.size(); ++j)
  {
    vertex[j + 1] = segments[j].End;
  }
  for (size_t v = 0; v < numVertices; ++v)
  {
    for (int c = 0; c < 4; ++c)
    {
      value[v][c] = smp[vertex[v]].F[c]; // exact channels, and a run of one sample
    }
  }
  for (const int c : this->Fitted)
  {
    double y = smp[last].F[c];
    if (!segments.empty())
    {
      const Segment& lastSeg = segments.back();
      const auto range =
        Image(lastSeg.Lines[c], (smp[lastSeg.End].X - smp[lastSeg.Start].X) / this->RunWidth);
      y = std::min(std::max(y, range.first), range.second);
    }
    value[numVertices - 1][c] = std::isfinite(y) ? y : smp[last].F[c];
    for (size_t j = segments.size(); j-- > 0;)
    {
      const Segment& seg = segments[j];
      const double t = (smp[seg.End].X - smp[seg.Start].X) / this->RunWidth;
      y = StartThrough(seg.Lines[c], t, y, smp[seg.Start].F[c]);
      y = std::isfinite(y) ? std::max(y, 0.0) : smp[seg.Start].F[c];
      value[j][c] = y;
    }
  }
  // The nodes: the vertices, and the exact channels' nodes between them (the fitted channels
  // interpolated there).
  const auto& exactNodes = this->Settings.ExactNodes;
  const bool someExact = this->Fitted.size() < 4;
  size_t v = 0;
  for (int k = i0; k <= i1; ++k)
  {
    const bool isVertex = v < numVertices && smp[vertex[v]].X == all[k].X;
    if (!isVertex &&
      !(someExact && std::binary_search(exactNodes.begin(), exactNodes.end(), all[k].X)))
    {
      continue;
    }
    TransferFunctionModel::Node node;
    node.S = all[k].X;
    if (isVertex)
    {
      std::copy(value[v].begin(), value[v].end(), node.Value);
      ++v;
    }
    else
    {
      // Between vertices v - 1 and v.
      const double xa = smp[vertex[v - 1]].X, xb = smp[vertex[v]].X;
      const double u = (all[k].X - xa) / (xb - xa);
      for (int c = 0; c < 4; ++c)
      {
        node.Value[c] =
          this->Exact[c] ? all[k].F[c] : value[v - 1][c] + u * (value[v][c] - value[v - 1][c]);
      }
    }
    nodes.push_back(node);
  }
}

void Modeller::Fit(TransferFunctionModel& model)
{
  model.Nodes.clear();
  model.Jumps = 0;
  const int n = static_cast<int>(this->Samples.size());
  int i0 = 0;
  for (int i = 0; i < n; ++i)
  {
    if (i + 1 < n && !this->Samples[i].JumpAfter)
    {
      continue;
    }
    const size_t first = model.Nodes.size();
    this->FitRun(i0, i, model.Nodes);
    if (i + 1 < n)
    {
      // The run ends where the next begins: its last node and the next run's first make the
      // jump's pair, at the first scalar of the upper side (a run of one node, or one that
      // ends at an exact channel's node, keeps that node and holds its value up to there).
      const auto& exactNodes = this->Settings.ExactNodes;
      if (model.Nodes.size() == first + 1 ||
        std::binary_search(exactNodes.begin(), exactNodes.end(), model.Nodes.back().S))
      {
        model.Nodes.push_back(model.Nodes.back());
      }
      model.Nodes.back().S = this->Samples[i + 1].X;
      ++model.Jumps;
    }
    i0 = i + 1;
  }
  model.Samples = n;
}

std::vector<Check> Modeller::Measure(TransferFunctionModel& model)
{
  std::vector<Check> off;
  for (int c = 0; c < 4; ++c)
  {
    model.ChannelError[c] = 0.0;
  }
  int64_t points = 0;
  auto measure = [&](double x, const double* f, bool promote) {
    double m[4];
    EvaluateTransferFunctionModel(model, x, m);
    bool bad = false;
    for (int c = 0; c < 4; ++c)
    {
      const double e = std::fabs(m[c] - f[c]);
      model.ChannelError[c] = std::max(model.ChannelError[c], e);
      bad = bad || (!this->Exact[c] && e > this->EpsCheck[c]);
    }
    ++points;
    if (bad && promote)
    {
      off.push_back({ x, { f[0], f[1], f[2], f[3] } });
    }
  };
  for (const Check& q : this->Checks)
  {
    measure(q.X, q.F, true);
  }
  for (const Sample& s : this->Samples)
  {
    if (s.Preferred)
    {
      measure(s.X, s.F, false);
    }
  }
  const auto& cs = this->Settings.CheckScalars;
  const auto& cv = this->Settings.CheckValues;
  for (size_t i = 0; i < cs.size() && 4 * i + 3 < cv.size(); ++i)
  {
    if (cs[i] >= this->Settings.Lo && cs[i] <= this->Settings.Hi)
    {
      double f[4];
      for (int c = 0; c < 4; ++c)
      {
        f[c] = std::isfinite(cv[4 * i + c]) && cv[4 * i + c] > 0.0 ? cv[4 * i + c] : 0.0;
      }
      measure(cs[i], f, false);
    }
  }
  model.CheckPoints = points;
  model.Error = 0.0;
  for (const int c : this->Fitted)
  {
    model.Error = std::max(model.Error, model.ChannelError[c] / this->Scale[c]);
  }
  return off;
}

void Modeller::Promote(const std::vector<Check>& off)
{
  // Each check point is the midpoint of one sample interval: it splits that interval, whose
  // halves are refined (and checked) as the first samples were.
  std::vector<double> xs;
  for (const Check& q : off)
  {
    xs.push_back(q.X);
  }
  std::sort(xs.begin(), xs.end());
  std::vector<Check> keep;
  std::vector<Check> promoted;
  for (const Check& q : this->Checks)
  {
    (std::binary_search(xs.begin(), xs.end(), q.X) ? promoted : keep).push_back(q);
  }
  std::sort(promoted.begin(), promoted.end(),
    [](const Check& a, const Check& b) { return a.X < b.X; });
  this->Checks.swap(keep);
  std::vector<Sample> old;
  old.swap(this->Samples);
  size_t p = 0;
  for (size_t i = 0; i < old.size(); ++i)
  {
    this->Samples.push_back(old[i]);
    if (i + 1 == old.size())
    {
      break;
    }
    while (p < promoted.size() && promoted[p].X <= old[i].X)
    {
      ++p;
    }
    if (p < promoted.size() && promoted[p].X < old[i + 1].X)
    {
      Sample mid;
      mid.X = promoted[p].X;
      std::copy(promoted[p].F, promoted[p].F + 4, mid.F);
      this->Refine(old[i], mid, this->Samples, 0);
      this->Samples.push_back(mid);
      this->Refine(mid, old[i + 1], this->Samples, 0);
      ++p;
    }
  }
}

TransferFunctionModel Modeller::Run()
{
  TransferFunctionModel model;
  for (int c = 0; c < 4; ++c)
  {
    model.ChannelTolerance[c] = this->EpsCheck[c];
  }
  const double lo = this->Settings.Lo, hi = this->Settings.Hi;
  if (!std::isfinite(lo) || !std::isfinite(hi))
  {
    return model;
  }
  if (!(hi > lo))
  {
    TransferFunctionModel::Node node;
    node.S = lo;
    this->Evaluate(lo, node.Value);
    model.Nodes.push_back(node);
    model.Evaluations = this->Evaluations;
    return model;
  }
  this->InitialSamples();
  for (int fit = 1;; ++fit)
  {
    this->Fit(model);
    model.Fits = fit;
    const std::vector<Check> off = this->Measure(model);
    if (off.empty() || fit == MaxFits || this->Evaluations >= this->Settings.MaxEvaluations)
    {
      break;
    }
    this->Promote(off);
  }
  model.Evaluations = this->Evaluations;
  return model;
}
} // namespace

TransferFunctionModel ModelTransferFunction(
  const TransferFunctionSource& source, const TransferFunctionModelSettings& settings)
{
  TransferFunctionModelSettings sorted = settings;
  std::sort(sorted.ExactNodes.begin(), sorted.ExactNodes.end());
  Modeller modeller(source, sorted);
  return modeller.Run();
}

void EvaluateTransferFunctionModel(const TransferFunctionModel& model, double s, double values[4])
{
  const auto& nodes = model.Nodes;
  if (nodes.empty())
  {
    values[0] = values[1] = values[2] = values[3] = 0.0;
    return;
  }
  // The first node above s; at a jump's scalar the upper node's side.
  const auto upper = std::upper_bound(nodes.begin(), nodes.end(), s,
    [](double x, const TransferFunctionModel::Node& n) { return x < n.S; });
  if (upper == nodes.begin() || upper == nodes.end())
  {
    const auto& e = upper == nodes.begin() ? nodes.front() : nodes.back();
    std::copy(e.Value, e.Value + 4, values);
    return;
  }
  const auto& a = *(upper - 1);
  const auto& b = *upper;
  const double u = (s - a.S) / (b.S - a.S); // b.S > s >= a.S
  for (int c = 0; c < 4; ++c)
  {
    values[c] = a.Value[c] + u * (b.Value[c] - a.Value[c]);
  }
}

} // namespace tetspan
