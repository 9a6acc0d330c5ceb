// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanInside.h
 * @brief Koyamada's walk for a perspective camera inside the mesh (vertices behind the eye).
 */
#ifndef TetSpanInside_h
#define TetSpanInside_h

#include "TetSpanFrameAlgorithm.h"

namespace tetspan
{

/// Where every ray starts when the eye is inside the mesh.
struct InsideStart
{
  int32_t Cell = -1;   ///< tet containing the eye, -1 when the eye is outside the mesh
  double Scalar = 0.0; ///< scalar interpolated at the eye
};

/// Point location of the eye (mesh-local coordinates): the tet with the largest smallest
/// barycentric coordinate, if that is >= -1e-9 (the eye on a face or edge counts as inside).
bool LocateEye(const Mesh& mesh, const Frame& frame, const double eyeLocal[3], InsideStart& out);

/// The walk of one band: from the eye, then through the Screen's re-entries, in 3D.
void RenderBandKoyamadaInside(const BandContext& ctx, BandRays& rays,
  const InsideStart& start, WalkCounters& counters);

/// A frame with the eye inside (or at) the mesh, whatever the algorithm: every band walked by
/// RenderBandKoyamadaInside (the image is the same for any algorithm).
void RenderFrameInside(FrameContext& frame, const InsideStart& start);

} // namespace tetspan

#endif
