// SPDX-License-Identifier: BSD-3-Clause
// Melting Cells (thesis 3.5, appendix 6.2): object-space visibility ordering built on the fly by a
// topological sort over in-degrees, on the Screen, fill rule and integrators of the ray casters,
// with the cycle handling the thesis lacked. See TetSpanMeltingCells.h for the outline.
//
// Why the image is Koyamada's: a pixel's ray enters a cell through a face that covers the pixel
// (the front boundary face of its fragment, or the back face of the previous cell). Under the fill
// rule's symbolic perturbation the pixel centre is in general position, so it lies in exactly one
// back face of the cell, and that is the face whose two apex edges pass Koyamada's exit test. MC
// scan-converts that same back face (reversed to counter-clockwise) and calls the same
// InterpolateOnFace and SegmentIntegrator with the same arguments, so each pixel sees the same
// sequence of (depth, scalar) pairs, clamps, clips and integrations as in Koyamada's walk.
//
// Invariant (also after forcing a cell): when a cell is processed, every pixel it covers is either
// in it or already past it. Each pixel records the cell it is in (4 * cell + entry face); a cell
// only advances the pixels that are in it, and the Koyamada walk of the fallback advances pixels
// exactly like Koyamada does, so whatever order the cells come in, every pixel's integration is
// Koyamada's; any pixel left active when all cells are done is walked to its end.
//
// The memory variant of thesis 3.6.2 (MeltingCellsOptions::SortedExternalCells) keeps that
// invariant with one entry per pixel and no ray lists; see Admit for the order it needs and how a
// mesh that defeats it is detected.
#include "TetSpanFrameAlgorithm.h"
#include "TetSpanRaster.h"
#include "TetSpanTopology.h"
#include "TetSpanWalk.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <memory>
#include <numeric>

#if defined(__x86_64__) && defined(__GNUC__)
// Back-face spans four pixels at a time, compiled for AVX2 and chosen at run time.
#define TETSPAN_MC_AVX2 1
#define TETSPAN_AVX2 __attribute__((target("avx2")))
#include <immintrin.h>
#else
#define TETSPAN_MC_AVX2 0
#endif

namespace tetspan
{

namespace
{
/// The pixels whose centres a cell's faces can cover (the bounding box's rounding of
/// ScanConvertFrontTriangle), clipped to columns [0, width) and rows [y0, y1).
inline PixelBox CellPixelBox(
  const ProjectedVertex* pv, const int32_t* tv, int width, int y0, int y1)
{
  int64_t x0 = pv[tv[0]].FX, x1 = x0, yLo = pv[tv[0]].FY, yHi = yLo;
  for (int q = 1; q < 4; ++q)
  {
    x0 = std::min(x0, pv[tv[q]].FX);
    x1 = std::max(x1, pv[tv[q]].FX);
    yLo = std::min(yLo, pv[tv[q]].FY);
    yHi = std::max(yHi, pv[tv[q]].FY);
  }
  return { std::max<int64_t>(0, FirstPixelFrom(x0)),
    std::min<int64_t>(width - 1, LastPixelTo(x1)), std::max<int64_t>(y0, FirstPixelFrom(yLo)),
    std::min<int64_t>(y1 - 1, LastPixelTo(yHi)) };
}

// ---- Data ----
struct Frag
{
  double Depth, Scalar; // the Screen's InterpolateOnFace at the pixel centre: the segment's entry
  int32_t Face;  // tet * 4 + local face of the front boundary face
  int32_t Entry; // the tet's entry in the tile of the fragment's pixel (BuildDependencies)
};

constexpr int32_t PixelDone = -1;    // between segments (3.6.2: Z is the last exit depth)
constexpr int32_t PixelOpaque = -2;  // early ray termination: later cells skip it
constexpr int32_t PixelStopped = -3; // opaque geometry or a failed walk: nothing more to add
constexpr int32_t PixelEmpty = -4;   // 3.6.2 only: no segment has entered yet

/// The state of one pixel's ray (the thesis's first ray segment with its Sample), one cache line.
struct alignas(64) PixelState
{
  RayAccumulator Acc;
  double Z, S;           // current position: depth and scalar where the ray entered Code's cell
  double LengthPerDepth;
  int32_t Code = PixelDone; // 4 * cell + entry face, or PixelDone / PixelOpaque
  int32_t Frag;             // index (into Frags) of the current segment's fragment
};
inline bool Finished(int32_t code)
{
  return code == PixelOpaque || code == PixelStopped;
}

static_assert(offsetof(PixelState, Acc) == 0 && offsetof(PixelState, Z) == 32 &&
    offsetof(PixelState, S) == 40 && offsetof(PixelState, LengthPerDepth) == 48,
  "the span kernel loads Acc and (Z, S, LengthPerDepth) as 4 doubles each");

/// The pixels of a back face in scan order (columns, rows, and their states' offsets in the tile),
/// with room for eight past the end (where Offset repeats the last pixel's). Reserved for a whole
/// tile once, so that a span's stores check nothing.
struct FacePixels
{
  std::vector<int32_t> Column, Row, Offset;
  int Count = 0;
  void Reserve(size_t n)
  {
    if (this->Column.size() < n + 8)
    {
      const size_t size = std::max(2 * this->Column.size(), n + 8);
      this->Column.resize(size, 0);
      this->Row.resize(size, 0);
      this->Offset.resize(size, 0);
    }
  }
};

/// A pixel of a melted face whose ray did not go on into the neighbour: it terminated, or it left
/// the mesh at depth Z1 (then the melter advances it to its next segment).
struct StoppedPixel
{
  int Column, Row;
  bool Terminated;
  double Z1;
};

/// What a melted face adds to the WalkCounters.
struct FaceCounts
{
  int64_t Intersections = 0, Samples = 0, Terminated = 0, SkippedOpaque = 0;
};

#if TETSPAN_MC_AVX2
bool CpuHasAvx2()
{
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

/// Transposes the 4x4 block of rows a, b, c, d (its own inverse).
TETSPAN_AVX2 inline void Transpose4(__m256d& a, __m256d& b, __m256d& c, __m256d& d)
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
TETSPAN_AVX2 inline int LanesWhere(__m256d a, __m256d b)
{
  return _mm256_movemask_pd(_mm256_cmp_pd(a, b, Predicate));
}

TETSPAN_AVX2 inline __m256d Splat(double v)
{
  return _mm256_set1_pd(v);
}

/// All ones in the lanes set in `lanes` (a blend mask), from a table: built from the bits each
/// time, it cost a tenth of the kernel.
TETSPAN_AVX2 inline __m256d LaneMask(int lanes)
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
TETSPAN_AVX2 inline __m256d OneMinusExpNeg4(__m256d x, int lanes)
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

/// A transfer function of at most five nodes (four pieces) as four-lane tables, so that the
/// piece of each lane is a count of node comparisons and a permutation (MeltFaceMidPoint).
struct LaneTable
{
  bool Valid = false;
  int Interior = 0; // nodes strictly between the first and the last
  double FirstS = 0.0, LastS = 0.0, InteriorS[3] = { 0.0, 0.0, 0.0 };
  alignas(32) double S[4] = {}, R[4] = {}, G[4] = {}, B[4] = {}, Tau[4] = {};
  alignas(32) double DR[4] = {}, DG[4] = {}, DB[4] = {}, DTau[4] = {};
};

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
    if (i > 0)
    {
      t.InteriorS[i - 1] = a.S;
    }
  }
  return t;
}

/// column[i] in each lane, index holding floats 2i and 2i + 1 (the two halves of double i).
TETSPAN_AVX2 inline __m256d PickLanes(const double* column, __m256i index)
{
  return _mm256_castps_pd(
    _mm256_permutevar8x32_ps(_mm256_castpd_ps(_mm256_load_pd(column)), index));
}

/**
 * TransferFunction::Evaluate at the lanes of `lanes` of mid, bit for bit: its in-piece arithmetic
 * (EvaluateInPiece) on four lanes, each lane's piece the one Evaluate finds (the last node at or
 * below it: a count of comparisons with the table's nodes, else FindInterval per lane); lanes
 * outside the nodes (or NaN) call Evaluate. The other lanes are garbage.
 */
TETSPAN_AVX2 inline void EvaluateMidPoints(const TransferFunction& tf, const LaneTable& table,
  __m256d mid, int lanes, __m256d& r, __m256d& g, __m256d& b, __m256d& tau)
{
  __m256d start, dr, dg, db, dtau;
  int outside;
  if (table.Valid)
  {
    outside = lanes &
      ~(LanesWhere<_CMP_GE_OQ>(mid, Splat(table.FirstS)) &
        LanesWhere<_CMP_LT_OQ>(mid, Splat(table.LastS)));
    // Each comparison true is -1 in its lane: the piece is minus the sum.
    __m256i count = _mm256_setzero_si256();
    for (int q = 0; q < table.Interior; ++q)
    {
      count = _mm256_add_epi64(count,
        _mm256_castpd_si256(_mm256_cmp_pd(Splat(table.InteriorS[q]), mid, _CMP_LE_OQ)));
    }
    const __m256i piece = _mm256_sub_epi64(_mm256_setzero_si256(), count);
    // Double i of a table is floats 2i and 2i + 1.
    const __m256i twice =
      _mm256_slli_epi32(_mm256_or_si256(piece, _mm256_slli_epi64(piece, 32)), 1);
    const __m256i index = _mm256_add_epi32(twice, _mm256_set_epi32(1, 0, 1, 0, 1, 0, 1, 0));
    start = PickLanes(table.S, index);
    r = PickLanes(table.R, index);
    g = PickLanes(table.G, index);
    b = PickLanes(table.B, index);
    tau = PickLanes(table.Tau, index);
    dr = PickLanes(table.DR, index);
    dg = PickLanes(table.DG, index);
    db = PickLanes(table.DB, index);
    dtau = PickLanes(table.DTau, index);
  }
  else
  {
    alignas(32) double ms[4], starts[4];
    _mm256_store_pd(ms, mid);
    static const double zeros[4] = { 0.0, 0.0, 0.0, 0.0 };
    const double* node[4]; // each lane's piece: R, G, B, Tau of its start, and its slopes
    const double* slope[4];
    const int last = static_cast<int>(tf.GetNodes().size()) - 1;
    outside = 0;
    for (int l = 0; l < 4; ++l)
    {
      const int i = (lanes & (1 << l)) ? tf.FindInterval(ms[l]) : -1;
      const bool piece = i >= 0 && i < last;
      outside |= piece ? 0 : (lanes & (1 << l));
      node[l] = piece ? &tf.PieceStart(i).R : zeros;
      slope[l] = piece ? &tf.PieceSlope(i).R : zeros;
      starts[l] = piece ? tf.PieceStart(i).S : 0.0;
    }
    r = _mm256_loadu_pd(node[0]);
    g = _mm256_loadu_pd(node[1]);
    b = _mm256_loadu_pd(node[2]);
    tau = _mm256_loadu_pd(node[3]);
    Transpose4(r, g, b, tau);
    dr = _mm256_loadu_pd(slope[0]);
    dg = _mm256_loadu_pd(slope[1]);
    db = _mm256_loadu_pd(slope[2]);
    dtau = _mm256_loadu_pd(slope[3]);
    Transpose4(dr, dg, db, dtau);
    start = _mm256_load_pd(starts);
  }
  // EvaluateInPiece: ds = s - S_i, then start + ds * slope per channel.
  const __m256d ds = mid - start;
  r = r + ds * dr;
  g = g + ds * dg;
  b = b + ds * db;
  tau = tau + ds * dtau;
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

/// The widest box (columns) NarrowTriangleSpans takes: eight vectors of four a row.
constexpr int64_t NarrowSpanColumns = 32;
/// And its most vector tests (vectors a row times rows): beyond, the stepped bounds' setup costs
/// less (A/B on the three datasets: 40 against 24 and against no limit).
constexpr int64_t NarrowSpanTests = 40;

/**
 * ScanConvertFrontTriangleSpans's spans of the counter-clockwise triangle (u, v, w) in a narrow
 * frame, over its box (FrontTriangleBox) when that is at most NarrowSpanColumns wide: the same
 * exact int64 edges and tie-break (detail::DirectedEdge), each row's columns tested four at a
 * time, so the span of a row is the lowest and the highest column inside (a row of a triangle is
 * an interval). No division and no data-dependent loop, which the stepped
 * bounds' setup and the per-pixel tests cost on the many small back faces.
 */
template <typename EmitSpan>
TETSPAN_AVX2 inline void NarrowTriangleSpans(const ProjectedVertex* pv, int32_t u, int32_t v,
  int32_t w, const PixelBox& box, EmitSpan emitSpan)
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

/**
 * TileMelter::Step for the pixels `face` of a back face of `cell` (tilePixels: the tile's pixel
 * states), four at a time whatever their rows, where Step<UsualFrame<MidPoint>> applies without
 * opaque geometry and the exits come from the face's plane: bit-identical to stepping them one by
 * one (each operation is the scalar one, in the same order). Pixels not in the cell keep their
 * state. A pixel whose ray goes on takes code `next`; the others are listed in ends (in scan
 * order), for the melter to terminate or advance. Returns their number.
 */
TETSPAN_AVX2 int MeltFaceMidPoint(PixelState* tilePixels, const FacePixels& face, int32_t cell,
  int32_t next, const FaceInterpolator::AffineTerms& plane, const TransferFunction& tf,
  const LaneTable& table, double terminationAlpha, StoppedPixel* ends, FaceCounts& counts)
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
    const int integrate = active & LanesWhere<_CMP_ORD_Q>(s, s1) &
      LanesWhere<_CMP_GT_OQ>(length, _mm256_setzero_pd());
    samples += __builtin_popcount(integrate);
    if (integrate)
    {
      __m256d cr, cg, cb, tau;
      EvaluateMidPoints(tf, table, _mm256_set1_pd(0.5) * (s + s1), integrate, cr, cg, cb, tau);
      const int composite = integrate & LanesWhere<_CMP_GT_OQ>(tau, _mm256_setzero_pd());
      if (composite)
      {
        const __m256d w = t * OneMinusExpNeg4(tau * length, composite);
        const __m256d mask = LaneMask(composite);
        r = _mm256_blendv_pd(r, r + w * cr, mask);
        g = _mm256_blendv_pd(g, g + w * cg, mask);
        b = _mm256_blendv_pd(b, b + w * cb, mask);
        t = _mm256_blendv_pd(t, t - w, mask);
      }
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
#endif

/// Tiles [T0, T1] whose rows meet the cell's pixel bounding box; ImageCache::EntryOf[Base + t -
/// T0] is its entry in tile t.
struct CellTiles
{
  int32_t Base;
  int32_t T0, T1; // T1 < T0: the bounding box holds no pixel centre
};

/// What melting a cell in a tile reads, in one record per entry instead of a lookup per array
/// and neighbour (a closed cell, over finished pixels only, then costs about half the cache
/// lines): the entries of the neighbours behind its back faces in the same tile, its cell, its
/// face mask and its pixel box.
struct alignas(32) EntryInfo
{
  int32_t Behind[4]; // entry of the neighbour behind back face f in this tile, else -1
  int32_t Cell;
  uint16_t I0, I1, J0, J1; // CellPixelBox over the image (unless NoBox)
  uint8_t Mask;            // ViewCache::Mask
  uint8_t Flags;           // Degenerate, NoBox
  static constexpr uint8_t Degenerate = 1, NoBox = 2;
};
static_assert(sizeof(EntryInfo) == 32, "one entry record in half a cache line");

struct MeshKey
{
  const Mesh* Ptr = nullptr;
  const void* CellsData = nullptr;
  const void* PointsData = nullptr;
  int64_t NumTets = 0, NumPoints = 0;
  uint64_t Hash = 0;
  bool operator==(const MeshKey& o) const
  {
    return Ptr == o.Ptr && CellsData == o.CellsData && PointsData == o.PointsData &&
      NumTets == o.NumTets && NumPoints == o.NumPoints && Hash == o.Hash;
  }
};

MeshKey MakeMeshKey(const Mesh& m)
{
  MeshKey k;
  k.Ptr = &m;
  k.CellsData = m.Cells.data();
  k.PointsData = m.Points.data();
  k.NumTets = m.NumTets;
  k.NumPoints = m.NumPoints;
  // FNV-1a over a sample of cell records and points (a replaced mesh at the same address).
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* p, size_t n) {
    const unsigned char* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i)
    {
      h = (h ^ b[i]) * 1099511628211ull;
    }
  };
  const int samples = 64;
  for (int s = 0; s < samples && m.NumTets > 0; ++s)
  {
    mix(&m.Cells[static_cast<size_t>(m.NumTets - 1) * s / (samples - 1)], sizeof(CellRecord));
  }
  for (int s = 0; s < samples && m.NumPoints > 0; ++s)
  {
    mix(&m.Points[3 * (static_cast<size_t>(m.NumPoints - 1) * s / (samples - 1))],
      3 * sizeof(double));
  }
  k.Hash = h;
  return k;
}

/// What depends on the mesh alone.
struct MeshCache
{
  bool Valid = false;
  MeshKey Mesh_;
  /// Per cell: zero volume (relative to the mesh size, as OrientTetsPositive counts it). Its
  /// faces' orientations say nothing reliable, so each pixel is checked with the exit test.
  std::vector<uint8_t> Degenerate;
};

struct ViewCache
{
  bool Valid = false;
  MeshKey Mesh_;
  std::vector<double> Key;
  uint64_t Generation = 0;
  /// Per cell: bit f = face f front (counter-clockwise), bit 4 + f = back (clockwise).
  std::vector<uint8_t> Mask;
  /// Per cell: bit f = face f is a front boundary face the Screen would scan (3.6.2's front
  /// external cells are the cells with a bit set).
  std::vector<uint8_t> FrontBoundary;
};

struct ImageCache
{
  bool Valid = false;
  MeshKey Mesh_;
  std::vector<double> Key;
  uint64_t ViewGeneration = 0;
  uint64_t SceneGeneration = 0; // FrameContext's: the scalars of the fragments' entries
  int Width = 0, Height = 0, TileRows = 0, NumTiles = 0;
  int64_t FrontFaces = 0; // the face bins' count when the Screen was built
  std::vector<int32_t> FragStart; // per image pixel (row-major) + 1
  // Per image row: the columns [RowBegin, RowEnd) hold all of its pixels that have fragments.
  std::vector<int32_t> RowBegin, RowEnd;
  std::vector<Frag> Frags;
  std::vector<CellTiles> Tiles;   // per cell
  // The entries (in-degree, entry record) tile by tile: tile t's are [TileStart[t],
  // TileStart[t + 1]), entry e being cell TileCells[e] (in cell order), so that a tile's
  // in-degrees and records are its own cache lines (two threads' tiles shared the lines of
  // their in-degrees when entries went cell by cell).
  std::vector<int32_t> TileStart; // NumTiles + 1
  std::vector<int32_t> TileCells;
  std::vector<int32_t> EntryOf; // per cell and tile it meets (CellTiles): the entry
  std::vector<int32_t> InitDeg;   // per entry: internal + external in-degree in that tile
  std::vector<EntryInfo> Info;    // per entry
  // Per tile (SeedStart: NumTiles + 1): the entries of its cells with in-degree 0, in cell order,
  // that seed the CellQueue (3.6.2: not the front external ones, they come through
  // SortedExternalCells).
  std::vector<int32_t> SeedStart, Seeds;
  // The tiles by decreasing cell count, the order the threads take them in: the largest go
  // first and the small ones fill the gaps at the end (the tiles take from 0 to a seventh of a
  // frame, and a thread left with the last large one idled while the other waited).
  std::vector<int32_t> TileOrder;
  /// The cell's entry in tile `tile`, or -1 when it does not meet the tile.
  int32_t EntryIn(int32_t cell, int tile) const
  {
    const CellTiles& t = this->Tiles[cell];
    return (tile >= t.T0 && tile <= t.T1) ? this->EntryOf[t.Base + (tile - t.T0)] : -1;
  }
  bool Sec = false;       // built for the 3.6.2 variant: no Screen, internal in-degrees only
  bool SecFailed = false; // 3.6.2 was asked for but fell back to the ray lists for this image
  int64_t Bytes() const
  {
    return static_cast<int64_t>(this->Tiles.capacity() * sizeof(CellTiles) +
      this->Info.capacity() * sizeof(EntryInfo) +
      (this->TileStart.capacity() + this->TileCells.capacity() + this->EntryOf.capacity() +
        this->InitDeg.capacity() + this->SeedStart.capacity() + this->Seeds.capacity() +
        this->TileOrder.capacity()) *
        sizeof(int32_t));
  }
  int64_t ScreenBytes() const
  {
    return static_cast<int64_t>(
      (this->FragStart.capacity() + this->RowBegin.capacity() + this->RowEnd.capacity()) *
        sizeof(int32_t) +
      this->Frags.capacity() * sizeof(Frag));
  }
};

struct ThreadScratch
{
  // Between tiles every code is PixelDone (a tile resets the pixels it used as it stores them),
  // so that a tile initialises only its covered columns (an aborted tile stores and resets too);
  // Dirty: a tile gave up before that (3.6.2, whose frame then falls back to the ray lists).
  std::vector<PixelState> Pixels;
  bool Dirty = false;
  std::vector<int32_t> Queue; // entries
  std::vector<uint8_t> QueueCover; // per Queue slot: TileMelter::Cover
  std::vector<int32_t> CycleCells;
  std::vector<int32_t> Sec; // 3.6.2: the tile's SortedExternalCells still waiting
  std::vector<int32_t> OpenPixels; // per 8x8 block of the tile: pixels whose ray goes on
  FacePixels Face; // MeltFace's
  std::vector<StoppedPixel> StoppedPixels;
  // Strongly connected components.
  std::vector<int32_t> NodeCell, EdgeSrc, EdgeDst, AdjStart, Adj, Index, Low, Comp, Stack,
    CallNode, CallEdge, ForceOrder;
  std::vector<uint8_t> OnStack;
  int64_t Bytes() const
  {
    return static_cast<int64_t>(this->Pixels.capacity() * sizeof(PixelState) +
      (this->Queue.capacity() + this->Sec.capacity() + this->OpenPixels.capacity()) *
        sizeof(int32_t) +
      this->QueueCover.capacity());
  }
};

struct MeltingCellsCache
{
  MeshCache Mesh; // kept by --mc-no-cache too: a new view's frame does not redo it
  ViewCache View;
  ImageCache Image;
  uint64_t NextGeneration = 1;
  // Per entry: the working copy of InitDeg while the cell waits, then Taken (queued or
  // processed), in one array so that a release reads one cache line.
  std::vector<int32_t> Deg;
  std::vector<int32_t> NodeOf; // per entry, SCC node index during a stall
  std::vector<ThreadScratch> Threads;
};

/// Deg of a cell queued or processed. A waiting cell's count stays far above it (at 0 at least:
/// each dependency is released once, and the 3.6.2 variant keeps a cell waiting at 0).
constexpr int32_t Taken = std::numeric_limits<int32_t>::min() / 2;
inline bool Waiting(int32_t deg)
{
  return deg > Taken / 2;
}

/// A tile whose rays still going on are fewer than its cells left over this stops melting and
/// walks them (Koyamada's walk, the same integration): once early termination has ended most
/// rays, the cells behind them still cost their queue and dependency work, while a walk costs
/// only the cells its rays meet.
constexpr int64_t StragglerCells = 32;

// ---- One tile: its own pixels, in-degrees and CellQueue ----
class TileMelter
{
public:
  TileMelter(const BandContext& ctx, const ViewCache& view, const ImageCache& image,
    MeltingCellsCache& cache, ThreadScratch& ts, WalkCounters& cnt, int tile, bool lifo,
    FrameContext& fc, int thread, int64_t tilesDone, bool sec)
    : Ctx(ctx)
    , Cells(ctx.M.Cells.data())
    , PV(ctx.F.Vertices.data())
    , Mask(view.Mask.data())
    , Img(image)
    , Info(image.Info.data())
    , Deg(cache.Deg.data())
    , NodeOf(cache.NodeOf.data())
    , TS(ts)
    , Cnt(cnt)
    , Tile(tile)
    , Lifo(lifo)
    , FC(fc)
    , Thread(thread)
    , TilesDone(tilesDone)
    , Sec(sec)
    , FrontBoundary(view.FrontBoundary.data())
  {
    this->W = image.Width;
    this->Y0 = tile * image.TileRows;
    this->Y1 = std::min(image.Height, this->Y0 + image.TileRows);
    this->ProcessFn = ProcessFor(ctx);
    this->WalkFn = WalkFor(ctx);
#if TETSPAN_MC_AVX2
    this->SpanKernel = fc.Options.MeltingCells.Vectorized &&
      UsualFrame<SamplingMode::MidPoint>::Fits(ctx) && !ctx.MaxDepth && CpuHasAvx2();
    if (this->SpanKernel)
    {
      this->Table = MakeLaneTable(ctx.Integrator.GetTransferFunction());
    }
#endif
  }

  /// Returns false if the 3.6.2 variant gave up on this tile (nothing was stored).
  bool Run();

private:
  int32_t Entry(int32_t cell) const { return this->Img.EntryIn(cell, this->Tile); }
  PixelState& Pixel(int i, int j)
  {
    return this->TS.Pixels[static_cast<size_t>(j - this->Y0) * this->W + i];
  }
  /// Pixels whose ray goes on, per block of 2^BlockBits x 2^BlockBits pixels (ray lists only: there
  /// a negative code never turns back), so that a cell over finished pixels is not scan-converted.
  static constexpr int BlockBits = 3;
  int32_t& OpenPixels(int i, int j)
  {
    return this->TS.OpenPixels[static_cast<size_t>((j - this->Y0) >> BlockBits) * this->BlocksX +
      (i >> BlockBits)];
  }
  /// Ends the pixel's ray for good with the (negative) code.
  void Close(PixelState& P, int i, int j, int32_t code)
  {
    if (!this->Sec && P.Code >= 0)
    {
      --this->OpenPixels(i, j);
      --this->OpenTotal;
    }
    P.Code = code;
  }
  bool AnyOpenPixel(int32_t cell, const EntryInfo& info);
  size_t ImagePixel(int i, int j) const { return static_cast<size_t>(j) * this->W + i; }
  /// The columns of row j with fragments (3.6.2, no Screen: all of them).
  int ColumnBegin(int j) const { return this->Sec ? 0 : this->Img.RowBegin[j]; }
  int ColumnEnd(int j) const { return this->Sec ? this->W : this->Img.RowEnd[j]; }
  double MaxDepthAt(size_t p) const
  {
    return this->Ctx.MaxDepth ? static_cast<double>(this->Ctx.MaxDepth[p])
                              : std::numeric_limits<double>::infinity();
  }

  /// What a queued entry's pixels were found to be as it neared the head of the queue (the FIFO's
  /// prefetch): a finished pixel never opens again (ray lists), so Closed stays true; Open may
  /// be out of date by the time the cell is melted, which only costs its scan conversion.
  enum Cover : uint8_t
  {
    CoverUnknown,
    CoverOpen,
    CoverClosed
  };
  void Push(int32_t e)
  {
    this->Deg[e] = Taken;
    this->TS.QueueCover[this->Tail] = CoverUnknown;
    this->TS.Queue[this->Tail++] = e;
    this->Cnt.PeakQueue = std::max<int64_t>(this->Cnt.PeakQueue, this->Tail - this->Head);
  }
  /// Removes one dependency (internal or external) of the cell of entry e in this tile (-1:
  /// none); enqueues it when none are left.
  void Release(int32_t e)
  {
    if (e >= 0 && Waiting(this->Deg[e]) && --this->Deg[e] <= 0)
    {
      if (this->Sec && this->FrontBoundary[this->Info[e].Cell])
      {
        // Else it waits for a pass over the SortedExternalCells.
        this->Admit(this->Info[e].Cell, e);
      }
      else
      {
        this->Push(e);
      }
    }
  }
  void ReleaseFrom(size_t p, int32_t k)
  {
    if (this->Sec)
    {
      return; // no external dependencies
    }
    const int32_t end = this->Img.FragStart[p + 1];
    for (; k < end; ++k)
    {
      this->Release(this->Img.Frags[k].Entry);
    }
  }
  void StartSegment(PixelState& P, int32_t k)
  {
    const Frag& f = this->Img.Frags[k];
    ++this->Cnt.RaySegments;
    P.Frag = k;
    P.Code = f.Face;
    P.Z = f.Depth;
    P.S = f.Scalar;
  }
  /// The ray left the volume at depth lastExit: continue with the next fragment (Koyamada's
  /// overlap and depth-limit rules), releasing the cells of the fragments passed.
  void Advance(PixelState& P, int i, int j, double lastExit)
  {
    if (this->Sec)
    {
      // The next segment, if any, starts when its front external cell is admitted.
      P.Code = PixelDone;
      P.Z = lastExit;
      return;
    }
    const size_t p = this->ImagePixel(i, j);
    const int32_t end = this->Img.FragStart[p + 1];
    const double maxDepth = this->MaxDepthAt(p);
    for (int32_t k = P.Frag + 1; k < end; ++k)
    {
      const Frag& f = this->Img.Frags[k];
      this->Release(f.Entry);
      if (EntryBehindExit(f.Depth, lastExit, this->Ctx.OverlapTolerance))
      {
        ++this->Cnt.SkippedOverlaps;
        continue;
      }
      if (f.Depth >= maxDepth)
      {
        ++this->Cnt.DepthClippedRays;
        this->ReleaseFrom(p, k + 1);
        this->Close(P, i, j, PixelStopped);
        return;
      }
      this->StartSegment(P, k);
      return;
    }
    this->Close(P, i, j, PixelDone);
  }
  /// The pixel's ray, in cell, leaves it through face at (zExit, sExit) (KoyamadaExit, or the
  /// face's FaceInterpolator): Koyamada's integration step. Frames: as for IntegrateToExit.
  template <typename Frames>
  TETSPAN_STEP_INLINE void Step(
    PixelState& P, int i, int j, int32_t cell, int face, double zExit, double sExit);
  /// Koyamada's walk from the pixel's state until it is in cell target (or done); Int and
  /// Frames as in Koyamada's own walk (WalkFor picks them for the frame).
  template <typename Int, typename Frames>
  void WalkAs(PixelState& P, int i, int j, int32_t target);
  using WalkFunction = void (TileMelter::*)(PixelState&, int, int, int32_t);
  void Walk(PixelState& P, int i, int j, int32_t target)
  {
    (this->*(this->WalkFn))(P, i, j, target);
  }
  static WalkFunction WalkFor(const BandContext& ctx);
  /// Melts one cell; Frames as for IntegrateToExit (ProcessCell is the one that fits the frame).
  /// knownOpen: the cover was found open (else it is tested here).
  template <typename Frames>
  void Process(int32_t cell, int32_t e, bool knownOpen);
  /// A cell over finished pixels only (early termination, mostly): its back faces have nothing
  /// to add; it releases the cells behind them.
  void ReleaseBehind(int32_t e)
  {
    this->Deg[e] = Taken;
    ++this->ProcessedCells;
    ++this->Cnt.SkippedOpaqueCells;
    const EntryInfo& info = this->Info[e];
    for (int f = 0; f < 4; ++f)
    {
      if ((info.Mask & (0x10 << f)) && info.Behind[f] >= 0)
      {
        this->Release(info.Behind[f]);
      }
    }
  }
  /// Inlined: GCC deems an out-of-line function of prefetches pure and drops its calls.
  TETSPAN_STEP_INLINE void PrefetchQueued();
  using ProcessFunction = void (TileMelter::*)(int32_t, int32_t, bool);
  void ProcessCell(int32_t cell, int32_t e, bool knownOpen = false)
  {
    (this->*(this->ProcessFn))(cell, e, knownOpen);
  }
  static ProcessFunction ProcessFor(const BandContext& ctx);
  void Force(int32_t cell, int32_t e);
  void ComputeComponents();
  bool Admit(int32_t cell, int32_t e);
  void RecomputeNextEntries();
  bool SecPass(bool& blocked);
  bool IsSecCell(int32_t cell) const { return this->Sec && this->FrontBoundary[cell] != 0; }
  template <typename Emit>
  void ForEachFrontBoundaryPixel(int32_t cell, Emit emit)
  {
    const int32_t* tv = this->Cells[cell].Vertex;
    for (int f = 0; f < 4; ++f)
    {
      if (this->FrontBoundary[cell] & (1u << f))
      {
        const int* fv = TetFaceVertices[f];
        // The Screen's vertex order: the same pixels, depths and scalars as its fragments.
        const int32_t a = tv[fv[0]], b = tv[fv[1]], c = tv[fv[2]];
        ScanConvertFrontTriangle(this->Ctx.F, a, b, c, this->W, this->Y0, this->Y1,
          [&](int i, int j) { emit(i, j, 4 * cell + f, a, b, c); });
      }
    }
  }
  template <typename EmitSpan>
  void ForEachBackFaceSpan(int32_t cell, int face, EmitSpan emitSpan)
  {
    const int32_t* tv = this->Cells[cell].Vertex;
    const int* fv = TetFaceVertices[face];
    // Reversed, the clockwise back face is counter-clockwise: same fill rule, same pixels.
    ScanConvertFrontTriangleSpans(
      this->Ctx.F, tv[fv[2]], tv[fv[1]], tv[fv[0]], this->W, this->Y0, this->Y1, emitSpan);
  }
  template <typename Emit>
  void ForEachBackFacePixel(int32_t cell, int face, Emit emit)
  {
    this->ForEachBackFaceSpan(cell, face, [&](int j, int first, int last) TETSPAN_LAMBDA_INLINE {
      for (int i = first; i <= last; ++i)
      {
        emit(i, j);
      }
    });
  }
  /// Steps the pixels in cell through its back face f (MeltFaceMidPoint, on the face's plane),
  /// then terminates or advances those whose ray does not go on into the neighbour. False, with
  /// nothing done, for a face with pixels but no plane (FaceInterpolator::ComputePlane).
  bool MeltFace(int32_t cell, int f);

  const BandContext& Ctx;
  const CellRecord* Cells;
  const ProjectedVertex* PV;
  const uint8_t* Mask;
  const ImageCache& Img;
  const EntryInfo* Info;
  int32_t* Deg;
  int32_t* NodeOf;
  ThreadScratch& TS;
  WalkCounters& Cnt;
  int Tile;
  bool Lifo;
  FrameContext& FC;
  int Thread;
  int64_t TilesDone;
  bool Sec;
  const uint8_t* FrontBoundary;
  bool StalePixels = false; // 3.6.2: some pixel's next entry must be recomputed
  int W = 0, Y0 = 0, Y1 = 0, BlocksX = 0;
  int64_t OpenTotal = 0; // ray lists: the tile's pixels whose ray goes on
  int64_t Head = 0, Tail = 0;
  int64_t Deferred = 0; // cells over finished pixels set aside, in Queue[0, Deferred) (FIFO)
  int64_t ProcessedCells = 0, TileCount = 0;
  bool ComponentsDone = false;
  size_t ForcePos = 0;
  ProcessFunction ProcessFn = &TileMelter::Process<AnyFrame>;
  WalkFunction WalkFn = &TileMelter::WalkAs<WideInt, AnyFrame>;
  bool SpanKernel = false; // MeltFace applies (MidPoint usual frame, no opaque geometry, AVX2)
  LaneTable Table;         // its transfer function, when small
};

template <typename Frames>
TETSPAN_STEP_INLINE void TileMelter::Step(
  PixelState& P, int i, int j, int32_t cell, int face, double zExit, double sExit)
{
  const BandContext& ctx = this->Ctx;
  ++this->Cnt.Intersections;
  if (uint8_t* touched = Frames::Touched(ctx))
  {
    touched[cell] = 1;
  }
  const uint64_t t0 = Frames::Dissect(ctx) ? TETSPAN_TICKS() : 0;
  // The same integration step (clamps, depth limit, NaN and cell scalars) as Koyamada's walk.
  const StepRay ray(ctx, i, j, P.LengthPerDepth);
  double z1, s1;
  const StepEnd end = IntegrateToExit<Frames>(
    ctx, ray, cell, P.Z, P.S, zExit, sExit, z1, s1, P.Acc, this->Cnt);
  if (Frames::Dissect(ctx))
  {
    this->Cnt.TicksSampling += TETSPAN_TICKS() - t0;
  }
  if (end != StepEnd::Continue)
  {
    // Early ray termination or opaque geometry: the pixel stops, later cells skip it, and the
    // cells of its later segments are released.
    this->ReleaseFrom(this->ImagePixel(i, j), P.Frag + 1);
    this->Close(P, i, j, end == StepEnd::Terminated ? PixelOpaque : PixelStopped);
    return;
  }
  const int32_t next = this->Cells[cell].Next[face];
  if (next < 0)
  {
    this->Advance(P, i, j, z1);
    return;
  }
  P.Code = next;
  P.Z = z1;
  P.S = s1;
}

template <typename Int, typename Frames>
void TileMelter::WalkAs(PixelState& P, int i, int j, int32_t target)
{
  const PixelCentre centre(i, j);
  int64_t steps = 0;
  // A ray crosses each cell at most once; more steps than cells means an inverted mesh.
  const int64_t maxSteps = this->Ctx.M.NumTets + 4;
  while (P.Code >= 0 && (P.Code >> 2) != target)
  {
    if (++steps > maxSteps)
    {
      ++this->Cnt.WalkFailures;
      this->ReleaseFrom(this->ImagePixel(i, j), P.Frag + 1);
      this->Close(P, i, j, PixelStopped);
      break;
    }
    const int32_t cell = P.Code >> 2;
    const int fin = P.Code & 3;
    double zExit, sExit;
    const int exitFace = KoyamadaExit<Int, Frames>(
      this->Ctx, centre, this->Cells[cell], fin, P.Z, P.S, zExit, sExit, this->Cnt.EdgeTests);
    if (exitFace < 0)
    {
      ++this->Cnt.Intersections;
      ++this->Cnt.WalkFailures;
      this->Advance(P, i, j, P.Z);
      continue;
    }
    this->Step<Frames>(P, i, j, cell, exitFace, zExit, sExit);
  }
  this->Cnt.KoyamadaCells += steps;
  this->Cnt.WalkSteps += steps;
}

TETSPAN_STEP_INLINE void TileMelter::PrefetchQueued()
{
  // The FIFO knows which cells come next, and their records, vertices and neighbours lie far
  // apart in memory: each is fetched a few cells ahead, in three stages, as each stage's
  // addresses become known (entry record -> cover, cell record and neighbours' entries ->
  // vertices). Processing waits on memory without it (a cache miss per array and neighbour). A
  // cell over finished pixels needs only its neighbours' entries.
  const int32_t* queue = this->TS.Queue.data();
  uint8_t* cover = this->TS.QueueCover.data();
  const int64_t far = this->Head + 12, mid = this->Head + 6, near = this->Head + 2;
  if (far < this->Tail)
  {
    __builtin_prefetch(&this->Info[queue[far]]);
  }
  if (mid < this->Tail)
  {
    const EntryInfo& info = this->Info[queue[mid]];
    const bool open = this->Sec || this->AnyOpenPixel(info.Cell, info);
    cover[mid] = open ? CoverOpen : CoverClosed;
    if (open)
    {
      __builtin_prefetch(&this->Cells[info.Cell]);
    }
    for (int q = 0; q < 4; ++q)
    {
      if (const int32_t e = info.Behind[q]; e >= 0)
      {
        __builtin_prefetch(&this->Deg[e]);
      }
    }
  }
  if (near < this->Tail && cover[near] != CoverClosed)
  {
    const CellRecord& rec = this->Cells[this->Info[queue[near]].Cell];
    for (int q = 0; q < 4; ++q)
    {
      __builtin_prefetch(&this->PV[rec.Vertex[q]]);
    }
  }
}

TileMelter::WalkFunction TileMelter::WalkFor(const BandContext& ctx)
{
  return ForFrames(ctx, [&](auto frames) {
    using Frames = decltype(frames);
    return ctx.F.Narrow ? &TileMelter::WalkAs<int64_t, Frames>
                        : &TileMelter::WalkAs<WideInt, Frames>;
  });
}

TileMelter::ProcessFunction TileMelter::ProcessFor(const BandContext& ctx)
{
  // As Koyamada's walk: the usual frame's per-pixel tests fold away.
  return ForFrames(ctx, [](auto frames) { return &TileMelter::Process<decltype(frames)>; });
}

template <typename Frames>
void TileMelter::Process(int32_t cell, int32_t e, bool knownOpen)
{
  const EntryInfo& info = this->Info[e];
  if (!this->Sec && !knownOpen && !this->AnyOpenPixel(cell, info))
  {
    this->ReleaseBehind(e);
    return;
  }
  this->Deg[e] = Taken;
  ++this->ProcessedCells;
  const uint8_t mask = info.Mask;
  const CellRecord& rec = this->Cells[cell];
  const bool degenerate = (info.Flags & EntryInfo::Degenerate) != 0;
  for (int f = 0; f < 4; ++f)
  {
    if (!(mask & (0x10 << f)))
    {
      continue;
    }
    if (info.Behind[f] >= 0)
    {
      this->Release(info.Behind[f]); // the neighbour behind this internal back face
    }
    const int* fv = TetFaceVertices[f];
    if constexpr (std::is_same<Frames, UsualFrame<SamplingMode::MidPoint>>::value)
    {
      if (this->SpanKernel && !degenerate && this->MeltFace(cell, f))
      {
        continue;
      }
    }
    const FaceInterpolator exitOnFace(this->Ctx.F, rec.Vertex[fv[0]], rec.Vertex[fv[1]],
      rec.Vertex[fv[2]], !ExitOnExactFace(Frames::Mode(this->Ctx)));
    this->ForEachBackFacePixel(cell, f, [&](int i, int j) TETSPAN_LAMBDA_INLINE {
      PixelState& P = this->Pixel(i, j);
      if (P.Code < 0)
      {
        if (P.Code == PixelOpaque)
        {
          ++this->Cnt.SkippedOpaqueSamples;
        }
        return;
      }
      if ((P.Code >> 2) != cell)
      {
        return;
      }
      // A zero-volume cell: take the face only where Koyamada's exit test takes it; the other
      // pixels stay in the cell and are walked at the end, exactly as Koyamada walks them.
      if (degenerate && FindExitFace(rec, P.Code & 3, this->PV, PixelCenterFixed(i),
                          PixelCenterFixed(j), this->Cnt.EdgeTests) != f)
      {
        return;
      }
      double zExit, sExit;
      if (!exitOnFace(i + 0.5, j + 0.5, zExit, sExit))
      {
        zExit = P.Z;
        sExit = P.S;
      }
      this->Step<Frames>(P, i, j, cell, f, zExit, sExit);
    });
  }
}

bool TileMelter::MeltFace(int32_t cell, int f)
{
#if TETSPAN_MC_AVX2
  FacePixels& face = this->TS.Face; // Run reserved a tile's pixels
  int32_t* const columnList = face.Column.data();
  int32_t* const rowList = face.Row.data();
  int32_t* const offsetList = face.Offset.data();
  int count = 0;
  auto appendSpan = [&](int j, int first, int last) TETSPAN_LAMBDA_INLINE {
    const int n = last - first + 1;
    const int32_t rowOffset = (j - this->Y0) * this->W;
    int32_t* columns = columnList + count;
    int32_t* rows = rowList + count;
    int32_t* offsets = offsetList + count;
    // Eight at a time, into the room past the end: spans are short (2 to 5 pixels on average),
    // and a loop whose trip count varies from span to span mispredicts its exit.
    const __m128i ramp = _mm_setr_epi32(0, 1, 2, 3), four = _mm_set1_epi32(4);
    const __m128i row = _mm_set1_epi32(j);
    __m128i column = _mm_add_epi32(_mm_set1_epi32(first), ramp);
    __m128i offset = _mm_add_epi32(_mm_set1_epi32(rowOffset + first), ramp);
    int k = 0;
    do
    {
      for (int h = 0; h < 8; h += 4) // unrolled
      {
        _mm_storeu_si128(reinterpret_cast<__m128i*>(columns + k + h), column);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(rows + k + h), row);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(offsets + k + h), offset);
        column = _mm_add_epi32(column, four);
        offset = _mm_add_epi32(offset, four);
      }
      k += 8;
    } while (k < n);
    count += n;
  };
  const int32_t* tv = this->Cells[cell].Vertex;
  const int* fv = TetFaceVertices[f];
  // Reversed, the clockwise back face is counter-clockwise (as ForEachBackFaceSpan).
  const int32_t u = tv[fv[2]], v = tv[fv[1]], w = tv[fv[0]];
  PixelBox box;
  if (!this->Ctx.F.Narrow)
  {
    this->ForEachBackFaceSpan(cell, f, appendSpan);
  }
  else if (FrontTriangleBox<int64_t>(this->PV, u, v, w, this->W, this->Y0, this->Y1, box))
  {
    const int64_t vectors = (box.I1 - box.I0) / 4 + 1;
    if (box.I1 - box.I0 < NarrowSpanColumns && vectors * (box.J1 - box.J0 + 1) <= NarrowSpanTests)
    {
      NarrowTriangleSpans(this->PV, u, v, w, box, appendSpan);
    }
    else
    {
      ScanConvertFrontTriangleBoxSpans<int64_t>(this->PV, u, v, w, box, appendSpan);
    }
  }
  face.Count = count;
  if (face.Count == 0)
  {
    return true; // no pixel centre in the tile (a quarter of the LOX Post's end-on faces)
  }
  FaceInterpolator::AffineTerms plane;
  if (!FaceInterpolator::ComputePlane(this->Ctx.F, tv[fv[0]], tv[fv[1]], tv[fv[2]], plane))
  {
    return false;
  }
  std::fill_n(face.Offset.begin() + face.Count, 3, face.Offset[face.Count - 1]);
  std::vector<StoppedPixel>& ends = this->TS.StoppedPixels; // as many as the tile's pixels
  FaceCounts counts;
  const int numEnds = MeltFaceMidPoint(this->TS.Pixels.data(), face, cell,
    this->Cells[cell].Next[f], plane, this->Ctx.Integrator.GetTransferFunction(), this->Table,
    this->Ctx.TerminationAlpha, ends.data(), counts);
  this->Cnt.Intersections += counts.Intersections;
  this->Cnt.Samples += counts.Samples;
  this->Cnt.TerminatedRays += counts.Terminated;
  this->Cnt.SkippedOpaqueSamples += counts.SkippedOpaque;
  for (int k = 0; k < numEnds; ++k)
  {
    const int i = ends[k].Column, j = ends[k].Row;
    PixelState& P = this->Pixel(i, j);
    if (ends[k].Terminated)
    {
      // As Step: later cells skip the pixel, and the cells of its later segments are released.
      this->ReleaseFrom(this->ImagePixel(i, j), P.Frag + 1);
      this->Close(P, i, j, PixelOpaque);
    }
    else
    {
      this->Advance(P, i, j, ends[k].Z1);
    }
  }
  return true;
#else
  (void)cell, (void)f;
  return false;
#endif
}

bool TileMelter::AnyOpenPixel(int32_t cell, const EntryInfo& info)
{
  PixelBox box;
  if (info.Flags & EntryInfo::NoBox)
  {
    const int32_t* tv = this->Cells[cell].Vertex;
    for (int q = 0; q < 4; ++q)
    {
      if (!this->PV[tv[q]].Projectable)
      {
        return true; // no bounds to trust
      }
    }
    box = CellPixelBox(this->PV, tv, this->W, this->Y0, this->Y1);
  }
  else
  {
    box = { info.I0, info.I1, std::max<int64_t>(info.J0, this->Y0),
      std::min<int64_t>(info.J1, this->Y1 - 1) };
  }
  if (box.Empty())
  {
    return false; // no pixel centre: nothing to scan-convert
  }
  for (int64_t by = (box.J0 - this->Y0) >> BlockBits; by <= (box.J1 - this->Y0) >> BlockBits;
       ++by)
  {
    const int32_t* row = this->TS.OpenPixels.data() + by * this->BlocksX;
    for (int64_t bx = box.I0 >> BlockBits; bx <= box.I1 >> BlockBits; ++bx)
    {
      if (row[bx] > 0)
      {
        return true;
      }
    }
  }
  return false;
}

void TileMelter::Force(int32_t cell, int32_t e)
{
  ++this->Cnt.ForcedCells;
  const uint8_t mask = this->Mask[cell];
  const int32_t* tv = this->Cells[cell].Vertex;
  int64_t walked = 0;
  for (int f = 0; f < 4; ++f)
  {
    if (!(mask & (0x10 << f)))
    {
      continue;
    }
    const int* fv = TetFaceVertices[f];
    this->ForEachBackFacePixel(cell, f, [&](int i, int j) {
      PixelState& P = this->Pixel(i, j);
      if (P.Code < 0 || (P.Code >> 2) == cell)
      {
        return;
      }
      double zf, sf;
      if (InterpolateOnFace(this->Ctx.F, tv[fv[0]], tv[fv[1]], tv[fv[2]], i + 0.5, j + 0.5, zf,
            sf) &&
        P.Z > zf)
      {
        return; // already past this cell
      }
      ++walked;
      this->Walk(P, i, j, cell);
    });
  }
  this->Cnt.WalkedPixels += walked;
  this->ProcessCell(cell, e);
}

void TileMelter::ComputeComponents()
{
  ThreadScratch& ts = this->TS;
  const ImageCache& img = this->Img;
  const int32_t b = img.TileStart[this->Tile], end = img.TileStart[this->Tile + 1];
  ts.NodeCell.clear();
  for (int32_t e = b; e < end; ++e) // the tile's entries
  {
    if (Waiting(this->Deg[e]))
    {
      this->NodeOf[e] = static_cast<int32_t>(ts.NodeCell.size());
      ts.NodeCell.push_back(img.TileCells[e]);
    }
    else
    {
      this->NodeOf[e] = -1;
    }
  }
  const int32_t n = static_cast<int32_t>(ts.NodeCell.size());
  auto nodeOf = [&](int32_t cell) {
    const int32_t e = this->Entry(cell);
    return e >= 0 ? this->NodeOf[e] : -1;
  };
  ts.EdgeSrc.clear();
  ts.EdgeDst.clear();
  // Internal: a cell before the neighbour behind its back face.
  for (int32_t u = 0; u < n; ++u)
  {
    const int32_t cell = ts.NodeCell[u];
    const uint8_t mask = this->Mask[cell];
    for (int f = 0; f < 4; ++f)
    {
      const int32_t next = this->Cells[cell].Next[f];
      if ((mask & (0x10 << f)) && next >= 0)
      {
        const int32_t v = nodeOf(next >> 2);
        if (v >= 0)
        {
          ts.EdgeSrc.push_back(u);
          ts.EdgeDst.push_back(v);
        }
      }
    }
  }
  // External: along each active pixel, the current cell before the cells of the later segments
  // (the current cell reaches its segment's exit cell through internal edges, so these edges
  // give the same components as the exit cell -> next entry cell pairs). The 3.6.2 variant has
  // no ray lists and forces only cells without front boundary faces, so internal edges suffice.
  for (int j = this->Y0; j < this->Y1 && !this->Sec; ++j)
  {
    for (int i = 0; i < this->W; ++i)
    {
      const PixelState& P = this->Pixel(i, j);
      if (P.Code < 0)
      {
        continue;
      }
      int32_t prev = nodeOf(P.Code >> 2);
      const size_t p = this->ImagePixel(i, j);
      for (int32_t k = P.Frag + 1; k < img.FragStart[p + 1]; ++k)
      {
        const int32_t v = nodeOf(img.Frags[k].Face >> 2);
        if (v < 0)
        {
          continue;
        }
        if (prev >= 0 && prev != v)
        {
          ts.EdgeSrc.push_back(prev);
          ts.EdgeDst.push_back(v);
        }
        prev = v;
      }
    }
  }
  // CSR.
  ts.AdjStart.assign(static_cast<size_t>(n) + 1, 0);
  for (const int32_t u : ts.EdgeSrc)
  {
    ++ts.AdjStart[u + 1];
  }
  for (int32_t u = 0; u < n; ++u)
  {
    ts.AdjStart[u + 1] += ts.AdjStart[u];
  }
  ts.Adj.resize(ts.EdgeSrc.size());
  {
    std::vector<int32_t> fill(ts.AdjStart.begin(), ts.AdjStart.end() - 1);
    for (size_t m = 0; m < ts.EdgeSrc.size(); ++m)
    {
      ts.Adj[fill[ts.EdgeSrc[m]]++] = ts.EdgeDst[m];
    }
  }
  // Tarjan, iterative. Components come out sinks first.
  ts.Index.assign(n, -1);
  ts.Low.assign(n, 0);
  ts.Comp.assign(n, -1);
  ts.OnStack.assign(n, 0);
  ts.Stack.clear();
  ts.CallNode.clear();
  ts.CallEdge.clear();
  int32_t counter = 0, numComp = 0;
  for (int32_t s = 0; s < n; ++s)
  {
    if (ts.Index[s] >= 0)
    {
      continue;
    }
    ts.Index[s] = ts.Low[s] = counter++;
    ts.Stack.push_back(s);
    ts.OnStack[s] = 1;
    ts.CallNode.push_back(s);
    ts.CallEdge.push_back(ts.AdjStart[s]);
    while (!ts.CallNode.empty())
    {
      const int32_t v = ts.CallNode.back();
      const int32_t it = ts.CallEdge.back();
      if (it < ts.AdjStart[v + 1])
      {
        ts.CallEdge.back() = it + 1;
        const int32_t w = ts.Adj[it];
        if (ts.Index[w] < 0)
        {
          ts.Index[w] = ts.Low[w] = counter++;
          ts.Stack.push_back(w);
          ts.OnStack[w] = 1;
          ts.CallNode.push_back(w);
          ts.CallEdge.push_back(ts.AdjStart[w]);
        }
        else if (ts.OnStack[w])
        {
          ts.Low[v] = std::min(ts.Low[v], ts.Index[w]);
        }
        continue;
      }
      if (ts.Low[v] == ts.Index[v])
      {
        for (;;)
        {
          const int32_t x = ts.Stack.back();
          ts.Stack.pop_back();
          ts.OnStack[x] = 0;
          ts.Comp[x] = numComp;
          if (x == v)
          {
            break;
          }
        }
        ++numComp;
      }
      ts.CallNode.pop_back();
      ts.CallEdge.pop_back();
      if (!ts.CallNode.empty())
      {
        const int32_t parent = ts.CallNode.back();
        ts.Low[parent] = std::min(ts.Low[parent], ts.Low[v]);
      }
    }
  }
  // Cells in non-trivial components; the force order lists sources first.
  std::vector<int32_t> size(numComp, 0);
  for (int32_t u = 0; u < n; ++u)
  {
    ++size[ts.Comp[u]];
  }
  for (int32_t u = 0; u < n; ++u)
  {
    if (size[ts.Comp[u]] > 1)
    {
      ts.CycleCells.push_back(ts.NodeCell[u]);
    }
  }
  std::vector<int32_t> start(static_cast<size_t>(numComp) + 1, 0);
  for (int32_t u = 0; u < n; ++u)
  {
    ++start[numComp - ts.Comp[u]]; // reversed component order
  }
  for (int32_t c = 0; c < numComp; ++c)
  {
    start[c + 1] += start[c];
  }
  ts.ForceOrder.resize(n);
  for (int32_t u = 0; u < n; ++u)
  {
    ts.ForceOrder[start[numComp - 1 - ts.Comp[u]]++] = ts.NodeCell[u];
  }
}

// ---- The memory variant of thesis 3.6.2 ----
//
// With one entry per pixel a segment may only start at a pixel that no segment is inside, and the
// segments must start in the order of the Screen's sorted list (depth, then face id) or the ray
// would composite a farther segment before a nearer one. The thesis takes the order from a 3D
// sort of the front external cells, which does not give it per pixel: on a non-convex mesh the
// far part's front external cells have in-degree 0 from the start. Here every pixel keeps, while
// it is not inside a segment, the first of the front boundary faces still waiting over it
// (PixelState::Frag, computed like a z-buffer with PixelState::S as the depth, the scalar being
// unused between segments). A front external cell whose in-degree is 0 is admitted only when
// each pixel of its front boundary faces is finished, or is outside the mesh and has this face
// as its next one; admission starts the segments (front faces before back faces, as in the
// thesis) and marks those pixels stale. Stale entries are recomputed over the waiting cells when
// the CellQueue runs dry and a pass over the SortedExternalCells admits nothing, so a mesh costs
// one recomputation per layer of front boundary faces (none for a convex mesh). The per-pixel
// sequence of segments is then exactly the Screen's, and Koyamada's overlap and depth rules apply
// to it unchanged. A cell that can never be admitted (front boundary faces that obstruct one
// another cyclically, or a pixel held by a cycle) makes the tile give up; the frame is then
// rendered with the ray lists (SecFallbacks), so the image is always Koyamada's.

bool TileMelter::Admit(int32_t cell, int32_t e)
{
  bool ready = true;
  this->ForEachFrontBoundaryPixel(
    cell, [&](int i, int j, int32_t face, int32_t a, int32_t b, int32_t c) {
      const PixelState& P = this->Pixel(i, j);
      if (!ready || Finished(P.Code) || (P.Code < 0 && P.Frag == face))
      {
        return;
      }
      double z, sv;
      // Where the face gives no fragment (no interpolation) it does not hold the pixel up.
      ready = !InterpolateOnFace(this->Ctx.F, a, b, c, i + 0.5, j + 0.5, z, sv);
    });
  if (!ready)
  {
    return false;
  }
  this->ForEachFrontBoundaryPixel(
    cell, [&](int i, int j, int32_t face, int32_t a, int32_t b, int32_t c) {
      PixelState& P = this->Pixel(i, j);
      if (Finished(P.Code) || P.Frag != face)
      {
        return;
      }
      P.Frag = -1;
      this->StalePixels = true;
      double z, sv;
      if (!InterpolateOnFace(this->Ctx.F, a, b, c, i + 0.5, j + 0.5, z, sv))
      {
        return;
      }
      if (P.Code == PixelEmpty)
      {
        ++this->Cnt.Pixels;
        P.LengthPerDepth = this->Ctx.C.LengthPerDepth(i + 0.5, j + 0.5);
        P.Code = PixelDone;
      }
      // Koyamada's rules for the next fragment of the list (P.Z is the last exit).
      if (EntryBehindExit(z, P.Z, this->Ctx.OverlapTolerance))
      {
        ++this->Cnt.SkippedOverlaps;
        return;
      }
      if (z >= this->MaxDepthAt(this->ImagePixel(i, j)))
      {
        ++this->Cnt.DepthClippedRays;
        P.Code = PixelStopped;
        return;
      }
      ++this->Cnt.RaySegments;
      P.Code = face;
      P.Z = z;
      P.S = sv;
    });
  this->Push(e);
  return true;
}

void TileMelter::RecomputeNextEntries()
{
  ++this->Cnt.SecRecomputes;
  const double inf = std::numeric_limits<double>::infinity();
  for (PixelState& P : this->TS.Pixels)
  {
    if (P.Code == PixelDone || P.Code == PixelEmpty)
    {
      P.S = inf;
      P.Frag = -1;
    }
  }
  for (const int32_t cell : this->TS.Sec)
  {
    if (!Waiting(this->Deg[this->Entry(cell)]))
    {
      continue;
    }
    this->ForEachFrontBoundaryPixel(
      cell, [&](int i, int j, int32_t face, int32_t a, int32_t b, int32_t c) {
        PixelState& P = this->Pixel(i, j);
        if (P.Code != PixelDone && P.Code != PixelEmpty)
        {
          return; // inside a segment (stays stale) or finished
        }
        double z, sv;
        if (InterpolateOnFace(this->Ctx.F, a, b, c, i + 0.5, j + 0.5, z, sv) &&
          (z < P.S || (z == P.S && face < P.Frag)))
        {
          P.S = z; // the Screen's order: depth, then face id
          P.Frag = face;
        }
      });
  }
  this->StalePixels = false;
}

bool TileMelter::SecPass(bool& blocked)
{
  ++this->Cnt.SecPasses;
  bool admitted = false;
  blocked = false;
  std::vector<int32_t>& sec = this->TS.Sec;
  size_t kept = 0;
  for (size_t k = 0; k < sec.size(); ++k)
  {
    const int32_t cell = sec[k];
    const int32_t e = this->Entry(cell);
    if (!Waiting(this->Deg[e]))
    {
      continue; // admitted earlier: leaves the list
    }
    if (this->Deg[e] <= 0)
    {
      if (this->Admit(cell, e))
      {
        admitted = true;
        continue;
      }
      blocked = true;
    }
    sec[kept++] = cell;
  }
  sec.resize(kept);
  return admitted;
}

bool TileMelter::Run()
{
  const ImageCache& img = this->Img;
  const BandContext& ctx = this->Ctx;
  ThreadScratch& ts = this->TS;
  const int32_t cb = img.TileStart[this->Tile], ce = img.TileStart[this->Tile + 1];
  this->TileCount = ce - cb;
  ts.Queue.resize(std::max<int64_t>(1, this->TileCount));
  ts.QueueCover.resize(ts.Queue.size());
  ts.ForceOrder.clear();
  this->Head = this->Tail = this->Deferred = 0;
  // The tile's in-degrees, into this core's cache just before they are counted down.
  std::copy(img.InitDeg.begin() + cb, img.InitDeg.begin() + ce, this->Deg + cb);
  // The CellQueue seeded with the unobstructed cells.
  for (int32_t k = img.SeedStart[this->Tile]; k < img.SeedStart[this->Tile + 1]; ++k)
  {
    this->Push(img.Seeds[k]); // an entry: no lookup of the cell's tiles, a cache miss each
  }

  ts.Pixels.resize(static_cast<size_t>(this->Y1 - this->Y0) * this->W);
  if (this->SpanKernel)
  {
    ts.Face.Reserve(ts.Pixels.size()); // a back face covers each pixel once at most
    ts.StoppedPixels.resize(std::max(ts.StoppedPixels.size(), ts.Pixels.size()));
  }
  if (ts.Dirty)
  {
    for (PixelState& P : ts.Pixels)
    {
      P.Code = PixelDone;
    }
  }
  ts.Dirty = true;
  if (this->Sec)
  {
    // One entry per pixel, empty; the front external cells of the tile, in cell order.
    for (PixelState& P : ts.Pixels)
    {
      P.Acc = RayAccumulator();
      P.Code = PixelEmpty;
      P.Z = -std::numeric_limits<double>::infinity();
    }
    ts.Sec.clear();
    for (int32_t k = cb; k < ce; ++k)
    {
      if (this->FrontBoundary[img.TileCells[k]])
      {
        ts.Sec.push_back(img.TileCells[k]);
      }
    }
    this->RecomputeNextEntries();
  }
  // The first ray segment of every covered pixel (its Sample is the pixel's accumulator).
  if (!this->Sec)
  {
    this->BlocksX = (this->W >> BlockBits) + 1;
    ts.OpenPixels.assign(
      static_cast<size_t>(this->BlocksX) * (((this->Y1 - this->Y0) >> BlockBits) + 1), 0);
  }
  for (int j = this->Y0; j < this->Y1 && !this->Sec; ++j)
  {
    for (int i = this->ColumnBegin(j); i < this->ColumnEnd(j); ++i)
    {
      PixelState& P = this->Pixel(i, j);
      P.Acc = RayAccumulator();
      const size_t p = this->ImagePixel(i, j);
      const int32_t first = img.FragStart[p], last = img.FragStart[p + 1];
      if (first == last)
      {
        continue;
      }
      ++this->Cnt.Pixels;
      P.LengthPerDepth = ctx.C.LengthPerDepth(i + 0.5, j + 0.5);
      P.Frag = first;
      if (img.Frags[first].Depth >= this->MaxDepthAt(p))
      {
        ++this->Cnt.DepthClippedRays;
        this->ReleaseFrom(p, first + 1);
        continue;
      }
      this->StartSegment(P, first);
      ++this->OpenPixels(i, j);
      ++this->OpenTotal;
    }
  }
  bool blocked = false;
  if (this->Sec)
  {
    this->SecPass(blocked);
  }

  bool aborted = false, stragglers = false;
  int64_t sinceCheck = 0;
  for (;;)
  {
    while ((this->Tail > this->Head || this->Deferred > 0) && (this->Sec || this->OpenTotal > 0))
    {
      if (this->Tail > this->Head)
      {
        const int64_t slot = this->Lifo ? --this->Tail : this->Head++;
        const int32_t e = ts.Queue[slot];
        const uint8_t cover = ts.QueueCover[slot];
        if (this->Lifo && this->Tail == this->Head)
        {
          this->Head = this->Tail = 0;
        }
        if (!this->Lifo)
        {
          this->PrefetchQueued();
        }
        if (cover == CoverClosed)
        {
          // Over finished pixels only (early ray termination): it adds nothing to the image and
          // only unblocks the cells behind it, so it waits until no cell over open pixels is
          // ready. Most never come back: by then so few rays go on that they are walked (the
          // LOX Post seen from the side: 98k of the 116k cells taken, a 20% faster frame). The
          // FIFO's slots before Head are free: they hold these, as a stack.
          ts.Queue[this->Deferred++] = e;
          continue;
        }
        this->ProcessCell(this->Info[e].Cell, e, cover == CoverOpen);
      }
      else
      {
        this->ReleaseBehind(ts.Queue[--this->Deferred]);
      }
      if (!this->Sec && this->OpenTotal * StragglerCells < this->TileCount - this->ProcessedCells)
      {
        stragglers = true;
        break;
      }
      if (++sinceCheck >= 8192)
      {
        sinceCheck = 0;
        if (this->FC.Abort.load(std::memory_order_relaxed))
        {
          aborted = true;
          break;
        }
        if (this->Thread == 0 && this->FC.Progress && this->TileCount > 0 &&
          this->FC.Progress((this->TilesDone + double(this->ProcessedCells) / this->TileCount) /
            std::max(1, img.NumTiles)))
        {
          this->FC.Abort.store(true);
          aborted = true;
          break;
        }
      }
    }
    if (aborted || this->ProcessedCells >= this->TileCount)
    {
      break;
    }
    if (!this->Sec && (this->OpenTotal == 0 || stragglers))
    {
      // Every ray of the tile has ended (early ray termination, mostly), or so few go on that
      // walking them costs less than melting the cells left: these are skipped, queued or
      // waiting, and the walk below finishes the rays.
      this->Cnt.SkippedOpaqueCells += this->TileCount - this->ProcessedCells;
      if (stragglers)
      {
        ++this->Cnt.StragglerTiles;
      }
      break;
    }
    if (this->Sec)
    {
      // The thesis's repeated passes, with the stale next entries recomputed when needed.
      if (this->SecPass(blocked))
      {
        continue;
      }
      if (blocked && this->StalePixels)
      {
        this->RecomputeNextEntries();
        if (this->SecPass(blocked))
        {
          continue;
        }
      }
    }
    // The queue ran dry with cells left: a visibility cycle (or cells behind one).
    ++this->Cnt.Stalls;
    if (!this->ComponentsDone)
    {
      this->ComputeComponents();
      this->ComponentsDone = true;
      this->ForcePos = 0;
    }
    // A front external cell is never forced in the 3.6.2 variant: its segments could start out
    // of order.
    int32_t forced = -1;
    while (this->ForcePos < ts.ForceOrder.size())
    {
      const int32_t cell = ts.ForceOrder[this->ForcePos++];
      if (Waiting(this->Deg[this->Entry(cell)]) && !this->IsSecCell(cell))
      {
        forced = cell;
        break;
      }
    }
    if (forced < 0)
    {
      for (int32_t e = cb; e < ce && forced < 0; ++e) // the tile's entries
      {
        const int32_t cell = img.TileCells[e];
        if (Waiting(this->Deg[e]) && !this->IsSecCell(cell))
        {
          forced = cell;
        }
      }
    }
    if (forced < 0)
    {
      if (this->Sec)
      {
        return false; // only front external cells left, none admissible
      }
      break;
    }
    this->Force(forced, this->Entry(forced));
  }

  // Pixels still active (stragglers, cycles broken late, degenerate input): finished by ray
  // casting, each in the pass that stores it. Uncovered pixels keep PixelDone throughout
  // (nothing starts a segment there).
  int64_t walked = 0;
  for (int j = this->Y0; j < this->Y1; ++j)
  {
    for (int i = this->ColumnBegin(j); i < this->ColumnEnd(j); ++i)
    {
      PixelState& P = this->Pixel(i, j);
      if (!aborted && P.Code >= 0)
      {
        ++walked;
        this->Walk(P, i, j, -1);
      }
      const size_t p = this->ImagePixel(i, j);
      if (this->Sec ? P.Code != PixelEmpty : img.FragStart[p] != img.FragStart[p + 1])
      {
        StorePixel(ctx.Out, i, j, P.Acc);
      }
      P.Code = PixelDone;
    }
  }
  this->Cnt.WalkedPixels += walked;
  ts.Dirty = false;
  return true;
}

std::vector<double> ViewKey(const Camera& c)
{
  std::vector<double> k = { c.Perspective ? 1.0 : 0.0 };
  for (int r = 0; r < 3; ++r)
  {
    for (int q = 0; q < 3; ++q)
    {
      k.push_back(c.EyeFromWorld[4 * r + q]);
    }
    // The orientation of a projected face depends on the eye position only in perspective.
    k.push_back(c.Perspective ? c.EyeFromWorld[4 * r + 3] : 0.0);
  }
  return k;
}

/// What the image cache depends on besides the view: the image, the tiles asked for (automatic
/// tiles depend on the thread count, not on the frame: the same camera covers the same rows) and
/// the bands of its Screen. A frame whose key matches needs no face bins.
std::vector<double> ImageKey(
  const Camera& c, int requestedTileRows, int numThreads, int bandHeight, bool sec)
{
  std::vector<double> k(c.EyeFromWorld, c.EyeFromWorld + 12);
  const double more[] = { double(c.Width), double(c.Height), c.Perspective ? 1.0 : 0.0, c.Fx, c.Fy,
    c.Cx, c.Cy, c.NearDepth, double(requestedTileRows),
    requestedTileRows > 0 ? 0.0 : double(numThreads), double(bandHeight), sec ? 1.0 : 0.0 };
  k.insert(k.end(), std::begin(more), std::end(more));
  return k;
}

bool SameKey(const std::vector<double>& a, const std::vector<double>& b)
{
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

/// MeshCache: what the cells are, whatever the view.
void BuildMesh(const Mesh& mesh, ThreadPool& pool, MeshCache& cache)
{
  cache.Degenerate.resize(mesh.NumTets);
  double diag2 = 0.0;
  for (int d = 0; d < 3; ++d)
  {
    const double e = mesh.Bounds[2 * d + 1] - mesh.Bounds[2 * d];
    diag2 += e > 0 ? e * e : 0.0;
  }
  const double threshold = 1e-12 * diag2 * std::sqrt(diag2);
  const double* pts = mesh.Points.data();
  const int64_t chunk = 16384;
  pool.ParallelFor((mesh.NumTets + chunk - 1) / chunk, [&](int64_t item, int) {
    const int64_t b = item * chunk, e = std::min<int64_t>(mesh.NumTets, b + chunk);
    for (int64_t c = b; c < e; ++c)
    {
      const int32_t* tv = mesh.Cells[c].Vertex;
      const double vol = TetSignedVolume(
        pts + 3 * tv[0], pts + 3 * tv[1], pts + 3 * tv[2], pts + 3 * tv[3]);
      cache.Degenerate[c] = !(std::fabs(vol) > threshold);
    }
  });
}

void BuildView(const Mesh& mesh, const Frame& frame, ThreadPool& pool, ViewCache& view)
{
  view.Mask.resize(mesh.NumTets);
  const ProjectedVertex* pv = frame.Vertices.data();
  const int64_t chunk = 16384;
  pool.ParallelFor((mesh.NumTets + chunk - 1) / chunk, [&](int64_t item, int) {
    const int64_t b = item * chunk, e = std::min<int64_t>(mesh.NumTets, b + chunk);
    for (int64_t c = b; c < e; ++c)
    {
      const int32_t* tv = mesh.Cells[c].Vertex;
      uint8_t m = 0;
      for (int f = 0; f < 4; ++f)
      {
        const int* fv = TetFaceVertices[f];
        const WideInt a = TriangleArea2(pv, tv[fv[0]], tv[fv[1]], tv[fv[2]]);
        m |= a > 0 ? uint8_t(1u << f) : (a < 0 ? uint8_t(0x10u << f) : uint8_t(0));
      }
      view.Mask[c] = m;
    }
  });
  // The faces FaceBins gives the Screen: boundary, counter-clockwise, wholly in front of the eye.
  view.FrontBoundary.assign(mesh.NumTets, 0);
  for (const int32_t face : mesh.BoundaryFaces)
  {
    const int32_t cell = face >> 2, f = face & 3;
    const int32_t* tv = mesh.Cells[cell].Vertex;
    const int* fv = TetFaceVertices[f];
    if ((view.Mask[cell] & (1u << f)) && pv[tv[fv[0]]].Projectable &&
      pv[tv[fv[1]]].Projectable && pv[tv[fv[2]]].Projectable)
    {
      view.FrontBoundary[cell] |= uint8_t(1u << f);
    }
  }
}

/// The Screen of the whole image (flattened BandScreens). Returns false if it is too large for
/// 32-bit fragment indices.
bool BuildScreen(FrameContext& fc, ImageCache& img)
{
  const BandContext& ctx = fc.Band;
  const FaceBins& bins = fc.Bins.Get();
  const int numBands = bins.NumBands;
  const int W = ctx.C.Width, H = ctx.C.Height;
  std::vector<std::vector<Frag>> bandFrags(numBands);
  std::vector<std::vector<int32_t>> bandStart(numBands);
  fc.Pool.ParallelFor(numBands, [&](int64_t band, int thread) {
    const auto a = Clock::now();
    BandScreen& screen = fc.Screens[thread];
    screen.Build(ctx.M, ctx.F, ctx.C, bins, static_cast<int>(band));
    std::vector<Frag>& out = bandFrags[band];
    out.resize(screen.Sorted.size());
    for (size_t k = 0; k < screen.Sorted.size(); ++k)
    {
      out[k].Depth = screen.Sorted[k].Depth;
      out[k].Scalar = screen.Sorted[k].Scalar;
      out[k].Face = screen.Sorted[k].Face;
    }
    bandStart[band] = screen.Start;
    fc.RayGenSeconds[thread] += Seconds(a, Clock::now());
  });
  std::vector<int64_t> base(static_cast<size_t>(numBands) + 1, 0);
  for (int b = 0; b < numBands; ++b)
  {
    base[b + 1] = base[b] + static_cast<int64_t>(bandFrags[b].size());
  }
  if (base[numBands] >= std::numeric_limits<int32_t>::max())
  {
    return false;
  }
  img.Frags.resize(base[numBands]);
  img.FragStart.resize(static_cast<size_t>(W) * H + 1);
  fc.Pool.ParallelFor(numBands, [&](int64_t band, int thread) {
    const auto a = Clock::now();
    const int y0 = static_cast<int>(band) * bins.BandHeight;
    const int y1 = std::min(H, y0 + bins.BandHeight);
    std::copy(bandFrags[band].begin(), bandFrags[band].end(), img.Frags.begin() + base[band]);
    const int n = W * (y1 - y0);
    for (int l = 0; l < n; ++l)
    {
      img.FragStart[static_cast<size_t>(y0) * W + l] =
        static_cast<int32_t>(base[band] + bandStart[band][l]);
    }
    std::vector<Frag>().swap(bandFrags[band]);
    fc.RayGenSeconds[thread] += Seconds(a, Clock::now());
  });
  img.FragStart[static_cast<size_t>(W) * H] = static_cast<int32_t>(base[numBands]);
  img.RowBegin.assign(H, 0);
  img.RowEnd.assign(H, 0);
  fc.Pool.ParallelFor(H, [&](int64_t j, int) {
    const int32_t* row = img.FragStart.data() + j * W;
    int begin = 0, end = W;
    while (begin < W && row[begin] == row[begin + 1])
    {
      ++begin;
    }
    while (end > begin && row[end - 1] == row[end])
    {
      --end;
    }
    img.RowBegin[j] = begin;
    img.RowEnd[j] = end;
  });
  return true;
}

/// The fragments' entry scalars for the frame's scalars, as the Screen interpolates them.
void RefreshEntryScalars(FrameContext& fc, ImageCache& img)
{
  const BandContext& ctx = fc.Band;
  img.SceneGeneration = fc.SceneGeneration;
  if (img.Sec)
  {
    return; // no fragments
  }
  fc.Pool.ParallelFor(img.Height, [&](int64_t j, int) {
    for (int i = img.RowBegin[j]; i < img.RowEnd[j]; ++i)
    {
      const size_t p = static_cast<size_t>(j) * img.Width + i;
      for (int32_t k = img.FragStart[p]; k < img.FragStart[p + 1]; ++k)
      {
        Frag& f = img.Frags[k];
        const int32_t* tv = ctx.M.Cells[f.Face >> 2].Vertex;
        const int* fv = TetFaceVertices[f.Face & 3];
        double depth; // unchanged
        InterpolateOnFace(
          ctx.F, tv[fv[0]], tv[fv[1]], tv[fv[2]], i + 0.5, j + 0.5, depth, f.Scalar);
      }
    }
  });
}

/// Tiles of each cell (pixel bounding box) and the per-tile in-degrees; the external ones only
/// when the image has a Screen (not in the 3.6.2 variant).
void BuildDependencies(FrameContext& fc, const std::vector<uint8_t>& degenerate,
  const ViewCache& view, ImageCache& img)
{
  const BandContext& ctx = fc.Band;
  const Mesh& mesh = ctx.M;
  const ProjectedVertex* pv = ctx.F.Vertices.data();
  const int W = img.Width, H = img.Height, R = img.TileRows;
  img.Tiles.resize(mesh.NumTets);
  // Boxes in 16 bits: larger images leave them out (AnyOpenPixel then projects the vertices).
  const bool narrowImage = W <= 65536 && H <= 65536;
  struct CellBox
  {
    uint16_t I0, I1, J0, J1;
    bool Projectable; // all four vertices (else the box is not to be trusted)
  };
  std::vector<CellBox> boxes(mesh.NumTets); // each cell's, for all of its entries
  const int64_t chunk = 16384;
  fc.Pool.ParallelFor((mesh.NumTets + chunk - 1) / chunk, [&](int64_t item, int) {
    const int64_t b = item * chunk, e = std::min<int64_t>(mesh.NumTets, b + chunk);
    for (int64_t c = b; c < e; ++c)
    {
      const int32_t* tv = mesh.Cells[c].Vertex;
      const PixelBox box = CellPixelBox(pv, tv, W, 0, H);
      CellTiles& t = img.Tiles[c];
      if (box.Empty())
      {
        t.T0 = 0;
        t.T1 = -1;
        continue;
      }
      t.T0 = static_cast<int32_t>(box.J0 / R);
      t.T1 = static_cast<int32_t>(box.J1 / R);
      CellBox& cb = boxes[c];
      cb.Projectable = narrowImage && pv[tv[0]].Projectable && pv[tv[1]].Projectable &&
        pv[tv[2]].Projectable && pv[tv[3]].Projectable;
      cb.I0 = static_cast<uint16_t>(box.I0);
      cb.I1 = static_cast<uint16_t>(box.I1);
      cb.J0 = static_cast<uint16_t>(box.J0);
      cb.J1 = static_cast<uint16_t>(box.J1);
    }
  });
  img.TileStart.assign(static_cast<size_t>(img.NumTiles) + 1, 0);
  int64_t entries = 0;
  for (int64_t c = 0; c < mesh.NumTets; ++c)
  {
    CellTiles& t = img.Tiles[c];
    t.Base = static_cast<int32_t>(entries);
    for (int32_t q = t.T0; q <= t.T1; ++q)
    {
      ++img.TileStart[q + 1];
    }
    entries += std::max(0, t.T1 - t.T0 + 1);
  }
  for (int q = 0; q < img.NumTiles; ++q)
  {
    img.TileStart[q + 1] += img.TileStart[q];
  }
  img.TileCells.resize(entries);
  img.EntryOf.resize(entries);
  {
    std::vector<int32_t> fill(img.TileStart.begin(), img.TileStart.end() - 1);
    for (int64_t c = 0; c < mesh.NumTets; ++c)
    {
      const CellTiles& t = img.Tiles[c];
      for (int32_t q = t.T0; q <= t.T1; ++q)
      {
        img.EntryOf[t.Base + (q - t.T0)] = fill[q];
        img.TileCells[fill[q]++] = static_cast<int32_t>(c);
      }
    }
  }
  img.InitDeg.assign(entries, 0);
  img.Info.resize(entries);
  const uint8_t* mask = view.Mask.data();
  // The entries in chunks, whatever their tiles (one tile can hold half of them: the LOX Post
  // seen end-on).
  fc.Pool.ParallelFor((entries + chunk - 1) / chunk, [&](int64_t item, int) {
    const int32_t b = static_cast<int32_t>(item * chunk);
    const int32_t end = static_cast<int32_t>(std::min<int64_t>(entries, b + chunk));
    int T = static_cast<int>(
      std::upper_bound(img.TileStart.begin(), img.TileStart.end(), b) - img.TileStart.begin() - 1);
    auto entry = [&](int32_t cell) { return img.EntryIn(cell, T); };
    // Internal: one per front internal face whose neighbour also meets the tile.
    for (int32_t e = b; e < end; ++e)
    {
      while (e >= img.TileStart[T + 1])
      {
        ++T;
      }
      const int32_t c = img.TileCells[e];
      const CellRecord& rec = mesh.Cells[c];
      int32_t deg = 0;
      EntryInfo& info = img.Info[e];
      for (int f = 0; f < 4; ++f)
      {
        if ((mask[c] & (1u << f)) && rec.Next[f] >= 0 && entry(rec.Next[f] >> 2) >= 0)
        {
          ++deg;
        }
        info.Behind[f] =
          (mask[c] & (0x10u << f)) && rec.Next[f] >= 0 ? entry(rec.Next[f] >> 2) : -1;
      }
      img.InitDeg[e] = deg;
      info.Cell = c;
      info.Mask = mask[c];
      info.Flags = degenerate[c] ? EntryInfo::Degenerate : 0;
      const CellBox& box = boxes[c]; // not empty: in the tile
      if (box.Projectable)
      {
        info.I0 = box.I0;
        info.I1 = box.I1;
        info.J0 = box.J0;
        info.J1 = box.J1;
      }
      else
      {
        info.Flags |= EntryInfo::NoBox;
      }
    }
  });
  std::vector<CellBox>().swap(boxes);
  std::vector<std::vector<int32_t>> seeds(img.NumTiles);
  fc.Pool.ParallelFor(img.NumTiles, [&](int64_t tile, int) {
    const int T = static_cast<int>(tile);
    auto entry = [&](int32_t cell) { return img.EntryIn(cell, T); };
    // External: one per ray segment that is not the first of its pixel.
    const int y0 = T * R, y1 = std::min(H, y0 + R);
    for (size_t p = static_cast<size_t>(y0) * W; p < static_cast<size_t>(y1) * W && !img.Sec; ++p)
    {
      for (int32_t k = img.FragStart[p]; k < img.FragStart[p + 1]; ++k)
      {
        Frag& f = img.Frags[k];
        f.Entry = entry(f.Face >> 2);
        if (f.Entry >= 0 && k > img.FragStart[p])
        {
          ++img.InitDeg[f.Entry];
        }
      }
    }
    for (int32_t e = img.TileStart[T]; e < img.TileStart[T + 1]; ++e)
    {
      const int32_t c = img.TileCells[e];
      if (img.InitDeg[e] == 0 && !(img.Sec && view.FrontBoundary[c]))
      {
        seeds[T].push_back(e);
      }
    }
  });
  img.SeedStart.assign(static_cast<size_t>(img.NumTiles) + 1, 0);
  for (int q = 0; q < img.NumTiles; ++q)
  {
    img.SeedStart[q + 1] = img.SeedStart[q] + static_cast<int32_t>(seeds[q].size());
  }
  img.Seeds.clear();
  img.Seeds.reserve(img.SeedStart[img.NumTiles]);
  for (const std::vector<int32_t>& tileSeeds : seeds)
  {
    img.Seeds.insert(img.Seeds.end(), tileSeeds.begin(), tileSeeds.end());
  }
  img.TileOrder.resize(img.NumTiles);
  std::iota(img.TileOrder.begin(), img.TileOrder.end(), 0);
  auto cells = [&](int32_t t) { return img.TileStart[t + 1] - img.TileStart[t]; };
  std::stable_sort(img.TileOrder.begin(), img.TileOrder.end(),
    [&](int32_t a, int32_t b) { return cells(a) > cells(b); });
}
} // namespace

bool MeltingCellsHasVectorSteps()
{
#if TETSPAN_MC_AVX2
  return CpuHasAvx2();
#else
  return false;
#endif
}

namespace
{
/// Melting Cells' frame: the visibility preprocessing (kept between frames in Cache while the
/// mesh, the view and the image stay), then the tiles melted in parallel.
class MeltingCellsAlgorithm final : public FrameAlgorithm
{
public:
  void RenderFrame(FrameContext& fc) override;

private:
  MeltingCellsCache Cache;
};
}

std::unique_ptr<FrameAlgorithm> CreateMeltingCellsAlgorithm()
{
  return std::unique_ptr<FrameAlgorithm>(new MeltingCellsAlgorithm);
}

void MeltingCellsAlgorithm::RenderFrame(FrameContext& fc)
{
  const BandContext& ctx = fc.Band;
  const MeltingCellsOptions& settings = fc.Options.MeltingCells;
  const int numThreads = fc.Pool.GetNumberOfThreads();
  const int W = ctx.C.Width, H = ctx.C.Height;
  MeltingCellsCache* cache = &this->Cache;
  if (!settings.CachePreprocessing)
  {
    cache->View.Valid = false;
    cache->Image.Valid = false;
  }
  const MeshKey meshKey = MakeMeshKey(ctx.M);
  uint64_t prepTicks = 0;

  if (!(cache->Mesh.Valid && cache->Mesh.Mesh_ == meshKey))
  {
    const uint64_t t0 = TETSPAN_TICKS();
    BuildMesh(ctx.M, fc.Pool, cache->Mesh);
    prepTicks += TETSPAN_TICKS() - t0;
    cache->Mesh.Valid = true;
    cache->Mesh.Mesh_ = meshKey;
  }

  // Visibility preprocessing, step 1: face orientations (the internal dependencies). Independent
  // of the transfer function and of the image size.
  ViewCache& view = cache->View;
  const std::vector<double> viewKey = ViewKey(ctx.C);
  if (!(view.Valid && view.Mesh_ == meshKey && SameKey(view.Key, viewKey)))
  {
    const uint64_t t0 = TETSPAN_TICKS();
    BuildView(ctx.M, ctx.F, fc.Pool, view);
    prepTicks += TETSPAN_TICKS() - t0;
    view.Valid = true;
    view.Mesh_ = meshKey;
    view.Key = viewKey;
    view.Generation = cache->NextGeneration++;
    ++fc.Counters[0].ViewBuilds;
  }

  // Step 2: the Screen, the tiles and the external dependencies (3.6.2: the tiles and the
  // internal in-degrees only). Independent of the transfer function.
  ImageCache& img = cache->Image;
  const bool secWanted = settings.SortedExternalCells;
  const std::vector<double> imageKey =
    ImageKey(ctx.C, settings.TileRows, numThreads, fc.Bins.BandHeight(), secWanted);
  const bool imageCached = img.Valid && img.Mesh_ == meshKey &&
    img.ViewGeneration == view.Generation && SameKey(img.Key, imageKey);
  int tileRows = img.TileRows;
  if (imageCached)
  {
    fc.Bins.FrontFaces = img.FrontFaces;
    if (img.SceneGeneration != fc.SceneGeneration)
    {
      RefreshEntryScalars(fc, img); // new scalars, same geometry
    }
  }
  else
  {
    // Automatic tiles: the FIFO melts a tile in waves that sweep all of its pixels, so their
    // states should stay in a core's cache (about 2 MB of them; 900x900 in one tile: 1.2x
    // slower), and about four tiles per thread over the rows the mesh covers (the bands with
    // front boundary faces) balance the load: the LOX Post seen end-on covers 108 rows of 900.
    const FaceBins& bins = fc.Bins.Get();
    const int64_t stateRowBytes = int64_t(std::max(1, W)) * int64_t(sizeof(PixelState));
    const int cacheRows =
      static_cast<int>(std::max<int64_t>(8, (int64_t(2) << 20) / stateRowBytes));
    int firstBand = -1, lastBand = -1;
    for (int b = 0; b < bins.NumBands; ++b)
    {
      if (bins.BandStart[b + 1] > bins.BandStart[b])
      {
        firstBand = firstBand < 0 ? b : firstBand;
        lastBand = b;
      }
    }
    const int coveredRows = firstBand < 0
      ? H
      : std::min(H, (lastBand + 1) * bins.BandHeight) - firstBand * bins.BandHeight;
    const int balanceRows = numThreads <= 1
      ? H
      : std::max(8, (coveredRows + 4 * numThreads - 1) / (4 * numThreads));
    tileRows = settings.TileRows > 0 ? settings.TileRows : std::min(cacheRows, balanceRows);
    tileRows = std::min(std::max(1, tileRows), H);
  }
  const int numTiles = (H + tileRows - 1) / tileRows;
  auto buildImage = [&](bool sec) {
    img.Valid = false;
    img.Width = W;
    img.Height = H;
    img.TileRows = tileRows;
    img.NumTiles = numTiles;
    img.Sec = sec;
    img.SecFailed = secWanted && !sec;
    img.FrontFaces = fc.Bins.Get().FrontFaces;
    if (sec)
    {
      // No ray lists at all: neither the flattened Screen nor the band Screens it is built from.
      std::vector<int32_t>().swap(img.FragStart);
      std::vector<int32_t>().swap(img.RowBegin);
      std::vector<int32_t>().swap(img.RowEnd);
      std::vector<Frag>().swap(img.Frags);
      for (BandScreen& screen : fc.Screens)
      {
        screen = BandScreen();
      }
    }
    else if (!BuildScreen(fc, img))
    {
      return false;
    }
    const uint64_t t0 = TETSPAN_TICKS();
    BuildDependencies(fc, cache->Mesh.Degenerate, view, img);
    prepTicks += TETSPAN_TICKS() - t0;
    img.Valid = true;
    img.Mesh_ = meshKey;
    img.Key = imageKey;
    img.ViewGeneration = view.Generation;
    img.SceneGeneration = fc.SceneGeneration;
    ++fc.Counters[0].ImageBuilds;
    return true;
  };
  if (!imageCached && !buildImage(secWanted))
  {
    // More ray segments than 32-bit indices: render with Koyamada's walk (same image).
    RenderFrameKoyamada(fc);
    return;
  }

  // Rendering: each tile melts its cells with its own queue; the in-degrees are copied.
  cache->Threads.resize(numThreads);
  auto melt = [&]() {
    cache->Deg.resize(img.InitDeg.size()); // each tile copies its own entries' in-degrees
    cache->NodeOf.resize(img.InitDeg.size());
    for (ThreadScratch& ts : cache->Threads)
    {
      ts.CycleCells.clear();
    }
    std::atomic<int64_t> tilesDone(0);
    std::atomic<bool> gaveUp(false);
    fc.Pool.ParallelFor(numTiles, [&](int64_t item, int thread) {
      if (fc.Abort.load(std::memory_order_relaxed) || gaveUp.load(std::memory_order_relaxed))
      {
        return;
      }
      const int32_t tile = img.TileOrder[item];
      const auto a = Clock::now();
      TileMelter melter(ctx, view, img, *cache, cache->Threads[thread], fc.Counters[thread],
        tile, settings.Lifo, fc, thread, tilesDone.load(), img.Sec);
      if (!melter.Run())
      {
        gaveUp.store(true);
      }
      fc.WalkSeconds[thread] += Seconds(a, Clock::now());
      const int64_t done = tilesDone.fetch_add(1) + 1;
      if (thread == 0 && fc.Progress && fc.Progress(double(done) / numTiles))
      {
        fc.Abort.store(true);
      }
    });
    return !gaveUp.load();
  };
  const std::vector<WalkCounters> countersBefore = fc.Counters;
  if (!melt())
  {
    // The 3.6.2 variant cannot order this mesh's segments with one entry per pixel: the frame
    // (and, while the view and size stay, the next ones) use the ray lists. The counters of the
    // attempt are dropped; its time stays in the frame's.
    fc.Counters = countersBefore;
    if (!buildImage(false))
    {
      RenderFrameKoyamada(fc);
      return;
    }
    melt();
  }
  if (img.SecFailed)
  {
    ++fc.Counters[0].SecFallbacks;
  }
  // Wall-clock ticks; the renderer divides the sum over threads by the thread count.
  fc.Counters[0].TicksPreprocessing += prepTicks * static_cast<uint64_t>(numThreads);
  int64_t bytes = img.Bytes() +
    static_cast<int64_t>(cache->Deg.capacity() * sizeof(int32_t) +
      cache->NodeOf.capacity() * sizeof(int32_t) + view.Mask.capacity() +
      cache->Mesh.Degenerate.capacity() + view.FrontBoundary.capacity());
  for (const ThreadScratch& ts : cache->Threads)
  {
    bytes += ts.Bytes();
  }
  fc.Counters[0].MeltingCellsBytes = bytes;
  fc.Counters[0].MeltingCellsScreenBytes = img.ScreenBytes();

  // Distinct cells found in cycles (a cell can be in a cycle of several tiles).
  std::vector<int32_t> cycle;
  for (ThreadScratch& ts : cache->Threads)
  {
    cycle.insert(cycle.end(), ts.CycleCells.begin(), ts.CycleCells.end());
  }
  std::sort(cycle.begin(), cycle.end());
  fc.Counters[0].CellsInCycles +=
    static_cast<int64_t>(std::unique(cycle.begin(), cycle.end()) - cycle.begin());
  if (!settings.CachePreprocessing)
  {
    cache->View = ViewCache();
    cache->Image = ImageCache();
  }
}

} // namespace tetspan
