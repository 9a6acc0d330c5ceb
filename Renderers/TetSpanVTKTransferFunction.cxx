// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanVTKTransferFunction.cxx
 * @brief The transfer-function half of TetSpanVTKBridge.h: BuildTransferFunction, which reads
 * vtkColorTransferFunction / vtkPiecewiseFunction / vtkVolumeProperty, models them with the
 * core's TetSpanTransferFunctionModel, and sets clamping, range-end values and the NaN colour.
 */
#include "TetSpanVTKBridge.h"

#include "TetSpanTransferFunction.h"
#include "TetSpanTransferFunctionModel.h"

#include "vtkColorTransferFunction.h"
#include "vtkPiecewiseFunction.h"
#include "vtkSmartPointer.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

namespace tetspan
{
namespace bridge
{

namespace
{
/// VTK's interpolation thresholds (vtkColorTransferFunction::GetTable, vtkPiecewiseFunction::
/// GetTable): sharpness below 0.01 interpolates linearly, and the midpoint is kept in
/// [1e-5, 1 - 1e-5].
constexpr double LinearSharpness = 0.01;
constexpr double MidpointMargin = 0.00001;
/// VTK's Lab/CIEDE2000 colours are 8-bit (MapValue of the colour path it computes).
constexpr double CIEDE2000Step = 1.0 / 255;
/// Entries of the VTK table per node interval of a Lab/CIEDE2000 colour function.
constexpr int CIEDE2000TableSize = 512;

/// A node of a VTK function: its scalar, and the midpoint and sharpness of the interval it
/// starts.
struct VTKNode
{
  double X, Midpoint, Sharpness;
};

std::vector<VTKNode> NodesOf(vtkColorTransferFunction* f)
{
  std::vector<VTKNode> nodes;
  double v[6];
  for (int i = 0; f && i < f->GetSize(); ++i)
  {
    f->GetNodeValue(i, v);
    nodes.push_back({ v[0], v[4], v[5] });
  }
  return nodes;
}

std::vector<VTKNode> NodesOf(vtkPiecewiseFunction* f)
{
  std::vector<VTKNode> nodes;
  double v[4];
  for (int i = 0; f && i < f->GetSize(); ++i)
  {
    f->GetNodeValue(i, v);
    nodes.push_back({ v[0], v[2], v[3] });
  }
  return nodes;
}

/// True when VTK interpolates linearly between consecutive nodes, which all differ.
bool Linear(const std::vector<VTKNode>& nodes)
{
  for (size_t i = 0; i + 1 < nodes.size(); ++i)
  {
    if (!(nodes[i].X < nodes[i + 1].X) || std::fabs(nodes[i].Midpoint - 0.5) > 1e-12 ||
      !(nodes[i].Sharpness < LinearSharpness))
    {
      return false;
    }
  }
  return true;
}

void AddWithNeighbours(double x, std::vector<double>& out)
{
  out.push_back(std::nextafter(x, -HUGE_VAL));
  out.push_back(x);
  out.push_back(std::nextafter(x, HUGE_VAL));
}

/**
 * Where a modelled VTK function may kink or jump: its nodes and the midpoints of shaped
 * intervals (a kink for midpoints other than 0.5 and for Diverging, which passes through white
 * there; a step for sharpness above 0.99). Where it may jump (Step just above every node, two
 * nodes at one scalar, a step) the neighbouring doubles too, so that the jump's two sides are
 * samples.
 */
void AddBreakpoints(
  const std::vector<VTKNode>& nodes, bool step, bool everyMidpoint, std::vector<double>& out)
{
  for (size_t i = 0; i < nodes.size(); ++i)
  {
    const bool duplicate = i + 1 < nodes.size() && nodes[i + 1].X == nodes[i].X;
    if (step || duplicate)
    {
      AddWithNeighbours(nodes[i].X, out);
    }
    else
    {
      out.push_back(nodes[i].X);
    }
    if (i + 1 < nodes.size() &&
      (everyMidpoint || std::fabs(nodes[i].Midpoint - 0.5) > 1e-12 ||
        !(nodes[i].Sharpness < LinearSharpness)))
    {
      const double m = std::min(std::max(nodes[i].Midpoint, MidpointMargin), 1.0 - MidpointMargin);
      const double x = nodes[i].X + m * (nodes[i + 1].X - nodes[i].X);
      if (nodes[i].Sharpness > 1.0 - LinearSharpness)
      {
        AddWithNeighbours(x, out);
      }
      else
      {
        out.push_back(x);
      }
    }
  }
}

/**
 * VTK's colours of a function with many nodes, each node interval from a copy of its two nodes:
 * vtkColorTransferFunction::GetTable finds a scalar's interval by a scan from the first node,
 * which makes one colour cost as much as the nodes before it. The copy interpolates the same
 * nodes with the same settings, so its colours are the same bits (a log scale takes the whole
 * function's range into account: then the function itself). Scalars on or outside the first
 * node, and every scalar for few nodes, take the function itself.
 */
class IntervalColors
{
public:
  IntervalColors(vtkColorTransferFunction* f)
    : Function(f)
  {
    double v[6];
    for (int i = 0; f->GetScale() == VTK_CTF_LINEAR && f->GetSize() > 8 && i < f->GetSize(); ++i)
    {
      f->GetNodeValue(i, v);
      this->Nodes.push_back({ v[0], v[1], v[2], v[3], v[4], v[5] });
    }
    this->Copies.resize(this->Nodes.size());
  }

  void GetColor(double x, double rgb[3]) const
  {
    // The interval i with X_i < x <= X_i+1, as VTK assigns scalars to node intervals.
    const auto it = std::lower_bound(this->Nodes.begin(), this->Nodes.end(), x,
      [](const std::array<double, 6>& n, double s) { return n[0] < s; });
    if (it == this->Nodes.begin() || it == this->Nodes.end())
    {
      this->Function->GetTable(x, x, 1, rgb);
      return;
    }
    const size_t i = static_cast<size_t>(it - this->Nodes.begin()) - 1;
    auto& copy = this->Copies[i];
    if (!copy)
    {
      const auto& a = this->Nodes[i];
      const auto& b = this->Nodes[i + 1];
      copy = vtkSmartPointer<vtkColorTransferFunction>::New();
      copy->SetColorSpace(this->Function->GetColorSpace());
      copy->SetHSVWrap(this->Function->GetHSVWrap());
      copy->AddRGBPoint(a[0], a[1], a[2], a[3], a[4], a[5]);
      copy->AddRGBPoint(b[0], b[1], b[2], b[3]);
    }
    copy->GetTable(x, x, 1, rgb);
  }

private:
  vtkColorTransferFunction* Function;
  std::vector<std::array<double, 6>> Nodes; // x r g b midpoint sharpness
  mutable std::vector<vtkSmartPointer<vtkColorTransferFunction>> Copies;
};

/**
 * VTK's Lab/CIEDE2000 colours between the nodes from one vtkColorTransferFunction::GetTable per
 * node interval: each table computes the interval's colour path once, where one GetColor
 * computes it again (about 0.1 s). Linear between the table's entries; at the first node,
 * outside the nodes, and for a function with fewer than two nodes, VTK's own colour (no path is
 * computed there).
 */
class CIEDE2000Colors
{
public:
  CIEDE2000Colors(vtkColorTransferFunction* f, const std::vector<VTKNode>& nodes)
    : Function(f)
  {
    for (size_t i = 0; i + 1 < nodes.size(); ++i)
    {
      const double x0 = nodes[i].X, x1 = nodes[i + 1].X;
      if (!(x0 < x1))
      {
        continue;
      }
      // The entries from the double above x0 (VTK gives x0 itself the previous interval's end,
      // or the first node's colour as it is, where the path starts from its gamut-mapped
      // colour) to x1, at the scalars GetTable samples: all in one interval, one path.
      Interval t;
      t.X0 = x0;
      t.X1 = x1;
      const int n = CIEDE2000TableSize + 1;
      const double start = std::nextafter(x0, HUGE_VAL);
      t.X.resize(n);
      t.RGB.resize(3 * n);
      f->GetTable(start, x1, n, t.RGB.data());
      for (int j = 0; j < n; ++j)
      {
        t.X[j] = start + (static_cast<double>(j) / static_cast<double>(n - 1)) * (x1 - start);
      }
      this->Intervals.push_back(std::move(t));
    }
  }

  void GetColor(double x, double rgb[3]) const
  {
    // The interval with X0 < x <= X1, as VTK assigns scalars to node intervals.
    const auto it = std::lower_bound(this->Intervals.begin(), this->Intervals.end(), x,
      [](const Interval& t, double s) { return t.X1 < s; });
    if (it == this->Intervals.end() || !(x > it->X0))
    {
      this->Function->GetTable(x, x, 1, rgb);
      return;
    }
    const auto& xs = it->X;
    const size_t j = std::min<size_t>(
      std::max<size_t>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin(), 1), xs.size() - 1);
    const double w = xs[j] > xs[j - 1] ? (x - xs[j - 1]) / (xs[j] - xs[j - 1]) : 1.0;
    const double u = std::min(std::max(w, 0.0), 1.0);
    for (int c = 0; c < 3; ++c)
    {
      rgb[c] = (1.0 - u) * it->RGB[3 * (j - 1) + c] + u * it->RGB[3 * j + c];
    }
  }

  /// Every table entry: the scalars and VTK's colours there.
  template <class Visit>
  void ForEachEntry(Visit&& visit) const
  {
    for (const Interval& t : this->Intervals)
    {
      for (size_t j = 0; j < t.X.size(); ++j)
      {
        visit(t.X[j], &t.RGB[3 * j]);
      }
    }
  }

private:
  struct Interval
  {
    double X0, X1;
    std::vector<double> X, RGB;
  };
  vtkColorTransferFunction* Function;
  std::vector<Interval> Intervals;
};
} // namespace

void BuildTransferFunction(vtkColorTransferFunction* color, vtkPiecewiseFunction* gray,
  vtkPiecewiseFunction* opacity, double unitDistance, double tolerance, TransferFunction& out)
{
  out.Clear();
  out.SetClamping(true);
  out.SetNanColor(0.0, 0.0, 0.0);
  if (!opacity || opacity->GetSize() == 0)
  {
    out.Finalize();
    return;
  }
  const double unit = unitDistance > 0.0 && std::isfinite(unitDistance) ? unitDistance : 1.0;
  const double tol =
    tolerance > 0.0 && std::isfinite(tolerance) ? tolerance : DefaultTransferFunctionTolerance;
  const std::vector<VTKNode> opacityNodes = NodesOf(opacity);
  const std::vector<VTKNode> colorNodes = color ? NodesOf(color) : NodesOf(gray);
  const bool opacityExact = Linear(opacityNodes) && !opacity->GetUseLogScale();
  bool colorExact = Linear(colorNodes);
  if (color)
  {
    colorExact = colorExact && color->GetColorSpace() == VTK_CTF_RGB &&
      color->GetScale() == VTK_CTF_LINEAR;
  }
  else if (gray)
  {
    colorExact = colorExact && !gray->GetUseLogScale();
  }
  const bool cie = color && !colorExact && color->GetColorSpace() == VTK_CTF_LAB_CIEDE2000;
  std::unique_ptr<CIEDE2000Colors> cieColors;
  std::unique_ptr<IntervalColors> intervalColors;
  if (cie)
  {
    cieColors.reset(new CIEDE2000Colors(color, colorNodes));
  }
  else if (color && !colorExact)
  {
    intervalColors.reset(new IntervalColors(color));
  }
  // VTK's own evaluation: the continuous colour (GetTable ignores a discretizable function's
  // discretization and IndexedLookup), the gray value, or white; the opacity per unit distance.
  auto colorAt = [&](double x, double rgb[3]) {
    if (cieColors)
    {
      cieColors->GetColor(x, rgb);
    }
    else if (intervalColors)
    {
      intervalColors->GetColor(x, rgb);
    }
    else if (color)
    {
      color->GetTable(x, x, 1, rgb);
    }
    else if (gray)
    {
      rgb[0] = rgb[1] = rgb[2] = gray->GetValue(x);
    }
    else
    {
      rgb[0] = rgb[1] = rgb[2] = 1.0;
    }
  };
  const TransferFunctionSource source = [&](double x, double v[4]) {
    colorAt(x, v);
    v[3] = opacity->GetValue(x);
  };

  TransferFunctionModelSettings settings;
  double lo = opacityNodes.front().X, hi = opacityNodes.back().X;
  if (!colorNodes.empty())
  {
    lo = std::min(lo, colorNodes.front().X);
    hi = std::max(hi, colorNodes.back().X);
  }
  settings.Lo = lo;
  settings.Hi = hi;
  settings.Tolerance = tol;
  // The opacity's full scale: the range of its values over [lo, hi].
  double oMin = std::min(opacity->GetValue(lo), opacity->GetValue(hi)), oMax = oMin;
  for (int i = 0; i < opacity->GetSize(); ++i)
  {
    double v[4];
    opacity->GetNodeValue(i, v);
    oMin = std::min(oMin, v[1]);
    oMax = std::max(oMax, v[1]);
  }
  const double oScale = oMax > oMin ? oMax - oMin : std::max(std::fabs(oMax), 0.0);
  settings.FullScale[3] = oScale > 0.0 ? oScale : 1.0;
  for (const auto* nodes : { &opacityNodes, &colorNodes })
  {
    if (!nodes->empty())
    {
      // A function whose range ends inside [lo, hi] may jump to its outside value there.
      AddWithNeighbours(nodes->front().X, settings.Breakpoints);
      AddWithNeighbours(nodes->back().X, settings.Breakpoints);
    }
  }
  if (colorExact)
  {
    std::fill(settings.Exact, settings.Exact + 3, true);
    for (const VTKNode& n : colorNodes)
    {
      settings.ExactNodes.push_back(n.X);
    }
  }
  else
  {
    AddBreakpoints(colorNodes, color && color->GetColorSpace() == VTK_CTF_STEP,
      color && color->GetColorSpace() == VTK_CTF_DIVERGING, settings.Breakpoints);
  }
  if (opacityExact)
  {
    settings.Exact[3] = true;
    for (const VTKNode& n : opacityNodes)
    {
      settings.ExactNodes.push_back(n.X);
    }
  }
  else
  {
    AddBreakpoints(opacityNodes, false, false, settings.Breakpoints);
  }
  if (colorExact && opacityExact)
  {
    settings.Samples = 1; // nothing to fit: the nodes are the model
  }
  if (cieColors)
  {
    std::fill(settings.Resolution, settings.Resolution + 3, CIEDE2000Step);
    // Measured at VTK's own colours, the table's entries.
    cieColors->ForEachEntry([&](double x, const double* rgb) {
      settings.CheckScalars.push_back(x);
      settings.CheckValues.insert(settings.CheckValues.end(), rgb, rgb + 3);
      settings.CheckValues.push_back(opacity->GetValue(x));
    });
  }
  const TransferFunctionModel model = ModelTransferFunction(source, settings);
  if (model.Nodes.empty())
  {
    out.Finalize(); // a non-finite node range
    return;
  }
  for (const auto& n : model.Nodes)
  {
    out.AddNode(n.S, n.Value[0], n.Value[1], n.Value[2], n.Value[3] / unit);
  }
  // The sides: VTK's values beyond the nodes, held from the end node where it has them within
  // the tolerance.
  double error = model.Error;
  auto side = [&](double x, const TransferFunctionModel::Node& end, bool& exactAtEnd) {
    double v[4];
    source(x, v);
    TransferFunction::RangeEnd e;
    e.HoldColor = e.HoldTau = true;
    double colorOff = 0.0;
    for (int c = 0; c < 3; ++c)
    {
      const double d = std::fabs(v[c] - end.Value[c]);
      e.HoldColor = e.HoldColor && d <= (settings.Exact[c] ? 0.0 : model.ChannelTolerance[c]);
      colorOff = std::max(colorOff, d);
      e.Color[c] = v[c];
    }
    const double tauOff = std::fabs(v[3] - end.Value[3]);
    e.HoldTau = tauOff <= (settings.Exact[3] ? 0.0 : model.ChannelTolerance[3]);
    e.Tau = v[3] / unit;
    error = std::max(error, e.HoldColor ? colorOff : 0.0);
    error = std::max(error, e.HoldTau ? tauOff / settings.FullScale[3] : 0.0);
    exactAtEnd = e.HoldColor && e.HoldTau;
    return e;
  };
  bool heldBelow = true, heldAbove = true;
  out.SetBelowRange(side(std::nextafter(lo, -HUGE_VAL), model.Nodes.front(), heldBelow));
  out.SetAboveRange(side(std::nextafter(hi, HUGE_VAL), model.Nodes.back(), heldAbove));
  if (!heldAbove)
  {
    // VTK keeps the last node's value at its scalar; the above side starts one ulp later.
    const auto& last = model.Nodes.back();
    out.AddNode(std::nextafter(last.S, HUGE_VAL), last.Value[0], last.Value[1], last.Value[2],
      last.Value[3] / unit);
  }
  if (color)
  {
    const double* nan = color->GetNanColor();
    out.SetNanColor(nan[0], nan[1], nan[2]);
  }
  out.Finalize();
  out.SetModelError(error);
}

void BuildTransferFunction(vtkVolumeProperty* property, double tolerance, TransferFunction& out)
{
  if (!property)
  {
    out.Clear();
    out.Finalize();
    return;
  }
  const bool rgb = property->GetColorChannels(0) == 3;
  BuildTransferFunction(rgb ? property->GetRGBTransferFunction(0) : nullptr,
    rgb ? nullptr : property->GetGrayTransferFunction(0), property->GetScalarOpacity(0),
    property->GetScalarOpacityUnitDistance(0), tolerance, out);
}

void BuildTransferFunction(vtkVolumeProperty* property, TransferFunction& out)
{
  BuildTransferFunction(property, DefaultTransferFunctionTolerance, out);
}

} // namespace bridge
} // namespace tetspan
