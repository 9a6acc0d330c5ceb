// SPDX-License-Identifier: BSD-3-Clause
// Melting Cells' AVX-512 kernels: a back face's pixels stepped eight at a time
// (MeltFaceMidPoint512, MeltFaceExact512: TetSpanMeltingCellsLanes.txx on the eight-lane layer
// below), each operation the scalar step's, in the same order, so that the image is the same to
// the bit as the four-lane and the per-pixel steps'. A pixel's state is one cache line, one zmm
// register: eight loads and an 8x8 transpose give the lanes, instead of the four-lane layer's
// sixteen loads and four 4x4 transposes for the same pixels. This file alone is compiled for
// AVX-512 F/DQ/VL/BW (without contraction of products and sums: CMakeLists.txt); the melter calls
// it only where CpuHasAvx512(). As for the AVX2 file, only the functions declared in
// TetSpanMeltingCells.h leave it.
#include "TetSpanMeltingCells.h"

#include "TetSpanExp.h"

#include <algorithm>

#if TETSPAN_AVX512
#if !defined(__AVX512F__) || !defined(__AVX512DQ__) || !defined(__AVX512VL__)
#error "TetSpanMeltingCellsKernels512.cxx is to be compiled for AVX-512 (-mavx512f/dq/vl/bw)"
#endif
#include <immintrin.h>

namespace tetspan
{
namespace mc
{

namespace
{
/// Transposes the 8x8 block of rows a[0..7] (its own inverse).
inline void Transpose8(__m512d a[8])
{
  __m512d t[8], u[8];
  for (int q = 0; q < 8; q += 2) // unrolled
  {
    t[q] = _mm512_unpacklo_pd(a[q], a[q + 1]);     // a_q[0] a_q+1[0] a_q[2] a_q+1[2] ...
    t[q + 1] = _mm512_unpackhi_pd(a[q], a[q + 1]); // the odd columns
  }
  // 128-bit pieces: u[0] = columns 0 and 4 of rows 0-3 (interleaved), u[2] = 2 and 6, and the
  // same for rows 4-7 in u[4], u[6]; the odd columns in u[1], u[3], u[5], u[7].
  for (int q = 0; q < 2; ++q)
  {
    u[q] = _mm512_shuffle_f64x2(t[q], t[q + 2], 0x88);
    u[q + 2] = _mm512_shuffle_f64x2(t[q], t[q + 2], 0xDD);
    u[q + 4] = _mm512_shuffle_f64x2(t[q + 4], t[q + 6], 0x88);
    u[q + 6] = _mm512_shuffle_f64x2(t[q + 4], t[q + 6], 0xDD);
  }
  a[0] = _mm512_shuffle_f64x2(u[0], u[4], 0x88);
  a[4] = _mm512_shuffle_f64x2(u[0], u[4], 0xDD);
  a[2] = _mm512_shuffle_f64x2(u[2], u[6], 0x88);
  a[6] = _mm512_shuffle_f64x2(u[2], u[6], 0xDD);
  a[1] = _mm512_shuffle_f64x2(u[1], u[5], 0x88);
  a[5] = _mm512_shuffle_f64x2(u[1], u[5], 0xDD);
  a[3] = _mm512_shuffle_f64x2(u[3], u[7], 0x88);
  a[7] = _mm512_shuffle_f64x2(u[3], u[7], 0xDD);
}

/// The lane layer of TetSpanMeltingCellsLanes.txx on eight AVX-512 lanes: comparisons give mask
/// registers and selections are masked blends (no lane-mask table).
struct Avx512Lanes
{
  static constexpr int N = 8;
  using V = __m512d;
  using Index = __m512i; // the piece of each lane
  struct Rows
  {
    V R, G, B, T, Z, S, LengthPerDepth, Rest; // Rest: Code and Frag
  };
  static V Splat(double v) { return _mm512_set1_pd(v); }
  static V Zero() { return _mm512_setzero_pd(); }
  static V Load(const double* p) { return _mm512_load_pd(p); }
  static void Store(double* p, V v) { _mm512_store_pd(p, v); }
  template <int Predicate>
  static int Where(V a, V b)
  {
    return _mm512_cmp_pd_mask(a, b, Predicate);
  }
  static V Select(int lanes, V a, V b)
  {
    return _mm512_mask_blend_pd(static_cast<__mmask8>(lanes), b, a);
  }
  template <int Predicate>
  static V SelectWhere(V x, V y, V a, V b)
  {
    return _mm512_mask_blend_pd(_mm512_cmp_pd_mask(x, y, Predicate), b, a);
  }
  static V Abs(V x) { return _mm512_andnot_pd(_mm512_set1_pd(-0.0), x); }
  static V Min(V a, V b) { return _mm512_min_pd(a, b); }
  static V Max(V a, V b) { return _mm512_max_pd(a, b); }
  static V Ceil(V x)
  {
    return _mm512_roundscale_pd(x, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC);
  }
  static void ExpScale(V y, V& dk, V& scale)
  {
    const __m256i k = _mm512_cvttpd_epi32(y);
    dk = _mm512_cvtepi32_pd(k);
    scale = _mm512_castsi512_pd(_mm512_slli_epi64(
      _mm512_sub_epi64(_mm512_set1_epi64(1023), _mm512_cvtepi32_epi64(k)), 52));
  }
  static Index PieceIndex(const LaneTable& table, V v)
  {
    __m512i piece = _mm512_setzero_si512();
    for (int q = 0; q < table.Interior; ++q)
    {
      piece = _mm512_mask_add_epi64(piece,
        _mm512_cmp_pd_mask(_mm512_set1_pd(table.InteriorS[q]), v, _CMP_LE_OQ), piece,
        _mm512_set1_epi64(1));
    }
    return piece;
  }
  static Index NextIndex(Index index) { return _mm512_add_epi64(index, _mm512_set1_epi64(1)); }
  static V Pick(const double* column, Index index)
  {
    // The table's four doubles twice: the piece's three bits always land on its entry.
    return _mm512_permutexvar_pd(index, _mm512_broadcast_f64x4(_mm256_load_pd(column)));
  }
  static V PixelCentres(const int32_t* p)
  {
    return _mm512_cvtepi32_pd(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p))) +
      _mm512_set1_pd(0.5);
  }
  static void LoadNodes(const double* const node[N], V& a, V& b, V& c, V& d)
  {
    alignas(64) double v[4][N];
    for (int l = 0; l < N; ++l)
    {
      for (int q = 0; q < 4; ++q)
      {
        v[q][l] = node[l][q];
      }
    }
    a = _mm512_load_pd(v[0]);
    b = _mm512_load_pd(v[1]);
    c = _mm512_load_pd(v[2]);
    d = _mm512_load_pd(v[3]);
  }
  static int LoadActive(
    PixelState* const lane[N], int inSpan, int32_t cell, int64_t& skippedOpaque, Rows& rows)
  {
    __m512d a[8];
    for (int l = 0; l < N; ++l) // unrolled: one cache line a pixel
    {
      a[l] = _mm512_load_pd(&lane[l]->Acc.R);
    }
    Transpose8(a);
    // The low halves of Rest are the codes; cell >= 0: finished pixels never match.
    const __m256i codes = _mm512_cvtepi64_epi32(_mm512_castpd_si512(a[7]));
    const int active =
      inSpan & _mm256_cmpeq_epi32_mask(_mm256_srai_epi32(codes, 2), _mm256_set1_epi32(cell));
    if (active != inSpan) // an active lane is not opaque
    {
      skippedOpaque += __builtin_popcount(
        inSpan & _mm256_cmpeq_epi32_mask(codes, _mm256_set1_epi32(PixelOpaque)));
    }
    rows = { a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7] };
    return active;
  }
  static V WithCode(V rest, int32_t next)
  {
    return _mm512_castsi512_pd(
      _mm512_mask_blend_epi32(0x5555, _mm512_castpd_si512(rest), _mm512_set1_epi32(next)));
  }
  static void StoreRows(PixelState* const lane[N], Rows rows)
  {
    __m512d a[8] = { rows.R, rows.G, rows.B, rows.T, rows.Z, rows.S, rows.LengthPerDepth,
      rows.Rest };
    Transpose8(a);
    for (int l = N - 1; l >= 0; --l) // unrolled; the last first (StoreRows in the .txx)
    {
      _mm512_store_pd(&lane[l]->Acc.R, a[l]);
    }
  }
};

#include "TetSpanMeltingCellsLanes.txx"
} // namespace

int MeltFaceMidPoint512(PixelState* tilePixels, const FacePixels& face, int32_t cell,
  int32_t next, const FaceInterpolator::AffineTerms& plane, const TransferFunction& tf,
  const LaneTable& table, double terminationAlpha, StoppedPixel* ends, FaceCounts& counts)
{
  return MeltFaceMidPointLanes<Avx512Lanes>(
    tilePixels, face, cell, next, plane, tf, table, terminationAlpha, ends, counts);
}

int MeltFaceExact512(PixelState* tilePixels, const FacePixels& face, int32_t cell,
  int32_t next, const FaceInterpolator::AffineTerms& plane, const SegmentIntegrator& integrator,
  const LaneTable& table, double terminationAlpha, StoppedPixel* ends, FaceCounts& counts)
{
  return MeltFaceExactLanes<Avx512Lanes>(
    tilePixels, face, cell, next, plane, integrator, table, terminationAlpha, ends, counts);
}

} // namespace mc
} // namespace tetspan

#endif
