// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanTransferFunctionModel.h
 * @brief The piecewise-linear function with few nodes that stays within a tolerance of a source
 * transfer function (r, g, b, opacity of a scalar), for TransferFunction.
 *
 * The Exact integrator splits a ray segment at every node, so a transfer function costs what its
 * node count costs. A source that is not piecewise linear (VTK's colour spaces other than RGB,
 * midpoint and sharpness shaping, Step) is modelled rather than resampled densely:
 *
 * - Sampling: a uniform grid over [Lo, Hi] plus the Breakpoints, refined where the source leaves
 *   the chord between two samples by more than 1/32 of the tolerance. A discontinuity is refined
 *   down to two adjacent doubles a < b (bisection on the source), which become a jump: two nodes
 *   at b, the left one with the value up to a, the right one with the value from b.
 * - Fit: between jumps, a greedy sleeve fit of all channels at once. Each segment goes as far as
 *   some line per channel stays within the tolerance of every sample, its start free within the
 *   values the previous segment can end at (the feasible lines are a convex polygon per
 *   channel); the node values are chosen afterwards, back to front, closest to the source. A
 *   segment ends at a breakpoint instead (the source's own nodes, where it has kinks) when the
 *   next segment from there reaches at least as far.
 * - Check: the model is measured against the source at the midpoints between samples (points
 *   the fit never saw) and at the breakpoints; where it is off by more than the tolerance, those
 *   points become samples and the fit is redone.
 *
 * Exact channels are not fitted: the source is linear in them between ExactNodes (a linear VTK
 * function beside a non-linear one), so they keep their nodes and take the source's value at
 * every node of the result.
 */
#ifndef TetSpanTransferFunctionModel_h
#define TetSpanTransferFunctionModel_h

#include "TetSpanTransferFunction.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace tetspan
{

/// A source transfer function: its channels (r, g, b, opacity) at scalar s, into values[0..3].
using TransferFunctionSource = std::function<void(double s, double values[4])>;

/// What to model and how closely.
struct TransferFunctionModelSettings
{
  double Lo = 0.0, Hi = 1.0; ///< the scalar range modelled (Lo < Hi; else one node at Lo)
  /// Largest error per channel as a fraction of FullScale; at least
  /// MinimumTransferFunctionTolerance (NaN and smaller values are taken as that).
  double Tolerance = DefaultTransferFunctionTolerance;
  /// Each channel's full scale (1 for colours; the opacity function's value range). Zero,
  /// negative or NaN is taken as 1.
  double FullScale[4] = { 1.0, 1.0, 1.0, 1.0 };
  /**
   * The source's own value step per channel, when its values are quantized (VTK's Lab/CIEDE2000
   * colours are 8-bit): steps up to this size are not jumps, the fit passes through the middle
   * of the steps (within Tolerance * FullScale + Resolution / 2 of the samples), and a channel is
   * within tolerance when within Tolerance * FullScale + 1.5 Resolution of the source (the
   * samples are half a step from what they round, and a step from their neighbours).
   */
  double Resolution[4] = { 0.0, 0.0, 0.0, 0.0 };
  /// Channels the source is linear in between consecutive ExactNodes (and jumps only at
  /// breakpoint pairs): not fitted, their values are the source's at every node.
  bool Exact[4] = { false, false, false, false };
  /// The nodes of the exact channels: every one is a node of the model.
  std::vector<double> ExactNodes;
  /**
   * Scalars where the source may have a kink or a jump: always sampled, and preferred as nodes.
   * A jump known to lie between two adjacent doubles a < b is found without bisection when both
   * are given.
   */
  std::vector<double> Breakpoints;
  /// Uniform sample intervals over [Lo, Hi] before the refinement.
  int Samples = 256;
  /// Bound on source evaluations (a source that never resolves, such as noise, stops there and
  /// reports its error).
  int64_t MaxEvaluations = 1 << 20;
  /**
   * Extra points to measure the model at: scalars and the source's values there (4 per
   * scalar), when the source given is itself an interpolation of the function these values come
   * from.
   */
  std::vector<double> CheckScalars, CheckValues;
};

/// The model: nodes as TransferFunction takes them, and how far they are from the source.
struct TransferFunctionModel
{
  struct Node
  {
    double S;
    double Value[4]; ///< r, g, b, opacity
  };
  std::vector<Node> Nodes; ///< ascending S; two nodes at one S are a jump
  /// Largest |model - source| per channel at the check points (absolute).
  double ChannelError[4] = { 0.0, 0.0, 0.0, 0.0 };
  /// The largest ChannelError / FullScale over the fitted channels (0 when all are exact).
  double Error = 0.0;
  /// The largest error each channel may have: Tolerance * FullScale + 1.5 Resolution.
  double ChannelTolerance[4] = { 0.0, 0.0, 0.0, 0.0 };
  int64_t Evaluations = 0; ///< source evaluations
  int64_t Samples = 0;     ///< samples the last fit used
  int64_t CheckPoints = 0; ///< points the model was measured at
  int64_t Jumps = 0;       ///< jumps (node pairs at one scalar)
  int Fits = 0;            ///< fits done (more than 1: check points became samples)
};

/**
 * Models `source` over [settings.Lo, settings.Hi] (see the file's description). The result has
 * at least one node, none for a non-finite range; NaN, infinite and negative source values are
 * taken as 0 (as TransferFunction::AddNode takes them).
 */
TransferFunctionModel ModelTransferFunction(
  const TransferFunctionSource& source, const TransferFunctionModelSettings& settings);

/**
 * The model's value at s: linear between nodes, the right-hand node at a jump, the end nodes'
 * values outside (as TransferFunction::Evaluate with the end values held).
 */
void EvaluateTransferFunctionModel(const TransferFunctionModel& model, double s, double values[4]);

} // namespace tetspan

#endif
