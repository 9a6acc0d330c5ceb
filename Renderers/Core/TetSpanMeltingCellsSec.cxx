// SPDX-License-Identifier: BSD-3-Clause
// Melting Cells: the memory variant of thesis 3.6.2 (MeltingCellsOptions::SortedExternalCells),
// the TileMelter's admission of front external cells from the tile's SortedExternalCells.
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
#include "TetSpanMeltingCellsTile.h"

#include "TetSpanRaster.h"

#include <cstdint>
#include <limits>
#include <vector>

namespace tetspan
{
namespace mc
{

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

} // namespace mc
} // namespace tetspan
