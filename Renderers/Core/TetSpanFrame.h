// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanFrame.h
 * @brief The per-frame projection of the mesh vertices (private to the core): snapped
 * fixed-point coordinates for the coverage decisions, doubles for interpolation (conventions in
 * TetSpanScene.h).
 */
#ifndef TetSpanFrame_h
#define TetSpanFrame_h

#include "TetSpanScene.h"

#include <cmath>
#include <cstdint>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace tetspan
{

class ThreadPool;

/// One projected vertex: what a walk step reads of a vertex besides its scalar. 24 bytes (the
/// snapped coordinates are recomputed from X and Y: two instructions each), so the projection of
/// a large mesh takes a fraction of the mesh's own memory.
struct ProjectedVertex
{
  double X, Y;  ///< pixel coordinates (0 when the vertex is not projectable)
  double Depth; ///< along the view direction (world units)

  /// Snapped pixel coordinates * SubPixel (Frame::Snap of X and Y), for the coverage decisions.
  int64_t FX() const;
  int64_t FY() const;
};

/// Per-frame projection of the mesh vertices.
struct Frame
{
  /// 1/2^18 pixel: snapping moves a vertex by at most 2e-6 pixel, far below image precision.
  static constexpr int SubPixelBits = 18;
  static constexpr int64_t SubPixel = int64_t(1) << SubPixelBits;
  /// Fixed-point coordinates stay below 2^60 so that differences fit in int64 and edge
  /// functions (products of two differences) in 128-bit integers.
  static constexpr double GuardBandPixels = double(int64_t(1) << (60 - SubPixelBits));

  /// Below this magnitude (4096 pixels) differences of fixed-point coordinates fit in 31 bits and
  /// edge functions in int64_t.
  static constexpr int64_t NarrowLimit = int64_t(1) << 30;

  /// Snapped fixed-point coordinate of a pixel coordinate: round to nearest (ties to even, the
  /// CPU's default rounding) of x * SubPixel. Exact arithmetic on it decides every coverage test;
  /// any deterministic rounding would do, since every reader snaps with this one function.
  static int64_t Snap(double x)
  {
#if defined(__SSE2__)
    return _mm_cvtsd_si64(_mm_set_sd(x * static_cast<double>(SubPixel)));
#else
    return std::llrint(x * static_cast<double>(SubPixel));
#endif
  }

  std::vector<ProjectedVertex> Vertices;
  /// The scene's point scalars, by vertex (null with cell scalars: ScalarAt is then 0). The frame
  /// points at them rather than copying them: a time step on the same geometry replaces only
  /// this pointer.
  const double* Scalars = nullptr;
  /// 1 / Depth of every vertex, for perspective frames only (empty otherwise).
  std::vector<double> InvDepth;
  /// 0 for a vertex behind the eye or outside the guard band (its X, Y are then 0 and
  /// meaningless), 1 otherwise.
  std::vector<uint8_t> Projectable;
  /// Eye coordinates of every vertex (3 per vertex), for the camera-inside walk whose rays start
  /// at the eye and meet vertices behind it: ProjectEye fills them for such a frame only, and
  /// Project empties them (24 bytes a vertex that other frames neither write nor keep).
  std::vector<double> Eye;
  bool Perspective = false;
  /// Every projectable vertex and every pixel centre lies within NarrowLimit of the origin, so
  /// the walks may use the int64_t edge functions (the usual case: off-screen vertices more than
  /// a few thousand pixels away make a frame wide).
  bool Narrow = false;
  int64_t VerticesOutsideGuardBand = 0; ///< used vertices behind the eye or too far off screen
  double DepthRange[2] = { 0, 0 };

  /// Projects all vertices (threaded) and attaches the point scalars (may be null). Returns false
  /// if some vertex cannot be projected.
  bool Project(
    const Mesh& mesh, const Camera& camera, const double* pointScalars, ThreadPool& pool);
  /// Fills Eye for the camera of the last Project (threaded), with Project's arithmetic.
  void ProjectEye(const Mesh& mesh, const Camera& camera, ThreadPool& pool);
  /// Replaces the point scalars of the projected vertices (may be null), keeping the projection.
  void AttachScalars(const double* pointScalars) { this->Scalars = pointScalars; }

  double ScalarAt(int32_t v) const { return this->Scalars ? this->Scalars[v] : 0.0; }

  /// Bytes the frame holds (the scene's scalars are not the frame's).
  int64_t Bytes() const
  {
    return static_cast<int64_t>(this->Vertices.size() * sizeof(ProjectedVertex) +
      (this->InvDepth.size() + this->Eye.size()) * sizeof(double) + this->Projectable.size());
  }
};

static_assert(sizeof(ProjectedVertex) == 24, "three doubles a vertex");

inline int64_t ProjectedVertex::FX() const
{
  return Frame::Snap(this->X);
}

inline int64_t ProjectedVertex::FY() const
{
  return Frame::Snap(this->Y);
}

/// The renderer's last projection: a frame of the same scene and camera (a transfer-function
/// edit, a redraw) reuses it.
class ProjectionCache
{
public:
  /// The frame for `camera`, projected again only when the mesh generation or the camera
  /// changed; new scalars on the same mesh (a time step) only replace the frame's scalar
  /// pointer. `projected` is Frame::Project's answer.
  const Frame& Update(const Mesh& mesh, const Camera& camera, const double* pointScalars,
    uint64_t meshGeneration, ThreadPool& pool, bool& projected);
  /// The last frame's Eye coordinates, computed once for its camera (the camera inside the mesh).
  void ProjectEye(const Mesh& mesh, ThreadPool& pool);

private:
  Frame Current;
  bool Valid = false;
  bool Projected = false;
  uint64_t MeshGeneration = 0;
  Camera View;
};

} // namespace tetspan

#endif
