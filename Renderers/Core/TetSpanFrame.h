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

#include <cstdint>
#include <vector>

namespace tetspan
{

class ThreadPool;

/// One projected vertex, one cache line: what a walk step reads of a vertex.
struct alignas(64) ProjectedVertex
{
  int64_t FX, FY;  ///< snapped pixel coordinates * SubPixel
  double X, Y;     ///< pixel coordinates
  double Depth;    ///< along the view direction (world units)
  double InvDepth; ///< 1 / Depth (perspective only)
  double Scalar;   ///< point scalar (0 with cell scalars)
  int32_t Projectable; ///< 0 when behind the eye or outside the guard band (FX, FY meaningless)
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

  std::vector<ProjectedVertex> Vertices;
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
  void AttachScalars(const double* pointScalars, ThreadPool& pool);
};

/// The renderer's last projection: a frame of the same scene and camera (a transfer-function
/// edit, a redraw) reuses it.
class ProjectionCache
{
public:
  /// The frame for `camera`, projected again only when the mesh generation or the camera
  /// changed; new scalars on the same mesh (a new scene generation: a time step) only replace
  /// the vertices' scalars. `projected` is Frame::Project's answer.
  const Frame& Update(const Mesh& mesh, const Camera& camera, const double* pointScalars,
    uint64_t meshGeneration, uint64_t sceneGeneration, ThreadPool& pool, bool& projected);
  /// The last frame's Eye coordinates, computed once for its camera (the camera inside the mesh).
  void ProjectEye(const Mesh& mesh, ThreadPool& pool);

private:
  Frame Current;
  bool Valid = false;
  bool Projected = false;
  uint64_t MeshGeneration = 0;
  uint64_t Generation = 0;
  Camera View;
};

} // namespace tetspan

#endif
