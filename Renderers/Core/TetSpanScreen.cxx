// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanScreen.h"

#include "TetSpanRaster.h"
#include "TetSpanTopology.h"

#include <algorithm>
#include <chrono>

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

/// The rows [j0, j1] whose pixel centres a projected triangle's y-extent covers (clipped to the
/// image; empty when j0 > j1).
inline void TriangleRows(const ProjectedVertex* pv, const int32_t v[3], int height, int64_t& j0,
  int64_t& j1)
{
  const int64_t y[3] = { pv[v[0]].FY(), pv[v[1]].FY(), pv[v[2]].FY() };
  j0 = std::max<int64_t>(0, FirstPixelFrom(std::min({ y[0], y[1], y[2] })));
  j1 = std::min<int64_t>(height - 1, LastPixelTo(std::max({ y[0], y[1], y[2] })));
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
  const uint8_t* projectable = frame.Projectable.data();
  for (const int32_t face : mesh.BoundaryFaces)
  {
    int32_t v[3];
    FaceVertices(mesh, face, v);
    if (!projectable[v[0]] || !projectable[v[1]] || !projectable[v[2]])
    {
      continue; // partly behind the eye: only the camera-inside walk can see it
    }
    if ((frame.Narrow ? TriangleArea2<int64_t>(pv, v[0], v[1], v[2])
                      : TriangleArea2(pv, v[0], v[1], v[2])) <= 0)
    {
      continue;
    }
    int64_t j0, j1;
    TriangleRows(pv, v, camera.Height, j0, j1);
    const int64_t x[3] = { pv[v[0]].FX(), pv[v[1]].FX(), pv[v[2]].FX() };
    const int64_t xmin = std::min({ x[0], x[1], x[2] }), xmax = std::max({ x[0], x[1], x[2] });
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
  const int y0 = band * bins.BandHeight;
  const int32_t first = bins.BandStart[band];
  this->Build(mesh, frame, camera, bins.BandFaces.data() + first,
    static_cast<size_t>(bins.BandStart[band + 1] - first), y0,
    std::min(camera.Height, y0 + bins.BandHeight));
}

void BandScreen::Build(const Mesh& mesh, const Frame& frame, const Camera& camera,
  const int32_t* faces, size_t numFaces, int y0, int y1)
{
  this->Width = camera.Width;
  this->Y0 = y0;
  this->Y1 = y1;
  const int numPixels = this->Width * (this->Y1 - this->Y0);
  this->Unsorted.clear();
  for (size_t k = 0; k < numFaces; ++k)
  {
    const int32_t face = faces[k];
    int32_t v[3];
    FaceVertices(mesh, face, v);
    auto emit = [&](int i, int j) {
      Fragment f;
      f.Face = face;
      f.Pixel = (j - this->Y0) * this->Width + i;
      if (!InterpolateOnFace(frame, v[0], v[1], v[2], i + 0.5, j + 0.5, f.Depth, f.Scalar))
      {
        return;
      }
      this->Unsorted.push_back(f);
    };
    ScanConvertFrontTriangle(frame, v[0], v[1], v[2], this->Width, this->Y0, this->Y1, emit);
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

void BandRays::Begin(const Mesh& mesh, const Frame& frame, const Camera& camera,
  const FaceBins& bins, int band, bool perScanline)
{
  this->Width = camera.Width;
  this->Y0 = band * bins.BandHeight;
  this->Y1 = std::min(camera.Height, this->Y0 + bins.BandHeight);
  this->PerScanline = perScanline;
  this->RowBuildSeconds = 0.0;
  if (!perScanline)
  {
    this->Screen.Build(mesh, frame, camera, bins, band);
    return;
  }
  this->M = &mesh;
  this->F = &frame;
  this->C = &camera;
  // The y-bucket: the band's faces by the top row they cover.
  this->Pending.clear();
  this->Active.clear();
  this->NextPending = 0;
  const ProjectedVertex* pv = frame.Vertices.data();
  for (int32_t k = bins.BandStart[band]; k < bins.BandStart[band + 1]; ++k)
  {
    const int32_t face = bins.BandFaces[k];
    int32_t v[3];
    FaceVertices(mesh, face, v);
    int64_t j0, j1;
    TriangleRows(pv, v, camera.Height, j0, j1);
    const int32_t top = static_cast<int32_t>(std::min<int64_t>(j1, this->Y1 - 1));
    const int32_t bottom = static_cast<int32_t>(std::max<int64_t>(j0, this->Y0));
    if (bottom <= top)
    {
      this->Pending.push_back({ top, bottom, face });
    }
  }
  std::stable_sort(this->Pending.begin(), this->Pending.end(),
    [](const PendingFace& a, const PendingFace& b) { return a.Top > b.Top; });
}

const BandScreen& BandRays::Row(int j)
{
  if (!this->PerScanline)
  {
    return this->Screen;
  }
  const auto start = std::chrono::steady_clock::now();
  // Faces whose top row is reached join the active list; faces whose bottom row is passed leave.
  while (this->NextPending < this->Pending.size() && this->Pending[this->NextPending].Top >= j)
  {
    this->Active.push_back(this->Pending[this->NextPending++]);
  }
  this->RowFaces.clear();
  size_t kept = 0;
  for (const PendingFace& f : this->Active)
  {
    if (f.Bottom <= j)
    {
      this->RowFaces.push_back(f.Face);
      this->Active[kept++] = f;
    }
  }
  this->Active.resize(kept);
  this->Screen.Build(*this->M, *this->F, *this->C, this->RowFaces.data(), this->RowFaces.size(),
    j, j + 1);
  this->RowBuildSeconds +=
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return this->Screen;
}

int64_t BandRays::Bytes() const
{
  return this->Screen.Bytes() +
    static_cast<int64_t>((this->Pending.capacity() + this->Active.capacity()) *
        sizeof(PendingFace) +
      this->RowFaces.capacity() * sizeof(int32_t));
}

} // namespace tetspan
