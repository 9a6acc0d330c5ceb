// SPDX-License-Identifier: BSD-3-Clause
// Span-Buffer Ray Casting (thesis 3.3, appendix 6.3) and Hybrid SBRC (3.4, 6.4).
//
// The rays are Koyamada's, in scanline order inside each band (top row first, left to right);
// what changes is how a ray finds its exit from a cell. The first ray that enters a cell
// *activates* it: its back faces and back-face edges are identified once. For every scanline on
// which a ray then needs the cell, a *span* is created: the columns covered by each back face on
// that row, with the exit face, depth and scalar of every covered pixel, written into the
// MainBuffer (an arena reset at every row that grows when full). Rays read their exit from the
// span instead of testing faces. Edges live in a hash table keyed by their two vertex ids, shared
// by all cells that use them, so each edge's crossing with a row is computed once; expired edges
// leave the table at the end of each row, and cells are freed through a y-bucket at the row of
// their projection's bottom, so early ray termination never keeps cells alive.
//
// Exactness. An edge's crossing with a row is the exact first pixel column on its right side
// under TetSpan's one fill rule (integer arithmetic on the snapped vertices, the same tie-break,
// TieSign), so a span assigns every pixel to exactly the back face Koyamada's exit test would
// choose. A back face covers, on a row, the columns between the crossings of its two active
// edges; with exact crossings these intervals partition the cell's row without any ordering
// step, which is why the thesis's depth-first edge sort is not needed (ties, where two crossings
// coincide, give empty intervals instead of mis-ordered ones). Depth and scalar are the face
// plane's, stepped along the row, equal to Koyamada's per-pixel interpolation up to rounding.
//
// H-SBRC chooses per cell, when a ray first reaches it, between Koyamada's test and SBRC with the
// cost model of HybridCost, the area from the Exact Area or the Bounding Box Area heuristic.
#include "TetSpanFrameAlgorithm.h"

#include "TetSpanTopology.h"
#include "TetSpanWalk.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace tetspan
{

namespace
{

enum class SBRCVariant
{
  SBRC,                  ///< every touched cell is activated
  HybridExactArea,       ///< H-SBRC, area = half the sum of the projected face areas
  HybridBoundingBoxArea  ///< H-SBRC, area = half the projected bounding box
};

constexpr int32_t Inactive = -1;
constexpr int32_t UseKoyamada = -2;

/// Local vertex pairs of the six edges of a tet, and for each face its three edges.
constexpr int EdgeVertices[6][2] = { { 0, 1 }, { 0, 2 }, { 0, 3 }, { 1, 2 }, { 1, 3 }, { 2, 3 } };

int LocalEdge(int a, int b)
{
  if (a > b)
  {
    std::swap(a, b);
  }
  for (int e = 0; e < 6; ++e)
  {
    if (EdgeVertices[e][0] == a && EdgeVertices[e][1] == b)
    {
      return e;
    }
  }
  return -1;
}

struct FaceEdgeTable
{
  int Edges[4][3];
  FaceEdgeTable()
  {
    for (int f = 0; f < 4; ++f)
    {
      const int* v = TetFaceVertices[f];
      for (int k = 0; k < 3; ++k)
      {
        this->Edges[f][k] = LocalEdge(v[k], v[(k + 1) % 3]);
      }
    }
  }
};
const FaceEdgeTable FaceEdges;

/// Ceil division for a positive divisor.
template <typename T>
inline T CeilDiv(T n, T d)
{
  const T q = n / d;
  return (q * d < n) ? q + 1 : q;
}

/**
 * First pixel column whose centre lies on the right of (or on) edge a-b on the row whose centre
 * is at fixed-point y = py; the edge must cross that row. "On the edge counts as right" is the
 * tie-break (TieSign) for both edge directions, so this column agrees with the exit test's edge
 * signs exactly.
 */
int32_t CrossingColumn(const ProjectedVertex& a, const ProjectedVertex& b, int64_t py)
{
  const int64_t ax = a.FX(), ay = a.FY();
  const int64_t dx = b.FX() - ax, dy = b.FY() - ay;
  const int64_t s = Frame::SubPixel;
  // Pixel i is right of the edge when (i S + S/2 - xa) |dy| >= dx (py - ya) sign(dy).
  const int64_t d = dy > 0 ? dy : -dy;
  const int64_t ey = py - ay;
  WideInt c;
  constexpr int64_t small = int64_t(1) << 30;
  if (std::abs(dx) < small && std::abs(ey) < small && d < small && std::abs(ax) < small)
  {
    // Everything fits in 64 bits (the usual case: a few thousand pixels, 2^18 sub-pixels).
    const int64_t k = dx * ey;
    const int64_t n = (dy > 0 ? k : -k) + (ax - s / 2) * d;
    c = CeilDiv<int64_t>(n, s * d);
  }
  else
  {
    const WideInt k = WideInt(dx) * ey;
    const WideInt n = (dy > 0 ? k : -k) + (WideInt(ax) - s / 2) * d;
    c = CeilDiv<WideInt>(n, WideInt(s) * d);
  }
  const WideInt lo = -(WideInt(1) << 30), hi = WideInt(1) << 30;
  return static_cast<int32_t>(c < lo ? lo : (c > hi ? hi : c));
}

/// Lowest row index whose centre the edge crosses (active rows: minFY <= py < maxFY).
inline int32_t LowestRow(int64_t minFY)
{
  return static_cast<int32_t>(FirstPixelFrom(minFY));
}

/// Shared crossings of the back-face edges with the current row (thesis: the Edge hash table).
class EdgeTable
{
public:
  struct Entry
  {
    uint64_t Key;
    int32_t Column;    // crossing column on row Row
    int32_t Row;       // the row Column belongs to
    int32_t LowestRow; // the edge leaves the table after this row
  };

  void Reset()
  {
    this->Entries.clear();
    this->Index.assign(this->Index.empty() ? 1024 : this->Index.size(), -1);
  }

  /// Crossing column of edge (a, b) on row `row`; inserted on first use.
  int32_t Column(const ProjectedVertex* pv, int32_t a, int32_t b, int32_t row, int64_t py,
    WalkCounters& cnt)
  {
    if (a > b)
    {
      std::swap(a, b);
    }
    const uint64_t key = (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
    const size_t mask = this->Index.size() - 1;
    size_t h = Hash(key) & mask;
    ++cnt.EdgeLookups;
    for (;;)
    {
      const int32_t e = this->Index[h];
      if (e < 0)
      {
        break;
      }
      Entry& found = this->Entries[e];
      if (found.Key == key)
      {
        if (found.Row != row)
        {
          // Next scanline: the crossing is stepped exactly, once per edge and row, for all the
          // cells that share the edge.
          found.Column = CrossingColumn(pv[a], pv[b], py);
          found.Row = row;
        }
        return found.Column;
      }
      h = (h + 1) & mask;
    }
    ++cnt.EdgesInserted;
    const ProjectedVertex& va = pv[a];
    const ProjectedVertex& vb = pv[b];
    const Entry entry{ key, CrossingColumn(va, vb, py), row,
      LowestRow(std::min(va.FY(), vb.FY())) };
    this->Index[h] = static_cast<int32_t>(this->Entries.size());
    this->Entries.push_back(entry);
    if (2 * this->Entries.size() > this->Index.size())
    {
      this->Rehash(2 * this->Index.size());
    }
    cnt.PeakHashEntries =
      std::max<int64_t>(cnt.PeakHashEntries, static_cast<int64_t>(this->Entries.size()));
    return entry.Column;
  }

  /// End of a row: edges whose lowest row is this one leave the table.
  void EndRow(int32_t row)
  {
    size_t kept = 0;
    for (const Entry& e : this->Entries)
    {
      if (e.LowestRow < row)
      {
        this->Entries[kept++] = e;
      }
    }
    if (kept != this->Entries.size())
    {
      this->Entries.resize(kept);
      this->Rehash(this->Index.size());
    }
  }

  size_t Bytes() const
  {
    return this->Entries.capacity() * sizeof(Entry) + this->Index.capacity() * sizeof(int32_t);
  }

private:
  static size_t Hash(uint64_t k)
  {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return static_cast<size_t>(k);
  }

  void Rehash(size_t size)
  {
    this->Index.assign(size, -1);
    const size_t mask = size - 1;
    for (size_t i = 0; i < this->Entries.size(); ++i)
    {
      size_t h = Hash(this->Entries[i].Key) & mask;
      while (this->Index[h] >= 0)
      {
        h = (h + 1) & mask;
      }
      this->Index[h] = static_cast<int32_t>(i);
    }
  }

  std::vector<Entry> Entries;
  std::vector<int32_t> Index;
};

/// One pixel of a span: the exit face and the exit point.
struct SpanPixel
{
  double Depth;
  double Scalar;
  int32_t Face;
};

/// Per active cell (thesis: EdgeInfo): its back faces and the span of the current row.
struct ActiveCell
{
  int32_t Cell;
  int32_t LastRow;    // row of the current span
  int32_t SpanOffset; // into the MainBuffer
  int32_t StartX, EndX;
  int32_t BottomRow;
  uint8_t NumBackFaces;
  uint8_t BackFaces[3];
};

/// Everything one thread needs for one band.
struct SBRCThreadState
{
  std::vector<int32_t> CellSlot; // per cell: Inactive, UseKoyamada or an ActiveCell index
  std::vector<int32_t> Touched;  // cells whose slot is set, to reset them after the band
  std::vector<ActiveCell> Cells;
  std::vector<int32_t> FreeCells;
  std::vector<std::vector<int32_t>> YBucket; // per band row: active cells to free after it
  std::vector<SpanPixel> MainBuffer;
  size_t MainUsed = 0;
  EdgeTable Edges;
  int64_t LiveCells = 0;

  void StartBand(int64_t numTets, int rows)
  {
    if (static_cast<int64_t>(this->CellSlot.size()) != numTets)
    {
      this->CellSlot.assign(numTets, Inactive);
    }
    for (const int32_t c : this->Touched)
    {
      this->CellSlot[c] = Inactive;
    }
    this->Touched.clear();
    this->Cells.clear();
    this->FreeCells.clear();
    this->YBucket.resize(rows);
    for (auto& b : this->YBucket)
    {
      b.clear();
    }
    this->Edges.Reset();
    this->MainUsed = 0;
    this->LiveCells = 0;
  }
};

/// The cell's projected area in pixels by the Exact Area or Bounding Box Area heuristic, and the
/// number of rows it spans.
void CellFootprint(
  const ProjectedVertex* pv, const CellRecord& c, bool exactArea, double& area, double& rows)
{
  const double s2 = double(Frame::SubPixel) * double(Frame::SubPixel);
  int64_t minY = std::numeric_limits<int64_t>::max(), maxY = std::numeric_limits<int64_t>::min();
  int64_t minX = minY, maxX = maxY;
  for (int k = 0; k < 4; ++k)
  {
    const ProjectedVertex& v = pv[c.Vertex[k]];
    minX = std::min(minX, v.FX());
    maxX = std::max(maxX, v.FX());
    minY = std::min(minY, v.FY());
    maxY = std::max(maxY, v.FY());
  }
  rows = double(maxY - minY) / Frame::SubPixel + 1.0;
  if (!exactArea)
  {
    area = 0.5 * double(maxX - minX) * double(maxY - minY) / s2;
    return;
  }
  double sum = 0.0;
  for (int f = 0; f < 4; ++f)
  {
    const int* fv = TetFaceVertices[f];
    const ProjectedVertex& a = pv[c.Vertex[fv[0]]];
    const ProjectedVertex& b = pv[c.Vertex[fv[1]]];
    const ProjectedVertex& d = pv[c.Vertex[fv[2]]];
    sum += std::fabs(double(b.FX() - a.FX()) * double(d.FY() - a.FY()) -
      double(b.FY() - a.FY()) * double(d.FX() - a.FX()));
  }
  // Each face's |cross| is twice its area; front and back faces both cover the footprint.
  area = 0.25 * sum / s2;
}

class SBRCBand
{
public:
  SBRCBand(const BandContext& ctx, BandRays& rays, SBRCThreadState& state,
    SBRCVariant variant, const HybridCost& cost, WalkCounters& cnt)
    : Ctx(ctx)
    , Rays(rays)
    , State(state)
    , Variant(variant)
    , Cost(cost)
    , Cnt(cnt)
    , Cells(ctx.M.Cells.data())
    , PV(ctx.F.Vertices.data())
  {
  }

  void Run()
  {
    this->State.StartBand(this->Ctx.M.NumTets, this->Rays.Y1 - this->Rays.Y0);
    // Scanline order: top row first.
    for (int j = this->Rays.Y1 - 1; j >= this->Rays.Y0; --j)
    {
      this->Row = j;
      this->RowPy = PixelCenterFixed(j);
      this->RowScreen = &this->Rays.Row(j);
      this->State.MainUsed = 0;
      for (int i = 0; i < this->Rays.Width; ++i)
      {
        this->RenderPixel(i, j);
      }
      this->EndRow(j);
    }
    this->Cnt.PeakMainBuffer = std::max<int64_t>(this->Cnt.PeakMainBuffer,
      static_cast<int64_t>(this->State.MainBuffer.capacity() * sizeof(SpanPixel)));
  }

private:
  void RenderPixel(int i, int j)
  {
    WalkCounters& cnt = this->Cnt;
    auto step = [&](const PixelRay& ray, int32_t cell, int fin, double z0, double s0,
                  int& exitFace, double& z1, double& s1, RayAccumulator& acc) {
      const CellRecord& c = this->Cells[cell];
      const int32_t slot = this->Schema(cell);
      const SpanPixel* sp = nullptr;
      if (slot == UseKoyamada)
      {
        ++cnt.KoyamadaCells;
      }
      else
      {
        ++cnt.SpanCells;
        sp = this->Lookup(slot, i);
      }
      if (!sp || sp->Face == fin)
      {
        // Koyamada's schema; or no span pixel, or the entry face looks back-facing: the mesh is
        // folded or the tet has no volume, so there is no consistent outward orientation, and
        // Koyamada's test (which never returns the entry face) decides, as the Koyamada walk
        // would.
        const uint64_t t0 = this->Ctx.Dissect ? TETSPAN_TICKS() : 0;
        double zExit, sExit;
        exitFace =
          KoyamadaExit<WideInt>(this->Ctx, ray, c, fin, z0, s0, zExit, sExit, cnt.EdgeTests);
        if (this->Ctx.Dissect)
        {
          cnt.TicksIntersection += TETSPAN_TICKS() - t0;
        }
        if (exitFace < 0)
        {
          return StepEnd::Continue;
        }
        const uint64_t t1 = this->Ctx.Dissect ? TETSPAN_TICKS() : 0;
        const StepEnd end =
          IntegrateToExit(this->Ctx, ray, cell, z0, s0, zExit, sExit, z1, s1, acc, cnt);
        if (this->Ctx.Dissect)
        {
          cnt.TicksSampling += TETSPAN_TICKS() - t1;
        }
        return end;
      }
      exitFace = sp->Face;
      const uint64_t t1 = this->Ctx.Dissect ? TETSPAN_TICKS() : 0;
      const StepEnd end =
        IntegrateToExit(this->Ctx, ray, cell, z0, s0, sp->Depth, sp->Scalar, z1, s1, acc, cnt);
      if (this->Ctx.Dissect)
      {
        cnt.TicksSampling += TETSPAN_TICKS() - t1;
      }
      return end;
    };
    WalkPixel(this->Ctx, *this->RowScreen, i, j, nullptr, cnt, step);
  }

  /// The cell's schema: UseKoyamada, or the index of its ActiveCell (activating it first).
  int32_t Schema(int32_t cell)
  {
    SBRCThreadState& st = this->State;
    int32_t slot = st.CellSlot[cell];
    if (slot != Inactive)
    {
      return slot;
    }
    st.Touched.push_back(cell);
    if (this->Variant != SBRCVariant::SBRC)
    {
      double area, rows;
      CellFootprint(this->PV, this->Cells[cell], this->Variant == SBRCVariant::HybridExactArea,
        area, rows);
      const HybridCost& k = this->Cost;
      if (2.0 * k.Delta * area <= k.Kappa + k.Lambda * area + k.Mu * rows)
      {
        st.CellSlot[cell] = UseKoyamada;
        return UseKoyamada;
      }
    }
    slot = this->Activate(cell);
    st.CellSlot[cell] = slot;
    return slot;
  }

  /// Activation: back faces of the cell and its y-bucket entry.
  int32_t Activate(int32_t cell)
  {
    const uint64_t t0 = this->Ctx.Dissect ? TETSPAN_TICKS() : 0;
    SBRCThreadState& st = this->State;
    const CellRecord& c = this->Cells[cell];
    ActiveCell a;
    a.Cell = cell;
    a.LastRow = std::numeric_limits<int32_t>::max();
    a.SpanOffset = 0;
    a.StartX = a.EndX = 0;
    a.NumBackFaces = 0;
    int64_t minY = std::numeric_limits<int64_t>::max();
    for (int k = 0; k < 4; ++k)
    {
      minY = std::min(minY, this->PV[c.Vertex[k]].FY());
    }
    for (int f = 0; f < 4; ++f)
    {
      const int* fv = TetFaceVertices[f];
      if (TriangleArea2(this->PV, c.Vertex[fv[0]], c.Vertex[fv[1]], c.Vertex[fv[2]]) < 0)
      {
        // clockwise: a back face
        a.BackFaces[a.NumBackFaces++] = static_cast<uint8_t>(f);
      }
    }
    // Freed after the row of the projection's bottom (or the band's last row).
    a.BottomRow = std::max(LowestRow(minY), this->Rays.Y0);
    int32_t slot;
    if (!st.FreeCells.empty())
    {
      slot = st.FreeCells.back();
      st.FreeCells.pop_back();
      st.Cells[slot] = a;
    }
    else
    {
      slot = static_cast<int32_t>(st.Cells.size());
      st.Cells.push_back(a);
    }
    st.YBucket[std::min(a.BottomRow, this->Rays.Y1 - 1) - this->Rays.Y0].push_back(slot);
    ++st.LiveCells;
    ++this->Cnt.CellsActivated;
    this->Cnt.PeakActiveCells = std::max(this->Cnt.PeakActiveCells, st.LiveCells);
    if (this->Ctx.Dissect)
    {
      this->Cnt.TicksActivation += TETSPAN_TICKS() - t0;
    }
    return slot;
  }

  /// The span pixel of column i, creating the row's span on first use.
  const SpanPixel* Lookup(int32_t slot, int i)
  {
    ActiveCell& a = this->State.Cells[slot];
    if (a.LastRow != this->Row)
    {
      this->CreateSpan(a);
    }
    const uint64_t t0 = this->Ctx.Dissect ? TETSPAN_TICKS() : 0;
    ++this->Cnt.SpanLookups;
    const SpanPixel* sp = nullptr;
    if (i >= a.StartX && i < a.EndX)
    {
      sp = &this->State.MainBuffer[a.SpanOffset + (i - a.StartX)];
      if (sp->Face < 0)
      {
        sp = nullptr;
      }
    }
    if (this->Ctx.Dissect)
    {
      this->Cnt.TicksSpanLookup += TETSPAN_TICKS() - t0;
    }
    return sp;
  }

  /// Span creation: every back face's columns on this row, with exit depth and scalar.
  void CreateSpan(ActiveCell& a)
  {
    const uint64_t t0 = this->Ctx.Dissect ? TETSPAN_TICKS() : 0;
    SBRCThreadState& st = this->State;
    const CellRecord& c = this->Cells[a.Cell];
    const int64_t py = this->RowPy;
    struct Interval
    {
      int32_t Lo, Hi;
      int Face;
    } iv[3];
    int n = 0;
    int32_t lo = std::numeric_limits<int32_t>::max(), hi = std::numeric_limits<int32_t>::min();
    for (int k = 0; k < a.NumBackFaces; ++k)
    {
      const int f = a.BackFaces[k];
      int32_t cols[2];
      int m = 0;
      for (int e = 0; e < 3 && m < 2; ++e)
      {
        const int le = FaceEdges.Edges[f][e];
        const int32_t va = c.Vertex[EdgeVertices[le][0]], vb = c.Vertex[EdgeVertices[le][1]];
        const int64_t ya = this->PV[va].FY(), yb = this->PV[vb].FY();
        // Active on this row: one end at or below the row centre, the other above it (the row is
        // perturbed upwards by the tie-break, so an end exactly on it counts as below).
        if (std::min(ya, yb) <= py && py < std::max(ya, yb))
        {
          cols[m++] = st.Edges.Column(this->PV, va, vb, this->Row, py, this->Cnt);
        }
      }
      if (m < 2)
      {
        continue;
      }
      Interval in{ std::max<int32_t>(0, std::min(cols[0], cols[1])),
        std::min<int32_t>(this->Rays.Width, std::max(cols[0], cols[1])), f };
      if (in.Lo < in.Hi)
      {
        iv[n++] = in;
        lo = std::min(lo, in.Lo);
        hi = std::max(hi, in.Hi);
      }
    }
    a.LastRow = this->Row;
    if (n == 0)
    {
      a.StartX = a.EndX = 0;
      return;
    }
    a.StartX = lo;
    a.EndX = hi;
    a.SpanOffset = static_cast<int32_t>(st.MainUsed);
    const size_t need = st.MainUsed + static_cast<size_t>(hi - lo);
    if (need > st.MainBuffer.size())
    {
      // Dynamic table: grow instead of failing when a row needs more span pixels.
      st.MainBuffer.resize(std::max(need, 2 * st.MainBuffer.size() + 1024));
    }
    SpanPixel* span = &st.MainBuffer[a.SpanOffset];
    for (int32_t x = lo; x < hi; ++x)
    {
      span[x - lo].Face = -1; // gaps only where intervals do not meet (never for a valid cell)
    }
    const double yd = this->Row + 0.5;
    const Frame& frame = this->Ctx.F;
    for (int k = 0; k < n; ++k)
    {
      const int* fv = TetFaceVertices[iv[k].Face];
      const int32_t u = c.Vertex[fv[0]], v = c.Vertex[fv[1]], w = c.Vertex[fv[2]];
      const int face = iv[k].Face;
      const int32_t x0 = iv[k].Lo, x1 = iv[k].Hi;
      const bool finite =
        std::isfinite(frame.ScalarAt(u) + frame.ScalarAt(v) + frame.ScalarAt(w));
      // Where the sampling needs it (ExitOnExactFace), where depth is not affine (perspective)
      // or a scalar is infinite, interpolate every pixel exactly as Koyamada's test does, for
      // bit-identical exits.
      const bool exactPerPixel = frame.Perspective || !finite ||
        ExitOnExactFace(this->Ctx.Integrator.GetMode());
      if (exactPerPixel)
      {
        for (int32_t x = x0; x < x1; ++x)
        {
          SpanPixel& p = span[x - lo];
          p.Face = InterpolateOnFace(frame, u, v, w, x + 0.5, yd, p.Depth, p.Scalar) ? face : -1;
        }
        continue;
      }
      // Parallel: depth and scalar are affine along the row, so one plane evaluation at each
      // end and a step per pixel (rounding differences to Koyamada's per-pixel values ~1e-15).
      double z0, s0, z1, s1;
      if (!InterpolateOnFace(frame, u, v, w, x0 + 0.5, yd, z0, s0) ||
        !InterpolateOnFace(frame, u, v, w, x0 + 1.5, yd, z1, s1))
      {
        continue; // gap: rays there take Koyamada's test (counted as a failure)
      }
      const double dz = z1 - z0, ds = s1 - s0;
      for (int32_t x = x0; x < x1; ++x)
      {
        SpanPixel& p = span[x - lo];
        const double t = x - x0;
        p.Face = face;
        p.Depth = z0 + t * dz;
        p.Scalar = s0 + t * ds;
      }
    }
    st.MainUsed = need;
    ++this->Cnt.SpansCreated;
    if (this->Ctx.Dissect)
    {
      this->Cnt.TicksSpanCreation += TETSPAN_TICKS() - t0;
    }
  }

  void EndRow(int j)
  {
    SBRCThreadState& st = this->State;
    st.Edges.EndRow(j);
    // Y-bucket: cells whose projection ends on this row are freed.
    auto& bucket = st.YBucket[j - this->Rays.Y0];
    for (const int32_t slot : bucket)
    {
      st.FreeCells.push_back(slot);
      // A later ray in this band re-activates the cell if it still needs it.
      st.CellSlot[st.Cells[slot].Cell] = Inactive;
      --st.LiveCells;
    }
    bucket.clear();
  }

  const BandContext& Ctx;
  BandRays& Rays;
  const BandScreen* RowScreen = nullptr; ///< the current row's ray segments
  SBRCThreadState& State;
  SBRCVariant Variant;
  const HybridCost& Cost;
  WalkCounters& Cnt;
  const CellRecord* Cells;
  const ProjectedVertex* PV;
  int Row = 0;
  int64_t RowPy = 0;
};
}

namespace
{
/// SBRC and H-SBRC's frame; the per-thread span structures stay between frames.
class SBRCAlgorithm final : public FrameAlgorithm
{
public:
  explicit SBRCAlgorithm(SBRCVariant variant)
    : Variant(variant)
  {
  }

  /// Spans and activations pay off over many rows of a cell: taller bands than the ray casters'
  /// (still several per thread for load balance).
  int BandHeight(const RenderOptions& options, int imageHeight, int threads) const override
  {
    return std::max(options.BandHeight, std::min(128, imageHeight / (8 * threads)));
  }

  void RenderFrame(FrameContext& fc) override
  {
    this->Threads.resize(fc.Pool.GetNumberOfThreads());
    ForEachBand(fc, [&](BandRays& rays, WalkCounters& counters, int thread) {
      SBRCBand band(fc.Band, rays, this->Threads[thread], this->Variant, fc.Options.Cost, counters);
      band.Run();
    });
  }

private:
  SBRCVariant Variant;
  std::vector<SBRCThreadState> Threads;
};
}

std::unique_ptr<FrameAlgorithm> CreateSBRCAlgorithm()
{
  return std::unique_ptr<FrameAlgorithm>(new SBRCAlgorithm(SBRCVariant::SBRC));
}

std::unique_ptr<FrameAlgorithm> CreateHSBRC_EAAlgorithm()
{
  return std::unique_ptr<FrameAlgorithm>(new SBRCAlgorithm(SBRCVariant::HybridExactArea));
}

std::unique_ptr<FrameAlgorithm> CreateHSBRC_BBAAlgorithm()
{
  return std::unique_ptr<FrameAlgorithm>(new SBRCAlgorithm(SBRCVariant::HybridBoundingBoxArea));
}

} // namespace tetspan
