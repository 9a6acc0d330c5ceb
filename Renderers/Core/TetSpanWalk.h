// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanWalk.h
 * @brief What every traversal shares: Koyamada's exit test (the exact edge-sign form) and the
 * integration of one ray segment inside one cell with its clamps. Koyamada walks with these;
 * H-SBRC uses the exit test for the cells it does not activate; Melting Cells falls back to them
 * for the pixels of cells in visibility cycles.
 */
#ifndef TetSpanWalk_h
#define TetSpanWalk_h

#include "TetSpanFrameAlgorithm.h"
#include "TetSpanRaster.h"
#include "TetSpanTopology.h"

#include <cmath>

namespace tetspan
{

/// What a step asks of its frame, read from the context: any frame.
struct AnyFrame
{
  static bool Perspective(const BandContext& ctx) { return ctx.F.Perspective; }
  static const double* CellScalars(const BandContext& ctx) { return ctx.CellScalars; }
  static uint8_t* Touched(const BandContext& ctx) { return ctx.Touched; }
  static SamplingMode Mode(const BandContext& ctx) { return ctx.Integrator.GetMode(); }
  static bool Dissect(const BandContext& ctx) { return ctx.Dissect; }
  static bool NearClip(const BandContext& ctx) { return ctx.MinDepth != nullptr; }
};

/**
 * The same answers fixed at compile time for the usual frame (parallel projection, point scalars,
 * no count of touched cells, no time dissection, no near clip) sampled with mode M: a walk
 * compiled for it saves about 15 instructions a step and gives the same results as with AnyFrame.
 */
template <SamplingMode M>
struct UsualFrame
{
  static constexpr bool Perspective(const BandContext&) { return false; }
  static constexpr const double* CellScalars(const BandContext&) { return nullptr; }
  static constexpr uint8_t* Touched(const BandContext&) { return nullptr; }
  static constexpr SamplingMode Mode(const BandContext&) { return M; }
  static constexpr bool Dissect(const BandContext&) { return false; }
  static constexpr bool NearClip(const BandContext&) { return false; }
  static bool Fits(const BandContext& ctx)
  {
    return !ctx.F.Perspective && !ctx.CellScalars && !ctx.Touched && !ctx.Dissect &&
      !ctx.MinDepth && ctx.Integrator.GetMode() == M;
  }
};

/// f(Frames()) for the frame policy that fits ctx: the usual frame of its sampling mode where one
/// fits (MidPoint, Exact), else AnyFrame. The one place where the walks pick it.
template <typename F>
auto ForFrames(const BandContext& ctx, F f)
{
  if (UsualFrame<SamplingMode::MidPoint>::Fits(ctx))
  {
    return f(UsualFrame<SamplingMode::MidPoint>());
  }
  if (UsualFrame<SamplingMode::Exact>::Fits(ctx))
  {
    return f(UsualFrame<SamplingMode::Exact>());
  }
  return f(AnyFrame());
}

/// The exit face FindExitFace found, as the triangle (Apex, U, V) of its exit test.
struct ExitTriangle
{
  int32_t Apex, U, V;
};

/**
 * Exit face of a ray that entered tet `cell` through face `fin` at the pixel centre (px, py): the
 * one other face that is back-facing and contains the pixel. Only the three edges from the apex
 * (the vertex opposite fin) to the entry face's vertices are tested, with the exact signs of
 * TetSpanRaster.h; the entry face's own edges are known to have the front sign. With
 * (a, b, c) = vertices fin+1, fin+2, fin+3 (mod 4), E_x = E(apex -> x) at the pixel and
 * t_x = s * sign(E_x), s = +1 for even fin (the cyclic order is the outward order) and -1 for odd
 * fin, the exit face is
 *   opposite c if t_a > 0 and t_b < 0,  opposite a if t_b > 0 and t_c < 0,
 *   opposite b if t_c > 0 and t_a < 0
 * (on average 2.67 signs). The exit face (apex, x, y), (x, y) = (a, b), (b, c) or (c, a), has the
 * twice-signed area A = E(apex -> x) at y, which is -s times its outward area, so it is
 * back-facing when s A > 0; `tri`, when given, receives (apex, x, y). Returns -1 when no face
 * qualifies (a projected edge of zero length, a face seen exactly edge-on). Int: see
 * EdgeFunction. edgeTests counts signs.
 */
template <typename Int = WideInt>
TETSPAN_STEP_INLINE int FindExitFace(const CellRecord& cell, int fin, const ProjectedVertex* pv,
  int64_t px, int64_t py, int64_t& edgeTests, ExitTriangle* tri = nullptr)
{
  const int la = (fin + 1) & 3, lb = (fin + 2) & 3, lc = (fin + 3) & 3;
  const int32_t apex = cell.Vertex[fin];
  const int32_t a = cell.Vertex[la], b = cell.Vertex[lb], c = cell.Vertex[lc];
  const int64_t apexX = pv[apex].FX(), apexY = pv[apex].FY();
  const Int dx = Int(px - apexX), dy = Int(py - apexY);
  // s = -1 multiplies the signs: E(x -> apex) = -E(apex -> x) and A(apex, y, x) = -A(apex, x, y)
  // exactly, ties included, and every edge keeps the apex as its origin (shared differences).
  // The parity of fin is random: a branch on it mispredicts.
  const int s = 1 - 2 * (fin & 1);
  struct Edge
  {
    Int U, V; // apex -> x
    Int T;    // s E(apex -> x) at the pixel, or s times the tie-break's sign where E = 0
  };
  auto edge = [&](int32_t x) {
    Edge r;
    r.U = Int(pv[x].FX() - apexX);
    r.V = Int(pv[x].FY() - apexY);
    r.T = s * (r.U * dy - r.V * dx); // EdgeFunction(apex, x), its operations
    if (r.T == 0)
    {
      r.T = s * TieSign(int64_t(r.U), int64_t(r.V)); // the differences at hand
    }
    return r;
  };
  // s A (TriangleArea2(apex, x, y)); a face seen exactly edge-on is never the exit.
  auto exits = [&](const Edge& ex, const Edge& ey, int32_t x, int32_t y) {
    const Int area = ex.U * ey.V - ex.V * ey.U;
    if (s * area <= 0)
    {
      return false;
    }
    if (tri)
    {
      *tri = ExitTriangle{ apex, x, y };
    }
    return true;
  };
  const Edge ea = edge(a);
  const Edge eb = edge(b);
  edgeTests += 2;
  if (ea.T > 0 && eb.T < 0 && exits(ea, eb, a, b))
  {
    return lc;
  }
  const Edge ec = edge(c);
  ++edgeTests;
  if (eb.T > 0 && ec.T < 0 && exits(eb, ec, b, c))
  {
    return la;
  }
  if (ec.T > 0 && ea.T < 0 && exits(ec, ea, c, a))
  {
    return lb;
  }
  return -1;
}

/// The sine (about) of the apex's angle below which InterpolateExit declines a face.
constexpr double SliverLimit = 1.0 / 1024;

/**
 * InterpolateOnFace on FindExitFace's exit triangle: the same weights (edge values of the unsnapped
 * pixel centre, so equal to them up to rounding), with the differences from the apex shared by
 * the three of them and the area; perspective is frame.Perspective. Returns false for a
 * degenerate or sliver triangle (then ExitOnFace's result is the one to use).
 */
TETSPAN_STEP_INLINE bool InterpolateExit(const Frame& frame, bool perspective,
  const ExitTriangle& tri, double xSub, double ySub, double& depth, double& scalar)
{
  // In sub-pixel units (the pixel centre xSub, ySub too): every difference, product and weight
  // is the one in pixels times a power of two, exactly, so the weights' ratios (depth, scalar)
  // and the sliver test are the same to the bit.
  const ProjectedVertex* pv = frame.Vertices.data();
  const ProjectedVertex &p = pv[tri.Apex], &u = pv[tri.U], &v = pv[tri.V];
  const double dx = xSub - p.XSub, dy = ySub - p.YSub;
  const double ux = u.XSub - p.XSub, uy = u.YSub - p.YSub;
  const double vx = v.XSub - p.XSub, vy = v.YSub - p.YSub;
  const double area = ux * vy - uy * vx;
  // A sliver (the apex's two edges nearly parallel on screen) is ill-conditioned: rounding moves
  // its exit by far more than elsewhere, so it is left to ExitOnFace, whose operations every
  // algorithm shares (the fuzzer found SBRC 9e-5 away on a face seen edge-on). Elsewhere the two
  // agree to about 1e-13 relative. Also rejects area 0.
  if (!(std::fabs(area) >= SliverLimit * (std::fabs(ux * vy) + std::fabs(uy * vx))))
  {
    return false;
  }
  // E(apex -> u) weighs v, E(v -> apex) weighs u, and the three sum to the area.
  const double wv = ux * dy - uy * dx, wu = dx * vy - dy * vx;
  return BlendOnFace(
    frame, perspective, tri.Apex, tri.U, tri.V, area - wu - wv, wu, wv, area, depth, scalar);
}

/**
 * Whether a ray segment's entry lies in front of where the previous segment left the mesh:
 * overlapping components (broken meshes) are skipped, but a re-entry at the exit depth (a crack
 * between non-matching faces) differs from it only by rounding and must be followed.
 */
inline bool EntryBehindExit(double entryDepth, double lastExit, double tolerance)
{
  return entryDepth < lastExit - tolerance;
}

/// What one integration step needs of its pixel's ray.
struct StepRay
{
  double LengthPerDepth; ///< world length per unit of depth along this ray
  double MaxDepth;       ///< opaque geometry or the clip box (infinity when none)
  double MinDepth;       ///< the clip box (minus infinity when none)

  StepRay(const BandContext& ctx, int i, int j, double lengthPerDepth)
    : LengthPerDepth(lengthPerDepth)
    , MaxDepth(ctx.MaxDepth
          ? static_cast<double>(ctx.MaxDepth[static_cast<size_t>(j) * ctx.C.Width + i])
          : HUGE_VAL)
    , MinDepth(ctx.MinDepth
          ? static_cast<double>(ctx.MinDepth[static_cast<size_t>(j) * ctx.C.Width + i])
          : -HUGE_VAL)
  {
  }
};

/// The centre of pixel (i, j), fixed-point for the exit tests and double for interpolation (in
/// pixels, and in sub-pixel units for InterpolateExit).
struct PixelCentre
{
  int64_t FX, FY;
  double X, Y;
  double XSub, YSub;

  PixelCentre(int i, int j)
    : FX(PixelCenterFixed(i))
    , FY(PixelCenterFixed(j))
    , X(i + 0.5)
    , Y(j + 0.5)
    , XSub(this->X * Frame::SubPixel)
    , YSub(this->Y * Frame::SubPixel)
  {
  }
};

/// Per-ray constants of one pixel.
struct PixelRay
  : StepRay
  , PixelCentre
{
  PixelRay(const BandContext& ctx, int i, int j)
    : StepRay(ctx, i, j, ctx.C.LengthPerDepth(i + 0.5, j + 0.5))
    , PixelCentre(i, j)
  {
  }
};

enum class StepEnd
{
  Continue,   ///< the ray goes on into the neighbour (or leaves the mesh)
  Terminated, ///< early ray termination
  Clipped     ///< reached opaque geometry
};

/**
 * The exit a step actually reaches from (z0, s0) towards (zExit, sExit), in z1, s1: never in front
 * of the entry (slivers), clipped at the pixel's MaxDepth. Returns true when clipped. The
 * geometry of IntegrateToExit, shared with the crossing recorder.
 */
TETSPAN_STEP_INLINE bool ClampExit(const StepRay& ray, double z0, double s0, double zExit,
  double sExit, double& z1, double& s1)
{
  z1 = zExit < z0 ? z0 : zExit;
  s1 = sExit;
  if (z1 > ray.MaxDepth)
  {
    const double w = z1 > z0 ? (ray.MaxDepth - z0) / (z1 - z0) : 0.0;
    s1 = s0 + (s1 - s0) * w;
    z1 = ray.MaxDepth;
    return true;
  }
  return false;
}

/**
 * The part of a cell's ray segment from (z0, s0) to (z1, s1) (ClampExit's) that is integrated,
 * as a RaySegment: from the ray's MinDepth when that lies behind z0 (the scalar is linear along
 * the segment; NaN scalars, transparent, when nothing is left), cell scalars replacing the
 * interpolated ones. Frames: as for IntegrateToExit.
 */
template <typename Frames = AnyFrame>
TETSPAN_STEP_INLINE RaySegment VisibleSegment(const BandContext& ctx, const StepRay& ray,
  int32_t cellId, double z0, double s0, double z1, double s1)
{
  double za = z0, sa = s0, sb = s1;
  if (Frames::NearClip(ctx) && z0 < ray.MinDepth)
  {
    // In front of the clip box: only the part behind MinDepth.
    if (!(z1 > ray.MinDepth))
    {
      return RaySegment{ NAN, NAN, 0.0, 0.0 };
    }
    sa = s0 + (s1 - s0) * ((ray.MinDepth - z0) / (z1 - z0));
    za = ray.MinDepth;
  }
  if (const double* cellScalars = Frames::CellScalars(ctx))
  {
    sa = sb = cellScalars[cellId];
  }
  return RaySegment{ sa, sb, za * ray.LengthPerDepth, z1 * ray.LengthPerDepth };
}

/**
 * Integrates the ray from (z0, s0) to the exit (zExit, sExit) of cell `cellId` (its
 * VisibleSegment), returning the exit actually reached in z1, s1 (ClampExit); NaN scalars are
 * transparent. Frames: AnyFrame, or a UsualFrame that fits ctx.
 */
template <typename Frames = AnyFrame>
TETSPAN_STEP_INLINE StepEnd IntegrateToExit(const BandContext& ctx, const StepRay& ray,
  int32_t cellId, double z0, double s0, double zExit, double sExit, double& z1, double& s1,
  RayAccumulator& acc, WalkCounters& cnt)
{
  const bool clipped = ClampExit(ray, z0, s0, zExit, sExit, z1, s1);
  const RaySegment g = VisibleSegment<Frames>(ctx, ray, cellId, z0, s0, z1, s1);
  if (!std::isnan(g.S0) && !std::isnan(g.S1))
  {
    cnt.Samples += ctx.Integrator.IntegrateAs(Frames::Mode(ctx), g.S0, g.S1, g.T0, g.T1, acc);
  }
  if (acc.Alpha() >= ctx.TerminationAlpha)
  {
    ++cnt.TerminatedRays;
    return StepEnd::Terminated;
  }
  if (clipped)
  {
    ++cnt.DepthClippedRays;
    return StepEnd::Clipped;
  }
  return StepEnd::Continue;
}

/// WalkPixel's default: every step integrates its own segment (IntegrateToExit).
struct NoDeferral
{
  static constexpr bool Enabled = false;
  bool Flush(const BandContext&, RayAccumulator&, WalkCounters&) { return false; }
};

/**
 * The segments of one ray that a walk has found and not yet integrated, up to Capacity: the walk
 * goes on through the next cells and integrates them a batch at a time (IntegrateSegments: the
 * same calls in the same order as IntegrateToExit's, so the same image to the bit). In Exact
 * mode under a colour map of many nodes, whether a segment crosses one is a coin toss; inside
 * the step, each mispredicted branch discarded the walk's loads and exit tests in flight, apart
 * only integration. A ray that terminates at a segment of a batch takes back the steps walked
 * past it (the counters as they were after that segment's step), so the statistics are those of
 * integrating at once. WalkPixel flushes where a segment of the ray ends; the step where the
 * batch is full or the ray is clipped (DeferToExit).
 */
class DeferredSegments
{
public:
  static constexpr bool Enabled = true;
  static constexpr int Capacity = 16;

  /// Whether a walk of ctx defers: Exact mode, no per-step timers or touched cells (the steps
  /// past a termination would be timed or marked).
  static bool Fits(const BandContext& ctx)
  {
    return ctx.Integrator.GetMode() == SamplingMode::Exact && !ctx.Dissect && !ctx.Touched;
  }

  /// Stores the segment of the step just done; true when the batch is full.
  bool Add(const RaySegment& segment, const WalkCounters& cnt)
  {
    this->Segments[this->Count] = segment;
    this->IntersectionsAfter[this->Count] = cnt.Intersections;
    this->EdgeTestsAfter[this->Count] = cnt.EdgeTests;
    return ++this->Count == Capacity;
  }

  /// Integrates the stored segments; true when the ray terminated at one of them.
  bool Flush(const BandContext& ctx, RayAccumulator& acc, WalkCounters& cnt)
  {
    if (this->Count == 0)
    {
      return false;
    }
    bool terminated;
    const int taken = ctx.Integrator.IntegrateSegments(
      this->Segments, this->Count, ctx.TerminationAlpha, acc, cnt.Samples, terminated);
    if (terminated)
    {
      cnt.Intersections = this->IntersectionsAfter[taken - 1];
      cnt.EdgeTests = this->EdgeTestsAfter[taken - 1];
      ++cnt.TerminatedRays;
    }
    this->Count = 0;
    return terminated;
  }

private:
  RaySegment Segments[Capacity];
  int64_t IntersectionsAfter[Capacity];
  int64_t EdgeTestsAfter[Capacity];
  int Count = 0;
};

/**
 * IntegrateToExit with the segment deferred: stored in `deferred`, integrated with its batch
 * when the batch is full or the ray is clipped here (then the step ends as IntegrateToExit's
 * would have, or Continue while the batch waits).
 */
template <typename Frames = AnyFrame>
TETSPAN_STEP_INLINE StepEnd DeferToExit(const BandContext& ctx, const StepRay& ray,
  int32_t cellId, double z0, double s0, double zExit, double sExit, double& z1, double& s1,
  RayAccumulator& acc, WalkCounters& cnt, DeferredSegments& deferred)
{
  const bool clipped = ClampExit(ray, z0, s0, zExit, sExit, z1, s1);
  const bool full = deferred.Add(VisibleSegment<Frames>(ctx, ray, cellId, z0, s0, z1, s1), cnt);
  if (!full && !clipped)
  {
    return StepEnd::Continue;
  }
  if (deferred.Flush(ctx, acc, cnt))
  {
    return StepEnd::Terminated;
  }
  if (clipped)
  {
    ++cnt.DepthClippedRays;
    return StepEnd::Clipped;
  }
  return StepEnd::Continue;
}

/// Where the ray of pixel centre (x, y) meets face `exitFace` of cell c (z0, s0 when the projected
/// face is degenerate). The face's vertices in TetFaceVertices order, as every algorithm
/// interpolates them: the same arguments give bit-identical exits (FaceInterpolator's plane
/// differs from them by rounding only).
TETSPAN_STEP_INLINE void ExitOnFace(const BandContext& ctx, double x, double y,
  const CellRecord& c, int exitFace, double z0, double s0, double& zExit, double& sExit)
{
  const int* fv = TetFaceVertices[exitFace];
  if (!InterpolateOnFace(ctx.F, c.Vertex[fv[0]], c.Vertex[fv[1]], c.Vertex[fv[2]], x, y, zExit,
        sExit))
  {
    zExit = z0;
    sExit = s0;
  }
}

/**
 * Koyamada's step geometry, shared by its walk, the crossing recorder, H-SBRC's Koyamada cells and
 * Melting Cells' walks: the exit face (FindExitFace) and the exit (zExit, sExit) on it, from the
 * exit test's triangle (InterpolateExit). Equidistant samples sit at fixed ray distances, so a
 * rounding at a cell boundary can move a whole sample: there the exit is ExitOnFace's, which
 * Melting Cells' scan conversion reproduces to the bit. Returns the exit face, -1 on a walk
 * failure (zExit, sExit = z0, s0). Frames: as for IntegrateToExit.
 */
template <typename Int, typename Frames = AnyFrame>
TETSPAN_STEP_INLINE int KoyamadaExit(const BandContext& ctx, const PixelCentre& ray,
  const CellRecord& c, int fin, double z0, double s0, double& zExit, double& sExit,
  int64_t& edgeTests)
{
  ExitTriangle tri;
  const int exitFace =
    FindExitFace<Int>(c, fin, ctx.F.Vertices.data(), ray.FX, ray.FY, edgeTests, &tri);
  if (exitFace < 0)
  {
    zExit = z0;
    sExit = s0;
    return -1;
  }
  if (ExitOnExactFace(Frames::Mode(ctx)) ||
    !InterpolateExit(ctx.F, Frames::Perspective(ctx), tri, ray.XSub, ray.YSub, zExit, sExit))
  {
    ExitOnFace(ctx, ray.X, ray.Y, c, exitFace, z0, s0, zExit, sExit);
  }
  return exitFace;
}

/// Where a ray segment starts: a cell, the face it enters through (-1: it starts inside, at the
/// eye), and the depth and scalar there.
struct SegmentStart
{
  int32_t Cell;
  int Face;
  double Depth;
  double Scalar;
};

/// WalkPixel's default: nothing to do at a segment's start.
struct NoSegmentHook
{
  void operator()(const PixelRay&, double, double) const {}
};

/**
 * The per-pixel walk every ray caster shares: the pixel's segments from the Screen in depth order
 * (overlaps skipped, opaque geometry respected, an optional first segment from the eye), each
 * followed cell to cell through face neighbours, bounded by the number of cells. What differs
 * between the algorithms is how one cell's exit is found: `step(cell, fin, z0, s0, exitFace, z1,
 * s1, acc)` finds it (exitFace < 0: walk failure), integrates to it (or defers: DeferToExit into
 * `deferred`, whose batch the walk integrates before it leaves a followed segment) and returns
 * how the step ended. `onSegment(ray, z0, s0)` sees where each followed segment starts (the
 * crossing recorder). Frames: as for IntegrateToExit.
 */
template <typename Frames = AnyFrame, typename Step, typename OnSegment = NoSegmentHook,
  typename Deferred = NoDeferral>
inline void WalkPixel(const BandContext& ctx, const BandScreen& screen, int i, int j,
  const SegmentStart* eyeStart, WalkCounters& cnt, Step&& step, OnSegment onSegment = {},
  Deferred* deferred = nullptr)
{
  const int local = (j - screen.Y0) * screen.Width + i;
  const int32_t first = screen.Start[local], last = screen.Start[local + 1];
  if (!eyeStart && first == last)
  {
    return;
  }
  ++cnt.Pixels;
  const PixelRay ray(ctx, i, j);
  const CellRecord* cells = ctx.M.Cells.data();
  RayAccumulator acc;
  // Integrates what the steps deferred: true when the ray terminated there (and the steps
  // since were taken back).
  auto flush = [&]() TETSPAN_LAMBDA_INLINE {
    if constexpr (Deferred::Enabled)
    {
      return deferred->Flush(ctx, acc, cnt);
    }
    return false;
  };
  double lastExit = eyeStart ? 0.0 : -HUGE_VAL; // nothing behind the eye is seen
  bool rayDone = false;
  for (int32_t k = eyeStart ? first - 1 : first; k < last && !rayDone; ++k)
  {
    SegmentStart s;
    if (k < first)
    {
      s = *eyeStart;
    }
    else
    {
      const Fragment& frag = screen.Sorted[k];
      if (EntryBehindExit(frag.Depth, lastExit, ctx.OverlapTolerance))
      {
        ++cnt.SkippedOverlaps;
        continue;
      }
      if (frag.Depth >= ray.MaxDepth)
      {
        ++cnt.DepthClippedRays;
        break;
      }
      s = SegmentStart{ frag.Face >> 2, frag.Face & 3, frag.Depth, frag.Scalar };
    }
    ++cnt.RaySegments;
    onSegment(ray, s.Depth, s.Scalar);
    int32_t cell = s.Cell;
    int fin = s.Face;
    double z0 = s.Depth, s0 = s.Scalar;
    // A straight ray meets a tet once: more steps than cells means a broken mesh.
    int64_t stepsLeft = ctx.M.NumTets + 1;
    for (;;)
    {
      if (--stepsLeft < 0)
      {
        rayDone = flush();
        cnt.WalkFailures += rayDone ? 0 : 1;
        break;
      }
      ++cnt.Intersections;
      {
        // The walk is one chain of loads (a cell's record names the next cell): the records of
        // the neighbours the ray may go on to are fetched while this step finds its exit. All
        // four, without a branch (testing for the entry face and the boundary doubled the
        // mispredicted branches); a boundary's -1 gives the address before the array, which a
        // prefetch may name (integer arithmetic: no pointer leaves the array).
        const int32_t* nb = cells[cell].Next;
        const uintptr_t base = reinterpret_cast<uintptr_t>(cells);
        for (int f = 0; f < 4; ++f)
        {
          __builtin_prefetch(reinterpret_cast<const void*>(
            base + static_cast<uintptr_t>(intptr_t(nb[f] >> 2) * intptr_t(sizeof(CellRecord)))));
        }
      }
      if (uint8_t* touched = Frames::Touched(ctx))
      {
        touched[cell] = 1;
      }
      int exitFace;
      double z1, s1;
      const StepEnd end = step(ray, cell, fin, z0, s0, exitFace, z1, s1, acc);
      if (exitFace < 0)
      {
        rayDone = flush();
        cnt.WalkFailures += rayDone ? 0 : 1;
        lastExit = z0;
        break;
      }
      if (end != StepEnd::Continue)
      {
        rayDone = true;
        break;
      }
      const int32_t next = cells[cell].Next[exitFace];
      if (next < 0)
      {
        rayDone = flush();
        lastExit = z1;
        break;
      }
      fin = next & 3;
      cell = next >> 2;
      z0 = z1;
      s0 = s1;
    }
  }
  StorePixel(ctx.Out, i, j, acc);
}

/// Columns of a band that a ray caster walks before the next ones: square blocks in the default
/// bands of 8 rows.
constexpr int WalkBlockColumns = 8;

/**
 * Calls `visit(screen, i, j)` for every pixel of the band, each with the Screen of its row: in
 * blocks of WalkBlockColumns columns, every row of a block before the next block, so that the
 * rays below a ray follow it within a block's width while the cells they share are still in the
 * core's cache (whole rows: a row's cells left it before the next row's rays came). Per scanline
 * the rows must come top-down: then whole rows.
 */
template <typename Visit>
inline void ForEachBandPixel(BandRays& rays, Visit&& visit)
{
  const int block = rays.AnyRowOrder() ? WalkBlockColumns : rays.Width;
  for (int i0 = 0; i0 < rays.Width; i0 += block)
  {
    const int i1 = std::min(rays.Width, i0 + block);
    for (int j = rays.Y1 - 1; j >= rays.Y0; --j)
    {
      const BandScreen& screen = rays.Row(j);
      for (int i = i0; i < i1; ++i)
      {
        visit(screen, i, j);
      }
    }
  }
}

} // namespace tetspan

#endif
