// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanTransferFunction.h"

#include <algorithm>
#include <cmath>

namespace tetspan
{

void TransferFunction::Clear()
{
  this->Nodes.clear();
  this->Buckets.clear();
  this->BucketScale = 0.0;
  this->NumNodes = 0;
  this->FirstS = this->LastS = HUGE_VAL;
  this->MaxTau = 0.0;
  ++this->Version;
}

void TransferFunction::AddNode(double s, double r, double g, double b, double tau)
{
  if (!std::isfinite(s))
  {
    return;
  }
  auto clean = [](double v) { return std::isfinite(v) && v > 0.0 ? v : 0.0; };
  this->Nodes.push_back({ s, clean(r), clean(g), clean(b), clean(tau) });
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
  this->MaxTau = 0.0;
  for (const Node& n : this->Nodes)
  {
    this->MaxTau = std::max(this->MaxTau, n.Tau);
  }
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
  this->Buckets.clear();
  this->BucketScale = 0.0;
  const size_t n = this->Nodes.size();
  if (n >= 16)
  {
    const double s0 = this->Nodes.front().S;
    const double range = this->Nodes.back().S - s0;
    if (range > 0.0)
    {
      const size_t numBuckets = 2 * n;
      this->BucketScale = static_cast<double>(numBuckets) / range;
      this->Buckets.resize(numBuckets + 1);
      size_t interval = 0;
      for (size_t b = 0; b <= numBuckets; ++b)
      {
        const double sb = s0 + static_cast<double>(b) / this->BucketScale;
        while (interval + 2 < n && this->Nodes[interval + 1].S <= sb)
        {
          ++interval;
        }
        this->Buckets[b] = static_cast<int>(interval);
      }
      this->LastBucket = numBuckets;
    }
  }
  this->NumNodes = static_cast<int>(n);
  this->FirstS = n ? this->Nodes.front().S : HUGE_VAL;
  this->LastS = n ? this->Nodes.back().S : HUGE_VAL;
  ++this->Version;
}

void TransferFunction::EvaluateOutside(int i, double out[4]) const
{
  const int n = static_cast<int>(this->Nodes.size());
  if (n == 0 || !this->Clamping)
  {
    out[0] = out[1] = out[2] = out[3] = 0.0;
    return;
  }
  const Node& e = i < 0 ? this->Nodes.front() : this->Nodes.back();
  out[0] = e.R;
  out[1] = e.G;
  out[2] = e.B;
  out[3] = e.Tau;
}

double TransferFunction::EvaluateTau(double s) const
{
  double v[4];
  this->Evaluate(s, v);
  return v[3];
}

} // namespace tetspan
