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
 *   B = (tau1 - tau0) l / 2, T = A + B. J is closed form when tau is constant and otherwise
 *   Gauss-Legendre: 4 points when the optical depth grows by at most 0.1 over the piece (the usual
 *   case), else 5 points on sub-intervals over which it grows by at most 0.5; absolute error
 *   below 1e-11 (TestCoreIntegrator); the integrand beyond optical depth 60 is dropped (< 1e-26).
 */
#ifndef TetSpanIntegrator_h
#define TetSpanIntegrator_h

#include "TetSpanExp.h"
#include "TetSpanTransferFunction.h"

#include <cmath>

namespace tetspan
{

enum class SamplingMode : int
{
  MidPoint = 0,
  Equidistant = 1,
  Exact = 2
};

/// Front-to-back accumulator of one ray (premultiplied colour, transmittance).
struct RayAccumulator
{
  double R = 0.0, G = 0.0, B = 0.0;
  double T = 1.0; // transmittance = 1 - alpha
  double Alpha() const { return 1.0 - this->T; }
};

class SegmentIntegrator
{
public:
  SegmentIntegrator(const TransferFunction& tf, SamplingMode mode, double sampleDistance);

  /**
   * Integrates a segment where the scalar goes linearly from s0 to s1 while the distance along the
   * ray goes from t0 to t1 (world units, t1 >= t0). Returns the number of transfer-function
   * evaluations or pieces (a sampling-work counter for the statistics).
   */
  int Integrate(double s0, double s1, double t0, double t1, RayAccumulator& acc) const
  {
    const double length = t1 - t0;
    if (!(length > 0.0))
    {
      return 0;
    }
    if (this->Mode == SamplingMode::MidPoint)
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
    return this->Mode == SamplingMode::Exact ? this->IntegrateExact(s0, s1, length, acc)
                                             : this->IntegrateEquidistant(s0, s1, t0, t1, acc);
  }

  /// Exact contribution of a piece with linear colour/tau (exposed for the tests).
  static void IntegrateLinearPiece(const double c0[3], const double c1[3], double tau0,
    double tau1, double length, double color[3], double& transmittance);

  /// J(A, B) = int_0^1 exp(-(A u + B u^2)) du for A >= 0, A + 2B >= 0.
  static double GaussianIntegral(double a, double b);

  SamplingMode GetMode() const { return this->Mode; }

private:
  int IntegrateExact(double s0, double s1, double length, RayAccumulator& acc) const;
  int IntegrateEquidistant(double s0, double s1, double t0, double t1, RayAccumulator& acc) const;

  const TransferFunction& TF;
  SamplingMode Mode;
  double SampleDistance;
};

} // namespace tetspan

#endif
