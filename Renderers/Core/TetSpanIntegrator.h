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
 *   crosses nodes is walked interval by interval in ray order, and every piece takes the same
 *   decision (CompositePiece): when the optical depth grows by at most 0.1 over the piece (the
 *   usual case, a thin cell) J is a short series times one exponential; a piece that grows by at
 *   most 0.4 is split into that many thin pieces; otherwise J is closed form when tau is constant
 *   (one exponential) and else 5-point Gauss-Legendre on sub-intervals over which the depth grows
 *   by at most 0.5; absolute error below 1e-11 (TestCoreIntegrator); the integrand beyond
 *   optical depth 60 is dropped (< 1e-26). Outside the node range a piece takes the transfer
 *   function's outside values (EvaluateInInterval(-1) or (n - 1)), constant on each side.
 */
#ifndef TetSpanIntegrator_h
#define TetSpanIntegrator_h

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
inline void ThinPiece(double a, double b, double& j, double& transmittance)
{
  const double t = a + b;
  const double x = 0.25 * t * t, h = 0.5 * b;
  const double f0 =
    1.0 + h * (1.0 / 3 + h * (1.0 / 15 + h * (1.0 / 105 + h * (1.0 / 945 + h * (1.0 / 10395)))));
  const double f1 = 1.0 / 6 + h * (1.0 / 30 + h * (1.0 / 210 + h * (1.0 / 1890)));
  const double f2 = 1.0 / 120 + h * (1.0 / 840 + h * (1.0 / 7560));
  const double f3 = 1.0 / 5040 + h * (1.0 / 45360);
  const double half = ExpNegSmall(0.5 * t);
  transmittance = half * half;
  j = half * (f0 + x * (f1 + x * (f2 + x * f3)));
}

/**
 * Composites a thin piece (ThinPiece's a, b) of the transfer function's interval starting at node
 * n with slopes d, whose scalar goes from n.S + ds0 to n.S + ds0 + ds:
 * C = c0 (1 - J) + c1 (J - e^-T) = c0 (1 - e^-T) + (c1 - c0) (J - e^-T) with the colours
 * expanded on the piece, c0 = n + ds0 d and c1 - c0 = ds d, so that neither end is evaluated.
 */
TETSPAN_STEP_INLINE void CompositeThinPiece(const TransferFunction::Node& n,
  const TransferFunction::Slope& d, double ds0, double ds, double a, double b, RayAccumulator& acc)
{
  double j, transmittance;
  ThinPiece(a, b, j, transmittance);
  const double opacity = 1.0 - transmittance;
  const double w0 = acc.T * opacity;
  const double w1 = acc.T * (opacity * ds0 + (j - transmittance) * ds);
  acc.R += w0 * n.R + w1 * d.R;
  acc.G += w0 * n.G + w1 * d.G;
  acc.B += w0 * n.B + w1 * d.B;
  acc.T *= transmittance;
}

class SegmentIntegrator
{
public:
  SegmentIntegrator(const TransferFunction& tf, SamplingMode mode, double sampleDistance);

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
      const int i = this->TF.FindPieceInterval(s0, s1);
      if (i >= 0)
      {
        const TransferFunction::Node& n = this->TF.PieceStart(i);
        CompositePiece(n, this->TF.PieceSlope(i), s0 - n.S, s1 - s0, length, acc);
        return 1;
      }
      return this->IntegrateCrossing(s0, s1, length, acc);
    }
    return this->IntegrateEquidistant(s0, s1, t0, t1, acc);
  }

  /// Exact contribution of a piece with linear colour/tau (exposed for the tests).
  static void IntegrateLinearPiece(const double c0[3], const double c1[3], double tau0,
    double tau1, double length, double color[3], double& transmittance);

  /// J(A, B) = int_0^1 exp(-(A u + B u^2)) du for A >= 0, A + 2B >= 0.
  static double GaussianIntegral(double a, double b);

  SamplingMode GetMode() const { return this->Mode; }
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
    const double tau = n.Tau + ds0 * d.Tau;
    const double tau0 = std::max(tau, 0.0), tau1 = std::max(tau + ds * d.Tau, 0.0);
    const double a = tau0 * length, b = 0.5 * (tau1 - tau0) * length;
    const double slope = std::max(a, a + 2.0 * b); // the optical depth's growth
    if (slope <= ThinPieceSlope)
    {
      CompositeThinPiece(n, d, ds0, ds, a, b, acc);
    }
    else if (slope <= ThinPieceSlope * MaxThinSplits)
    {
      IntegrateThinSplit(n, d, ds0, ds, tau0, tau1, length, acc);
    }
    else
    {
      CompositeThickPiece(n, d, ds0, ds, a, b, acc);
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
  /// A segment that crosses transfer-function nodes or leaves the node range: its pieces, one per
  /// interval met, in ray order. Returns the number of pieces of non-zero length.
  int IntegrateCrossing(double s0, double s1, double length, RayAccumulator& acc) const;
  /// CompositePiece for the piece sa..sb of interval k as FindInterval numbers it (-1 and n - 1:
  /// outside the node range, where the transfer function's outside values hold).
  void CompositeInInterval(int k, double sa, double sb, double length, RayAccumulator& acc) const;
  int IntegrateEquidistant(double s0, double s1, double t0, double t1, RayAccumulator& acc) const;

  const TransferFunction& TF;
  SamplingMode Mode;
  double SampleDistance;
};

} // namespace tetspan

#endif
