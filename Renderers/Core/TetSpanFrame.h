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

namespace tetspan
{

class ThreadPool;

/// One projected vertex: what a walk step reads of a vertex besides its scalar, 24 bytes, so that
/// the projection of a large mesh takes a fraction of the mesh's own memory. The pixel
/// coordinates are kept in sub-pixel units (times Frame::SubPixel, a power of two, so X() and Y()
/// are exact): snapping them is then one instruction on the stored value.
struct ProjectedVertex
{
  double XSub, YSub; ///< pixel coordinates * SubPixel (0 when the vertex is not projectable)
  double Depth;      ///< along the view direction (world units)

  /// Pixel coordinates.
  double X() const;
  double Y() const;
  /// Snapped pixel coordinates * SubPixel (Frame::Snap), for the coverage decisions.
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

  /// Snapped fixed-point coordinate of a coordinate in sub-pixel units (pixels * SubPixel): round
  /// to nearest, ties to even (the default rounding mode, which all of the core's arithmetic
  /// assumes). Exact arithmetic on it decides every coverage test; any deterministic rounding
  /// would do, since every reader snaps with this one function.
  static int64_t Snap(double sub)
  {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    // One instruction on the register (the intrinsic adds a move); not volatile, so repeated
    // snaps of one coordinate are computed once.
    int64_t r;
    __asm__("cvtsd2siq %1, %0" : "=r"(r) : "xm"(sub));
    return r;
#else
    return std::llrint(sub);
#endif
  }

  std::vector<ProjectedVertex> Vertices;
  /// The scene's point scalars, by vertex, or zeros (Zeros) with cell scalars: never null, so
  /// that the walk's interpolation needs no test. The frame points at them rather than copying
  /// them: a time step on the same geometry replaces only this pointer.
  const double* Scalars = nullptr;
  std::vector<double> Zeros;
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
  /// Replaces the point scalars of the projected vertices (null: zeros), keeping the projection.
  void AttachScalars(const double* pointScalars);

  double ScalarAt(int32_t v) const { return this->Scalars[v]; }

  /// Bytes the frame holds (the scene's scalars are not the frame's).
  int64_t Bytes() const
  {
    return static_cast<int64_t>(this->Vertices.size() * sizeof(ProjectedVertex) +
      (this->InvDepth.size() + this->Eye.size() + this->Zeros.size()) * sizeof(double) +
      this->Projectable.size());
  }
};

static_assert(sizeof(ProjectedVertex) == 24, "three doubles a vertex");

inline double ProjectedVertex::X() const
{
  return this->XSub * (1.0 / Frame::SubPixel);
}

inline double ProjectedVertex::Y() const
{
  return this->YSub * (1.0 / Frame::SubPixel);
}

inline int64_t ProjectedVertex::FX() const
{
  return Frame::Snap(this->XSub);
}

inline int64_t ProjectedVertex::FY() const
{
  return Frame::Snap(this->YSub);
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
