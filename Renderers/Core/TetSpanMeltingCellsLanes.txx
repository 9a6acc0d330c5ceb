// SPDX-License-Identifier: BSD-3-Clause
// Melting Cells' span kernels over L::N lanes, written once for every vector width: a back face's
// pixels stepped L::N at a time (MeltFaceLanes), the exponential, the transfer-function pieces and
// the Exact thin pieces on lanes, each operation the scalar step's, in the same order, so that the
// image is the same to the bit whatever the width.
//
// Included, inside an anonymous namespace, by each ISA's kernel file after its lane layer L:
//   N                           lanes; V their doubles, Index a piece index per lane
//   Splat(v), Zero(), Load(p), Store(p, v)          (aligned to the vector)
//   Where<Predicate>(a, b)      the lanes where a Predicate b, as bits
//   Select(lanes, a, b)         a in the lanes set, b elsewhere;  SelectWhere<P>(x, y, a, b): a
//                               where x P y
//   Abs, Min, Max               as andnot with -0.0, minpd and maxpd (the second operand on NaN)
//   ExpScale(y, dk, scale)      k = trunc(y) as int32, dk = k, scale = 2^-k
//   PieceIndex(table, v), Pick(column, index)       LaneTable's piece of each lane, its values
//   PixelCentres(int32_t*)      N pixel indices + 0.5
//   LoadNodes(node[N], a, b, c, d)                  four consecutive doubles from each lane's
//                                                   pointer, as four vectors
//   LoadActive(lane, inSpan, cell, skipped, rows)   the lanes' codes: those in `cell` (and the
//                                                   opaque ones counted); rows loaded if any
//   WithCode(rest, next)        the Code halves of rest replaced by next
//   StoreRows(lane, rows)       every lane's state back, the last lane first: the lanes past a
//                               face's pixels alias its last pixel and hold its state as
//                               loaded, so its own lane's store comes after theirs (a store
//                               per lane, not a branch on how many are real)
// Every helper here is a template on L, so that each width's file has its own code.

template <class L>
struct LanePieces
{
  using V = typename L::V;
  int Inside;
  V S, NextS, R, G, B, Tau, DR, DG, DB, DTau;
};

/// OneMinusExpNeg of the lanes set in `lanes`, bit for bit: the same series and range reduction
/// (TetSpanExp.h), operation by operation (no FMA in these targets); the scalar function on the
/// lanes it answers otherwise (opaque, negative, NaN).
template <class L>
TETSPAN_STEP_INLINE typename L::V OneMinusExpNegLanes(typename L::V x, int lanes)
{
  using V = typename L::V;
  const V ax = L::Abs(x);
  const int shortLanes = L::template Where<_CMP_LE_OQ>(ax, L::Splat(ExpShortSeriesLimit));
  const int seriesLanes = L::template Where<_CMP_LE_OQ>(ax, L::Splat(ExpSeriesLimit));
  const double* a = OneMinusExpNegTerms;
  auto c = [](double v) TETSPAN_LAMBDA_INLINE { return L::Splat(v); };
  const V x2 = x * x, x4 = x2 * x2;
  const V p0 = (c(a[0]) + c(a[1]) * x) + (c(a[2]) + c(a[3]) * x) * x2;
  const V p1 = (c(a[4]) + c(a[5]) * x) + (c(a[6]) + c(a[7]) * x) * x2;
  // Both series, without a branch: whether some lane needs the longer one is a coin toss (a
  // quarter of the Blunt Fin's eight-lane steps).
  const V x8 = x4 * x4;
  const V p2 = (c(a[8]) + c(a[9]) * x) + (c(a[10]) + c(a[11]) * x) * x2;
  const V terms8 = p0 + p1 * x4; // the short series' sum, the long one's first eight terms
  V r = L::Select(shortLanes, x * terms8, x * (terms8 + p2 * x8));
  const int beyondLanes = lanes & ~seriesLanes;
  if (!beyondLanes)
  {
    return r;
  }
  // OneMinusExpNegReduced, where it applies.
  const int reducedLanes = beyondLanes & L::template Where<_CMP_GT_OQ>(x, L::Zero()) &
    L::template Where<_CMP_LT_OQ>(x, c(ExpOpaqueLimit));
  if (reducedLanes)
  {
    V dk, scale;
    L::ExpScale(x * c(ExpInvLn2) + c(0.5), dk, scale);
    const V t = (x - dk * c(ExpLn2Hi)) - dk * c(ExpLn2Lo);
    const double* e = ExpNegTerms;
    const V t2 = t * t, t4 = t2 * t2, t8 = t4 * t4;
    const V q0 = (c(e[1]) + c(e[2]) * t) + (c(e[3]) + c(e[4]) * t) * t2;
    const V q1 = (c(e[5]) + c(e[6]) * t) + (c(e[7]) + c(e[8]) * t) * t2;
    const V q2 = (c(e[9]) + c(e[10]) * t) + (c(e[11]) + c(e[12]) * t) * t2;
    const V minusOne = t * ((q0 + q1 * t4) + (q2 + c(e[13]) * t4) * t8);
    r = L::Select(reducedLanes, (c(1.0) - scale) - scale * minusOne, r);
  }
  if (const int otherLanes = beyondLanes & ~reducedLanes)
  {
    // Opaque (1), and negative or NaN optical depths (the scalar function's own answer).
    alignas(64) double xs[L::N], rs[L::N];
    L::Store(xs, x);
    L::Store(rs, r);
    for (int l = 0; l < L::N; ++l)
    {
      if (otherLanes & (1 << l))
      {
        rs[l] = OneMinusExpNeg(xs[l]);
      }
    }
    r = L::Load(rs);
  }
  return r;
}

/// The LaneTable's pieces at each lane's index into p (all but Inside).
template <class L>
TETSPAN_STEP_INLINE void PickPieces(
  const LaneTable& table, typename L::Index index, LanePieces<L>& p)
{
  p.S = L::Pick(table.S, index);
  p.NextS = L::Pick(table.NextS, index);
  p.R = L::Pick(table.R, index);
  p.G = L::Pick(table.G, index);
  p.B = L::Pick(table.B, index);
  p.Tau = L::Pick(table.Tau, index);
  p.DR = L::Pick(table.DR, index);
  p.DG = L::Pick(table.DG, index);
  p.DB = L::Pick(table.DB, index);
  p.DTau = L::Pick(table.DTau, index);
}

/// Interval piece[l] of tf into lane l of p (-1: none, zeros there), its end node's scalar as
/// NextS, and Inside the lanes that have one.
template <class L>
TETSPAN_STEP_INLINE void GatherPieces(
  const TransferFunction& tf, const int piece[L::N], LanePieces<L>& p)
{
  alignas(64) double starts[L::N], nexts[L::N];
  static const double zeros[4] = { 0.0, 0.0, 0.0, 0.0 };
  const double* node[L::N]; // each lane's piece: R, G, B, Tau of its start, and its slopes
  const double* slope[L::N];
  p.Inside = 0;
  for (int l = 0; l < L::N; ++l)
  {
    const int i = piece[l];
    p.Inside |= i >= 0 ? (1 << l) : 0;
    node[l] = i >= 0 ? &tf.PieceStart(i).R : zeros;
    slope[l] = i >= 0 ? &tf.PieceSlope(i).R : zeros;
    starts[l] = i >= 0 ? tf.PieceStart(i).S : 0.0;
    nexts[l] = i >= 0 ? tf.PieceStart(i + 1).S : 0.0;
  }
  L::LoadNodes(node, p.R, p.G, p.B, p.Tau);
  L::LoadNodes(slope, p.DR, p.DG, p.DB, p.DTau);
  p.S = L::Load(starts);
  p.NextS = L::Load(nexts);
}

/// The transfer-function piece of each lane of `lanes` at scalar v, as FindLowInterval finds it
/// (S_i <= v < S_i+1 inside the node range): its start node and slopes, and its end node's
/// scalar, from the LaneTable (a count of comparisons with its nodes and a permutation) or, for
/// longer functions, FindLowInterval per lane (then each lane's piece, -1 outside, in `pieces`
/// unless null: an array apart, so that the result stays in registers). Inside: the lanes that
/// have one; the other lanes are garbage.
template <class L>
TETSPAN_STEP_INLINE LanePieces<L> FindPieces(const TransferFunction& tf, const LaneTable& table,
  typename L::V v, int lanes, int* pieces = nullptr)
{
  LanePieces<L> p;
  if (table.Valid)
  {
    p.Inside = lanes & L::template Where<_CMP_GE_OQ>(v, L::Splat(table.FirstS)) &
      L::template Where<_CMP_LT_OQ>(v, L::Splat(table.LastS));
    PickPieces<L>(table, L::PieceIndex(table, v), p);
    return p;
  }
  alignas(64) double vs[L::N];
  L::Store(vs, v);
  int found[L::N];
  int* piece = pieces ? pieces : found;
  for (int l = 0; l < L::N; ++l)
  {
    piece[l] = (lanes & (1 << l)) ? tf.FindLowInterval(vs[l]) : -1;
  }
  GatherPieces<L>(tf, piece, p);
  return p;
}

/**
 * The pieces after FindPieces' (at lo, its pieces in `pieces` without a LaneTable) in the lanes
 * of `which`: piece i + 1, and as its NextS the scalar of node i + 2. Inside: the lanes where node
 * i + 2 exists (IsOneNode's first test); the other lanes are garbage.
 */
template <class L>
TETSPAN_STEP_INLINE LanePieces<L> NextPieces(const TransferFunction& tf, const LaneTable& table,
  const int* pieces, typename L::V lo, int which)
{
  LanePieces<L> q;
  if (table.Valid)
  {
    // Node i + 2 exists where an interior node lies above lo (then i + 1 is a table piece too).
    q.Inside = table.Interior > 0
      ? which & L::template Where<_CMP_LT_OQ>(lo, L::Splat(table.InteriorS[table.Interior - 1]))
      : 0;
    PickPieces<L>(table, L::NextIndex(L::PieceIndex(table, lo)), q); // p's index, plus one
    return q;
  }
  // Piece i + 1 where node i + 2 exists.
  const int numNodes = static_cast<int>(tf.GetNodes().size());
  int next[L::N];
  for (int l = 0; l < L::N; ++l)
  {
    const bool inside = (which & (1 << l)) && pieces[l] >= 0 && pieces[l] + 2 < numNodes;
    next[l] = inside ? pieces[l] + 1 : -1;
  }
  GatherPieces<L>(tf, next, q);
  return q;
}

/**
 * TransferFunction::Evaluate at the lanes of `lanes` of mid, bit for bit: its in-piece arithmetic
 * (EvaluateInPiece) on the lanes, each lane's piece the one Evaluate finds (FindPieces); lanes
 * outside the nodes (or NaN) call Evaluate. The other lanes are garbage.
 */
template <class L>
TETSPAN_STEP_INLINE void EvaluateMidPoints(const TransferFunction& tf, const LaneTable& table,
  typename L::V mid, int lanes, typename L::V& r, typename L::V& g, typename L::V& b,
  typename L::V& tau)
{
  const LanePieces<L> p = FindPieces<L>(tf, table, mid, lanes);
  const int outside = lanes & ~p.Inside;
  // EvaluateInPiece: ds = s - S_i, then start + ds * slope per channel.
  const typename L::V ds = mid - p.S;
  r = p.R + ds * p.DR;
  g = p.G + ds * p.DG;
  b = p.B + ds * p.DB;
  tau = p.Tau + ds * p.DTau;
  if (outside)
  {
    alignas(64) double ms[L::N], v[4][L::N];
    L::Store(ms, mid);
    L::Store(v[0], r);
    L::Store(v[1], g);
    L::Store(v[2], b);
    L::Store(v[3], tau);
    for (int l = 0; l < L::N; ++l)
    {
      if (outside & (1 << l))
      {
        double rgbTau[4];
        tf.Evaluate(ms[l], rgbTau);
        for (int q = 0; q < 4; ++q)
        {
          v[q][l] = rgbTau[q];
        }
      }
    }
    r = L::Load(v[0]);
    g = L::Load(v[1]);
    b = L::Load(v[2]);
    tau = L::Load(v[3]);
  }
}

/// SegmentIntegrator::Depth on the lanes: piece n's part from ds0 to ds0 + ds over `length`
/// (std::max(x, 0.0) and std::max(a, a + 2 b) as maxpd(0, x) and maxpd(a + 2 b, a): the same
/// operand on ties and NaN).
template <class L>
struct LaneDepth
{
  typename L::V Tau0, Tau1, A, B, Slope;
};
template <class L>
TETSPAN_STEP_INLINE LaneDepth<L> DepthLanes(const LanePieces<L>& n, typename L::V ds0,
  typename L::V ds, typename L::V length)
{
  LaneDepth<L> d;
  const typename L::V tau = n.Tau + ds0 * n.DTau;
  d.Tau0 = L::Max(L::Zero(), tau);
  d.Tau1 = L::Max(L::Zero(), tau + ds * n.DTau);
  d.A = d.Tau0 * length;
  d.B = L::Splat(0.5) * (d.Tau1 - d.Tau0) * length;
  d.Slope = L::Max(d.A + L::Splat(2.0) * d.B, d.A);
  return d;
}

/**
 * SegmentIntegrator::IntegrateAs(Exact, s, s1, z lengthPerDepth, z1 lengthPerDepth) for the
 * lanes of `lanes` (their length > 0, scalars not NaN), bit for bit: where the segment stays in
 * one interval (FindLowInterval, IsOnePiece), the lane takes CompositePiece's thin piece or
 * IntegrateThinSplit's thin sub-pieces on the lanes; where it crosses one node with two thin
 * pieces, IntegrateOneNode's two; the others IntegrateExact, each on its own accumulator.
 * Returns the pieces integrated.
 */
template <class L>
TETSPAN_STEP_INLINE int64_t IntegrateExactLanes(const TransferFunction& tf,
  const LaneTable& table, const SegmentIntegrator& integrator, int lanes, typename L::V z,
  typename L::V s, typename L::V lengthPerDepth, typename L::V z1, typename L::V s1,
  typename L::V length, typename L::V& r, typename L::V& g, typename L::V& b, typename L::V& t)
{
  using V = typename L::V;
  // std::min(s, s1) and std::max(s, s1), as the integrator takes them.
  const V lo = L::Min(s1, s), hi = L::Max(s1, s);
  int pieces[L::N]; // without a LaneTable: each lane's piece, for NextPieces
  const LanePieces<L> p = FindPieces<L>(tf, table, lo, lanes, pieces);
  const int onePiece = p.Inside & L::template Where<_CMP_GE_OQ>(p.NextS, hi);
  // CompositePiece: Depth, then the thin test.
  const V ds0 = s - p.S, ds = s1 - s;
  const LaneDepth<L> d = DepthLanes<L>(p, ds0, ds, length);
  const int thin = onePiece & L::template Where<_CMP_LE_OQ>(d.Slope, L::Splat(ThinPieceSlope));
  // CompositePieceTerms, in the lanes of `which`, of piece n's part from `from` to `from + by`.
  auto composite = [&](int which, const LanePieces<L>& n, V from, V by, V j, V transmittance)
    TETSPAN_LAMBDA_INLINE {
      const V opacity = L::Splat(1.0) - transmittance;
      const V w0 = t * opacity;
      const V w1 = t * (opacity * from + (j - transmittance) * by);
      r = L::Select(which, r + (w0 * n.R + w1 * n.DR), r);
      g = L::Select(which, g + (w0 * n.G + w1 * n.DG), g);
      b = L::Select(which, b + (w0 * n.B + w1 * n.DB), b);
      t = L::Select(which, t * transmittance, t);
    };
  if (thin)
  {
    V j, transmittance;
    ThinPiece(d.A, d.B, j, transmittance);
    composite(thin, p, ds0, ds, j, transmittance);
  }
  // CompositeThickerPiece's IntegrateThinSplit: a piece up to MaxThinSplits times too thick,
  // as equal thin sub-pieces in ray order, each lane with its own count of them.
  const int split = onePiece & ~thin &
    L::template Where<_CMP_LE_OQ>(d.Slope, L::Splat(ThinPieceSlope * MaxThinSplits));
  if (split)
  {
    // std::max(1, int(std::ceil(std::max(tau0, tau1) * length / ThinPieceSlope))), in doubles
    // (a small whole number: exact either way).
    const V count = L::Max(L::Splat(1.0),
      L::Ceil((L::Max(d.Tau1, d.Tau0) * length) / L::Splat(ThinPieceSlope)));
    const V l = length / count;
    V tauA = d.Tau0, dsA = ds0;
    for (int k = 1;; ++k)
    {
      const V kv = L::Splat(static_cast<double>(k));
      const int live = split & L::template Where<_CMP_LE_OQ>(kv, count);
      if (!live)
      {
        break;
      }
      const int last = split & L::template Where<_CMP_EQ_OQ>(kv, count);
      const V u = kv / count;
      const V tauB = L::Select(last, d.Tau1, d.Tau0 + (d.Tau1 - d.Tau0) * u);
      const V dsB = L::Select(last, ds0 + ds, ds0 + ds * u);
      V j, transmittance;
      ThinPiece(tauA * l, L::Splat(0.5) * (tauB - tauA) * l, j, transmittance);
      composite(live, p, dsA, dsB - dsA, j, transmittance);
      tauA = tauB;
      dsA = dsB;
    }
  }
  // IntegrateOneNode where its two pieces are thin: a segment that crosses one node (i + 1)
  // and stays below the next (IsOneNode), the node strictly inside it.
  int twoThin = 0;
  if (const int crossing = lanes & p.Inside & ~onePiece)
  {
    const LanePieces<L> q = NextPieces<L>(tf, table, pieces, lo, crossing);
    const int oneNode = q.Inside & L::template Where<_CMP_GT_OQ>(q.NextS, hi);
    if (oneNode)
    {
      // First the piece the ray enters in (interval i rising, i + 1 falling), then the other.
      const int up = L::template Where<_CMP_GT_OQ>(ds, L::Zero());
      auto pick = [&](bool first) TETSPAN_LAMBDA_INLINE {
        const LanePieces<L>&x = first ? p : q, &y = first ? q : p;
        LanePieces<L> n;
        n.S = L::Select(up, x.S, y.S);
        n.R = L::Select(up, x.R, y.R);
        n.G = L::Select(up, x.G, y.G);
        n.B = L::Select(up, x.B, y.B);
        n.Tau = L::Select(up, x.Tau, y.Tau);
        n.DR = L::Select(up, x.DR, y.DR);
        n.DG = L::Select(up, x.DG, y.DG);
        n.DB = L::Select(up, x.DB, y.DB);
        n.DTau = L::Select(up, x.DTau, y.DTau);
        return n;
      };
      const LanePieces<L> na = pick(true), nb = pick(false);
      const V sm = p.NextS;
      const V tm = length * ((sm - s) / ds);
      const V ds0a = s - na.S, dsa = sm - s, ds0b = sm - nb.S, dsb = s1 - sm;
      const V la = tm, lb = length - tm;
      const LaneDepth<L> da = DepthLanes<L>(na, ds0a, dsa, la);
      const LaneDepth<L> db = DepthLanes<L>(nb, ds0b, dsb, lb);
      twoThin = oneNode & L::template Where<_CMP_GT_OQ>(la, L::Zero()) &
        L::template Where<_CMP_GT_OQ>(lb, L::Zero()) &
        L::template Where<_CMP_LE_OQ>(da.Slope, L::Splat(ThinPieceSlope)) &
        L::template Where<_CMP_LE_OQ>(db.Slope, L::Splat(ThinPieceSlope));
      if (twoThin)
      {
        V j, transmittance;
        ThinPiece(da.A, da.B, j, transmittance);
        composite(twoThin, na, ds0a, dsa, j, transmittance);
        ThinPiece(db.A, db.B, j, transmittance);
        composite(twoThin, nb, ds0b, dsb, j, transmittance);
      }
    }
  }
  int64_t integrated = __builtin_popcount(thin | split) + 2 * __builtin_popcount(twoThin);
  if (const int other = lanes & ~(thin | split | twoThin))
  {
    alignas(64) double zs[L::N], ss[L::N], ls[L::N], z1s[L::N], s1s[L::N], v[4][L::N];
    L::Store(zs, z);
    L::Store(ss, s);
    L::Store(ls, lengthPerDepth);
    L::Store(z1s, z1);
    L::Store(s1s, s1);
    L::Store(v[0], r);
    L::Store(v[1], g);
    L::Store(v[2], b);
    L::Store(v[3], t);
    for (int l = 0; l < L::N; ++l)
    {
      if (other & (1 << l))
      {
        RayAccumulator acc;
        acc.R = v[0][l];
        acc.G = v[1][l];
        acc.B = v[2][l];
        acc.T = v[3][l];
        integrated += integrator.IntegrateExact(ss[l], s1s[l], zs[l] * ls[l], z1s[l] * ls[l], acc);
        v[0][l] = acc.R;
        v[1][l] = acc.G;
        v[2][l] = acc.B;
        v[3][l] = acc.T;
      }
    }
    r = L::Load(v[0]);
    g = L::Load(v[1]);
    b = L::Load(v[2]);
    t = L::Load(v[3]);
  }
  return integrated;
}

/**
 * The kernels' common part: the face's pixels L::N at a time, their exits on its plane, the
 * termination test and the stores. `integrate(lanes, z, s, lengthPerDepth, z1, s1, length, r,
 * g, b, t)` composites the segments of the lanes set in `lanes` into the accumulators (r, g, b,
 * t: the lanes' channels) and returns the pieces.
 */
template <class L, typename Integrate>
TETSPAN_STEP_INLINE int MeltFaceLanes(PixelState* tilePixels, const FacePixels& face,
  int32_t cell, int32_t next, const FaceInterpolator::AffineTerms& plane,
  double terminationAlpha, StoppedPixel* ends, FaceCounts& counts, Integrate integrate)
{
  using V = typename L::V;
  constexpr int N = L::N;
  const V planeX = L::Splat(plane.AX), planeY = L::Splat(plane.AY);
  const V z0 = L::Splat(plane.Z0), zx = L::Splat(plane.ZX);
  const V zy = L::Splat(plane.ZY), s0 = L::Splat(plane.S0);
  const V sx = L::Splat(plane.SX), sy = L::Splat(plane.SY);
  const int32_t* columns = face.Column.data();
  const int32_t* rows = face.Row.data();
  const int32_t* offsets = face.Offset.data();
  const int n = face.Count;
  int numEnds = 0;
  // Counted in registers: the vector stores below may alias anything.
  int64_t intersections = 0, samples = 0, terminatedRays = 0, skippedOpaque = 0;
  for (int k = 0; k < n; k += N)
  {
    const int m = std::min(N, n - k);
    PixelState* lane[N];
    for (int l = 0; l < N; ++l)
    {
      lane[l] = tilePixels + offsets[k + l]; // past the end: the last pixel (see StoreRows)
    }
    const int inSpan = (1 << m) - 1;
    typename L::Rows state;
    const int active = L::LoadActive(lane, inSpan, cell, skippedOpaque, state);
    if (active == 0)
    {
      continue;
    }
    intersections += __builtin_popcount(active);
    V& r = state.R;
    V& g = state.G;
    V& b = state.B;
    V& t = state.T;
    const V z = state.Z, s = state.S, lengthPerDepth = state.LengthPerDepth;
    // FaceInterpolator's plane at the pixel centres, then ClampExit and IntegrateAs's length.
    const V dx = L::PixelCentres(columns + k) - planeX;
    const V dy = L::PixelCentres(rows + k) - planeY;
    const V zExit = z0 + (zx * dx + zy * dy);
    const V s1 = s0 + (sx * dx + sy * dy);
    const V z1 = L::template SelectWhere<_CMP_LT_OQ>(zExit, z, z, zExit);
    const V length = z1 * lengthPerDepth - z * lengthPerDepth;
    const int lanes = active & L::template Where<_CMP_ORD_Q>(s, s1) &
      L::template Where<_CMP_GT_OQ>(length, L::Zero());
    if (lanes)
    {
      samples += integrate(lanes, z, s, lengthPerDepth, z1, s1, length, r, g, b, t);
    }
    const int terminated = active &
      L::template Where<_CMP_GE_OQ>(L::Splat(1.0) - t, L::Splat(terminationAlpha));
    terminatedRays += __builtin_popcount(terminated);
    // The pixels that go on take the exit and the neighbour's code; the others keep theirs.
    const int goOn = next >= 0 ? active & ~terminated : 0;
    state.Z = L::Select(goOn, z1, z);
    state.S = L::Select(goOn, s1, s);
    state.Rest = L::Select(goOn, L::WithCode(state.Rest, next), state.Rest);
    L::StoreRows(lane, state);
    if (const int stopped = active & ~goOn)
    {
      alignas(64) double z1s[N];
      L::Store(z1s, z1);
      for (int l = 0; l < m; ++l)
      {
        if (stopped & (1 << l))
        {
          ends[numEnds++] = { columns[k + l], rows[k + l], (terminated & (1 << l)) != 0,
            z1s[l] };
        }
      }
    }
  }
  counts.Intersections += intersections;
  counts.Samples += samples;
  counts.Terminated += terminatedRays;
  counts.SkippedOpaque += skippedOpaque;
  return numEnds;
}

/// MeltFaceMidPoint's body on L's lanes.
template <class L>
TETSPAN_STEP_INLINE int MeltFaceMidPointLanes(PixelState* tilePixels, const FacePixels& face,
  int32_t cell, int32_t next, const FaceInterpolator::AffineTerms& plane,
  const TransferFunction& tf, const LaneTable& table, double terminationAlpha, StoppedPixel* ends,
  FaceCounts& counts)
{
  using V = typename L::V;
  return MeltFaceLanes<L>(tilePixels, face, cell, next, plane, terminationAlpha, ends, counts,
    [&](int lanes, V, V s, V, V, V s1, V length, V& r, V& g, V& b, V& t) TETSPAN_LAMBDA_INLINE {
      V cr, cg, cb, tau;
      EvaluateMidPoints<L>(tf, table, L::Splat(0.5) * (s + s1), lanes, cr, cg, cb, tau);
      const int composite = lanes & L::template Where<_CMP_GT_OQ>(tau, L::Zero());
      if (composite)
      {
        const V w = t * OneMinusExpNegLanes<L>(tau * length, composite);
        r = L::Select(composite, r + w * cr, r);
        g = L::Select(composite, g + w * cg, g);
        b = L::Select(composite, b + w * cb, b);
        t = L::Select(composite, t - w, t);
      }
      return static_cast<int64_t>(__builtin_popcount(lanes));
    });
}

/// MeltFaceExact's body on L's lanes.
template <class L>
TETSPAN_STEP_INLINE int MeltFaceExactLanes(PixelState* tilePixels, const FacePixels& face,
  int32_t cell, int32_t next, const FaceInterpolator::AffineTerms& plane,
  const SegmentIntegrator& integrator, const LaneTable& table, double terminationAlpha,
  StoppedPixel* ends, FaceCounts& counts)
{
  using V = typename L::V;
  const TransferFunction& tf = integrator.GetTransferFunction();
  return MeltFaceLanes<L>(tilePixels, face, cell, next, plane, terminationAlpha, ends, counts,
    [&](int lanes, V z, V s, V lengthPerDepth, V z1, V s1, V length, V& r, V& g, V& b,
      V& t) TETSPAN_LAMBDA_INLINE {
      return IntegrateExactLanes<L>(
        tf, table, integrator, lanes, z, s, lengthPerDepth, z1, s1, length, r, g, b, t);
    });
}
