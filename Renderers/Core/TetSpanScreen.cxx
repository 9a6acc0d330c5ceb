// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanScreen.h"

#include "TetSpanRaster.h"
#include "TetSpanTopology.h"

#include <algorithm>

namespace tetspan
{

namespace
{
inline void FaceVertices(const Mesh& mesh, int32_t face, int32_t out[3])
{
  const int32_t* tv = mesh.Cells[face >> 2].Vertex;
  const int* fv = TetFaceVertices[face & 3];
  out[0] = tv[fv[0]];
  out[1] = tv[fv[1]];
  out[2] = tv[fv[2]];
}
}

void FaceBins::Build(const Mesh& mesh, const Frame& frame, const Camera& camera, int bandHeight)
{
  this->BandHeight = std::max(1, bandHeight);
  this->NumBands = (camera.Height + this->BandHeight - 1) / this->BandHeight;
  this->BandStart.assign(this->NumBands + 1, 0);
  const ProjectedVertex* pv = frame.Vertices.data();
  const int64_t S = Frame::SubPixel;
  // Front faces and their band ranges (first pass counts, second pass fills).
  std::vector<int32_t> front;
  std::vector<int32_t> range; // band0, band1 per front face
  front.reserve(mesh.BoundaryFaces.size() / 2 + 1);
  range.reserve(mesh.BoundaryFaces.size() + 2);
  for (const int32_t face : mesh.BoundaryFaces)
  {
    int32_t v[3];
    FaceVertices(mesh, face, v);
    if (!pv[v[0]].Projectable || !pv[v[1]].Projectable || !pv[v[2]].Projectable)
    {
      continue; // partly behind the eye: only the camera-inside walk can see it
    }
    const int64_t ux = pv[v[0]].FX, uy = pv[v[0]].FY;
    const int64_t vx = pv[v[1]].FX, vy = pv[v[1]].FY;
    const int64_t wx = pv[v[2]].FX, wy = pv[v[2]].FY;
    if (WideInt(vx - ux) * (wy - uy) - WideInt(vy - uy) * (wx - ux) <= 0)
    {
      continue;
    }
    const int64_t lo = std::min({ uy, vy, wy }) - S / 2;
    const int64_t hi = std::max({ uy, vy, wy }) - S / 2;
    int64_t j0 = lo >= 0 ? (lo + S - 1) / S : 0;
    int64_t j1 = hi >= 0 ? hi / S : -1;
    j1 = std::min<int64_t>(j1, camera.Height - 1);
    const int64_t xmin = std::min({ ux, vx, wx }), xmax = std::max({ ux, vx, wx });
    if (j0 > j1 || xmax < S / 2 || xmin > camera.Width * S)
    {
      continue;
    }
    const int32_t b0 = static_cast<int32_t>(j0 / this->BandHeight);
    const int32_t b1 = static_cast<int32_t>(j1 / this->BandHeight);
    front.push_back(face);
    range.push_back(b0);
    range.push_back(b1);
    for (int32_t b = b0; b <= b1; ++b)
    {
      ++this->BandStart[b + 1];
    }
  }
  this->FrontFaces = static_cast<int64_t>(front.size());
  for (int b = 0; b < this->NumBands; ++b)
  {
    this->BandStart[b + 1] += this->BandStart[b];
  }
  this->BandFaces.resize(this->BandStart[this->NumBands]);
  std::vector<int32_t> fill(this->BandStart.begin(), this->BandStart.end() - 1);
  for (size_t k = 0; k < front.size(); ++k)
  {
    for (int32_t b = range[2 * k]; b <= range[2 * k + 1]; ++b)
    {
      this->BandFaces[fill[b]++] = front[k];
    }
  }
}

void BandScreen::Build(
  const Mesh& mesh, const Frame& frame, const Camera& camera, const FaceBins& bins, int band)
{
  this->Width = camera.Width;
  this->Y0 = band * bins.BandHeight;
  this->Y1 = std::min(camera.Height, this->Y0 + bins.BandHeight);
  const int numPixels = this->Width * (this->Y1 - this->Y0);
  this->Unsorted.clear();
  const ProjectedVertex* pv = frame.Vertices.data();
  for (int32_t k = bins.BandStart[band]; k < bins.BandStart[band + 1]; ++k)
  {
    const int32_t face = bins.BandFaces[k];
    int32_t v[3];
    FaceVertices(mesh, face, v);
    ScanConvertFrontTriangle(pv, v[0], v[1], v[2], this->Width, this->Y0, this->Y1,
      [&](int i, int j) {
        Fragment f;
        f.Face = face;
        f.Pixel = (j - this->Y0) * this->Width + i;
        if (!InterpolateOnFace(frame, v[0], v[1], v[2], i + 0.5, j + 0.5, f.Depth, f.Scalar))
        {
          return;
        }
        this->Unsorted.push_back(f);
      });
  }
  // Counting sort by pixel, then by entry depth inside each (short) list.
  this->Start.assign(numPixels + 1, 0);
  for (const Fragment& f : this->Unsorted)
  {
    ++this->Start[f.Pixel + 1];
  }
  for (int p = 0; p < numPixels; ++p)
  {
    this->Start[p + 1] += this->Start[p];
  }
  this->Sorted.resize(this->Unsorted.size());
  {
    std::vector<int32_t>& cursor = this->Cursor;
    cursor.assign(this->Start.begin(), this->Start.end() - 1);
    for (const Fragment& f : this->Unsorted)
    {
      this->Sorted[cursor[f.Pixel]++] = f;
    }
  }
  for (int p = 0; p < numPixels; ++p)
  {
    const int32_t b = this->Start[p], e = this->Start[p + 1];
    if (e - b > 1)
    {
      // Depth ties (a shared boundary edge seen by two faces cannot happen with the fill rule,
      // but coincident faces of two components can) are broken by face id, for determinism.
      std::sort(this->Sorted.begin() + b, this->Sorted.begin() + e,
        [](const Fragment& x, const Fragment& y) {
          return x.Depth < y.Depth || (x.Depth == y.Depth && x.Face < y.Face);
        });
    }
  }
}

} // namespace tetspan
