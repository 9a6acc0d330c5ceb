// SPDX-License-Identifier: BSD-3-Clause
// Melting Cells: one tile melted (TileMelter), its cells taken from the CellQueue as their
// in-degrees reach 0, the stalls of visibility cycles broken by forcing a cell, and the rays left
// walked to their end. See TetSpanMeltingCells.h for the outline.
//
// Why the image is Koyamada's: a pixel's ray enters a cell through a face that covers the pixel
// (the front boundary face of its fragment, or the back face of the previous cell). Under the fill
// rule's symbolic perturbation the pixel centre is in general position, so it lies in exactly one
// back face of the cell, and that is the face whose two apex edges pass Koyamada's exit test. MC
// scan-converts that same back face (reversed to counter-clockwise) and calls the same
// InterpolateOnFace and SegmentIntegrator with the same arguments, so each pixel sees the same
// sequence of (depth, scalar) pairs, clamps, clips and integrations as in Koyamada's walk.
//
// Invariant (also after forcing a cell): when a cell is processed, every pixel it covers is either
// in it or already past it. Each pixel records the cell it is in (4 * cell + entry face); a cell
// only advances the pixels that are in it, and the Koyamada walk of the fallback advances pixels
// exactly like Koyamada does, so whatever order the cells come in, every pixel's integration is
// Koyamada's; any pixel left active when all cells are done is walked to its end.
//
// The memory variant of thesis 3.6.2 (MeltingCellsOptions::SortedExternalCells) keeps that
// invariant with one entry per pixel and no ray lists; see TetSpanMeltingCellsSec.cxx for the
// order it needs and how a mesh that defeats it is detected.
#include "TetSpanMeltingCellsTile.h"

#include "TetSpanRaster.h"
#include "TetSpanTopology.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

namespace tetspan
{
namespace mc
{

namespace
{
/// A tile whose rays still going on are fewer than its cells left over this stops melting and
/// walks them (Koyamada's walk, the same integration): once early termination has ended most
/// rays, the cells behind them still cost their queue and dependency work, while a walk costs
/// only the cells its rays meet.
constexpr int64_t StragglerCells = 32;
} // namespace

TileMelter::TileMelter(const BandContext& ctx, const ViewCache& view, const ImageCache& image,
  MeltingCellsCache& cache, ThreadScratch& ts, WalkCounters& cnt, int tile, bool lifo,
  FrameContext& fc, int thread, int64_t tilesDone, bool sec)
  : Ctx(ctx)
  , Cells(ctx.M.Cells.data())
  , PV(ctx.F.Vertices.data())
  , Projectable(ctx.F.Projectable.data())
  , Mask(view.Mask.data())
  , Img(image)
  , Info(image.Info.data())
  , Deg(cache.Deg.data())
  , NodeOf(cache.NodeOf.data())
  , TS(ts)
  , Cnt(cnt)
  , Tile(tile)
  , Lifo(lifo)
  , FC(fc)
  , Thread(thread)
  , TilesDone(tilesDone)
  , Sec(sec)
  , FrontBoundary(view.FrontBoundary.data())
{
  this->W = image.Width;
  this->Y0 = tile * image.TileRows;
  this->Y1 = std::min(image.Height, this->Y0 + image.TileRows);
  this->ProcessFn = ProcessFor(ctx);
  this->WalkFn = WalkFor(ctx);
#if TETSPAN_AVX2
  this->ExactKernel = UsualFrame<SamplingMode::Exact>::Fits(ctx);
  this->SpanKernel = fc.Options.MeltingCells.Vectorized &&
    (UsualFrame<SamplingMode::MidPoint>::Fits(ctx) || this->ExactKernel) && !ctx.MaxDepth &&
    CpuHasAvx2();
  if (this->SpanKernel)
  {
    this->Table = MakeLaneTable(ctx.Integrator.GetTransferFunction());
  }
#endif
#if TETSPAN_AVX512
  this->WideKernel = this->SpanKernel && fc.Options.MeltingCells.Avx512 && CpuHasAvx512();
#endif
}

template <typename Frames>
TETSPAN_STEP_INLINE void TileMelter::Step(
  PixelState& P, int i, int j, int32_t cell, int face, double zExit, double sExit)
{
  const BandContext& ctx = this->Ctx;
  ++this->Cnt.Intersections;
  if (uint8_t* touched = Frames::Touched(ctx))
  {
    touched[cell] = 1;
  }
  const uint64_t t0 = Frames::Dissect(ctx) ? TETSPAN_TICKS() : 0;
  // The same integration step (clamps, depth limit, NaN and cell scalars) as Koyamada's walk.
  const StepRay ray(ctx, i, j, P.LengthPerDepth);
  double z1, s1;
  const StepEnd end = IntegrateToExit<Frames>(
    ctx, ray, cell, P.Z, P.S, zExit, sExit, z1, s1, P.Acc, this->Cnt);
  if (Frames::Dissect(ctx))
  {
    this->Cnt.TicksSampling += TETSPAN_TICKS() - t0;
  }
  if (end != StepEnd::Continue)
  {
    // Early ray termination or opaque geometry: the pixel stops, later cells skip it, and the
    // cells of its later segments are released.
    this->ReleaseFrom(this->ImagePixel(i, j), P.Frag + 1);
    this->Close(P, i, j, end == StepEnd::Terminated ? PixelOpaque : PixelStopped);
    return;
  }
  const int32_t next = this->Cells[cell].Next[face];
  if (next < 0)
  {
    this->Advance(P, i, j, z1);
    return;
  }
  P.Code = next;
  P.Z = z1;
  P.S = s1;
}

template <typename Int, typename Frames>
void TileMelter::WalkAs(PixelState& P, int i, int j, int32_t target)
{
  const PixelCentre centre(i, j);
  int64_t steps = 0;
  // A ray crosses each cell at most once; more steps than cells means an inverted mesh.
  const int64_t maxSteps = this->Ctx.M.NumTets + 4;
  while (P.Code >= 0 && (P.Code >> 2) != target)
  {
    if (++steps > maxSteps)
    {
      ++this->Cnt.WalkFailures;
      this->ReleaseFrom(this->ImagePixel(i, j), P.Frag + 1);
      this->Close(P, i, j, PixelStopped);
      break;
    }
    const int32_t cell = P.Code >> 2;
    const int fin = P.Code & 3;
    double zExit, sExit;
    const int exitFace = KoyamadaExit<Int, Frames>(
      this->Ctx, centre, this->Cells[cell], fin, P.Z, P.S, zExit, sExit, this->Cnt.EdgeTests);
    if (exitFace < 0)
    {
      ++this->Cnt.Intersections;
      ++this->Cnt.WalkFailures;
      this->Advance(P, i, j, P.Z);
      continue;
    }
    this->Step<Frames>(P, i, j, cell, exitFace, zExit, sExit);
  }
  this->Cnt.KoyamadaCells += steps;
  this->Cnt.WalkSteps += steps;
}

TETSPAN_STEP_INLINE void TileMelter::PrefetchQueued()
{
  // The FIFO knows which cells come next, and their records, vertices and neighbours lie far
  // apart in memory: each is fetched a few cells ahead, in three stages, as each stage's
  // addresses become known (entry record -> cover, cell record and neighbours' entries ->
  // vertices). Processing waits on memory without it (a cache miss per array and neighbour). A
  // cell over finished pixels needs only its neighbours' entries.
  const int32_t* queue = this->TS.Queue.data();
  uint8_t* cover = this->TS.QueueCover.data();
  const int64_t far = this->Head + 12, mid = this->Head + 6, near = this->Head + 2;
  if (far < this->Tail)
  {
    __builtin_prefetch(&this->Info[queue[far]]);
  }
  if (mid < this->Tail)
  {
    const EntryInfo& info = this->Info[queue[mid]];
    const bool open = this->Sec || this->AnyOpenPixel(info.Cell, info);
    cover[mid] = open ? CoverOpen : CoverClosed;
    if (open)
    {
      __builtin_prefetch(&this->Cells[info.Cell]);
    }
    for (int q = 0; q < 4; ++q)
    {
      if (const int32_t e = info.Behind[q]; e >= 0)
      {
        __builtin_prefetch(&this->Deg[e]);
      }
    }
  }
  if (near < this->Tail && cover[near] != CoverClosed)
  {
    const CellRecord& rec = this->Cells[this->Info[queue[near]].Cell];
    for (int q = 0; q < 4; ++q)
    {
      __builtin_prefetch(&this->PV[rec.Vertex[q]]);
    }
  }
}

TileMelter::WalkFunction TileMelter::WalkFor(const BandContext& ctx)
{
  return ForFrames(ctx, [&](auto frames) {
    using Frames = decltype(frames);
    return ctx.F.Narrow ? &TileMelter::WalkAs<int64_t, Frames>
                        : &TileMelter::WalkAs<WideInt, Frames>;
  });
}

TileMelter::ProcessFunction TileMelter::ProcessFor(const BandContext& ctx)
{
  // As Koyamada's walk: the usual frame's per-pixel tests fold away.
  return ForFrames(ctx, [](auto frames) { return &TileMelter::Process<decltype(frames)>; });
}

template <typename Frames>
void TileMelter::Process(int32_t cell, int32_t e, bool knownOpen)
{
  const EntryInfo& info = this->Info[e];
  if (!this->Sec && !knownOpen && !this->AnyOpenPixel(cell, info))
  {
    this->ReleaseBehind(e);
    return;
  }
  this->Deg[e] = Taken;
  ++this->ProcessedCells;
  const uint8_t mask = info.Mask;
  const CellRecord& rec = this->Cells[cell];
  const bool degenerate = (info.Flags & EntryInfo::Degenerate) != 0;
  for (int f = 0; f < 4; ++f)
  {
    if (!(mask & (0x10 << f)))
    {
      continue;
    }
    if (info.Behind[f] >= 0)
    {
      this->Release(info.Behind[f]); // the neighbour behind this internal back face
    }
    const int* fv = TetFaceVertices[f];
    if constexpr (std::is_same<Frames, UsualFrame<SamplingMode::MidPoint>>::value ||
      std::is_same<Frames, UsualFrame<SamplingMode::Exact>>::value)
    {
      if (this->SpanKernel && !degenerate && this->MeltFace(cell, f))
      {
        continue;
      }
    }
    const FaceInterpolator exitOnFace(this->Ctx.F, rec.Vertex[fv[0]], rec.Vertex[fv[1]],
      rec.Vertex[fv[2]], !ExitOnExactFace(Frames::Mode(this->Ctx)));
    this->ForEachBackFacePixel(cell, f, [&](int i, int j) TETSPAN_LAMBDA_INLINE {
      PixelState& P = this->Pixel(i, j);
      if (P.Code < 0)
      {
        if (P.Code == PixelOpaque)
        {
          ++this->Cnt.SkippedOpaqueSamples;
        }
        return;
      }
      if ((P.Code >> 2) != cell)
      {
        return;
      }
      // A zero-volume cell: take the face only where Koyamada's exit test takes it; the other
      // pixels stay in the cell and are walked at the end, exactly as Koyamada walks them.
      if (degenerate && FindExitFace(rec, P.Code & 3, this->PV, PixelCenterFixed(i),
                          PixelCenterFixed(j), this->Cnt.EdgeTests) != f)
      {
        return;
      }
      double zExit, sExit;
      if (!exitOnFace(i + 0.5, j + 0.5, zExit, sExit))
      {
        zExit = P.Z;
        sExit = P.S;
      }
      this->Step<Frames>(P, i, j, cell, f, zExit, sExit);
    });
  }
}

bool TileMelter::MeltFace(int32_t cell, int f)
{
#if TETSPAN_AVX2
  FacePixels& face = this->TS.Face; // Run reserved a tile's pixels
  FaceSpanAppender append{ face.Column.data(), face.Row.data(), face.Offset.data(), 0, this->Y0,
    this->W };
  auto appendSpan = [&](int j, int first, int last) TETSPAN_LAMBDA_INLINE {
    append(j, first, last);
  };
  const int32_t* tv = this->Cells[cell].Vertex;
  const int* fv = TetFaceVertices[f];
  // Reversed, the clockwise back face is counter-clockwise (as ForEachBackFaceSpan).
  const int32_t u = tv[fv[2]], v = tv[fv[1]], w = tv[fv[0]];
  PixelBox box;
  if (!this->Ctx.F.Narrow)
  {
    this->ForEachBackFaceSpan(cell, f, appendSpan);
  }
  else if (FrontTriangleBox<int64_t>(this->PV, u, v, w, this->W, this->Y0, this->Y1, box))
  {
    const int64_t vectors = (box.I1 - box.I0) / 4 + 1;
    if (box.I1 - box.I0 < NarrowSpanColumns && vectors * (box.J1 - box.J0 + 1) <= NarrowSpanTests)
    {
      NarrowTriangleSpans(this->PV, u, v, w, box, append);
    }
    else
    {
      ScanConvertFrontTriangleBoxSpans<int64_t>(this->PV, u, v, w, box, appendSpan);
    }
  }
  face.Count = append.Count;
  if (face.Count == 0)
  {
    return true; // no pixel centre in the tile (a quarter of the LOX Post's end-on faces)
  }
  FaceInterpolator::AffineTerms plane;
  if (!FaceInterpolator::ComputePlane(this->Ctx.F, tv[fv[0]], tv[fv[1]], tv[fv[2]], plane))
  {
    return false;
  }
  std::fill_n(face.Offset.begin() + face.Count, 7, face.Offset[face.Count - 1]);
  std::vector<StoppedPixel>& ends = this->TS.StoppedPixels; // as many as the tile's pixels
  FaceCounts counts;
  const int32_t next = this->Cells[cell].Next[f];
  auto melt = [&](auto exact, auto midPoint) TETSPAN_LAMBDA_INLINE {
    return this->ExactKernel
      ? exact(this->TS.Pixels.data(), face, cell, next, plane, this->Ctx.Integrator,
          this->Table, this->Ctx.TerminationAlpha, ends.data(), counts)
      : midPoint(this->TS.Pixels.data(), face, cell, next, plane,
          this->Ctx.Integrator.GetTransferFunction(), this->Table, this->Ctx.TerminationAlpha,
          ends.data(), counts);
  };
#if TETSPAN_AVX512
  const int numEnds = this->WideKernel ? melt(MeltFaceExact512, MeltFaceMidPoint512)
                                        : melt(MeltFaceExact, MeltFaceMidPoint);
  this->Cnt.WideVectorIntersections += this->WideKernel ? counts.Intersections : 0;
#else
  const int numEnds = melt(MeltFaceExact, MeltFaceMidPoint);
#endif
  this->Cnt.Intersections += counts.Intersections;
  this->Cnt.VectorIntersections += counts.Intersections;
  this->Cnt.Samples += counts.Samples;
  this->Cnt.TerminatedRays += counts.Terminated;
  this->Cnt.SkippedOpaqueSamples += counts.SkippedOpaque;
  for (int k = 0; k < numEnds; ++k)
  {
    const int i = ends[k].Column, j = ends[k].Row;
    PixelState& P = this->Pixel(i, j);
    if (ends[k].Terminated)
    {
      // As Step: later cells skip the pixel, and the cells of its later segments are released.
      this->ReleaseFrom(this->ImagePixel(i, j), P.Frag + 1);
      this->Close(P, i, j, PixelOpaque);
    }
    else
    {
      this->Advance(P, i, j, ends[k].Z1);
    }
  }
  return true;
#else
  (void)cell, (void)f;
  return false;
#endif
}

bool TileMelter::AnyOpenPixel(int32_t cell, const EntryInfo& info)
{
  PixelBox box;
  if (info.Flags & EntryInfo::NoBox)
  {
    const int32_t* tv = this->Cells[cell].Vertex;
    for (int q = 0; q < 4; ++q)
    {
      if (!this->Projectable[tv[q]])
      {
        return true; // no bounds to trust
      }
    }
    box = CellPixelBox(this->PV, tv, this->W, this->Y0, this->Y1);
  }
  else
  {
    box = { info.I0, info.I1, std::max<int64_t>(info.J0, this->Y0),
      std::min<int64_t>(info.J1, this->Y1 - 1) };
  }
  if (box.Empty())
  {
    return false; // no pixel centre: nothing to scan-convert
  }
  for (int64_t by = (box.J0 - this->Y0) >> BlockBits; by <= (box.J1 - this->Y0) >> BlockBits;
       ++by)
  {
    const int32_t* row = this->TS.OpenPixels.data() + by * this->BlocksX;
    for (int64_t bx = box.I0 >> BlockBits; bx <= box.I1 >> BlockBits; ++bx)
    {
      if (row[bx] > 0)
      {
        return true;
      }
    }
  }
  return false;
}

void TileMelter::Force(int32_t cell, int32_t e)
{
  ++this->Cnt.ForcedCells;
  const uint8_t mask = this->Mask[cell];
  const int32_t* tv = this->Cells[cell].Vertex;
  int64_t walked = 0;
  for (int f = 0; f < 4; ++f)
  {
    if (!(mask & (0x10 << f)))
    {
      continue;
    }
    const int* fv = TetFaceVertices[f];
    this->ForEachBackFacePixel(cell, f, [&](int i, int j) {
      PixelState& P = this->Pixel(i, j);
      if (P.Code < 0 || (P.Code >> 2) == cell)
      {
        return;
      }
      double zf, sf;
      if (InterpolateOnFace(this->Ctx.F, tv[fv[0]], tv[fv[1]], tv[fv[2]], i + 0.5, j + 0.5, zf,
            sf) &&
        P.Z > zf)
      {
        return; // already past this cell
      }
      ++walked;
      this->Walk(P, i, j, cell);
    });
  }
  this->Cnt.WalkedPixels += walked;
  this->ProcessCell(cell, e);
}

void TileMelter::ComputeComponents()
{
  ThreadScratch& ts = this->TS;
  const ImageCache& img = this->Img;
  const int32_t b = img.TileStart[this->Tile], end = img.TileStart[this->Tile + 1];
  ts.NodeCell.clear();
  for (int32_t e = b; e < end; ++e) // the tile's entries
  {
    if (Waiting(this->Deg[e]))
    {
      this->NodeOf[e] = static_cast<int32_t>(ts.NodeCell.size());
      ts.NodeCell.push_back(img.TileCells[e]);
    }
    else
    {
      this->NodeOf[e] = -1;
    }
  }
  const int32_t n = static_cast<int32_t>(ts.NodeCell.size());
  auto nodeOf = [&](int32_t cell) {
    const int32_t e = this->Entry(cell);
    return e >= 0 ? this->NodeOf[e] : -1;
  };
  ts.EdgeSrc.clear();
  ts.EdgeDst.clear();
  // Internal: a cell before the neighbour behind its back face.
  for (int32_t u = 0; u < n; ++u)
  {
    const int32_t cell = ts.NodeCell[u];
    const uint8_t mask = this->Mask[cell];
    for (int f = 0; f < 4; ++f)
    {
      const int32_t next = this->Cells[cell].Next[f];
      if ((mask & (0x10 << f)) && next >= 0)
      {
        const int32_t v = nodeOf(next >> 2);
        if (v >= 0)
        {
          ts.EdgeSrc.push_back(u);
          ts.EdgeDst.push_back(v);
        }
      }
    }
  }
  // External: along each active pixel, the current cell before the cells of the later segments
  // (the current cell reaches its segment's exit cell through internal edges, so these edges
  // give the same components as the exit cell -> next entry cell pairs). The 3.6.2 variant has
  // no ray lists and forces only cells without front boundary faces, so internal edges suffice.
  for (int j = this->Y0; j < this->Y1 && !this->Sec; ++j)
  {
    for (int i = 0; i < this->W; ++i)
    {
      const PixelState& P = this->Pixel(i, j);
      if (P.Code < 0)
      {
        continue;
      }
      int32_t prev = nodeOf(P.Code >> 2);
      const size_t p = this->ImagePixel(i, j);
      for (int32_t k = P.Frag + 1; k < img.FragStart[p + 1]; ++k)
      {
        const int32_t v = nodeOf(img.Frags[k].Face >> 2);
        if (v < 0)
        {
          continue;
        }
        if (prev >= 0 && prev != v)
        {
          ts.EdgeSrc.push_back(prev);
          ts.EdgeDst.push_back(v);
        }
        prev = v;
      }
    }
  }
  // CSR.
  ts.AdjStart.assign(static_cast<size_t>(n) + 1, 0);
  for (const int32_t u : ts.EdgeSrc)
  {
    ++ts.AdjStart[u + 1];
  }
  for (int32_t u = 0; u < n; ++u)
  {
    ts.AdjStart[u + 1] += ts.AdjStart[u];
  }
  ts.Adj.resize(ts.EdgeSrc.size());
  {
    std::vector<int32_t> fill(ts.AdjStart.begin(), ts.AdjStart.end() - 1);
    for (size_t m = 0; m < ts.EdgeSrc.size(); ++m)
    {
      ts.Adj[fill[ts.EdgeSrc[m]]++] = ts.EdgeDst[m];
    }
  }
  // Tarjan, iterative. Components come out sinks first.
  ts.Index.assign(n, -1);
  ts.Low.assign(n, 0);
  ts.Comp.assign(n, -1);
  ts.OnStack.assign(n, 0);
  ts.Stack.clear();
  ts.CallNode.clear();
  ts.CallEdge.clear();
  int32_t counter = 0, numComp = 0;
  for (int32_t s = 0; s < n; ++s)
  {
    if (ts.Index[s] >= 0)
    {
      continue;
    }
    ts.Index[s] = ts.Low[s] = counter++;
    ts.Stack.push_back(s);
    ts.OnStack[s] = 1;
    ts.CallNode.push_back(s);
    ts.CallEdge.push_back(ts.AdjStart[s]);
    while (!ts.CallNode.empty())
    {
      const int32_t v = ts.CallNode.back();
      const int32_t it = ts.CallEdge.back();
      if (it < ts.AdjStart[v + 1])
      {
        ts.CallEdge.back() = it + 1;
        const int32_t w = ts.Adj[it];
        if (ts.Index[w] < 0)
        {
          ts.Index[w] = ts.Low[w] = counter++;
          ts.Stack.push_back(w);
          ts.OnStack[w] = 1;
          ts.CallNode.push_back(w);
          ts.CallEdge.push_back(ts.AdjStart[w]);
        }
        else if (ts.OnStack[w])
        {
          ts.Low[v] = std::min(ts.Low[v], ts.Index[w]);
        }
        continue;
      }
      if (ts.Low[v] == ts.Index[v])
      {
        for (;;)
        {
          const int32_t x = ts.Stack.back();
          ts.Stack.pop_back();
          ts.OnStack[x] = 0;
          ts.Comp[x] = numComp;
          if (x == v)
          {
            break;
          }
        }
        ++numComp;
      }
      ts.CallNode.pop_back();
      ts.CallEdge.pop_back();
      if (!ts.CallNode.empty())
      {
        const int32_t parent = ts.CallNode.back();
        ts.Low[parent] = std::min(ts.Low[parent], ts.Low[v]);
      }
    }
  }
  // Cells in non-trivial components; the force order lists sources first.
  std::vector<int32_t> size(numComp, 0);
  for (int32_t u = 0; u < n; ++u)
  {
    ++size[ts.Comp[u]];
  }
  for (int32_t u = 0; u < n; ++u)
  {
    if (size[ts.Comp[u]] > 1)
    {
      ts.CycleCells.push_back(ts.NodeCell[u]);
    }
  }
  std::vector<int32_t> start(static_cast<size_t>(numComp) + 1, 0);
  for (int32_t u = 0; u < n; ++u)
  {
    ++start[numComp - ts.Comp[u]]; // reversed component order
  }
  for (int32_t c = 0; c < numComp; ++c)
  {
    start[c + 1] += start[c];
  }
  ts.ForceOrder.resize(n);
  for (int32_t u = 0; u < n; ++u)
  {
    ts.ForceOrder[start[numComp - 1 - ts.Comp[u]]++] = ts.NodeCell[u];
  }
}

bool TileMelter::Run()
{
  const ImageCache& img = this->Img;
  const BandContext& ctx = this->Ctx;
  ThreadScratch& ts = this->TS;
  const int32_t cb = img.TileStart[this->Tile], ce = img.TileStart[this->Tile + 1];
  this->TileCount = ce - cb;
  ts.Queue.resize(std::max<int64_t>(1, this->TileCount));
  ts.QueueCover.resize(ts.Queue.size());
  ts.ForceOrder.clear();
  this->Head = this->Tail = this->Deferred = 0;
  // The tile's in-degrees, into this core's cache just before they are counted down.
  std::copy(img.InitDeg.begin() + cb, img.InitDeg.begin() + ce, this->Deg + cb);
  // The CellQueue seeded with the unobstructed cells.
  for (int32_t k = img.SeedStart[this->Tile]; k < img.SeedStart[this->Tile + 1]; ++k)
  {
    this->Push(img.Seeds[k]); // an entry: no lookup of the cell's tiles, a cache miss each
  }

  ts.Pixels.resize(static_cast<size_t>(this->Y1 - this->Y0) * this->W);
  if (this->SpanKernel)
  {
    ts.Face.Reserve(ts.Pixels.size()); // a back face covers each pixel once at most
    ts.StoppedPixels.resize(std::max(ts.StoppedPixels.size(), ts.Pixels.size()));
  }
  if (ts.Dirty)
  {
    for (PixelState& P : ts.Pixels)
    {
      P.Code = PixelDone;
    }
  }
  ts.Dirty = true;
  if (this->Sec)
  {
    // One entry per pixel, empty; the front external cells of the tile, in cell order.
    for (PixelState& P : ts.Pixels)
    {
      P.Acc = RayAccumulator();
      P.Code = PixelEmpty;
      P.Z = -std::numeric_limits<double>::infinity();
    }
    ts.Sec.clear();
    for (int32_t k = cb; k < ce; ++k)
    {
      if (this->FrontBoundary[img.TileCells[k]])
      {
        ts.Sec.push_back(img.TileCells[k]);
      }
    }
    this->RecomputeNextEntries();
  }
  // The first ray segment of every covered pixel (its Sample is the pixel's accumulator).
  if (!this->Sec)
  {
    this->BlocksX = (this->W >> BlockBits) + 1;
    ts.OpenPixels.assign(
      static_cast<size_t>(this->BlocksX) * (((this->Y1 - this->Y0) >> BlockBits) + 1), 0);
  }
  for (int j = this->Y0; j < this->Y1 && !this->Sec; ++j)
  {
    for (int i = this->ColumnBegin(j); i < this->ColumnEnd(j); ++i)
    {
      PixelState& P = this->Pixel(i, j);
      P.Acc = RayAccumulator();
      const size_t p = this->ImagePixel(i, j);
      const int32_t first = img.FragStart[p], last = img.FragStart[p + 1];
      if (first == last)
      {
        continue;
      }
      ++this->Cnt.Pixels;
      P.LengthPerDepth = ctx.C.LengthPerDepth(i + 0.5, j + 0.5);
      P.Frag = first;
      if (img.Frags[first].Depth >= this->MaxDepthAt(p))
      {
        ++this->Cnt.DepthClippedRays;
        this->ReleaseFrom(p, first + 1);
        continue;
      }
      this->StartSegment(P, first);
      ++this->OpenPixels(i, j);
      ++this->OpenTotal;
    }
  }
  bool blocked = false;
  if (this->Sec)
  {
    this->SecPass(blocked);
  }

  bool aborted = false, stragglers = false;
  int64_t sinceCheck = 0;
  for (;;)
  {
    while ((this->Tail > this->Head || this->Deferred > 0) && (this->Sec || this->OpenTotal > 0))
    {
      if (this->Tail > this->Head)
      {
        const int64_t slot = this->Lifo ? --this->Tail : this->Head++;
        const int32_t e = ts.Queue[slot];
        const uint8_t cover = ts.QueueCover[slot];
        if (this->Lifo && this->Tail == this->Head)
        {
          this->Head = this->Tail = 0;
        }
        if (!this->Lifo)
        {
          this->PrefetchQueued();
        }
        if (cover == CoverClosed)
        {
          // Over finished pixels only (early ray termination): it adds nothing to the image and
          // only unblocks the cells behind it, so it waits until no cell over open pixels is
          // ready. Most never come back: by then so few rays go on that they are walked (the
          // LOX Post seen from the side: 98k of the 116k cells taken, a 20% faster frame). The
          // FIFO's slots before Head are free: they hold these, as a stack.
          ts.Queue[this->Deferred++] = e;
          continue;
        }
        this->ProcessCell(this->Info[e].Cell, e, cover == CoverOpen);
      }
      else
      {
        this->ReleaseBehind(ts.Queue[--this->Deferred]);
      }
      if (!this->Sec && this->OpenTotal * StragglerCells < this->TileCount - this->ProcessedCells)
      {
        stragglers = true;
        break;
      }
      if (++sinceCheck >= 8192)
      {
        sinceCheck = 0;
        if (this->FC.Abort.load(std::memory_order_relaxed))
        {
          aborted = true;
          break;
        }
        if (this->Thread == 0 && this->FC.Progress && this->TileCount > 0 &&
          this->FC.Progress((this->TilesDone + double(this->ProcessedCells) / this->TileCount) /
            std::max(1, img.NumTiles)))
        {
          this->FC.Abort.store(true);
          aborted = true;
          break;
        }
      }
    }
    if (aborted || this->ProcessedCells >= this->TileCount)
    {
      break;
    }
    if (!this->Sec && (this->OpenTotal == 0 || stragglers))
    {
      // Every ray of the tile has ended (early ray termination, mostly), or so few go on that
      // walking them costs less than melting the cells left: these are skipped, queued or
      // waiting, and the walk below finishes the rays.
      this->Cnt.SkippedOpaqueCells += this->TileCount - this->ProcessedCells;
      if (stragglers)
      {
        ++this->Cnt.StragglerTiles;
      }
      break;
    }
    if (this->Sec)
    {
      // The thesis's repeated passes, with the stale next entries recomputed when needed.
      if (this->SecPass(blocked))
      {
        continue;
      }
      if (blocked && this->StalePixels)
      {
        this->RecomputeNextEntries();
        if (this->SecPass(blocked))
        {
          continue;
        }
      }
    }
    // The queue ran dry with cells left: a visibility cycle (or cells behind one).
    ++this->Cnt.Stalls;
    if (!this->ComponentsDone)
    {
      this->ComputeComponents();
      this->ComponentsDone = true;
      this->ForcePos = 0;
    }
    // A front external cell is never forced in the 3.6.2 variant: its segments could start out
    // of order.
    int32_t forced = -1;
    while (this->ForcePos < ts.ForceOrder.size())
    {
      const int32_t cell = ts.ForceOrder[this->ForcePos++];
      if (Waiting(this->Deg[this->Entry(cell)]) && !this->IsSecCell(cell))
      {
        forced = cell;
        break;
      }
    }
    if (forced < 0)
    {
      for (int32_t e = cb; e < ce && forced < 0; ++e) // the tile's entries
      {
        const int32_t cell = img.TileCells[e];
        if (Waiting(this->Deg[e]) && !this->IsSecCell(cell))
        {
          forced = cell;
        }
      }
    }
    if (forced < 0)
    {
      if (this->Sec)
      {
        return false; // only front external cells left, none admissible
      }
      break;
    }
    this->Force(forced, this->Entry(forced));
  }

  // Pixels still active (stragglers, cycles broken late, degenerate input): finished by ray
  // casting, each in the pass that stores it. Uncovered pixels keep PixelDone throughout
  // (nothing starts a segment there).
  int64_t walked = 0;
  for (int j = this->Y0; j < this->Y1; ++j)
  {
    for (int i = this->ColumnBegin(j); i < this->ColumnEnd(j); ++i)
    {
      PixelState& P = this->Pixel(i, j);
      if (!aborted && P.Code >= 0)
      {
        ++walked;
        this->Walk(P, i, j, -1);
      }
      const size_t p = this->ImagePixel(i, j);
      if (this->Sec ? P.Code != PixelEmpty : img.FragStart[p] != img.FragStart[p + 1])
      {
        StorePixel(ctx.Out, i, j, P.Acc);
      }
      P.Code = PixelDone;
    }
  }
  this->Cnt.WalkedPixels += walked;
  ts.Dirty = false;
  return true;
}

} // namespace mc
} // namespace tetspan
