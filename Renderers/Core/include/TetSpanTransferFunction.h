// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanTransferFunction.h
 * @brief Piecewise-linear transfer function: scalar -> (r, g, b, tau).
 *
 * One merged, sorted node list carries all four channels, so every channel is linear between
 * two consecutive nodes and the Exact integrator only has to split a segment at node scalars.
 * tau is the attenuation coefficient per world unit (see TetSpanIntegrator.h for the optical
 * model). Outside the node range the end values are held (VTK's Clamping on) or are zero.
 */
#ifndef TetSpanTransferFunction_h
#define TetSpanTransferFunction_h

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace tetspan
{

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

  bool Empty() const { return this->Nodes.empty(); }
  const std::vector<Node>& GetNodes() const { return this->Nodes; }
  void SetClamping(bool clamp) { this->Clamping = clamp; }
  bool GetClamping() const { return this->Clamping; }
  /// True when tau is zero everywhere: nothing can be seen, rendering can skip all work.
  bool IsFullyTransparent() const { return this->MaxTau <= 0.0; }
  double GetMaxTau() const { return this->MaxTau; }

  /// Index i of the interval [S_i, S_i+1) holding s: -1 below the first node, n-1 above the last.
  int FindInterval(double s) const
  {
    if (!(s >= this->FirstS))
    {
      return -1;
    }
    return s >= this->LastS ? this->NumNodes - 1 : this->FindInside(s);
  }

  /// The interval that holds a segment's scalars s0..s1 (either order) with no node strictly
  /// between them, as FindInterval(min(s0, s1)) gives it, when that is a linear piece
  /// (0 <= i < n - 1); -1 otherwise (a node inside, or outside the node range).
  int FindPieceInterval(double s0, double s1) const
  {
    const double lo = std::min(s0, s1), hi = std::max(s0, s1);
    if (!(lo >= this->FirstS) || lo >= this->LastS)
    {
      return -1;
    }
    const int i = this->FindInside(lo);
    return this->Nodes.data()[i + 1].S >= hi ? i : -1;
  }

  /// Evaluates all channels at s (rgbTau[0..3]); NaN gives zero (transparent). The same values
  /// as EvaluateInInterval(FindInterval(s), s) with fewer tests: every ray-cell step calls it.
  void Evaluate(double s, double rgbTau[4]) const
  {
    if (!(s >= this->FirstS) || s >= this->LastS)
    {
      if (s != s)
      {
        rgbTau[0] = rgbTau[1] = rgbTau[2] = rgbTau[3] = 0.0;
        return;
      }
      this->EvaluateOutside(s >= this->LastS ? this->NumNodes - 1 : -1, rgbTau);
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
      this->EvaluateOutside(i, rgbTau);
      return;
    }
    this->EvaluatePiece(i, s, rgbTau);
  }

  /// EvaluateInInterval for an s within interval i's nodes (an interval from FindPieceInterval
  /// and an s of that segment, or FindInside(s)): no range checks or clamps are needed.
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

  /// Attenuation only (cheaper; used to skip fully transparent cells).
  double EvaluateTau(double s) const;

  /// Monotonic counter bumped on every change; caches compare it.
  uint64_t GetVersion() const { return this->Version; }

private:
  void EvaluateOutside(int i, double rgbTau[4]) const;

  /// FindInterval for FirstS <= s < LastS (so at least two nodes): the bucket, then a scan that
  /// stops before the last node; S_i <= s < S_i+1 exactly.
  int FindInside(double s) const
  {
    const Node* nodes = this->Nodes.data();
    int i = 0;
    if (this->BucketScale > 0.0)
    {
      const size_t b = static_cast<size_t>((s - this->FirstS) * this->BucketScale);
      i = this->Buckets.data()[std::min(b, this->LastBucket)];
      // (s - S_0) * scale can round up to a bucket that starts just above s, past a node.
      while (i > 0 && nodes[i].S > s)
      {
        --i;
      }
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
  bool Clamping = true;
  double MaxTau = 0.0;
  uint64_t Version = 0;
  // Uniform buckets over [S_0, S_n-1] pointing at the first interval of each bucket, so that a
  // dense (resampled) function is searched in O(1) on average.
  std::vector<int> Buckets;
  double BucketScale = 0.0;
  size_t LastBucket = 0;
  // Copies of the node range for Evaluate (set by Finalize; Clear empties the range).
  int NumNodes = 0;
  double FirstS = HUGE_VAL, LastS = HUGE_VAL;
};

} // namespace tetspan

#endif
