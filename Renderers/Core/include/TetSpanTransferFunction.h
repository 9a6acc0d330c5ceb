// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanTransferFunction.h
 * @brief Piecewise-linear transfer function: scalar -> (r, g, b, tau).
 *
 * One merged, sorted node list carries all four channels, so every channel is linear between
 * two consecutive nodes and the Exact integrator only has to split a segment at node scalars.
 * tau is the attenuation coefficient per world unit (see TetSpanIntegrator.h for the optical
 * model). Below the first node and from the last node's scalar on, each side has one constant
 * value (RangeEnd): the end node's colour and tau held (VTK's Clamping on), or given values
 * (zero for Clamping off, VTK's below- and above-range colours). NaN scalars are transparent:
 * tau 0, with the NaN colour.
 *
 * A function built from VTK's functions (tetspan::bridge::BuildTransferFunction) is a model of
 * them: their nodes where they are linear, else the fewest nodes that stay within a tolerance
 * (TetSpanTransferFunctionModel.h); GetModelError says how far it is from them.
 */
#ifndef TetSpanTransferFunction_h
#define TetSpanTransferFunction_h

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace tetspan
{

/// Default largest error of a modelled transfer function, as a fraction of each channel's full
/// scale (colours in [0, 1]; the opacity function's value range): below an 8-bit step.
constexpr double DefaultTransferFunctionTolerance = 1.0 / 1024;
/// The smallest tolerance a model takes: node counts grow as 1 / sqrt(tolerance) for sources
/// that are nowhere linear.
constexpr double MinimumTransferFunctionTolerance = 1e-6;

class TransferFunction
{
public:
  struct Node
  {
    double S;
    double R, G, B, Tau;
  };
  /// Per-interval slopes (d channel / d s) from node i to i+1, precomputed by Finalize().
  struct Slope
  {
    double R, G, B, Tau;
  };

  void Clear();
  /// Adds a node; nodes may come in any order and are sorted by Finalize().
  void AddNode(double s, double r, double g, double b, double tau);
  /// Sorts and merges nodes, builds the look-up accelerator. Must be called before use.
  void Finalize();

  /**
   * The value on one side outside the node range (below the first node's scalar, or from the
   * last node's scalar on). Colour and tau are separate, as VTK's colour and opacity functions
   * each have their own Clamping: each holds the end node's value or takes the given one.
   */
  struct RangeEnd
  {
    bool HoldColor = true; ///< the end node's colour (else Color)
    bool HoldTau = true;   ///< the end node's tau (else Tau)
    double Color[3] = { 0.0, 0.0, 0.0 };
    double Tau = 0.0;

    bool operator==(const RangeEnd& o) const
    {
      return this->HoldColor == o.HoldColor && this->HoldTau == o.HoldTau &&
        this->Color[0] == o.Color[0] && this->Color[1] == o.Color[1] &&
        this->Color[2] == o.Color[2] && this->Tau == o.Tau;
    }
    bool operator!=(const RangeEnd& o) const { return !(*this == o); }
  };

  bool Empty() const { return this->Nodes.empty(); }
  const std::vector<Node>& GetNodes() const { return this->Nodes; }
  /// Both sides hold the end values (true) or are zero, colour and tau (false).
  void SetClamping(bool clamp);
  /// True when both sides hold the end node's colour and tau.
  bool GetClamping() const;
  /// Below the first node's scalar. Negative or non-finite values are taken as zero.
  void SetBelowRange(const RangeEnd& below);
  const RangeEnd& GetBelowRange() const { return this->Below; }
  /// From the last node's scalar on (a function that keeps its last node's value at that
  /// scalar, as VTK's do, ends with a second node one ulp above it).
  void SetAboveRange(const RangeEnd& above);
  const RangeEnd& GetAboveRange() const { return this->Above; }
  /// The colour Evaluate gives NaN scalars (VTK's NanColor); their tau is 0 whatever it is.
  void SetNanColor(double r, double g, double b);
  const double* GetNanColor() const { return this->NanColor; }
  /**
   * How far this function is from the functions it models, as the largest error over the
   * channels, each relative to its full scale (0: taken exactly, or not a model). Set by its
   * builder (tetspan::bridge::BuildTransferFunction); Clear resets it.
   */
  void SetModelError(double error);
  double GetModelError() const { return this->ModelError; }
  /// True when tau is zero everywhere: nothing can be seen, rendering can skip all work.
  bool IsFullyTransparent() const { return this->MaxTau <= 0.0; }
  /// The largest tau, over the nodes and the sides.
  double GetMaxTau() const { return this->MaxTau; }

  /// Index i of the interval [S_i, S_i+1) holding s: -1 below the first node, n-1 from the last
  /// node's scalar on.
  int FindInterval(double s) const
  {
    if (!(s >= this->FirstS))
    {
      return -1;
    }
    return s >= this->LastS ? this->NumNodes - 1 : this->FindInside(s);
  }

  /// FindInterval(lo) for lo inside the node range [S_0, S_n-1); -1 otherwise (below it, from
  /// the last node on, NaN). A segment whose scalars go between lo and hi (lo <= hi) with
  /// i = FindLowInterval(lo) >= 0 is one linear piece when IsOnePiece(i, hi).
  int FindLowInterval(double lo) const
  {
    return lo >= this->FirstS && lo < this->LastS ? this->FindInside(lo) : -1;
  }
  /// No node lies strictly above interval i's start and below hi (i from FindLowInterval).
  bool IsOnePiece(int i, double hi) const { return this->Nodes.data()[i + 1].S >= hi; }
  /// Exactly one node (i + 1) lies strictly between interval i's start and hi, and hi is below
  /// the node after it, inside the node range (i from FindLowInterval, not IsOnePiece).
  bool IsOneNode(int i, double hi) const
  {
    return i + 2 < this->NumNodes && this->Nodes.data()[i + 2].S > hi;
  }

  /// Evaluates all channels at s (rgbTau[0..3]); NaN gives the NaN colour with tau 0
  /// (transparent). The same values as EvaluateInInterval(FindInterval(s), s) for other s, with
  /// fewer tests: every ray-cell step calls it.
  void Evaluate(double s, double rgbTau[4]) const
  {
    if (!(s >= this->FirstS) || s >= this->LastS)
    {
      this->EvaluateOutside(s, rgbTau); // out of line: the sides, NaN, no nodes
      return;
    }
    // S_i <= s < S_i+1: the piece needs no clamp.
    this->EvaluateInPiece(this->FindInside(s), s, rgbTau);
  }

  /// Evaluates the linear piece of interval i (as returned by FindInterval) at s; used by the
  /// Exact integrator so that a piece never picks up the value across a jump.
  void EvaluateInInterval(int i, double s, double rgbTau[4]) const
  {
    if (i < 0 || i >= this->NumNodes - 1)
    {
      this->EvaluateSide(i >= 0, rgbTau);
      return;
    }
    this->EvaluatePiece(i, s, rgbTau);
  }

  /// EvaluateInInterval for an s within interval i's nodes (a one-piece segment's interval and
  /// an s of that segment, or FindInside(s)): no range checks or clamps are needed.
  void EvaluateInPiece(int i, double s, double rgbTau[4]) const
  {
    const Node& a = this->Nodes.data()[i];
    const Slope& d = this->Slopes.data()[i];
    const double ds = s - a.S; // in [0, S_i+1 - S_i]: rounding is monotonic
    rgbTau[0] = a.R + ds * d.R;
    rgbTau[1] = a.G + ds * d.G;
    rgbTau[2] = a.B + ds * d.B;
    rgbTau[3] = a.Tau + ds * d.Tau;
  }

  /// Interval i's first node and slopes (0 <= i < NumNodes - 1): the piece is
  /// PieceStart(i) + (s - PieceStart(i).S) * PieceSlope(i).
  const Node& PieceStart(int i) const { return this->Nodes.data()[i]; }
  const Slope& PieceSlope(int i) const { return this->Slopes.data()[i]; }
  /// The slopes of every interval (NumNodes - 1 of them).
  const std::vector<Slope>& GetSlopes() const { return this->Slopes; }

  /// No interval from i to k (i <= k, both from FindInterval inside the node range) is the empty
  /// interval of a jump: the channels are continuous from S_i to S_k+1.
  bool IsContinuous(int i, int k) const
  {
    return this->EmptyBefore.data()[k + 1] == this->EmptyBefore.data()[i];
  }

  /// Attenuation only (cheaper; used to skip fully transparent cells).
  double EvaluateTau(double s) const;

  /// Monotonic counter bumped on every change; caches compare it.
  uint64_t GetVersion() const { return this->Version; }

private:
  /// Evaluate for s outside [FirstS, LastS) or NaN.
  void EvaluateOutside(double s, double rgbTau[4]) const;
  /// The value below the node range (above = false) or from the last node on (above = true).
  void EvaluateSide(bool above, double rgbTau[4]) const;
  void UpdateMaxTau();

  /// The bucket of s, FirstS <= s < LastS (up to LastBucket, which rounding may pass): monotonic
  /// in s, as every step rounds monotonically.
  int Bucket(double s) const { return static_cast<int>((s - this->FirstS) * this->BucketScale); }

  /// FindInterval for FirstS <= s < LastS (so at least two nodes): the bucket, then a scan up
  /// that stops before the last node; S_i <= s < S_i+1 exactly.
  int FindInside(double s) const
  {
    const Node* nodes = this->Nodes.data();
    int i = 0;
    if (this->BucketScale > 0.0)
    {
      i = this->Buckets.data()[std::min(this->Bucket(s), this->LastBucket)];
    }
    while (nodes[i + 1].S <= s)
    {
      ++i;
    }
    return i;
  }

  /// The linear piece of interval i, 0 <= i < NumNodes - 1.
  void EvaluatePiece(int i, double s, double rgbTau[4]) const
  {
    const Node& a = this->Nodes.data()[i];
    const Slope& d = this->Slopes.data()[i];
    // Clamped to the interval so that rounding never extrapolates past a node.
    const double ds = std::min(std::max(s - a.S, 0.0), this->Nodes.data()[i + 1].S - a.S);
    rgbTau[0] = a.R + ds * d.R;
    rgbTau[1] = a.G + ds * d.G;
    rgbTau[2] = a.B + ds * d.B;
    rgbTau[3] = a.Tau + ds * d.Tau;
  }

  std::vector<Node> Nodes;
  std::vector<Slope> Slopes;
  std::vector<int> EmptyBefore; // per node i: the empty intervals among 0 .. i - 1
  RangeEnd Below, Above;
  double NanColor[3] = { 0.0, 0.0, 0.0 };
  double ModelError = 0.0;
  double MaxTau = 0.0;
  uint64_t Version = 0;
  // Uniform buckets over [S_0, S_n-1], each pointing at the last node whose own bucket is below
  // it (no later than n - 2): every s of the bucket lies above that node, so the scan from there
  // only goes up, and a dense function is searched in O(1) on average. 16 per node (up to 2^16),
  // so that a bucket rarely holds a node even where a fitted map's nodes crowd (the scan's first
  // test predicts).
  std::vector<int> Buckets;
  double BucketScale = 0.0;
  int LastBucket = 0;
  // Copies of the node range for Evaluate (set by Finalize; Clear empties the range).
  int NumNodes = 0;
  double FirstS = HUGE_VAL, LastS = HUGE_VAL;
};

} // namespace tetspan

#endif
