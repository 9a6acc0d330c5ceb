// SPDX-License-Identifier: BSD-3-Clause
// Melting Cells' AVX2 kernels: a back face's pixels stepped four at a time (MeltFaceMidPoint,
// MeltFaceExact: TetSpanMeltingCellsLanes.txx on the four-lane layer below) and the narrow-frame
// scan conversion of its spans, each operation the scalar step's, in the same order, so that the
// image is the same to the bit. This file alone is compiled for AVX2 (without FMA, and with no
// contraction of products and sums: CMakeLists.txt); the melter calls it only where
// CpuHasAvx2(), and steps the pixels one by one elsewhere. Only the functions declared in
// TetSpanMeltingCells.h leave it: a header's inline function that this file emitted rather than
// inlined would be AVX2 code that the linker may keep for every caller.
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

/// The lane layer of TetSpanMeltingCellsLanes.txx on four AVX2 lanes.
struct Avx2Lanes
{
  static constexpr int N = 4;
  using V = __m256d;
  using Index = __m256i; // floats 2i and 2i + 1 of a table: its double i
  struct Rows
  {
    V R, G, B, T, Z, S, LengthPerDepth, Rest; // Rest: Code and Frag
  };
  static V Splat(double v) { return _mm256_set1_pd(v); }
  static V Zero() { return _mm256_setzero_pd(); }
  static V Load(const double* p) { return _mm256_load_pd(p); }
  static void Store(double* p, V v) { _mm256_store_pd(p, v); }
  template <int Predicate>
  static int Where(V a, V b)
  {
    return _mm256_movemask_pd(_mm256_cmp_pd(a, b, Predicate));
  }
  static V Select(int lanes, V a, V b) { return _mm256_blendv_pd(b, a, LaneMask(lanes)); }
  template <int Predicate>
  static V SelectWhere(V x, V y, V a, V b)
  {
    return _mm256_blendv_pd(b, a, _mm256_cmp_pd(x, y, Predicate));
  }
  static V Abs(V x) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), x); }
  static V Min(V a, V b) { return _mm256_min_pd(a, b); }
  static V Max(V a, V b) { return _mm256_max_pd(a, b); }
  static V Ceil(V x) { return _mm256_ceil_pd(x); }
  static void ExpScale(V y, V& dk, V& scale)
  {
    const __m128i k = _mm256_cvttpd_epi32(y);
    dk = _mm256_cvtepi32_pd(k);
    scale = _mm256_castsi256_pd(_mm256_slli_epi64(
      _mm256_sub_epi64(_mm256_set1_epi64x(1023), _mm256_cvtepi32_epi64(k)), 52));
  }
  static Index PieceIndex(const LaneTable& table, V v)
  {
    // Each comparison true is -1 in its lane: the piece is minus the sum.
    __m256i count = _mm256_setzero_si256();
    for (int q = 0; q < table.Interior; ++q)
    {
      count = _mm256_add_epi64(count,
        _mm256_castpd_si256(_mm256_cmp_pd(_mm256_set1_pd(table.InteriorS[q]), v, _CMP_LE_OQ)));
    }
    const __m256i piece = _mm256_sub_epi64(_mm256_setzero_si256(), count);
    const __m256i twice =
      _mm256_slli_epi32(_mm256_or_si256(piece, _mm256_slli_epi64(piece, 32)), 1);
    return _mm256_add_epi32(twice, _mm256_set_epi32(1, 0, 1, 0, 1, 0, 1, 0));
  }
  static Index NextIndex(Index index) { return _mm256_add_epi32(index, _mm256_set1_epi32(2)); }
  static V Pick(const double* column, Index index)
  {
    return _mm256_castps_pd(
      _mm256_permutevar8x32_ps(_mm256_castpd_ps(_mm256_load_pd(column)), index));
  }
  static V PixelCentres(const int32_t* p)
  {
    return _mm256_cvtepi32_pd(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))) + 0.5;
  }
  static void LoadNodes(const double* const node[N], V& a, V& b, V& c, V& d)
  {
    a = _mm256_loadu_pd(node[0]);
    b = _mm256_loadu_pd(node[1]);
    c = _mm256_loadu_pd(node[2]);
    d = _mm256_loadu_pd(node[3]);
    Transpose4(a, b, c, d);
  }
  static int LoadActive(
    PixelState* const lane[N], int inSpan, int32_t cell, int64_t& skippedOpaque, Rows& rows)
  {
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
      return 0;
    }
    rows.R = _mm256_load_pd(&lane[0]->Acc.R);
    rows.G = _mm256_load_pd(&lane[1]->Acc.R);
    rows.B = _mm256_load_pd(&lane[2]->Acc.R);
    rows.T = _mm256_load_pd(&lane[3]->Acc.R);
    Transpose4(rows.R, rows.G, rows.B, rows.T);
    rows.Z = _mm256_load_pd(&lane[0]->Z);
    rows.S = _mm256_load_pd(&lane[1]->Z);
    rows.LengthPerDepth = _mm256_load_pd(&lane[2]->Z);
    rows.Rest = _mm256_load_pd(&lane[3]->Z);
    Transpose4(rows.Z, rows.S, rows.LengthPerDepth, rows.Rest);
    return active;
  }
  static V WithCode(V rest, int32_t next)
  {
    return _mm256_castsi256_pd(
      _mm256_blend_epi32(_mm256_castpd_si256(rest), _mm256_set1_epi32(next), 0x55));
  }
  static void StoreRows(PixelState* const lane[N], Rows rows)
  {
    Transpose4(rows.R, rows.G, rows.B, rows.T);
    Transpose4(rows.Z, rows.S, rows.LengthPerDepth, rows.Rest);
    const V acc[4] = { rows.R, rows.G, rows.B, rows.T };
    const V pos[4] = { rows.Z, rows.S, rows.LengthPerDepth, rows.Rest };
    for (int l = N - 1; l >= 0; --l) // unrolled; the last first (StoreRows in the .txx)
    {
      _mm256_store_pd(&lane[l]->Acc.R, acc[l]);
      _mm256_store_pd(&lane[l]->Z, pos[l]);
    }
  }
};

#include "TetSpanMeltingCellsLanes.txx"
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

int MeltFaceMidPoint(PixelState* tilePixels, const FacePixels& face, int32_t cell,
  int32_t next, const FaceInterpolator::AffineTerms& plane, const TransferFunction& tf,
  const LaneTable& table, double terminationAlpha, StoppedPixel* ends, FaceCounts& counts)
{
  return MeltFaceMidPointLanes<Avx2Lanes>(
    tilePixels, face, cell, next, plane, tf, table, terminationAlpha, ends, counts);
}

int MeltFaceExact(PixelState* tilePixels, const FacePixels& face, int32_t cell, int32_t next,
  const FaceInterpolator::AffineTerms& plane, const SegmentIntegrator& integrator,
  const LaneTable& table, double terminationAlpha, StoppedPixel* ends, FaceCounts& counts)
{
  return MeltFaceExactLanes<Avx2Lanes>(
    tilePixels, face, cell, next, plane, integrator, table, terminationAlpha, ends, counts);
}

} // namespace mc
} // namespace tetspan

#endif
