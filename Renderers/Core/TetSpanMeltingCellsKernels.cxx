// SPDX-License-Identifier: BSD-3-Clause
// Melting Cells' span kernels: a back face's pixels stepped four at a time (MeltFaceMidPoint,
// MeltFaceExact) and the narrow-frame scan conversion of its spans, each operation the scalar
// step's, in the same order, so that the image is the same to the bit. This file alone is
// compiled for AVX2 (without FMA, and with no contraction of products and sums: CMakeLists.txt);
// the melter calls it only where CpuHasAvx2(), and steps the pixels one by one elsewhere. Only
// the functions declared in TetSpanMeltingCells.h leave it: a header's inline function that this
// file emitted rather than inlined would be AVX2 code that the linker may keep for every caller.
#include "TetSpanMeltingCells.h"

#include "TetSpanExp.h"

#include <algorithm>

#if TETSPAN_AVX2
#ifndef __AVX2__
#error "TetSpanMeltingCellsKernels.cxx is to be compiled for AVX2 (-mavx2)"
#endif
#include <immintrin.h>

namespace tetspan
{
namespace mc
{

namespace
{
/// Transposes the 4x4 block of rows a, b, c, d (its own inverse).
inline void Transpose4(__m256d& a, __m256d& b, __m256d& c, __m256d& d)
{
  const __m256d t0 = _mm256_unpacklo_pd(a, b), t1 = _mm256_unpackhi_pd(a, b);
  const __m256d t2 = _mm256_unpacklo_pd(c, d), t3 = _mm256_unpackhi_pd(c, d);
  a = _mm256_permute2f128_pd(t0, t2, 0x20);
  b = _mm256_permute2f128_pd(t1, t3, 0x20);
  c = _mm256_permute2f128_pd(t0, t2, 0x31);
  d = _mm256_permute2f128_pd(t1, t3, 0x31);
}

/// The lanes where a `Predicate` b (an immediate for the comparison: a template argument).
template <int Predicate>
inline int LanesWhere(__m256d a, __m256d b)
{
  return _mm256_movemask_pd(_mm256_cmp_pd(a, b, Predicate));
}

inline __m256d Splat(double v)
{
  return _mm256_set1_pd(v);
}

/// All ones in the lanes set in `lanes` (a blend mask), from a table: built from the bits each
/// time, it cost a tenth of the kernel.
inline __m256d LaneMask(int lanes)
{
  alignas(32) static const int64_t masks[16][4] = { { 0, 0, 0, 0 }, { -1, 0, 0, 0 },
    { 0, -1, 0, 0 }, { -1, -1, 0, 0 }, { 0, 0, -1, 0 }, { -1, 0, -1, 0 }, { 0, -1, -1, 0 },
    { -1, -1, -1, 0 }, { 0, 0, 0, -1 }, { -1, 0, 0, -1 }, { 0, -1, 0, -1 }, { -1, -1, 0, -1 },
    { 0, 0, -1, -1 }, { -1, 0, -1, -1 }, { 0, -1, -1, -1 }, { -1, -1, -1, -1 } };
  return _mm256_load_pd(reinterpret_cast<const double*>(masks[lanes & 15]));
}

/// OneMinusExpNeg of the lanes set in `lanes`, bit for bit: the same series and range reduction
/// (TetSpanExp.h), operation by operation (no FMA in this target); the scalar function on the
/// lanes it answers otherwise (opaque, negative, NaN).
inline __m256d OneMinusExpNeg4(__m256d x, int lanes)
{
  const __m256d ax = _mm256_andnot_pd(_mm256_set1_pd(-0.0), x);
  const int shortLanes = LanesWhere<_CMP_LE_OQ>(ax, _mm256_set1_pd(ExpShortSeriesLimit));
  const int seriesLanes = LanesWhere<_CMP_LE_OQ>(ax, _mm256_set1_pd(ExpSeriesLimit));
  const double* a = OneMinusExpNegTerms;
  const __m256d x2 = x * x, x4 = x2 * x2;
  const __m256d p0 = (Splat(a[0]) + Splat(a[1]) * x) + (Splat(a[2]) + Splat(a[3]) * x) * x2;
  const __m256d p1 = (Splat(a[4]) + Splat(a[5]) * x) + (Splat(a[6]) + Splat(a[7]) * x) * x2;
  __m256d r = x * (p0 + p1 * x4);
  if (lanes & seriesLanes & ~shortLanes)
  {
    const __m256d x8 = x4 * x4;
    const __m256d p2 = (Splat(a[8]) + Splat(a[9]) * x) + (Splat(a[10]) + Splat(a[11]) * x) * x2;
    r = _mm256_blendv_pd(x * ((p0 + p1 * x4) + p2 * x8), r, LaneMask(shortLanes));
  }
  const int beyondLanes = lanes & ~seriesLanes;
  if (!beyondLanes)
  {
    return r;
  }
  // OneMinusExpNegReduced, where it applies.
  const int reducedLanes = beyondLanes & LanesWhere<_CMP_GT_OQ>(x, _mm256_setzero_pd()) &
    LanesWhere<_CMP_LT_OQ>(x, Splat(ExpOpaqueLimit));
  if (reducedLanes)
  {
    const __m128i k = _mm256_cvttpd_epi32(x * Splat(ExpInvLn2) + Splat(0.5));
    const __m256d dk = _mm256_cvtepi32_pd(k);
    const __m256d t = (x - dk * Splat(ExpLn2Hi)) - dk * Splat(ExpLn2Lo);
    const __m256d scale = _mm256_castsi256_pd(_mm256_slli_epi64(
      _mm256_sub_epi64(_mm256_set1_epi64x(1023), _mm256_cvtepi32_epi64(k)), 52));
    const double* e = ExpNegTerms;
    const __m256d t2 = t * t, t4 = t2 * t2, t8 = t4 * t4;
    const __m256d q0 = (Splat(e[1]) + Splat(e[2]) * t) + (Splat(e[3]) + Splat(e[4]) * t) * t2;
    const __m256d q1 = (Splat(e[5]) + Splat(e[6]) * t) + (Splat(e[7]) + Splat(e[8]) * t) * t2;
    const __m256d q2 = (Splat(e[9]) + Splat(e[10]) * t) + (Splat(e[11]) + Splat(e[12]) * t) * t2;
    const __m256d minusOne = t * ((q0 + q1 * t4) + (q2 + Splat(e[13]) * t4) * t8);
    r = _mm256_blendv_pd(
      r, (Splat(1.0) - scale) - scale * minusOne, LaneMask(reducedLanes));
  }
  if (const int otherLanes = beyondLanes & ~reducedLanes)
  {
    // Opaque (1), and negative or NaN optical depths (the scalar function's own answer).
    alignas(32) double xs[4], rs[4];
    _mm256_store_pd(xs, x);
    _mm256_store_pd(rs, r);
    for (int l = 0; l < 4; ++l)
    {
      if (otherLanes & (1 << l))
      {
        rs[l] = OneMinusExpNeg(xs[l]);
      }
    }
    r = _mm256_load_pd(rs);
  }
  return r;
}

/// column[i] in each lane, index holding floats 2i and 2i + 1 (the two halves of double i).
inline __m256d PickLanes(const double* column, __m256i index)
{
  return _mm256_castps_pd(
    _mm256_permutevar8x32_ps(_mm256_castpd_ps(_mm256_load_pd(column)), index));
}

/// The transfer-function piece of each lane of `lanes` at scalar v, as FindLowInterval finds it
/// (S_i <= v < S_i+1 inside the node range): its start node and slopes, and its end node's
/// scalar. Inside: the lanes that have one; the other lanes are garbage.
struct LanePieces
{
  int Inside;
  __m256d S, NextS, R, G, B, Tau, DR, DG, DB, DTau;
};

/// LanePieces from the four-lane table (a count of comparisons with its nodes and a
/// permutation) or, for longer functions, FindLowInterval per lane.
inline LanePieces FindPieces(
  const TransferFunction& tf, const LaneTable& table, __m256d v, int lanes)
{
  LanePieces p;
  if (table.Valid)
  {
    p.Inside = lanes & LanesWhere<_CMP_GE_OQ>(v, Splat(table.FirstS)) &
      LanesWhere<_CMP_LT_OQ>(v, Splat(table.LastS));
    // Each comparison true is -1 in its lane: the piece is minus the sum.
    __m256i count = _mm256_setzero_si256();
    for (int q = 0; q < table.Interior; ++q)
    {
      count = _mm256_add_epi64(count,
        _mm256_castpd_si256(_mm256_cmp_pd(Splat(table.InteriorS[q]), v, _CMP_LE_OQ)));
    }
    const __m256i piece = _mm256_sub_epi64(_mm256_setzero_si256(), count);
    // Double i of a table is floats 2i and 2i + 1.
    const __m256i twice =
      _mm256_slli_epi32(_mm256_or_si256(piece, _mm256_slli_epi64(piece, 32)), 1);
    const __m256i index = _mm256_add_epi32(twice, _mm256_set_epi32(1, 0, 1, 0, 1, 0, 1, 0));
    p.S = PickLanes(table.S, index);
    p.NextS = PickLanes(table.NextS, index);
    p.R = PickLanes(table.R, index);
    p.G = PickLanes(table.G, index);
    p.B = PickLanes(table.B, index);
    p.Tau = PickLanes(table.Tau, index);
    p.DR = PickLanes(table.DR, index);
    p.DG = PickLanes(table.DG, index);
    p.DB = PickLanes(table.DB, index);
    p.DTau = PickLanes(table.DTau, index);
    return p;
  }
  alignas(32) double vs[4], starts[4], nexts[4];
  _mm256_store_pd(vs, v);
  static const double zeros[4] = { 0.0, 0.0, 0.0, 0.0 };
  const double* node[4]; // each lane's piece: R, G, B, Tau of its start, and its slopes
  const double* slope[4];
  p.Inside = 0;
  for (int l = 0; l < 4; ++l)
  {
    const int i = (lanes & (1 << l)) ? tf.FindLowInterval(vs[l]) : -1;
    p.Inside |= i >= 0 ? (1 << l) : 0;
    node[l] = i >= 0 ? &tf.PieceStart(i).R : zeros;
    slope[l] = i >= 0 ? &tf.PieceSlope(i).R : zeros;
    starts[l] = i >= 0 ? tf.PieceStart(i).S : 0.0;
    nexts[l] = i >= 0 ? tf.PieceStart(i + 1).S : 0.0;
  }
  p.R = _mm256_loadu_pd(node[0]);
  p.G = _mm256_loadu_pd(node[1]);
  p.B = _mm256_loadu_pd(node[2]);
  p.Tau = _mm256_loadu_pd(node[3]);
  Transpose4(p.R, p.G, p.B, p.Tau);
  p.DR = _mm256_loadu_pd(slope[0]);
  p.DG = _mm256_loadu_pd(slope[1]);
  p.DB = _mm256_loadu_pd(slope[2]);
  p.DTau = _mm256_loadu_pd(slope[3]);
  Transpose4(p.DR, p.DG, p.DB, p.DTau);
  p.S = _mm256_load_pd(starts);
  p.NextS = _mm256_load_pd(nexts);
  return p;
}

/**
 * TransferFunction::Evaluate at the lanes of `lanes` of mid, bit for bit: its in-piece arithmetic
 * (EvaluateInPiece) on four lanes, each lane's piece the one Evaluate finds (FindPieces); lanes
 * outside the nodes (or NaN) call Evaluate. The other lanes are garbage.
 */
inline void EvaluateMidPoints(const TransferFunction& tf, const LaneTable& table,
  __m256d mid, int lanes, __m256d& r, __m256d& g, __m256d& b, __m256d& tau)
{
  const LanePieces p = FindPieces(tf, table, mid, lanes);
  const int outside = lanes & ~p.Inside;
  // EvaluateInPiece: ds = s - S_i, then start + ds * slope per channel.
  const __m256d ds = mid - p.S;
  r = p.R + ds * p.DR;
  g = p.G + ds * p.DG;
  b = p.B + ds * p.DB;
  tau = p.Tau + ds * p.DTau;
  if (outside)
  {
    alignas(32) double ms[4], v[4][4];
    _mm256_store_pd(ms, mid);
    _mm256_store_pd(v[0], r);
    _mm256_store_pd(v[1], g);
    _mm256_store_pd(v[2], b);
    _mm256_store_pd(v[3], tau);
    for (int l = 0; l < 4; ++l)
    {
      if (outside & (1 << l))
      {
        double rgbTau[4];
        tf.Evaluate(ms[l], rgbTau);
        for (int q = 0; q < 4; ++q)
        {
          v[q][l] = rgbTau[q];
        }
      }
    }
    r = _mm256_load_pd(v[0]);
    g = _mm256_load_pd(v[1]);
    b = _mm256_load_pd(v[2]);
    tau = _mm256_load_pd(v[3]);
  }
}

/**
 * SegmentIntegrator::IntegrateAs(Exact, s, s1, z lengthPerDepth, z1 lengthPerDepth) for the
 * lanes of `lanes` (their length > 0, scalars not NaN), bit for bit: where the segment stays in
 * one interval (FindLowInterval, IsOnePiece) and its piece is thin (CompositePiece's test), the
 * lane takes ThinPiece and CompositePieceTerms on four lanes; the others IntegrateExact, each on
 * its own accumulator. Returns the pieces integrated.
 */
inline int64_t IntegrateExactLanes(const TransferFunction& tf, const LaneTable& table,
  const SegmentIntegrator& integrator, int lanes, __m256d z, __m256d s, __m256d lengthPerDepth,
  __m256d z1, __m256d s1, __m256d length, __m256d& r, __m256d& g, __m256d& b, __m256d& t)
{
  // std::min(s, s1) and std::max(s, s1), as the integrator takes them.
  const __m256d lo = _mm256_min_pd(s1, s), hi = _mm256_max_pd(s1, s);
  const LanePieces p = FindPieces(tf, table, lo, lanes);
  const int onePiece = p.Inside & LanesWhere<_CMP_GE_OQ>(p.NextS, hi);
  // CompositePiece: Depth (std::max(x, 0.0) and std::max(a, a + 2 b) as max_pd(0, x) and
  // max_pd(a + 2 b, a): the same operand on ties and NaN), then the thin test.
  const __m256d ds0 = s - p.S, ds = s1 - s;
  const __m256d tau = p.Tau + ds0 * p.DTau;
  const __m256d tau0 = _mm256_max_pd(_mm256_setzero_pd(), tau);
  const __m256d tau1 = _mm256_max_pd(_mm256_setzero_pd(), tau + ds * p.DTau);
  const __m256d a = tau0 * length, half = Splat(0.5) * (tau1 - tau0) * length;
  const __m256d depth = _mm256_max_pd(a + Splat(2.0) * half, a);
  const int thin = onePiece & LanesWhere<_CMP_LE_OQ>(depth, Splat(ThinPieceSlope));
  if (thin)
  {
    __m256d j, transmittance;
    ThinPiece(a, half, j, transmittance);
    const __m256d opacity = Splat(1.0) - transmittance;
    const __m256d w0 = t * opacity;
    const __m256d w1 = t * (opacity * ds0 + (j - transmittance) * ds);
    const __m256d mask = LaneMask(thin);
    r = _mm256_blendv_pd(r, r + (w0 * p.R + w1 * p.DR), mask);
    g = _mm256_blendv_pd(g, g + (w0 * p.G + w1 * p.DG), mask);
    b = _mm256_blendv_pd(b, b + (w0 * p.B + w1 * p.DB), mask);
    t = _mm256_blendv_pd(t, t * transmittance, mask);
  }
  int64_t pieces = __builtin_popcount(thin);
  if (const int other = lanes & ~thin)
  {
    alignas(32) double zs[4], ss[4], ls[4], z1s[4], s1s[4], v[4][4];
    _mm256_store_pd(zs, z);
    _mm256_store_pd(ss, s);
    _mm256_store_pd(ls, lengthPerDepth);
    _mm256_store_pd(z1s, z1);
    _mm256_store_pd(s1s, s1);
    _mm256_store_pd(v[0], r);
    _mm256_store_pd(v[1], g);
    _mm256_store_pd(v[2], b);
    _mm256_store_pd(v[3], t);
    for (int l = 0; l < 4; ++l)
    {
      if (other & (1 << l))
      {
        RayAccumulator acc;
        acc.R = v[0][l];
        acc.G = v[1][l];
        acc.B = v[2][l];
        acc.T = v[3][l];
        pieces += integrator.IntegrateExact(ss[l], s1s[l], zs[l] * ls[l], z1s[l] * ls[l], acc);
        v[0][l] = acc.R;
        v[1][l] = acc.G;
        v[2][l] = acc.B;
        v[3][l] = acc.T;
      }
    }
    r = _mm256_load_pd(v[0]);
    g = _mm256_load_pd(v[1]);
    b = _mm256_load_pd(v[2]);
    t = _mm256_load_pd(v[3]);
  }
  return pieces;
}
} // namespace

LaneTable MakeLaneTable(const TransferFunction& tf)
{
  LaneTable t;
  const int n = static_cast<int>(tf.GetNodes().size());
  if (n < 2 || n > 5)
  {
    return t;
  }
  t.Valid = true;
  t.Interior = n - 2;
  t.FirstS = tf.GetNodes().front().S;
  t.LastS = tf.GetNodes().back().S;
  for (int i = 0; i < n - 1; ++i)
  {
    const TransferFunction::Node& a = tf.PieceStart(i);
    const TransferFunction::Slope& d = tf.PieceSlope(i);
    t.S[i] = a.S;
    t.R[i] = a.R;
    t.G[i] = a.G;
    t.B[i] = a.B;
    t.Tau[i] = a.Tau;
    t.DR[i] = d.R;
    t.DG[i] = d.G;
    t.DB[i] = d.B;
    t.DTau[i] = d.Tau;
    t.NextS[i] = tf.PieceStart(i + 1).S;
    if (i > 0)
    {
      t.InteriorS[i - 1] = a.S;
    }
  }
  return t;
}

void NarrowTriangleSpans(const ProjectedVertex* pv, int32_t u, int32_t v, int32_t w,
  const PixelBox& box, FaceSpanAppender& emitSpan)
{
  const int64_t px0 = PixelCenterFixed(static_cast<int>(box.I0));
  const int64_t py0 = PixelCenterFixed(static_cast<int>(box.J0));
  const int32_t from[3] = { u, v, w }, to[3] = { v, w, u };
  const int vectors = static_cast<int>((box.I1 - box.I0) / 4 + 1);
  __m256i value[3][NarrowSpanColumns / 4], stepY[3];
  for (int k = 0; k < 3; ++k)
  {
    // The scan conversion's own edge (value at the box's first pixel, steps, tie-break), less
    // one where the tie is outside: a pixel is inside where all three are >= 0, so the sign bit
    // of their OR is the test.
    detail::DirectedEdge<int64_t> edge;
    edge.Setup(pv, from[k], to[k], px0, py0);
    const int64_t stepX = edge.StepX;
    // Vector adds: columns past the box may leave the frame's exact range, harmlessly (masked),
    // but a scalar overflow would be undefined.
    value[k][0] = _mm256_add_epi64(_mm256_set1_epi64x(edge.TieInside ? edge.E : edge.E - 1),
      _mm256_setr_epi64x(0, stepX, 2 * stepX, 3 * stepX));
    for (int c = 1; c < vectors; ++c)
    {
      value[k][c] = _mm256_add_epi64(value[k][c - 1], _mm256_set1_epi64x(4 * stepX));
    }
    stepY[k] = _mm256_set1_epi64x(edge.StepY);
  }
  const uint32_t columns = box.I1 - box.I0 >= 31 ? ~0u : (1u << (box.I1 - box.I0 + 1)) - 1;
  for (int64_t j = box.J0; j <= box.J1; ++j)
  {
    uint32_t outside = 0;
    for (int c = 0; c < vectors; ++c)
    {
      const __m256i any = _mm256_or_si256(value[0][c], _mm256_or_si256(value[1][c], value[2][c]));
      outside |= static_cast<uint32_t>(_mm256_movemask_pd(_mm256_castsi256_pd(any))) << (4 * c);
      for (int k = 0; k < 3; ++k)
      {
        value[k][c] = _mm256_add_epi64(value[k][c], stepY[k]);
      }
    }
    const uint32_t inside = ~outside & columns;
    if (inside)
    {
      emitSpan(static_cast<int>(j), static_cast<int>(box.I0 + __builtin_ctz(inside)),
        static_cast<int>(box.I0 + 31 - __builtin_clz(inside)));
    }
  }
}

namespace
{
/**
 * The kernels' common part: the face's pixels four at a time, their exits on its plane, the
 * termination test and the stores. `integrate(lanes, z, s, lengthPerDepth, z1, s1, length, r,
 * g, b, t)` composites the segments of the lanes set in `lanes` into the accumulators (r, g, b,
 * t: the four lanes' channels) and returns the pieces.
 */
template <typename Integrate>
TETSPAN_STEP_INLINE int MeltFaceLanes(PixelState* tilePixels, const FacePixels& face,
  int32_t cell, int32_t next, const FaceInterpolator::AffineTerms& plane,
  double terminationAlpha, StoppedPixel* ends, FaceCounts& counts, Integrate integrate)
{
  const __m256d planeX = _mm256_set1_pd(plane.AX), planeY = _mm256_set1_pd(plane.AY);
  const __m256d z0 = _mm256_set1_pd(plane.Z0), zx = _mm256_set1_pd(plane.ZX);
  const __m256d zy = _mm256_set1_pd(plane.ZY), s0 = _mm256_set1_pd(plane.S0);
  const __m256d sx = _mm256_set1_pd(plane.SX), sy = _mm256_set1_pd(plane.SY);
  const __m256i nextCodes = _mm256_set1_epi32(next);
  const int32_t* columns = face.Column.data();
  const int32_t* rows = face.Row.data();
  const int32_t* offsets = face.Offset.data();
  const int n = face.Count;
  int numEnds = 0;
  // Counted in registers: the vector stores below may alias anything.
  int64_t intersections = 0, samples = 0, terminatedRays = 0, skippedOpaque = 0;
  for (int k = 0; k < n; k += 4)
  {
    const int m = std::min(4, n - k);
    PixelState* lane[4];
    for (int l = 0; l < 4; ++l)
    {
      lane[l] = tilePixels + offsets[k + l]; // past the end: the last pixel, never stored
    }
    const int inSpan = (1 << m) - 1;
    const __m128i codes =
      _mm_set_epi32(lane[3]->Code, lane[2]->Code, lane[1]->Code, lane[0]->Code);
    // cell >= 0: finished pixels never match.
    const int active = inSpan &
      _mm_movemask_ps(_mm_castsi128_ps(
        _mm_cmpeq_epi32(_mm_srai_epi32(codes, 2), _mm_set1_epi32(cell))));
    if (active != inSpan) // an active lane is not opaque
    {
      skippedOpaque += __builtin_popcount(inSpan &
        _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(codes, _mm_set1_epi32(PixelOpaque)))));
    }
    if (active == 0)
    {
      continue;
    }
    intersections += __builtin_popcount(active);
    __m256d r = _mm256_load_pd(&lane[0]->Acc.R), g = _mm256_load_pd(&lane[1]->Acc.R);
    __m256d b = _mm256_load_pd(&lane[2]->Acc.R), t = _mm256_load_pd(&lane[3]->Acc.R);
    Transpose4(r, g, b, t);
    __m256d z = _mm256_load_pd(&lane[0]->Z), s = _mm256_load_pd(&lane[1]->Z);
    __m256d lengthPerDepth = _mm256_load_pd(&lane[2]->Z), rest = _mm256_load_pd(&lane[3]->Z);
    Transpose4(z, s, lengthPerDepth, rest); // rest: Code and Frag
    // FaceInterpolator's plane at the pixel centres, then ClampExit and IntegrateAs's length.
    const __m256d dx = (_mm256_cvtepi32_pd(_mm_loadu_si128(
                          reinterpret_cast<const __m128i*>(columns + k))) +
                         0.5) -
      planeX;
    const __m256d dy =
      (_mm256_cvtepi32_pd(_mm_loadu_si128(reinterpret_cast<const __m128i*>(rows + k))) + 0.5) -
      planeY;
    const __m256d zExit = z0 + (zx * dx + zy * dy);
    const __m256d s1 = s0 + (sx * dx + sy * dy);
    const __m256d z1 = _mm256_blendv_pd(zExit, z, _mm256_cmp_pd(zExit, z, _CMP_LT_OQ));
    const __m256d length = z1 * lengthPerDepth - z * lengthPerDepth;
    const int lanes = active & LanesWhere<_CMP_ORD_Q>(s, s1) &
      LanesWhere<_CMP_GT_OQ>(length, _mm256_setzero_pd());
    if (lanes)
    {
      samples += integrate(lanes, z, s, lengthPerDepth, z1, s1, length, r, g, b, t);
    }
    const int terminated = active &
      LanesWhere<_CMP_GE_OQ>(_mm256_set1_pd(1.0) - t, _mm256_set1_pd(terminationAlpha));
    terminatedRays += __builtin_popcount(terminated);
    // The pixels that go on take the exit and the neighbour's code; the others keep theirs.
    const int goOn = next >= 0 ? active & ~terminated : 0;
    const __m256d goOnMask = LaneMask(goOn);
    const __m256d zOut = _mm256_blendv_pd(z, z1, goOnMask);
    const __m256d sOut = _mm256_blendv_pd(s, s1, goOnMask);
    __m256d restOut = _mm256_blendv_pd(rest,
      _mm256_castsi256_pd(_mm256_blend_epi32(_mm256_castpd_si256(rest), nextCodes, 0x55)),
      goOnMask);
    __m256d zRow = zOut, sRow = sOut, lRow = lengthPerDepth;
    Transpose4(r, g, b, t);
    Transpose4(zRow, sRow, lRow, restOut);
    const __m256d accRows[4] = { r, g, b, t }, posRows[4] = { zRow, sRow, lRow, restOut };
    if (m == 4)
    {
      for (int l = 0; l < 4; ++l) // unrolled
      {
        _mm256_store_pd(&lane[l]->Acc.R, accRows[l]);
        _mm256_store_pd(&lane[l]->Z, posRows[l]);
      }
    }
    else
    {
      for (int l = 0; l < m; ++l)
      {
        _mm256_store_pd(&lane[l]->Acc.R, accRows[l]);
        _mm256_store_pd(&lane[l]->Z, posRows[l]);
      }
    }
    if (const int stopped = active & ~goOn)
    {
      alignas(32) double z1s[4];
      _mm256_store_pd(z1s, z1);
      for (int l = 0; l < m; ++l)
      {
        if (stopped & (1 << l))
        {
          ends[numEnds++] = { columns[k + l], rows[k + l], (terminated & (1 << l)) != 0,
            z1s[l] };
        }
      }
    }
  }
  counts.Intersections += intersections;
  counts.Samples += samples;
  counts.Terminated += terminatedRays;
  counts.SkippedOpaque += skippedOpaque;
  return numEnds;
}
} // namespace

int MeltFaceMidPoint(PixelState* tilePixels, const FacePixels& face, int32_t cell,
  int32_t next, const FaceInterpolator::AffineTerms& plane, const TransferFunction& tf,
  const LaneTable& table, double terminationAlpha, StoppedPixel* ends, FaceCounts& counts)
{
  return MeltFaceLanes(tilePixels, face, cell, next, plane, terminationAlpha, ends, counts,
    [&](int lanes, __m256d, __m256d s, __m256d, __m256d, __m256d s1,
      __m256d length, __m256d& r, __m256d& g, __m256d& b, __m256d& t) TETSPAN_LAMBDA_INLINE {
      __m256d cr, cg, cb, tau;
      EvaluateMidPoints(tf, table, _mm256_set1_pd(0.5) * (s + s1), lanes, cr, cg, cb, tau);
      const int composite = lanes & LanesWhere<_CMP_GT_OQ>(tau, _mm256_setzero_pd());
      if (composite)
      {
        const __m256d w = t * OneMinusExpNeg4(tau * length, composite);
        const __m256d mask = LaneMask(composite);
        r = _mm256_blendv_pd(r, r + w * cr, mask);
        g = _mm256_blendv_pd(g, g + w * cg, mask);
        b = _mm256_blendv_pd(b, b + w * cb, mask);
        t = _mm256_blendv_pd(t, t - w, mask);
      }
      return static_cast<int64_t>(__builtin_popcount(lanes));
    });
}

int MeltFaceExact(PixelState* tilePixels, const FacePixels& face, int32_t cell, int32_t next,
  const FaceInterpolator::AffineTerms& plane, const SegmentIntegrator& integrator,
  const LaneTable& table, double terminationAlpha, StoppedPixel* ends, FaceCounts& counts)
{
  const TransferFunction& tf = integrator.GetTransferFunction();
  return MeltFaceLanes(tilePixels, face, cell, next, plane, terminationAlpha, ends, counts,
    [&](int lanes, __m256d z, __m256d s, __m256d lengthPerDepth,
      __m256d z1, __m256d s1, __m256d length, __m256d& r, __m256d& g, __m256d& b,
      __m256d& t) TETSPAN_LAMBDA_INLINE {
      return IntegrateExactLanes(
        tf, table, integrator, lanes, z, s, lengthPerDepth, z1, s1, length, r, g, b, t);
    });
}

} // namespace mc
} // namespace tetspan

#endif
