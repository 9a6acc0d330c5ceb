// SPDX-License-Identifier: BSD-3-Clause
// Melting Cells' visibility preprocessing: what the tiles read, built once and kept while the
// mesh (MeshCache), the view (ViewCache) and the image (ImageCache) stay. The faces' orientations
// give the internal dependencies; the Screen of the whole image (the ray casters' BandScreens,
// flattened) gives the external ones; both are counted per tile, over the cells whose pixel
// bounding box meets it. The keys say when a cache is out of date.
#include "TetSpanMeltingCells.h"

#include "TetSpanScreen.h"
#include "TetSpanTopology.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <vector>

namespace tetspan
{
namespace mc
{

MeshKey MakeMeshKey(const Mesh& m)
{
  MeshKey k;
  k.Ptr = &m;
  k.CellsData = m.Cells.data();
  k.PointsData = m.Points.data();
  k.NumTets = m.NumTets;
  k.NumPoints = m.NumPoints;
  // FNV-1a over a sample of cell records and points (a replaced mesh at the same address).
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* p, size_t n) {
    const unsigned char* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i)
    {
      h = (h ^ b[i]) * 1099511628211ull;
    }
  };
  const int samples = 64;
  for (int s = 0; s < samples && m.NumTets > 0; ++s)
  {
    mix(&m.Cells[static_cast<size_t>(m.NumTets - 1) * s / (samples - 1)], sizeof(CellRecord));
  }
  for (int s = 0; s < samples && m.NumPoints > 0; ++s)
  {
    mix(&m.Points[3 * (static_cast<size_t>(m.NumPoints - 1) * s / (samples - 1))],
      3 * sizeof(double));
  }
  k.Hash = h;
  return k;
}

std::vector<double> ViewKey(const Camera& c)
{
  std::vector<double> k = { c.Perspective ? 1.0 : 0.0 };
  for (int r = 0; r < 3; ++r)
  {
    for (int q = 0; q < 3; ++q)
    {
      k.push_back(c.EyeFromWorld[4 * r + q]);
    }
    // The orientation of a projected face depends on the eye position only in perspective.
    k.push_back(c.Perspective ? c.EyeFromWorld[4 * r + 3] : 0.0);
  }
  return k;
}

std::vector<double> ImageKey(
  const Camera& c, int requestedTileRows, int numThreads, int bandHeight, bool sec)
{
  std::vector<double> k(c.EyeFromWorld, c.EyeFromWorld + 12);
  const double more[] = { double(c.Width), double(c.Height), c.Perspective ? 1.0 : 0.0, c.Fx, c.Fy,
    c.Cx, c.Cy, c.NearDepth, double(requestedTileRows),
    requestedTileRows > 0 ? 0.0 : double(numThreads), double(bandHeight), sec ? 1.0 : 0.0 };
  k.insert(k.end(), std::begin(more), std::end(more));
  return k;
}

bool SameKey(const std::vector<double>& a, const std::vector<double>& b)
{
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void BuildMesh(const Mesh& mesh, ThreadPool& pool, MeshCache& cache)
{
  cache.Degenerate.resize(mesh.NumTets);
  double diag2 = 0.0;
  for (int d = 0; d < 3; ++d)
  {
    const double e = mesh.Bounds[2 * d + 1] - mesh.Bounds[2 * d];
    diag2 += e > 0 ? e * e : 0.0;
  }
  const double threshold = 1e-12 * diag2 * std::sqrt(diag2);
  const double* pts = mesh.Points.data();
  const int64_t chunk = 16384;
  pool.ParallelFor((mesh.NumTets + chunk - 1) / chunk, [&](int64_t item, int) {
    const int64_t b = item * chunk, e = std::min<int64_t>(mesh.NumTets, b + chunk);
    for (int64_t c = b; c < e; ++c)
    {
      const int32_t* tv = mesh.Cells[c].Vertex;
      const double vol = TetSignedVolume(
        pts + 3 * tv[0], pts + 3 * tv[1], pts + 3 * tv[2], pts + 3 * tv[3]);
      cache.Degenerate[c] = !(std::fabs(vol) > threshold);
    }
  });
}

void BuildView(const Mesh& mesh, const Frame& frame, ThreadPool& pool, ViewCache& view)
{
  view.Mask.resize(mesh.NumTets);
  const ProjectedVertex* pv = frame.Vertices.data();
  const int64_t chunk = 16384;
  pool.ParallelFor((mesh.NumTets + chunk - 1) / chunk, [&](int64_t item, int) {
    const int64_t b = item * chunk, e = std::min<int64_t>(mesh.NumTets, b + chunk);
    for (int64_t c = b; c < e; ++c)
    {
      const int32_t* tv = mesh.Cells[c].Vertex;
      uint8_t m = 0;
      for (int f = 0; f < 4; ++f)
      {
        const int* fv = TetFaceVertices[f];
        const WideInt a = TriangleArea2(pv, tv[fv[0]], tv[fv[1]], tv[fv[2]]);
        m |= a > 0 ? uint8_t(1u << f) : (a < 0 ? uint8_t(0x10u << f) : uint8_t(0));
      }
      view.Mask[c] = m;
    }
  });
  // The faces FaceBins gives the Screen: boundary, counter-clockwise, wholly in front of the eye.
  view.FrontBoundary.assign(mesh.NumTets, 0);
  const uint8_t* projectable = frame.Projectable.data();
  for (const int32_t face : mesh.BoundaryFaces)
  {
    const int32_t cell = face >> 2, f = face & 3;
    const int32_t* tv = mesh.Cells[cell].Vertex;
    const int* fv = TetFaceVertices[f];
    if ((view.Mask[cell] & (1u << f)) && projectable[tv[fv[0]]] && projectable[tv[fv[1]]] &&
      projectable[tv[fv[2]]])
    {
      view.FrontBoundary[cell] |= uint8_t(1u << f);
    }
  }
}

bool BuildScreen(FrameContext& fc, ImageCache& img)
{
  const BandContext& ctx = fc.Band;
  const FaceBins& bins = fc.Bins.Get();
  const int numBands = bins.NumBands;
  const int W = ctx.C.Width, H = ctx.C.Height;
  std::vector<std::vector<Frag>> bandFrags(numBands);
  std::vector<std::vector<int32_t>> bandStart(numBands);
  fc.Pool.ParallelFor(numBands, [&](int64_t band, int thread) {
    const auto a = Clock::now();
    BandScreen& screen = fc.Screens[thread];
    screen.Build(ctx.M, ctx.F, ctx.C, bins, static_cast<int>(band));
    std::vector<Frag>& out = bandFrags[band];
    out.resize(screen.Sorted.size());
    for (size_t k = 0; k < screen.Sorted.size(); ++k)
    {
      out[k].Depth = screen.Sorted[k].Depth;
      out[k].Scalar = screen.Sorted[k].Scalar;
      out[k].Face = screen.Sorted[k].Face;
    }
    bandStart[band] = screen.Start;
    fc.RayGenSeconds[thread] += Seconds(a, Clock::now());
  });
  std::vector<int64_t> base(static_cast<size_t>(numBands) + 1, 0);
  for (int b = 0; b < numBands; ++b)
  {
    base[b + 1] = base[b] + static_cast<int64_t>(bandFrags[b].size());
  }
  if (base[numBands] >= std::numeric_limits<int32_t>::max())
  {
    return false;
  }
  img.Frags.resize(base[numBands]);
  img.FragStart.resize(static_cast<size_t>(W) * H + 1);
  fc.Pool.ParallelFor(numBands, [&](int64_t band, int thread) {
    const auto a = Clock::now();
    const int y0 = static_cast<int>(band) * bins.BandHeight;
    const int y1 = std::min(H, y0 + bins.BandHeight);
    std::copy(bandFrags[band].begin(), bandFrags[band].end(), img.Frags.begin() + base[band]);
    const int n = W * (y1 - y0);
    for (int l = 0; l < n; ++l)
    {
      img.FragStart[static_cast<size_t>(y0) * W + l] =
        static_cast<int32_t>(base[band] + bandStart[band][l]);
    }
    std::vector<Frag>().swap(bandFrags[band]);
    fc.RayGenSeconds[thread] += Seconds(a, Clock::now());
  });
  img.FragStart[static_cast<size_t>(W) * H] = static_cast<int32_t>(base[numBands]);
  img.RowBegin.assign(H, 0);
  img.RowEnd.assign(H, 0);
  fc.Pool.ParallelFor(H, [&](int64_t j, int) {
    const int32_t* row = img.FragStart.data() + j * W;
    int begin = 0, end = W;
    while (begin < W && row[begin] == row[begin + 1])
    {
      ++begin;
    }
    while (end > begin && row[end - 1] == row[end])
    {
      --end;
    }
    img.RowBegin[j] = begin;
    img.RowEnd[j] = end;
  });
  return true;
}

void RefreshEntryScalars(FrameContext& fc, ImageCache& img)
{
  const BandContext& ctx = fc.Band;
  img.SceneGeneration = fc.SceneGeneration;
  if (img.Sec)
  {
    return; // no fragments
  }
  fc.Pool.ParallelFor(img.Height, [&](int64_t j, int) {
    for (int i = img.RowBegin[j]; i < img.RowEnd[j]; ++i)
    {
      const size_t p = static_cast<size_t>(j) * img.Width + i;
      for (int32_t k = img.FragStart[p]; k < img.FragStart[p + 1]; ++k)
      {
        Frag& f = img.Frags[k];
        const int32_t* tv = ctx.M.Cells[f.Face >> 2].Vertex;
        const int* fv = TetFaceVertices[f.Face & 3];
        double depth; // unchanged
        InterpolateOnFace(
          ctx.F, tv[fv[0]], tv[fv[1]], tv[fv[2]], i + 0.5, j + 0.5, depth, f.Scalar);
      }
    }
  });
}

void BuildDependencies(FrameContext& fc, const std::vector<uint8_t>& degenerate,
  const ViewCache& view, ImageCache& img)
{
  const BandContext& ctx = fc.Band;
  const Mesh& mesh = ctx.M;
  const ProjectedVertex* pv = ctx.F.Vertices.data();
  const uint8_t* projectable = ctx.F.Projectable.data();
  const int W = img.Width, H = img.Height, R = img.TileRows;
  img.Tiles.resize(mesh.NumTets);
  // Boxes in 16 bits: larger images leave them out (AnyOpenPixel then projects the vertices).
  const bool narrowImage = W <= 65536 && H <= 65536;
  struct CellBox
  {
    uint16_t I0, I1, J0, J1;
    bool Projectable; // all four vertices (else the box is not to be trusted)
  };
  std::vector<CellBox> boxes(mesh.NumTets); // each cell's, for all of its entries
  const int64_t chunk = 16384;
  fc.Pool.ParallelFor((mesh.NumTets + chunk - 1) / chunk, [&](int64_t item, int) {
    const int64_t b = item * chunk, e = std::min<int64_t>(mesh.NumTets, b + chunk);
    for (int64_t c = b; c < e; ++c)
    {
      const int32_t* tv = mesh.Cells[c].Vertex;
      const PixelBox box = CellPixelBox(pv, tv, W, 0, H);
      CellTiles& t = img.Tiles[c];
      if (box.Empty())
      {
        t.T0 = 0;
        t.T1 = -1;
        continue;
      }
      t.T0 = static_cast<int32_t>(box.J0 / R);
      t.T1 = static_cast<int32_t>(box.J1 / R);
      CellBox& cb = boxes[c];
      cb.Projectable = narrowImage && projectable[tv[0]] && projectable[tv[1]] &&
        projectable[tv[2]] && projectable[tv[3]];
      cb.I0 = static_cast<uint16_t>(box.I0);
      cb.I1 = static_cast<uint16_t>(box.I1);
      cb.J0 = static_cast<uint16_t>(box.J0);
      cb.J1 = static_cast<uint16_t>(box.J1);
    }
  });
  img.TileStart.assign(static_cast<size_t>(img.NumTiles) + 1, 0);
  int64_t entries = 0;
  for (int64_t c = 0; c < mesh.NumTets; ++c)
  {
    CellTiles& t = img.Tiles[c];
    t.Base = static_cast<int32_t>(entries);
    for (int32_t q = t.T0; q <= t.T1; ++q)
    {
      ++img.TileStart[q + 1];
    }
    entries += std::max(0, t.T1 - t.T0 + 1);
  }
  for (int q = 0; q < img.NumTiles; ++q)
  {
    img.TileStart[q + 1] += img.TileStart[q];
  }
  img.TileCells.resize(entries);
  img.EntryOf.resize(entries);
  {
    std::vector<int32_t> fill(img.TileStart.begin(), img.TileStart.end() - 1);
    for (int64_t c = 0; c < mesh.NumTets; ++c)
    {
      const CellTiles& t = img.Tiles[c];
      for (int32_t q = t.T0; q <= t.T1; ++q)
      {
        img.EntryOf[t.Base + (q - t.T0)] = fill[q];
        img.TileCells[fill[q]++] = static_cast<int32_t>(c);
      }
    }
  }
  img.InitDeg.assign(entries, 0);
  img.Info.resize(entries);
  const uint8_t* mask = view.Mask.data();
  // The entries in chunks, whatever their tiles (one tile can hold half of them: the LOX Post
  // seen end-on).
  fc.Pool.ParallelFor((entries + chunk - 1) / chunk, [&](int64_t item, int) {
    const int32_t b = static_cast<int32_t>(item * chunk);
    const int32_t end = static_cast<int32_t>(std::min<int64_t>(entries, b + chunk));
    int T = static_cast<int>(
      std::upper_bound(img.TileStart.begin(), img.TileStart.end(), b) - img.TileStart.begin() - 1);
    auto entry = [&](int32_t cell) { return img.EntryIn(cell, T); };
    // Internal: one per front internal face whose neighbour also meets the tile.
    for (int32_t e = b; e < end; ++e)
    {
      while (e >= img.TileStart[T + 1])
      {
        ++T;
      }
      const int32_t c = img.TileCells[e];
      const CellRecord& rec = mesh.Cells[c];
      int32_t deg = 0;
      EntryInfo& info = img.Info[e];
      for (int f = 0; f < 4; ++f)
      {
        if ((mask[c] & (1u << f)) && rec.Next[f] >= 0 && entry(rec.Next[f] >> 2) >= 0)
        {
          ++deg;
        }
        info.Behind[f] =
          (mask[c] & (0x10u << f)) && rec.Next[f] >= 0 ? entry(rec.Next[f] >> 2) : -1;
      }
      img.InitDeg[e] = deg;
      info.Cell = c;
      info.Mask = mask[c];
      info.Flags = degenerate[c] ? EntryInfo::Degenerate : 0;
      const CellBox& box = boxes[c]; // not empty: in the tile
      if (box.Projectable)
      {
        info.I0 = box.I0;
        info.I1 = box.I1;
        info.J0 = box.J0;
        info.J1 = box.J1;
      }
      else
      {
        info.Flags |= EntryInfo::NoBox;
      }
    }
  });
  std::vector<CellBox>().swap(boxes);
  std::vector<std::vector<int32_t>> seeds(img.NumTiles);
  fc.Pool.ParallelFor(img.NumTiles, [&](int64_t tile, int) {
    const int T = static_cast<int>(tile);
    auto entry = [&](int32_t cell) { return img.EntryIn(cell, T); };
    // External: one per ray segment that is not the first of its pixel.
    const int y0 = T * R, y1 = std::min(H, y0 + R);
    for (size_t p = static_cast<size_t>(y0) * W; p < static_cast<size_t>(y1) * W && !img.Sec; ++p)
    {
      for (int32_t k = img.FragStart[p]; k < img.FragStart[p + 1]; ++k)
      {
        Frag& f = img.Frags[k];
        f.Entry = entry(f.Face >> 2);
        if (f.Entry >= 0 && k > img.FragStart[p])
        {
          ++img.InitDeg[f.Entry];
        }
      }
    }
    for (int32_t e = img.TileStart[T]; e < img.TileStart[T + 1]; ++e)
    {
      const int32_t c = img.TileCells[e];
      if (img.InitDeg[e] == 0 && !(img.Sec && view.FrontBoundary[c]))
      {
        seeds[T].push_back(e);
      }
    }
  });
  img.SeedStart.assign(static_cast<size_t>(img.NumTiles) + 1, 0);
  for (int q = 0; q < img.NumTiles; ++q)
  {
    img.SeedStart[q + 1] = img.SeedStart[q] + static_cast<int32_t>(seeds[q].size());
  }
  img.Seeds.clear();
  img.Seeds.reserve(img.SeedStart[img.NumTiles]);
  for (const std::vector<int32_t>& tileSeeds : seeds)
  {
    img.Seeds.insert(img.Seeds.end(), tileSeeds.begin(), tileSeeds.end());
  }
  img.TileOrder.resize(img.NumTiles);
  std::iota(img.TileOrder.begin(), img.TileOrder.end(), 0);
  auto cells = [&](int32_t t) { return img.TileStart[t + 1] - img.TileStart[t]; };
  std::stable_sort(img.TileOrder.begin(), img.TileOrder.end(),
    [&](int32_t a, int32_t b) { return cells(a) > cells(b); });
}

} // namespace mc
} // namespace tetspan
