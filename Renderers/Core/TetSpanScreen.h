// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanScreen.h
 * @brief The Screen of ray segments (thesis 3.1.4), built one horizontal band at a time.
 *
 * Every front-facing boundary face is scan-converted with the fill rule of TetSpanRaster.h; each
 * covered pixel gets a Fragment (entry depth, entry scalar, entry face), and each pixel's list is
 * sorted by entry depth so that a ray re-entering a non-convex mesh follows every segment in
 * order. Working band by band keeps the Screen small (a few rows) and lets the threads build
 * and consume their bands independently; the result does not depend on the thread count.
 */
#ifndef TetSpanScreen_h
#define TetSpanScreen_h

#include "TetSpanRaster.h"
#include "TetSpanFrame.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace tetspan
{

/// One ray segment's entry into the mesh.
struct Fragment
{
  double Depth;
  double Scalar;
  int32_t Face; ///< tet * 4 + local face of the boundary face
  int32_t Pixel; ///< index inside the band (row-major)
};

/// Front-facing boundary faces binned by band: BandFaces[BandStart[b] .. BandStart[b+1]).
struct FaceBins
{
  int BandHeight = 8;
  int NumBands = 0;
  std::vector<int32_t> BandStart;
  std::vector<int32_t> BandFaces;
  int64_t FrontFaces = 0;

  void Build(const Mesh& mesh, const Frame& frame, const Camera& camera, int bandHeight);
  int64_t Bytes() const
  {
    return static_cast<int64_t>((BandStart.size() + BandFaces.size()) * sizeof(int32_t));
  }
};

/// A frame's FaceBins, built on first use: Melting Cells' frames that reuse their cached Screen
/// need none. Not thread-safe: Get() them on the frame's thread, before a parallel loop.
class LazyFaceBins
{
public:
  LazyFaceBins(FaceBins& bins, const Mesh& mesh, const Frame& frame, const Camera& camera,
    int bandHeight)
    : Bins(bins)
    , M(mesh)
    , F(frame)
    , C(camera)
    , Height(std::max(1, bandHeight))
  {
  }
  const FaceBins& Get()
  {
    if (!this->Built)
    {
      this->Bins.Build(this->M, this->F, this->C, this->Height);
      this->Built = true;
      this->FrontFaces = this->Bins.FrontFaces;
    }
    return this->Bins;
  }
  int BandHeight() const { return this->Height; } ///< FaceBins::BandHeight, before building
  /// FaceBins::FrontFaces: the built bins', else what a cache of the same view recalls; -1 if
  /// neither.
  int64_t FrontFaces = -1;

private:
  FaceBins& Bins;
  const Mesh& M;
  const Frame& F;
  const Camera& C;
  int Height;
  bool Built = false;
};

/// The per-pixel sorted ray-segment lists of one band.
class BandScreen
{
public:
  /// Scan-converts the band's faces.
  void Build(
    const Mesh& mesh, const Frame& frame, const Camera& camera, const FaceBins& bins, int band);
  /// Scan-converts the given front boundary faces over rows [y0, y1).
  void Build(const Mesh& mesh, const Frame& frame, const Camera& camera, const int32_t* faces,
    size_t numFaces, int y0, int y1);

  int Y0 = 0, Y1 = 0, Width = 0;
  /// Fragments of pixel p (inside the band): Sorted[Start[p] .. Start[p+1]).
  std::vector<int32_t> Start;
  std::vector<Fragment> Sorted;
  int64_t Bytes() const
  {
    return static_cast<int64_t>(this->Start.capacity() * sizeof(int32_t) +
      (this->Sorted.capacity() + this->Unsorted.capacity()) * sizeof(Fragment));
  }

private:
  std::vector<Fragment> Unsorted;
  std::vector<int32_t> Cursor;
};

/**
 * The ray segments of one band, handed to its walker row by row from the top: either the band's
 * whole Screen built at once (thesis 3.1.4), or, per scanline, one row at a time from an active
 * list of the band's front boundary faces (the y-bucketed faces of thesis 3.6.1, after
 * Challinger): then the Screen never holds more than one row, whatever the band height, at the
 * price of one triangle setup per face and row. Both give the same lists.
 */
class BandRays
{
public:
  void Begin(const Mesh& mesh, const Frame& frame, const Camera& camera, const FaceBins& bins,
    int band, bool perScanline);
  /// Row j's lists (a Screen whose rows include j). Per scanline, rows must come top-down.
  const BandScreen& Row(int j);
  /// Whether Row() may be asked for the rows in any order, again and again (not per scanline).
  bool AnyRowOrder() const { return !this->PerScanline; }

  int Y0 = 0, Y1 = 0, Width = 0;
  /// Seconds spent building row Screens in Row() since Begin (ray generation, T_R).
  double RowBuildSeconds = 0.0;
  int64_t Bytes() const;

private:
  struct PendingFace
  {
    int32_t Top, Bottom, Face;
  };
  BandScreen Screen;
  bool PerScanline = false;
  const Mesh* M = nullptr;
  const Frame* F = nullptr;
  const Camera* C = nullptr;
  std::vector<PendingFace> Pending; // by top row, highest first
  size_t NextPending = 0;
  std::vector<PendingFace> Active;
  std::vector<int32_t> RowFaces;
};

/// Pixel columns [I0, I1] and rows [J0, J1].
struct PixelBox
{
  int64_t I0, I1, J0, J1;
  bool Empty() const { return this->I0 > this->I1 || this->J0 > this->J1; }
};

/// The pixels whose centres the front-facing (counter-clockwise) triangle (u, v, w) can cover,
/// the rows restricted to [y0, y1) and the columns to [0, width): false when there are none or the
/// triangle is back-facing or degenerate (ScanConvertFrontTriangle's box).
template <typename Int = WideInt>
bool FrontTriangleBox(const ProjectedVertex* pv, int32_t u, int32_t v, int32_t w, int width,
  int y0, int y1, PixelBox& box);

/// ScanConvertFrontTriangleSpans over the triangle's box (FrontTriangleBox, true).
template <typename Int = WideInt, typename EmitSpan>
void ScanConvertFrontTriangleBoxSpans(const ProjectedVertex* pv, int32_t u, int32_t v, int32_t w,
  const PixelBox& box, EmitSpan emitSpan);

/// Calls emit(i, j) for every pixel centre inside the front-facing (counter-clockwise) triangle
/// (u, v, w), rows restricted to [y0, y1) and columns to [0, width). Back-facing or degenerate
/// triangles cover nothing. Int: WideInt always, int64_t when the frame is narrow (EdgeFunction).
template <typename Int = WideInt, typename Emit>
void ScanConvertFrontTriangle(
  const ProjectedVertex* pv, int32_t u, int32_t v, int32_t w, int width, int y0, int y1, Emit emit);

/// The same pixels, one call emitSpan(j, first, last) per row that has any (columns first..last).
template <typename Int = WideInt, typename EmitSpan>
void ScanConvertFrontTriangleSpans(const ProjectedVertex* pv, int32_t u, int32_t v, int32_t w,
  int width, int y0, int y1, EmitSpan emitSpan);

/// Both of them over the frame's vertices, in the integer width the frame allows (int64_t where
/// it is narrow, else WideInt: the same pixels either way, TestCoreRaster).
template <typename Emit>
void ScanConvertFrontTriangle(
  const Frame& frame, int32_t u, int32_t v, int32_t w, int width, int y0, int y1, Emit emit);
template <typename EmitSpan>
void ScanConvertFrontTriangleSpans(const Frame& frame, int32_t u, int32_t v, int32_t w, int width,
  int y0, int y1, EmitSpan emitSpan);

} // namespace tetspan

#include "TetSpanScreen.txx"

#endif
