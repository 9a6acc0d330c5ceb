// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanTransferFunction.h"

#include <algorithm>
#include <cmath>

namespace tetspan
{

namespace
{
double NonNegative(double v)
{
  return std::isfinite(v) && v > 0.0 ? v : 0.0;
}

TransferFunction::RangeEnd Cleaned(const TransferFunction::RangeEnd& e)
{
  TransferFunction::RangeEnd c = e;
  for (double& v : c.Color)
  {
    v = NonNegative(v);
  }
  c.Tau = NonNegative(c.Tau);
  return c;
}
}

void TransferFunction::Clear()
{
  this->Nodes.clear();
  this->Slopes.clear();
  this->EmptyBefore.clear();
  this->Buckets.clear();
  this->BucketScale = 0.0;
  this->NumNodes = 0;
  this->FirstS = this->LastS = HUGE_VAL;
  this->MaxTau = 0.0;
  this->ModelError = 0.0;
  ++this->Version;
}

void TransferFunction::SetClamping(bool clamp)
{
  RangeEnd e;
  e.HoldColor = e.HoldTau = clamp;
  this->SetBelowRange(e);
  this->SetAboveRange(e);
}

bool TransferFunction::GetClamping() const
{
  return this->Below.HoldColor && this->Below.HoldTau && this->Above.HoldColor &&
    this->Above.HoldTau;
}

void TransferFunction::SetBelowRange(const RangeEnd& below)
{
  this->Below = Cleaned(below);
  this->UpdateMaxTau();
  ++this->Version;
}

void TransferFunction::SetAboveRange(const RangeEnd& above)
{
  this->Above = Cleaned(above);
  this->UpdateMaxTau();
  ++this->Version;
}

void TransferFunction::SetNanColor(double r, double g, double b)
{
  this->NanColor[0] = NonNegative(r);
  this->NanColor[1] = NonNegative(g);
  this->NanColor[2] = NonNegative(b);
  ++this->Version;
}

void TransferFunction::SetModelError(double error)
{
  this->ModelError = error >= 0.0 ? error : 0.0; // NaN too
}

void TransferFunction::UpdateMaxTau()
{
  this->MaxTau = 0.0;
  for (const Node& n : this->Nodes)
  {
    this->MaxTau = std::max(this->MaxTau, n.Tau);
  }
  // A side's own tau shows only where there is a side, that is when there are nodes.
  if (!this->Nodes.empty())
  {
    this->MaxTau = std::max(this->MaxTau, this->Below.HoldTau ? 0.0 : this->Below.Tau);
    this->MaxTau = std::max(this->MaxTau, this->Above.HoldTau ? 0.0 : this->Above.Tau);
  }
}

void TransferFunction::AddNode(double s, double r, double g, double b, double tau)
{
  if (!std::isfinite(s))
  {
    return;
  }
  this->Nodes.push_back({ s, NonNegative(r), NonNegative(g), NonNegative(b), NonNegative(tau) });
  ++this->Version;
}

void TransferFunction::Finalize()
{
  std::stable_sort(this->Nodes.begin(), this->Nodes.end(),
    [](const Node& a, const Node& b) { return a.S < b.S; });
  // Nodes with equal scalar describe a jump; keep the first and the last of each run only.
  std::vector<Node> merged;
  for (size_t i = 0; i < this->Nodes.size(); ++i)
  {
    const bool sameAsPrev = i > 0 && this->Nodes[i].S == this->Nodes[i - 1].S;
    const bool sameAsNext = i + 1 < this->Nodes.size() && this->Nodes[i].S == this->Nodes[i + 1].S;
    if (sameAsPrev && sameAsNext)
    {
      continue;
    }
    merged.push_back(this->Nodes[i]);
  }
  this->Nodes.swap(merged);
  this->UpdateMaxTau();
  this->Slopes.assign(this->Nodes.empty() ? 0 : this->Nodes.size() - 1, Slope{ 0, 0, 0, 0 });
  for (size_t i = 0; i + 1 < this->Nodes.size(); ++i)
  {
    const Node& a = this->Nodes[i];
    const Node& b = this->Nodes[i + 1];
    const double w = b.S - a.S;
    if (w > 0.0)
    {
      this->Slopes[i] = { (b.R - a.R) / w, (b.G - a.G) / w, (b.B - a.B) / w, (b.Tau - a.Tau) / w };
    }
  }
  this->EmptyBefore.assign(this->Nodes.size(), 0);
  for (size_t i = 1; i < this->Nodes.size(); ++i)
  {
    this->EmptyBefore[i] =
      this->EmptyBefore[i - 1] + (this->Nodes[i].S == this->Nodes[i - 1].S ? 1 : 0);
  }
  this->Buckets.clear();
  this->BucketScale = 0.0;
  const size_t n = this->Nodes.size();
  this->NumNodes = static_cast<int>(n);
  this->FirstS = n ? this->Nodes.front().S : HUGE_VAL;
  this->LastS = n ? this->Nodes.back().S : HUGE_VAL;
  const double range = n ? this->LastS - this->FirstS : 0.0;
  // 16 a node, up to 2^16 buckets (256 KB), and never fewer than 2 a node; none for a range so
  // narrow that the scale overflows.
  const size_t numBuckets = std::max(2 * n, std::min(16 * n, size_t(1) << 16));
  const double scale = range > 0.0 ? static_cast<double>(numBuckets) / range : 0.0;
  if (n >= 16 && std::isfinite(scale) && scale > 0.0)
  {
    this->BucketScale = scale;
    this->LastBucket = static_cast<int>(numBuckets);
    this->Buckets.resize(numBuckets + 1);
    size_t k = 0; // the last node (up to n - 2) whose bucket is below b
    for (int b = 0; b <= this->LastBucket; ++b)
    {
      while (k + 2 < n && this->Bucket(this->Nodes[k + 1].S) < b)
      {
        ++k;
      }
      this->Buckets[b] = static_cast<int>(k);
    }
  }
  ++this->Version;
}

void TransferFunction::EvaluateOutside(double s, double out[4]) const
{
  if (s != s)
  {
    out[0] = this->NanColor[0];
    out[1] = this->NanColor[1];
    out[2] = this->NanColor[2];
    out[3] = 0.0;
    return;
  }
  this->EvaluateSide(!(s < this->FirstS), out);
}

void TransferFunction::EvaluateSide(bool above, double out[4]) const
{
  if (this->Nodes.empty())
  {
    out[0] = out[1] = out[2] = out[3] = 0.0;
    return;
  }
  const RangeEnd& side = above ? this->Above : this->Below;
  const Node& e = above ? this->Nodes.back() : this->Nodes.front();
  out[0] = side.HoldColor ? e.R : side.Color[0];
  out[1] = side.HoldColor ? e.G : side.Color[1];
  out[2] = side.HoldColor ? e.B : side.Color[2];
  out[3] = side.HoldTau ? e.Tau : side.Tau;
}

double TransferFunction::EvaluateTau(double s) const
{
  double v[4];
  this->Evaluate(s, v);
  return v[3];
}

} // namespace tetspan
