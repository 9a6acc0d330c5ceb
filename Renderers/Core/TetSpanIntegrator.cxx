// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanIntegrator.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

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

#if TETSPAN_AVX2
bool CpuHasAvx2()
{
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#endif
#if TETSPAN_AVX512
bool CpuHasAvx512()
{
  static const bool has = __builtin_cpu_supports("avx512f") &&
    __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&
    __builtin_cpu_supports("avx512bw");
  return has;
}
#endif

void ThinPieces(const double* a, const double* b, double* j, double* transmittance, int n)
{
  int i = 0;
  for (; i + 1 < n; i += 2)
  {
    ThinPiecePair(a[i], b[i], a[i + 1], b[i + 1], j + i, transmittance + i);
  }
  if (i < n)
  {
    ThinPiece(a[i], b[i], j[i], transmittance[i]);
  }
}

SegmentIntegrator::SegmentIntegrator(
  const TransferFunction& tf, SamplingMode mode, double sampleDistance, bool vectorKernels)
  : TF(tf)
  , Mode(mode)
  , SampleDistance(sampleDistance > 0.0 ? sampleDistance : 1.0)
  , Batch(ThinPieces)
{
#if TETSPAN_AVX2
  if (vectorKernels && CpuHasAvx2())
  {
    this->Batch = ThinPiecesAvx2;
  }
#else
  (void)vectorKernels;
#endif
}

bool SegmentIntegrator::UsesAvx2() const
{
#if TETSPAN_AVX2
  return this->Batch == ThinPiecesAvx2;
#else
  return false;
#endif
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
  double length, RayAccumulator& acc)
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

void SegmentIntegrator::CompositeThickPiece(const TransferFunction::Node& n,
  const TransferFunction::Slope& d, double ds0, double ds, double a, double b,
  RayAccumulator& acc)
{
  // The optical depth grows by more than MaxThinSplits * ThinPieceSlope, so T > 0.2 and
  // 1 - e^-T has no cancellation.
  const double t = a + b;
  const double transmittance = ExpNeg(t);
  const double opacity = 1.0 - transmittance;
  // Constant tau (GaussianIntegral's test): J = (1 - e^-T) / T, with no second exponential.
  const double j = std::fabs(b) <= 1e-12 * a ? opacity / t : GaussianIntegral(a, b);
  CompositePieceTerms(n, d, ds0, ds, j, transmittance, acc);
}

void SegmentIntegrator::CompositeOutside(
  int k, double sa, double sb, double length, RayAccumulator& acc) const
{
  // Outside the node range the transfer function holds one value per side (whatever it is):
  // a piece of constant colour and tau.
  double v[4];
  this->TF.EvaluateInInterval(k, 0.5 * (sa + sb), v);
  const TransferFunction::Node held = { sa, v[0], v[1], v[2], v[3] };
  const TransferFunction::Slope flat = { 0.0, 0.0, 0.0, 0.0 };
  CompositePiece(held, flat, 0.0, sb - sa, length, acc);
}

template <SamplingMode M>
int SegmentIntegrator::IntegrateSegmentsAs(const RaySegment* segments, int n,
  double terminationAlpha, RayAccumulator& acc, int64_t& samples, bool& terminated) const
{
  for (int q = 0; q < n; ++q)
  {
    const RaySegment& g = segments[q];
    if (!std::isnan(g.S0) && !std::isnan(g.S1))
    {
      samples += this->IntegrateAs(M, g.S0, g.S1, g.T0, g.T1, acc);
    }
    if (acc.Alpha() >= terminationAlpha)
    {
      terminated = true;
      return q + 1;
    }
  }
  terminated = false;
  return n;
}

template <>
int SegmentIntegrator::IntegrateSegmentsAs<SamplingMode::Exact>(const RaySegment* segments,
  int n, double terminationAlpha, RayAccumulator& acc, int64_t& samples, bool& terminated) const
{
  // A batch at a time. First the pieces of IntegrateAs' usual segments, one thin piece inside an
  // interval or two across one node (IntegrateOneNode's), whose series then run together in the
  // vector kernel's lanes (Batch: ThinPiece's results to the bit); then every segment in ray
  // order, those with their J and transmittance at hand, the others as IntegrateAs takes them.
  constexpr int BatchSize = 16;
  constexpr int Other = 0, OnePiece = 1, OneNode = 2;
  double pa[2 * BatchSize], pb[2 * BatchSize], pj[2 * BatchSize], pt[2 * BatchSize];
  int kind[BatchSize], interval[BatchSize];
  OneNodeSplit split[BatchSize];
  for (int q0 = 0; q0 < n; q0 += BatchSize)
  {
    const int m = std::min(BatchSize, n - q0);
    const RaySegment* batch = segments + q0;
    int lanes = 0;
    for (int q = 0; q < m; ++q)
    {
      const RaySegment& g = batch[q];
      const double length = g.T1 - g.T0;
      kind[q] = Other;
      const bool visible = !std::isnan(g.S0) && !std::isnan(g.S1);
      const int i =
        visible && length > 0.0 ? this->TF.FindLowInterval(std::min(g.S0, g.S1)) : -1;
      if (i < 0)
      {
        continue;
      }
      const double hi = std::max(g.S0, g.S1);
      if (this->TF.IsOnePiece(i, hi))
      {
        const TransferFunction::Node& node = this->TF.PieceStart(i);
        const PieceDepth p =
          Depth(node, this->TF.PieceSlope(i), g.S0 - node.S, g.S1 - g.S0, length);
        if (p.Slope <= ThinPieceSlope)
        {
          kind[q] = OnePiece;
          interval[q] = i;
          pa[lanes] = p.A;
          pb[lanes++] = p.B;
        }
      }
      else if (this->TF.IsOneNode(i, hi))
      {
        const OneNodeSplit& p = split[q] = this->SplitAtNode(g.S0, g.S1, length, i);
        PieceDepth da, db;
        if (ThinPair(p, da, db))
        {
          kind[q] = OneNode;
          pa[lanes] = da.A;
          pb[lanes++] = da.B;
          pa[lanes] = db.A;
          pb[lanes++] = db.B;
        }
      }
    }
    const int vectors = (lanes + 3) & ~3; // whole vectors: the lanes past the last take depth 0
    std::fill(pa + lanes, pa + vectors, 0.0);
    std::fill(pb + lanes, pb + vectors, 0.0);
    this->Batch(pa, pb, pj, pt, vectors);
    int lane = 0;
    for (int q = 0; q < m; ++q)
    {
      const RaySegment& g = batch[q];
      if (kind[q] == OnePiece)
      {
        const TransferFunction::Node& node = this->TF.PieceStart(interval[q]);
        CompositePieceTerms(node, this->TF.PieceSlope(interval[q]), g.S0 - node.S, g.S1 - g.S0,
          pj[lane], pt[lane], acc);
        lane += 1;
        samples += 1;
      }
      else if (kind[q] == OneNode)
      {
        const OneNodeSplit& p = split[q];
        CompositePieceTerms(*p.Na, *p.Da, p.Ds0a, p.Dsa, pj[lane], pt[lane], acc);
        CompositePieceTerms(*p.Nb, *p.Db, p.Ds0b, p.Dsb, pj[lane + 1], pt[lane + 1], acc);
        lane += 2;
        samples += 2;
      }
      else if (!std::isnan(g.S0) && !std::isnan(g.S1))
      {
        samples += this->IntegrateAs(SamplingMode::Exact, g.S0, g.S1, g.T0, g.T1, acc);
      }
      if (acc.Alpha() >= terminationAlpha)
      {
        terminated = true;
        return q0 + q + 1;
      }
    }
  }
  terminated = false;
  return n;
}

int SegmentIntegrator::IntegrateSegments(const RaySegment* segments, int n,
  double terminationAlpha, RayAccumulator& acc, int64_t& samples, bool& terminated) const
{
  switch (this->Mode)
  {
    case SamplingMode::Exact:
      return this->IntegrateSegmentsAs<SamplingMode::Exact>(
        segments, n, terminationAlpha, acc, samples, terminated);
    case SamplingMode::MidPoint:
      return this->IntegrateSegmentsAs<SamplingMode::MidPoint>(
        segments, n, terminationAlpha, acc, samples, terminated);
    default:
      return this->IntegrateSegmentsAs<SamplingMode::Equidistant>(
        segments, n, terminationAlpha, acc, samples, terminated);
  }
}

int SegmentIntegrator::IntegrateExact(
  double s0, double s1, double t0, double t1, RayAccumulator& acc) const
{
  return this->IntegrateAs(SamplingMode::Exact, s0, s1, t0, t1, acc);
}

int SegmentIntegrator::IntegrateByParts(
  double s0, double s1, double length, int low, RayAccumulator& acc) const
{
  const double hi = std::max(s0, s1);
  const int top = this->TF.FindLowInterval(hi);
  // At least one node crossed (so s1 != s0), and no jump.
  if (top <= low || !this->TF.IsContinuous(low, top))
  {
    return -1;
  }
  const TransferFunction::Node* nodes = this->TF.GetNodes().data();
  const TransferFunction::Slope* slopes = this->TF.GetSlopes().data();
  const double ds = s1 - s0, inv = 1.0 / ds;
  const bool rising = ds > 0.0;
  const int firstInterval = rising ? low : top, lastInterval = rising ? top : low;
  double v0[4], v1[4];
  this->TF.EvaluateInPiece(firstInterval, s0, v0);
  this->TF.EvaluateInPiece(lastInterval, s1, v1);
  const double tau0 = std::max(v0[3], 0.0), tau1 = std::max(v1[3], 0.0), dtau = tau1 - tau0;
  // D(u) = A u + B u^2 on u in [0, 1]; its slope A + 2 B u is tau times the length.
  const double a = tau0 * length, b = 0.5 * dtau * length;
  // The nodes crossed, m of them, and the m + 1 pieces, in ray order: node i is
  // nodes[firstNode + i * step], at u = at(i) (at(m) = 1, the segment's end); piece p, in
  // interval firstInterval + p * step, ends there. Thin pieces add up to at most m + 1 times
  // ThinPieceSlope: a deeper segment is refused before any work.
  const int m = top - low, step = rising ? 1 : -1;
  if (!(a + b <= ThinPieceSlope * (m + 1)))
  {
    return -1;
  }
  const int firstNode = rising ? low + 1 : top;
  auto at = [&](int i) TETSPAN_LAMBDA_INLINE
  { return i < m ? (nodes[firstNode + i * step].S - s0) * inv : 1.0; };
  // tau linear: every node on the line between the ends (the first one decides most refusals,
  // those of a shaped opacity function, before any work).
  auto off = [&](int i, double u) TETSPAN_LAMBDA_INLINE
  { return std::fabs(nodes[firstNode + i * step].Tau - (tau0 + u * dtau)); };
  if (!(off(0, at(0)) * length <= ByPartsTauDeviation))
  {
    return -1;
  }
  // In batches of pieces, in ray order: their ends u and ThinPiece's a, b (each piece thin, and
  // each node on the line), then their J and transmittance (Batch), then the sum over the
  // pieces of the colour's slope times the integral of 1 - e^-D over the piece,
  // h (1 - e^-D(ua) J), where e^-D(ua) is the product of the transmittances before it.
  constexpr int BatchSize = 32;
  double u[BatchSize], pa[BatchSize], pb[BatchSize], pj[BatchSize], pt[BatchSize];
  double sum[3] = { 0.0, 0.0, 0.0 }, e = 1.0, worst = 0.0, ua = 0.0;
  for (int p0 = 0; p0 <= m; p0 += BatchSize)
  {
    const int n = std::min(BatchSize, m + 1 - p0);
    double start = ua;
    for (int q = 0; q < n; ++q)
    {
      const int p = p0 + q;
      const double ub = at(p), h = ub - start;
      pa[q] = (a + 2.0 * b * start) * h;
      pb[q] = b * h * h;
      if (!(std::max(pa[q], pa[q] + 2.0 * pb[q]) <= ThinPieceSlope))
      {
        return -1;
      }
      if (p < m)
      {
        worst = std::max(worst, off(p, ub));
      }
      u[q] = ub;
      start = ub;
    }
    // Whole vectors: the lanes past the last piece take a piece of zero depth.
    const int lanes = (n + 3) & ~3;
    std::fill(pa + n, pa + lanes, 0.0);
    std::fill(pb + n, pb + lanes, 0.0);
    this->Batch(pa, pb, pj, pt, lanes);
    for (int q = 0; q < n; ++q)
    {
      const TransferFunction::Slope& d = slopes[firstInterval + (p0 + q) * step];
      const double dg = (u[q] - ua) * (1.0 - e * pj[q]);
      sum[0] += d.R * dg;
      sum[1] += d.G * dg;
      sum[2] += d.B * dg;
      e *= pt[q];
      ua = u[q];
    }
  }
  if (!(worst * length <= ByPartsTauDeviation))
  {
    return -1;
  }
  const double opacity = 1.0 - e;
  acc.R += acc.T * (v1[0] * opacity - ds * sum[0]);
  acc.G += acc.T * (v1[1] * opacity - ds * sum[1]);
  acc.B += acc.T * (v1[2] * opacity - ds * sum[2]);
  acc.T *= e;
  // The pieces of non-zero length: one per interval, the last empty when s1 lies on its node.
  return m + (nodes[top].S < hi ? 1 : 0);
}

int SegmentIntegrator::IntegrateCrossing(
  double s0, double s1, double length, int low, RayAccumulator& acc) const
{
  const double ds = s1 - s0;
  if (!std::isfinite(ds))
  {
    return 0; // NaN or infinite scalars are transparent (the renderer turns infinities to NaN)
  }
  if (low >= 0)
  {
    const int pieces = this->IntegrateByParts(s0, s1, length, low, acc);
    if (pieces >= 0)
    {
      return pieces;
    }
  }
  // Locals, so that the per-piece loop reads no vector sizes after the out-of-line calls.
  const TransferFunction::Node* nodes = this->TF.GetNodes().data();
  const TransferFunction::Slope* slopes = this->TF.GetSlopes().data();
  const int numNodes = static_cast<int>(this->TF.GetNodes().size());
  // The interval [S_k, S_k+1) that holds s0: -1 below the first node, n - 1 from the last on.
  // From low (which holds min(s0, s1) inside the node range), falling scalars scan up to s0.
  int k = low;
  if (low < 0)
  {
    k = this->TF.FindInterval(s0);
  }
  else if (ds < 0.0)
  {
    while (k + 1 < numNodes && nodes[k + 1].S <= s0)
    {
      ++k;
    }
  }
  // A thin piece waits for the next one, so that their series run as a pair (ThinPiecePair);
  // the pieces are composited in ray order all the same.
  struct Waiting
  {
    const TransferFunction::Node* N;
    const TransferFunction::Slope* D;
    double Ds0, Ds, A, B;
  } w = {};
  bool waiting = false;
  auto flush = [&]() TETSPAN_LAMBDA_INLINE
  {
    if (waiting)
    {
      CompositeThinPiece(*w.N, *w.D, w.Ds0, w.Ds, w.A, w.B, acc);
      waiting = false;
    }
  };
  // One piece of interval i (inside the node range or not), from sa to sb over `len`.
  auto piece = [&](int i, double sa, double sb, double len) TETSPAN_LAMBDA_INLINE
  {
    if (i < 0 || i >= numNodes - 1)
    {
      flush();
      this->CompositeOutside(i, sa, sb, len, acc);
      return;
    }
    const TransferFunction::Node& n = nodes[i];
    const TransferFunction::Slope& d = slopes[i];
    const double ds0 = sa - n.S, dsp = sb - sa;
    const PieceDepth p = Depth(n, d, ds0, dsp, len);
    if (!(p.Slope <= ThinPieceSlope))
    {
      flush();
      CompositeThickerPiece(n, d, ds0, dsp, len, p, acc);
    }
    else if (!waiting)
    {
      w = { &n, &d, ds0, dsp, p.A, p.B };
      waiting = true;
    }
    else
    {
      double j[2], transmittance[2];
      ThinPiecePair(w.A, w.B, p.A, p.B, j, transmittance);
      CompositePieceTerms(*w.N, *w.D, w.Ds0, w.Ds, j[0], transmittance[0], acc);
      CompositePieceTerms(n, d, ds0, dsp, j[1], transmittance[1], acc);
      waiting = false;
    }
  };
  if (ds == 0.0)
  {
    piece(k, s0, s1, length);
    flush();
    return 1;
  }
  // Consecutive intervals in ray order: each piece ends at the next node the ray reaches, the last
  // one at s1. A piece's ray distance is length * u with u = (s - s0) / ds monotonic in s, so
  // pieces never overlap; those of zero length (the empty interval of a jump, whose two sides
  // are separate pieces) are skipped. Falling scalars: when s0 lies on node k (or on a jump),
  // the pieces of interval k and of the jump's empty interval have zero length, and the walk
  // goes on to the interval under s0. One loop for both directions, compiled for each (a
  // run-time direction costs about 20 instructions a piece).
  auto walk = [&](auto direction, int first) TETSPAN_LAMBDA_INLINE
  {
    constexpr bool rising = decltype(direction)::value;
    int k = first, pieces = 0;
    double sa = s0, ta = 0.0;
    for (;; k += rising ? 1 : -1)
    {
      // The node that ends interval k in ray order: its upper node rising, its lower falling.
      const int b = rising ? k + 1 : k;
      const bool last = (rising ? b >= numNodes : b < 0) ||
        !(rising ? nodes[b].S < s1 : nodes[b].S > s1);
      const double sb = last ? s1 : nodes[b].S;
      const double tb = last ? length : length * ((sb - s0) / ds);
      if (tb > ta)
      {
        piece(k, sa, sb, tb - ta);
        ++pieces;
      }
      if (last)
      {
        return pieces;
      }
      sa = sb;
      ta = tb;
    }
  };
  const int pieces = ds > 0.0 ? walk(std::true_type(), k) : walk(std::false_type(), k);
  flush();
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
    return this->IntegrateAs(SamplingMode::Exact, s0, s1, t0, t1, acc);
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
