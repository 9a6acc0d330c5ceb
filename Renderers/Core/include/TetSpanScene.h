// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanScene.h
 * @brief The renderer's inputs on flat arrays: the tetrahedral mesh (topology cache) and the
 * camera (the per-frame projection of the vertices is TetSpanFrame.h, private to the core).
 *
 * Coordinates are kept in double and re-centred on the mesh's bounding-box centre, so that a mesh
 * far from the origin (1e7) projects as precisely as one at the origin.
 *
 * Screen conventions: pixel (i, j) has its centre at x = i + 1/2, y = j + 1/2, y pointing up
 * (row 0 at the bottom, like vtkImageData and the OpenGL framebuffer). Depth is the distance along
 * the viewing direction in world units. For coverage decisions the projected vertices are snapped
 * to a fixed-point grid of 1/SubPixel pixel and all edge functions are evaluated exactly in
 * 128-bit integers, with one tie-break rule (a symbolic perturbation of the pixel centre), so that a pixel
 * centre on a shared edge or vertex belongs to exactly one face. Interpolated depth and scalar
 * values use the unsnapped double coordinates.
 */
#ifndef TetSpanScene_h
#define TetSpanScene_h

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace tetspan
{

/// One tet with its face neighbours, packed in 32 bytes so that a walk step touches one cache
/// line: Vertex[i] are point ids, Next[i] = 4 * neighbour + (face in the neighbour) across face
/// i (opposite vertex i), or -1 on the boundary.
struct alignas(32) CellRecord
{
  int32_t Vertex[4];
  int32_t Next[4];
};

/// Tetrahedral mesh with face adjacency (see TetSpanTopology.h for the conventions).
struct Mesh
{
  int64_t NumPoints = 0;
  int64_t NumTets = 0;
  std::vector<double> Points; ///< 3 * NumPoints, relative to Origin
  double Origin[3] = { 0, 0, 0 };
  double Bounds[6] = { 0, 0, 0, 0, 0, 0 }; ///< of Points (relative to Origin)
  std::vector<CellRecord> Cells;           ///< NumTets, positively oriented, with adjacency
  std::vector<int32_t> BoundaryFaces;      ///< tet * 4 + face for every boundary face
  std::vector<uint8_t> PointUsed;          ///< 1 for points of tets that are rendered
  int64_t UsedPoints = 0;
  int64_t FlippedTets = 0;
  int64_t DegenerateTets = 0;   ///< zero or near-zero volume (still walked)
  int64_t NonFiniteTets = 0;    ///< touching a NaN/Inf point: never walked
  int64_t DuplicatePoints = 0;  ///< points with the coordinates of another point
  int64_t CollapsedTets = 0;    ///< tets with two coincident vertices: left out of the topology
  int64_t DuplicateTets = 0;    ///< further copies of a tet (same four vertices): left out
  int64_t HiddenTets = 0;       ///< tets the caller left out (Build's hiddenTets, ghost cells)
  int64_t NonManifoldFaces = 0;

  /// Bytes of the core structures (the thesis's 28N + 33C, here with double coordinates).
  int64_t CoreBytes() const;

  /**
   * Builds the mesh from world points (3*numPoints doubles) and tets (4*numTets ids). Re-centres,
   * orients tets positively, builds adjacency unless neighbours are given (then they must be
   * consistent with the given tet order and are re-mapped for flipped tets). Tets referring to
   * invalid point ids are rejected: returns false and sets error. hiddenTets (per tet, or null):
   * nonzero tets are left out of the topology and of rendering, their faces with the others
   * becoming boundary faces (ghost cells that another rank renders); given neighbours are then
   * rebuilt.
   */
  bool Build(const double* worldPoints, int64_t numPoints, const int64_t* tets, int64_t numTets,
    const int64_t* neighbors, const uint8_t* neighborFaces, int numThreads, std::string* error,
    const uint8_t* hiddenTets = nullptr);
};

/// Camera: rigid world->eye transform and an intrinsic projection to pixels.
struct Camera
{
  int Width = 0, Height = 0;
  bool Perspective = false;
  /// Eye coordinates from world coordinates (row-major 3x4: rotation | translation). The eye looks
  /// down -z_eye, x_eye to the right, y_eye up.
  double EyeFromWorld[12] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 };
  /// Parallel: px = Cx + Fx * x_eye, py = Cy + Fy * y_eye. Perspective: px = Cx + Fx * x_eye / d,
  /// py = Cy + Fy * y_eye / d with d = -z_eye the depth.
  double Fx = 1, Fy = 1, Cx = 0, Cy = 0;
  /// Rays start at this depth (perspective: the near plane; parallel: any plane in front).
  double NearDepth = 0.0;

  /// World distance along the ray of pixel (px, py) per unit of depth (inline: once per ray).
  double LengthPerDepth(double px, double py) const
  {
    if (!this->Perspective)
    {
      return 1.0;
    }
    const double dx = (px - this->Cx) / this->Fx;
    const double dy = (py - this->Cy) / this->Fy;
    return std::sqrt(1.0 + dx * dx + dy * dy);
  }

  /// World-space ray of the pixel-plane point (px, py): origin on the eye plane (parallel) or at
  /// the eye (perspective), unit direction.
  void PixelRay(double px, double py, double origin[3], double direction[3]) const;

  /**
   * The thesis's view model (section 4.1): the volume with world bounds is centred at the
   * origin, rotated about x by theta, then about y by phi, then about z by omega (degrees), and
   * viewed along (0, 0, -1) with up (0, 1, 0). With perspectiveAngle = 0 the projection is
   * parallel and the window fits the bounding sphere with the given margin; otherwise the eye
   * is placed on +z so that the bounding sphere fits the vertical view angle (degrees).
   */
  static Camera Orbit(const double worldBounds[6], double theta, double phi, double omega,
    int width, int height, double perspectiveAngle = 0.0, double margin = 0.02);

  /**
   * This camera turned about its view-up axis through the world point `center` by `degrees`,
   * as a user orbiting the view turns it; the projection is unchanged. Viewed through it, the
   * scene turns about the screen's vertical by `degrees`: for a thesis view (Orbit) with omega
   * 0, the same as adding `degrees` to phi.
   */
  Camera TurnedAboutViewUp(const double center[3], double degrees) const;
};

/// The same image and projection, bit for bit.
bool SameCamera(const Camera& a, const Camera& b);

} // namespace tetspan

#endif
