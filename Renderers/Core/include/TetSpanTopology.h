// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanTopology.h
 * @brief Tetrahedral mesh topology on flat arrays: face adjacency, orientation, quality report.
 *
 * Shared by the filters (vtkTetSpanTetrahedralConnectivity) and the renderers so that there is
 * exactly one adjacency builder. Conventions used everywhere in TetSpan:
 * - a tet is 4 point ids; face i is the face opposite local vertex i;
 * - neighbors[4*t+i] is the tet across face i, or -1 on the boundary;
 * - neighborFaces[4*t+i] is the local index (0..3) of that face inside the neighbour, 255 on the
 *   boundary;
 * - a tet is positively oriented when det[p1-p0, p2-p0, p3-p0] > 0.
 */
#ifndef TetSpanTopology_h
#define TetSpanTopology_h

#include <cstdint>

namespace tetspan
{

/// Local vertex ids of face i (opposite vertex i), ordered so that the face normal points out of a
/// positively oriented tet (right-hand rule).
extern const int TetFaceVertices[4][3];

struct AdjacencyReport
{
  int64_t BoundaryFaces = 0;
  int64_t InteriorFaces = 0;    ///< faces shared by exactly two tets (counted once)
  int64_t NonManifoldFaces = 0; ///< faces shared by more than two tets; left as boundary
};

/**
 * Builds face adjacency. IndexT is int32_t or int64_t (vtkIdType). Faces shared by more than two
 * tets are counted in NonManifoldFaces and all their copies are marked as boundary (-1), so a
 * renderer never walks an ambiguous face. numThreads <= 0 means all hardware threads.
 */
template <typename IndexT>
AdjacencyReport BuildTetAdjacency(const IndexT* tets, int64_t numTets, int64_t numPoints,
  IndexT* neighbors, uint8_t* neighborFaces, int numThreads = 0);

struct OrientationReport
{
  int64_t Flipped = 0;    ///< tets that were negatively oriented and were reordered
  int64_t Degenerate = 0; ///< |volume| <= relTolerance * (mesh bounding-box diagonal)^3
  int64_t NonFinite = 0;  ///< tets touching a point with NaN/Inf coordinates
};

/**
 * Makes every tet positively oriented in place by swapping two vertices of negative tets, slivers
 * included. points: 3*numPoints doubles. Tets with |volume| below the tolerance are counted as
 * Degenerate; exactly flat ones (volume 0) cannot be oriented and are left as they are.
 */
template <typename IndexT>
OrientationReport OrientTetsPositive(const double* points, int64_t numPoints, IndexT* tets,
  int64_t numTets, double relTolerance = 1e-12);

/// Signed volume of a tet (positive for positive orientation).
double TetSignedVolume(const double* p0, const double* p1, const double* p2, const double* p3);

} // namespace tetspan

#endif
