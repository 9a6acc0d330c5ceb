// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanIntegrator.h
 * @brief Emission-absorption integration of one ray segment, composited front to back.
 *
 * Optical model (the one of vtkUnstructuredGridLinearRayIntegrator): along a ray with
 * attenuation tau(t) >= 0 per world unit and colour c(t), the segment [0, l] contributes
 *   C = integral_0^l c(t) tau(t) exp(-integral_0^t tau) dt,     alpha = 1 - exp(-integral_0^l tau)
 * and is composited front to back on premultiplied colour:
 *   Acc.rgb += Acc.T * C,   Acc.T *= (1 - alpha),   pixel alpha = 1 - Acc.T.
 *
 * Sampling modes:
 * - MidPoint: one sample per cell at the segment's midpoint, C = c(s_m) * alpha,
 *   alpha = 1 - exp(-tau(s_m) l) (the thesis's scheme).
 * - Equidistant: samples at ray distances (k + 1/2) dt from the ray origin, each standing for a
 *   slab of length dt (global positions, so the result does not depend on cell boundaries).
 * - Exact: s is linear along the segment and the transfer function is piecewise linear in s, so
 *   the segment is split at transfer-function nodes and each piece has linear tau and c. By parts,
 *   C = c0 - c1 exp(-T) + (c1 - c0) J with J = int_0^1 exp(-(A u + B u^2)) du, A = tau0 l,
 *   B = (tau1 - tau0) l / 2, T = A + B. A segment inside one interval is one piece; one that
 *   crosses nodes is walked interval by interval in ray order (one node, the usual crossing:
 *   inline, straight-line code), the series of its thin pieces running two at a time in the
 *   lanes of a vector (bit for bit the scalar results), and every piece takes the same
 *   decision (CompositePiece): when the optical depth grows by at most 0.1 over the piece (the
 *   usual case, a thin cell) J is a short series times one exponential; a piece that grows by at
 *   most 0.4 is split into that many thin pieces; otherwise J is closed form when tau is constant
 *   (one exponential) and else 5-point Gauss-Legendre on sub-intervals over which the depth grows
 *   by at most 0.5; absolute error below 1e-11 (TestCoreIntegrator); the integrand beyond
 *   optical depth 60 is dropped (< 1e-26). Outside the node range a piece takes the transfer
 *   function's outside values (EvaluateInInterval(-1) or (n - 1)), constant on each side.
 * - Exact, by parts: a segment that crosses several nodes while tau stays linear (a colour map
 *   of many nodes over a linear opacity ramp) is one piece for the optical depth D(u) = A u +
 *   B u^2 (u in [0, 1] along it) and many for the colour. By parts, with c continuous and its
 *   slope c' (per unit u) constant on each piece p from u_p to u_p+1:
 *     C = c1 (1 - e^-T) - sum_p c'_p int_p (1 - e^-D) du,
 *     int_p (1 - e^-D) du = h_p (1 - e^-D(u_p) J_p),   h_p = u_p+1 - u_p,
 *   with J_p the piece's J (ThinPiece) and e^-D(u_p) the product of the transmittances before
 *   it. A piece then costs its ThinPiece (in batches: ThinPieces, four to a vector with AVX2,
 *   two without; the same bits either way) and a few multiply-adds, and only that product is
 *   carried from piece to piece, where compositing piece after piece carries the colour and
 *   the transmittance. Every piece must be thin. No large terms cancel: each is at most the
 *   colour's change over its piece times the segment's opacity.
 * - Exact, a ray's segments as a batch (IntegrateSegments, for Koyamada's walk, which defers its
 *   segments): the thin pieces of the usual segments (one piece, or two across one node) take
 *   their series together, four to a vector with AVX2, then every segment is composited in ray
 *   order; the same bits as integrating the segments one by one.
 */
#ifndef TetSpanIntegrator_h
#define TetSpanIntegrator_h

#include "TetSpanCpu.h"
#include "TetSpanExp.h"
#include "TetSpanInline.h"
#include "TetSpanTransferFunction.h"
#include "TetSpanTypes.h"

#include <algorithm>
#include <cmath>

namespace tetspan
{

/**
 * Whether a segment's exit must be interpolated on the exit face per pixel, as Koyamada's test
 * does, rather than from a face plane stepped along a span: Equidistant samples sit at fixed ray
 * distances, so an exit moved by rounding can move a whole sample into the neighbour (visible
 * with cell scalars). The other modes integrate the same segment either way.
 */
inline bool ExitOnExactFace(SamplingMode mode)
{
  return mode == SamplingMode::Equidistant;
}

/// Front-to-back accumulator of one ray (premultiplied colour, transmittance).
struct RayAccumulator
{
  double R = 0.0, G = 0.0, B = 0.0;
  double T = 1.0; // transmittance = 1 - alpha
  double Alpha() const { return 1.0 - this->T; }
};

/// A ray segment for SegmentIntegrator::IntegrateSegments: the scalar goes linearly from S0 to S1
/// while the distance along the ray goes from T0 to T1; NaN scalars make it transparent.
struct RaySegment
{
  double S0, S1, T0, T1;
};

/// The most a segment's optical depth may differ from that of linear tau between its ends for
/// IntegrateByParts to take tau as linear.
constexpr double ByPartsTauDeviation = 1e-13;
/// A piece over which the optical depth grows by at most this much (a thin cell, the usual case)
/// takes ThinPiece.
constexpr double ThinPieceSlope = 0.1;
/// A piece up to this many times thicker is split into thin ones (cheaper than quadrature with
/// five exponentials there).
constexpr int MaxThinSplits = 4;

/**
 * J(A, B) = int_0^1 exp(-(A u + B u^2)) du and the transmittance exp(-T), T = A + B, of a piece
 * with max(A, A + 2B) <= ThinPieceSlope, in closed form up to 1e-13. With u = 1/2 + v the
 * exponent is T/2 + T v - B (1/4 - v^2); the odd part integrates to zero, and expanding
 * cosh(T v) exp(B (1/4 - v^2)) term by term gives
 *   J = exp(-T/2) sum_{a, m} x^a h^m (2a - 1)!! / ((2a)! (2a + 2m + 1)!!),  x = T^2 / 4, h = B / 2,
 * (for B = 0, exp(-T/2) sinh(T/2) / (T/2) = (1 - exp(-T)) / T). Here x <= 0.0025 and |h| <= 0.025,
 * so the terms kept (a + m <= 4, and h^5) leave out less than 1e-13. One exponential serves both
 * results: exp(-T) = exp(-T/2)^2.
 */
template <class T>
TETSPAN_STEP_INLINE void ThinPiece(T a, T b, T& j, T& transmittance)
{
  auto c = [](double v) TETSPAN_LAMBDA_INLINE { return Splat<T>(v); };
  const T t = a + b;
  const T x = c(0.25) * t * t, h = c(0.5) * b;
  const T f0 = c(1.0) +
    h * (c(1.0 / 3) +
          h * (c(1.0 / 15) + h * (c(1.0 / 105) + h * (c(1.0 / 945) + h * c(1.0 / 10395)))));
  const T f1 = c(1.0 / 6) + h * (c(1.0 / 30) + h * (c(1.0 / 210) + h * c(1.0 / 1890)));
  const T f2 = c(1.0 / 120) + h * (c(1.0 / 840) + h * c(1.0 / 7560));
  const T f3 = c(1.0 / 5040) + h * c(1.0 / 45360);
  const T half = ExpNegSmall(c(0.5) * t);
  transmittance = half * half;
  j = half * (f0 + x * (f1 + x * (f2 + x * f3)));
}

/**
 * ThinPiece of two pieces at once, in the lanes of a DoublePair: each piece gets ThinPiece's
 * result bit for bit. The series' chain of multiplications is what a piece waits for; two lanes
 * halve it for segments that cross nodes.
 */
TETSPAN_STEP_INLINE void ThinPiecePair(
  double a0, double b0, double a1, double b1, double j[2], double transmittance[2])
{
#if defined(__GNUC__)
  DoublePair jj, tt;
  ThinPiece(DoublePair{ a0, a1 }, DoublePair{ b0, b1 }, jj, tt);
  j[0] = jj[0];
  j[1] = jj[1];
  transmittance[0] = tt[0];
  transmittance[1] = tt[1];
#else
  ThinPiece(a0, b0, j[0], transmittance[0]);
  ThinPiece(a1, b1, j[1], transmittance[1]);
#endif
}

/**
 * ThinPiece of n pieces, (a[i], b[i]) into j[i] and transmittance[i], each bit for bit
 * ThinPiece's: two at a time in the lanes of a DoublePair (ThinPiecesAvx2: four at a time; n a
 * multiple of 4 takes no scalar steps).
 */
void ThinPieces(const double* a, const double* b, double* j, double* transmittance, int n);
#if TETSPAN_AVX2
/// ThinPieces compiled for AVX2 (TetSpanIntegratorKernels.cxx), only where CpuHasAvx2().
void ThinPiecesAvx2(const double* a, const double* b, double* j, double* transmittance, int n);
#endif
using ThinPiecesFunction = void (*)(const double*, const double*, double*, double*, int);

/**
 * Composites a piece of the transfer function's interval starting at node n with slopes d,
 * whose scalar goes from n.S + ds0 to n.S + ds0 + ds, from its J and transmittance (ThinPiece's,
 * or a thick piece's closed form or quadrature):
 * C = c0 (1 - J) + c1 (J - e^-T) = c0 (1 - e^-T) + (c1 - c0) (J - e^-T) with the colours
 * expanded on the piece, c0 = n + ds0 d and c1 - c0 = ds d, so that neither end is evaluated.
 */
TETSPAN_STEP_INLINE void CompositePieceTerms(const TransferFunction::Node& n,
  const TransferFunction::Slope& d, double ds0, double ds, double j, double transmittance,
  RayAccumulator& acc)
{
  const double opacity = 1.0 - transmittance;
  const double w0 = acc.T * opacity;
  const double w1 = acc.T * (opacity * ds0 + (j - transmittance) * ds);
  acc.R += w0 * n.R + w1 * d.R;
  acc.G += w0 * n.G + w1 * d.G;
  acc.B += w0 * n.B + w1 * d.B;
  acc.T *= transmittance;
}

/// CompositePieceTerms of a thin piece with ThinPiece's a, b.
TETSPAN_STEP_INLINE void CompositeThinPiece(const TransferFunction::Node& n,
  const TransferFunction::Slope& d, double ds0, double ds, double a, double b, RayAccumulator& acc)
{
  double j, transmittance;
  ThinPiece(a, b, j, transmittance);
  CompositePieceTerms(n, d, ds0, ds, j, transmittance, acc);
}

/// A piece's attenuation at its ends (clamped at zero), ThinPiece's a and b, and the growth of
/// its optical depth, which picks its method.
struct PieceDepth
{
  double Tau0, Tau1, A, B, Slope;
};

class SegmentIntegrator
{
public:
  /// vectorKernels: the AVX2 kernel for batches of thin pieces where the processor has it (the
  /// same results to the bit as the portable one, which `false` forces).
  SegmentIntegrator(const TransferFunction& tf, SamplingMode mode, double sampleDistance,
    bool vectorKernels = true);

  /**
   * Integrates a segment where the scalar goes linearly from s0 to s1 while the distance along the
   * ray goes from t0 to t1 (world units, t1 >= t0). Returns the number of transfer-function
   * evaluations or pieces (a sampling-work counter for the statistics). The scalars must not be
   * NaN (the walk makes such segments transparent before calling); an infinite scalar, or a
   * difference s1 - s0 that overflows, makes an Exact segment transparent.
   */
  TETSPAN_STEP_INLINE int Integrate(
    double s0, double s1, double t0, double t1, RayAccumulator& acc) const
  {
    return this->IntegrateAs(this->Mode, s0, s1, t0, t1, acc);
  }

  /// Integrate with the mode given (it must be GetMode()): a walk compiled for one mode passes a
  /// constant, and the dispatch folds away.
  TETSPAN_STEP_INLINE int IntegrateAs(
    SamplingMode mode, double s0, double s1, double t0, double t1, RayAccumulator& acc) const
  {
    const double length = t1 - t0;
    if (!(length > 0.0))
    {
      return 0;
    }
    if (mode == SamplingMode::MidPoint)
    {
      double v[4];
      this->TF.Evaluate(0.5 * (s0 + s1), v);
      if (v[3] > 0.0)
      {
        const double alpha = OneMinusExpNeg(v[3] * length);
        const double w = acc.T * alpha;
        acc.R += w * v[0];
        acc.G += w * v[1];
        acc.B += w * v[2];
        acc.T -= w;
      }
      return 1;
    }
    if (mode == SamplingMode::Exact)
    {
      // The usual segment inline: inside one transfer-function interval.
      const int i = this->TF.FindLowInterval(std::min(s0, s1));
      if (i >= 0)
      {
        const double hi = std::max(s0, s1);
        if (this->TF.IsOnePiece(i, hi))
        {
          const TransferFunction::Node& n = this->TF.PieceStart(i);
          CompositePiece(n, this->TF.PieceSlope(i), s0 - n.S, s1 - s0, length, acc);
          return 1;
        }
        // The usual crossing inline too: one node, both sides inside the node range.
        if (this->TF.IsOneNode(i, hi))
        {
          return this->IntegrateOneNode(s0, s1, length, i, acc);
        }
      }
      return this->IntegrateCrossing(s0, s1, length, i, acc);
    }
    return this->IntegrateEquidistant(s0, s1, t0, t1, acc);
  }

  /**
   * Integrates n segments in ray order, each as Integrate does (the same results to the bit),
   * and stops after the first that brings the accumulated alpha to terminationAlpha (a
   * transparent segment is tested too). Returns how many it took, adds their Integrate counts
   * to samples and says in terminated whether it stopped there. For a walk that integrates the
   * segments it found a batch at a time (DeferredSegments, TetSpanWalk.h).
   */
  int IntegrateSegments(const RaySegment* segments, int n, double terminationAlpha,
    RayAccumulator& acc, int64_t& samples, bool& terminated) const;

  /// IntegrateAs(Exact, ...) out of line (TetSpanIntegrator.cxx), for the AVX2 span kernels:
  /// called there inline, its body would be compiled for AVX2 and could become the copy that
  /// every caller links to.
  int IntegrateExact(double s0, double s1, double t0, double t1, RayAccumulator& acc) const;

  /// IntegrateCrossing of a segment inside the node range, with no jump, whose tau is linear
  /// along it (every node crossed lies on the line between the ends, to ByPartsTauDeviation of
  /// optical depth) and whose pieces are all thin: ParaView's default opacity ramp under a colour
  /// map of many nodes. Integrated by parts (see the file's description); -1, with acc untouched,
  /// where that does not apply. low: FindLowInterval(min(s0, s1)), >= 0. Public for the tests.
  int IntegrateByParts(
    double s0, double s1, double length, int low, RayAccumulator& acc) const;

  /// Exact contribution of a piece with linear colour/tau (exposed for the tests).
  static void IntegrateLinearPiece(const double c0[3], const double c1[3], double tau0,
    double tau1, double length, double color[3], double& transmittance);

  /// J(A, B) = int_0^1 exp(-(A u + B u^2)) du for A >= 0, A + 2B >= 0.
  static double GaussianIntegral(double a, double b);

  SamplingMode GetMode() const { return this->Mode; }
  /// Whether batches of thin pieces take the AVX2 kernel.
  bool UsesAvx2() const;
  const TransferFunction& GetTransferFunction() const { return this->TF; }

  /**
   * Composites one piece of a transfer-function interval: on it c(s) = n + (s - n.S) d and
   * tau(s) likewise, and the scalar goes from n.S + ds0 to n.S + ds0 + ds (ds of either sign)
   * over `length`. A thin piece takes CompositeThinPiece, one up to MaxThinSplits times thicker
   * IntegrateThinSplit, any other CompositeThickPiece. Every Exact piece comes here, the single
   * piece of a segment inside one interval and each piece of one that crosses nodes.
   */
  static TETSPAN_STEP_INLINE void CompositePiece(const TransferFunction::Node& n,
    const TransferFunction::Slope& d, double ds0, double ds, double length, RayAccumulator& acc)
  {
    const PieceDepth p = Depth(n, d, ds0, ds, length);
    if (p.Slope <= ThinPieceSlope)
    {
      CompositeThinPiece(n, d, ds0, ds, p.A, p.B, acc);
    }
    else
    {
      CompositeThickerPiece(n, d, ds0, ds, length, p, acc);
    }
  }

  /// CompositePiece's measures of a piece.
  static TETSPAN_STEP_INLINE PieceDepth Depth(const TransferFunction::Node& n,
    const TransferFunction::Slope& d, double ds0, double ds, double length)
  {
    const double tau = n.Tau + ds0 * d.Tau;
    const double tau0 = std::max(tau, 0.0), tau1 = std::max(tau + ds * d.Tau, 0.0);
    const double a = tau0 * length, b = 0.5 * (tau1 - tau0) * length;
    return { tau0, tau1, a, b, std::max(a, a + 2.0 * b) };
  }

  /// CompositePiece of a piece that is not thin (p from Depth).
  static TETSPAN_STEP_INLINE void CompositeThickerPiece(const TransferFunction::Node& n,
    const TransferFunction::Slope& d, double ds0, double ds, double length, const PieceDepth& p,
    RayAccumulator& acc)
  {
    if (p.Slope <= ThinPieceSlope * MaxThinSplits)
    {
      IntegrateThinSplit(n, d, ds0, ds, p.Tau0, p.Tau1, length, acc);
    }
    else
    {
      CompositeThickPiece(n, d, ds0, ds, p.A, p.B, acc);
    }
  }

private:
  /// A piece (CompositePiece's n, d, ds0, ds, with its tau0, tau1 clamped at zero) that is up to
  /// MaxThinSplits times too thick for ThinPiece: equal thin sub-pieces in ray order.
  static void IntegrateThinSplit(const TransferFunction::Node& n,
    const TransferFunction::Slope& d, double ds0, double ds, double tau0, double tau1,
    double length, RayAccumulator& acc);
  /// A piece (CompositePiece's n, d, ds0, ds, with ThinPiece's a, b) too thick to split: J in
  /// closed form for constant tau, else by quadrature (GaussianIntegral).
  static void CompositeThickPiece(const TransferFunction::Node& n,
    const TransferFunction::Slope& d, double ds0, double ds, double a, double b,
    RayAccumulator& acc);
  /// The two pieces of a segment whose scalars cross one node, node low + 1 (IsOneNode): each
  /// piece's interval start and slopes, its scalar from start.S + Ds0 over Ds, and its length.
  struct OneNodeSplit
  {
    const TransferFunction::Node *Na, *Nb;
    const TransferFunction::Slope *Da, *Db;
    double Ds0a, Dsa, Ds0b, Dsb, La, Lb;
  };
  TETSPAN_STEP_INLINE OneNodeSplit SplitAtNode(double s0, double s1, double length, int low) const
  {
    const TransferFunction::Node* nodes = this->TF.GetNodes().data();
    const TransferFunction::Slope* slopes = this->TF.GetSlopes().data();
    const double ds = s1 - s0;
    // The direction as arithmetic, not a branch: it is a coin toss from segment to segment.
    const int up = static_cast<int>(ds > 0.0);
    const int first = low + 1 - up, second = low + up;
    const double sm = nodes[low + 1].S;
    const double tm = length * ((sm - s0) / ds);
    return OneNodeSplit{ nodes + first, nodes + second, slopes + first, slopes + second,
      s0 - nodes[first].S, sm - s0, sm - nodes[second].S, s1 - sm, tm, length - tm };
  }
  /// Whether both pieces of a split have a length and are thin, so that their series run as a
  /// pair; their depths in a and b. IntegrateOneNode's decision, which the batches share.
  static TETSPAN_STEP_INLINE bool ThinPair(const OneNodeSplit& p, PieceDepth& a, PieceDepth& b)
  {
    a = Depth(*p.Na, *p.Da, p.Ds0a, p.Dsa, p.La);
    b = Depth(*p.Nb, *p.Db, p.Ds0b, p.Dsb, p.Lb);
    return p.La > 0.0 && p.Lb > 0.0 && a.Slope <= ThinPieceSlope && b.Slope <= ThinPieceSlope;
  }
  /// IntegrateCrossing of a segment whose scalars cross one node, node low + 1, with both sides
  /// inside the node range (TransferFunction::IsOneNode), the usual crossing: the pieces that
  /// IntegrateCrossing's walk makes of it, with the same arithmetic, in straight-line code.
  TETSPAN_STEP_INLINE int IntegrateOneNode(
    double s0, double s1, double length, int low, RayAccumulator& acc) const
  {
    const OneNodeSplit p = this->SplitAtNode(s0, s1, length, low);
    if (!(p.La > 0.0) || !(p.Lb > 0.0))
    {
      // The node at an end of the segment: one piece of non-zero length, or none.
      if (p.La > 0.0)
      {
        CompositePiece(*p.Na, *p.Da, p.Ds0a, p.Dsa, p.La, acc);
        return 1;
      }
      if (p.Lb > 0.0)
      {
        CompositePiece(*p.Nb, *p.Db, p.Ds0b, p.Dsb, p.Lb, acc);
        return 1;
      }
      return 0;
    }
    PieceDepth pa, pb;
    if (ThinPair(p, pa, pb))
    {
      double j[2], transmittance[2];
      ThinPiecePair(pa.A, pa.B, pb.A, pb.B, j, transmittance);
      CompositePieceTerms(*p.Na, *p.Da, p.Ds0a, p.Dsa, j[0], transmittance[0], acc);
      CompositePieceTerms(*p.Nb, *p.Db, p.Ds0b, p.Dsb, j[1], transmittance[1], acc);
    }
    else
    {
      CompositePiece(*p.Na, *p.Da, p.Ds0a, p.Dsa, p.La, acc);
      CompositePiece(*p.Nb, *p.Db, p.Ds0b, p.Dsb, p.Lb, acc);
    }
    return 2;
  }
  /// A segment that crosses transfer-function nodes or leaves the node range (low: the
  /// FindLowInterval of its smaller scalar): IntegrateByParts where it applies, else its pieces,
  /// one per interval met, in ray order. Returns the number of pieces of non-zero length.
  int IntegrateCrossing(
    double s0, double s1, double length, int low, RayAccumulator& acc) const;
  /// The piece sa..sb of interval k outside the node range (k = -1 or n - 1 as FindInterval
  /// numbers them), where the transfer function's outside values hold.
  void CompositeOutside(int k, double sa, double sb, double length, RayAccumulator& acc) const;
  int IntegrateEquidistant(double s0, double s1, double t0, double t1, RayAccumulator& acc) const;
  /// IntegrateSegments with the mode (GetMode()) a constant.
  template <SamplingMode M>
  int IntegrateSegmentsAs(const RaySegment* segments, int n, double terminationAlpha,
    RayAccumulator& acc, int64_t& samples, bool& terminated) const;

  const TransferFunction& TF;
  SamplingMode Mode;
  double SampleDistance;
  ThinPiecesFunction Batch;
};

} // namespace tetspan

#endif
