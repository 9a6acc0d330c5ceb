// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanVTKBridge.h"

#include "TetSpanScene.h"
#include "TetSpanTransferFunction.h"
#include "TetSpanTransferFunctionModel.h"
#include "TetSpanTypes.h"

#include "vtkArrayDispatch.h"
#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkDataArrayRange.h"
#include "vtkIdTypeArray.h"
#include "vtkMatrix4x4.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPoints.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <vector>

namespace tetspan
{
namespace bridge
{

std::shared_ptr<Mesh> BuildMesh(vtkUnstructuredGrid* grid, int numThreads, std::string* error)
{
  auto fail = [&](const std::string& why) -> std::shared_ptr<Mesh> {
    if (error)
    {
      *error = why;
    }
    return nullptr;
  };
  if (!grid)
  {
    return fail("no input grid");
  }
  const vtkIdType numPoints = grid->GetNumberOfPoints();
  const vtkIdType numCells = grid->GetNumberOfCells();
  if (numPoints == 0 || numCells == 0 || !grid->GetPoints())
  {
    return fail("the input grid is empty");
  }
  vtkCellArray* cells = grid->GetCells();
  std::vector<int64_t> tets(4 * static_cast<size_t>(numCells));
  vtkIdType nonTets = 0;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    cells->GetCellAtId(c, npts, pts);
    if (grid->GetCellType(c) != VTK_TETRA || npts != 4)
    {
      ++nonTets;
      continue;
    }
    for (int k = 0; k < 4; ++k)
    {
      tets[4 * c + k] = pts[k];
    }
  }
  if (nonTets)
  {
    return fail(std::to_string(nonTets) + " of " + std::to_string(numCells) +
      " cells are not linear tetrahedra; split them first (vtkTetSpanTetrahedralConnectivity or "
      "vtkDataSetTriangleFilter)");
  }
  std::vector<double> points(3 * static_cast<size_t>(numPoints));
  for (vtkIdType i = 0; i < numPoints; ++i)
  {
    grid->GetPoints()->GetPoint(i, &points[3 * i]);
  }
  // Reuse the adjacency of vtkTetSpanTetrahedralConnectivity when it is there.
  std::vector<int64_t> nb;
  std::vector<uint8_t> nbf;
  auto* nbArray = vtkIdTypeArray::SafeDownCast(grid->GetCellData()->GetArray("TetSpanNeighbors"));
  auto* nbfArray =
    vtkUnsignedCharArray::SafeDownCast(grid->GetCellData()->GetArray("TetSpanNeighborFaces"));
  if (nbArray && nbfArray && nbArray->GetNumberOfComponents() == 4 &&
    nbfArray->GetNumberOfComponents() == 4 && nbArray->GetNumberOfTuples() == numCells &&
    nbfArray->GetNumberOfTuples() == numCells)
  {
    nb.assign(nbArray->GetPointer(0), nbArray->GetPointer(0) + 4 * numCells);
    nbf.assign(nbfArray->GetPointer(0), nbfArray->GetPointer(0) + 4 * numCells);
  }
  auto mesh = std::make_shared<Mesh>();
  std::string why;
  if (!mesh->Build(points.data(), numPoints, tets.data(), numCells,
        nb.empty() ? nullptr : nb.data(), nbf.empty() ? nullptr : nbf.data(), numThreads, &why))
  {
    return fail(why);
  }
  return mesh;
}

namespace
{
/// vtkArrayDispatch worker: one component of every tuple, or the Euclidean norm of every tuple
/// (Component < 0), converted to double.
struct CopyComponentWorker
{
  int Component;
  double* Out;

  template <class ArrayT>
  void operator()(ArrayT* array) const
  {
    double* out = this->Out;
    if (this->Component >= 0)
    {
      for (const auto tuple : vtk::DataArrayTupleRange(array))
      {
        *out++ = static_cast<double>(tuple[this->Component]);
      }
      return;
    }
    for (const auto tuple : vtk::DataArrayTupleRange(array))
    {
      double sum = 0.0;
      for (const auto v : tuple)
      {
        sum += static_cast<double>(v) * static_cast<double>(v);
      }
      *out++ = std::sqrt(sum);
    }
  }
};
}

bool CopyScalars(vtkDataArray* array, int component, std::vector<double>& out)
{
  if (!array || component < MagnitudeComponent || component >= array->GetNumberOfComponents())
  {
    return false;
  }
  out.resize(static_cast<size_t>(array->GetNumberOfTuples()));
  CopyComponentWorker worker{ component, out.data() };
  // Arrays outside the dispatch list (e.g. implicit arrays) go through the generic range.
  if (!vtkArrayDispatch::Dispatch::Execute(array, worker))
  {
    worker(array);
  }
  return true;
}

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

bool CameraFromVTK(vtkRenderer* renderer, vtkVolume* volume, int width, int height,
  bool vtkPixelCorners, Camera& out, std::string* error)
{
  vtkCamera* cam = renderer ? renderer->GetActiveCamera() : nullptr;
  if (!cam || width <= 0 || height <= 0)
  {
    if (error)
    {
      *error = "no camera or empty image";
    }
    return false;
  }
  int vw, vh;
  renderer->GetTiledSize(&vw, &vh);
  const double aspect = vh > 0 ? double(vw) / double(vh) : 1.0;
  vtkMatrix4x4* view = cam->GetViewTransformMatrix();
  vtkNew<vtkMatrix4x4> model;
  if (volume)
  {
    volume->GetMatrix(model);
  }
  vtkNew<vtkMatrix4x4> eyeFromModel;
  vtkMatrix4x4::Multiply4x4(view, model, eyeFromModel);
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      out.EyeFromWorld[4 * r + c] = eyeFromModel->GetElement(r, c);
    }
  }
  out.Width = width;
  out.Height = height;
  const double* wc = cam->GetWindowCenter();
  // Ray i at viewport fraction i / width (VTK's corner convention) or (i + 1/2) / width.
  const double offset = vtkPixelCorners ? 0.5 : 0.0;
  out.Cx = 0.5 * width * (1.0 - wc[0]) + offset;
  out.Cy = 0.5 * height * (1.0 - wc[1]) + offset;
  if (cam->GetParallelProjection())
  {
    const double scale = cam->GetParallelScale();
    out.Perspective = false;
    out.Fx = 0.5 * width / (scale * aspect);
    out.Fy = 0.5 * height / scale;
    out.NearDepth = -1e300;
  }
  else
  {
    const double halfAngle = 0.5 * cam->GetViewAngle() * 3.14159265358979323846 / 180.0;
    const double t = std::tan(halfAngle);
    out.Perspective = true;
    if (cam->GetUseHorizontalViewAngle())
    {
      out.Fx = 0.5 * width / t;
      out.Fy = 0.5 * height * aspect / t;
    }
    else
    {
      out.Fx = 0.5 * width / (t * aspect);
      out.Fy = 0.5 * height / t;
    }
    out.NearDepth = 1e-9 * std::max(1e-300, cam->GetDistance());
  }
  if (!(out.Fx > 0) || !(out.Fy > 0) || !std::isfinite(out.Fx) || !std::isfinite(out.Fy))
  {
    if (error)
    {
      *error = "degenerate camera projection";
    }
    return false;
  }
  return true;
}

namespace
{
/// Window depth in [0, 1] -> depth along the view direction (world units).
double WindowDepthToViewDepth(double zb, vtkCamera* cam)
{
  const double* range = cam->GetClippingRange();
  const double n = range[0], f = range[1];
  if (cam->GetParallelProjection())
  {
    return n + zb * (f - n);
  }
  const double ndc = 2.0 * zb - 1.0;
  return 2.0 * f * n / ((f + n) - ndc * (f - n));
}
}

void DepthLimitsFromWindowDepth(const float* zbuffer, int bufferWidth, int bufferHeight,
  float raySpacing, vtkCamera* camera, int width, int height, std::vector<float>& out)
{
  out.resize(static_cast<size_t>(width) * height);
  for (int j = 0; j < height; ++j)
  {
    // float products, as the ray caster takes its z-buffer samples.
    const int zy = std::min(bufferHeight - 1, static_cast<int>(j * raySpacing));
    for (int i = 0; i < width; ++i)
    {
      const int zx = std::min(bufferWidth - 1, static_cast<int>(i * raySpacing));
      const float zb = zbuffer[static_cast<size_t>(zy) * bufferWidth + zx];
      out[static_cast<size_t>(j) * width + i] = zb >= 1.0f
        ? std::numeric_limits<float>::infinity()
        : static_cast<float>(WindowDepthToViewDepth(zb, camera));
    }
  }
}

bool DepthLimitsFromRenderer(
  vtkRenderer* renderer, float raySpacing, int width, int height, std::vector<float>& out)
{
  vtkRenderWindow* window = renderer ? renderer->GetRenderWindow() : nullptr;
  if (!window || width <= 0 || height <= 0)
  {
    return false;
  }
  int vw, vh;
  renderer->GetTiledSize(&vw, &vh);
  const double* vp = renderer->GetViewport();
  const int* winSize = window->GetActualSize();
  const int x0 = static_cast<int>(vp[0] * winSize[0]);
  const int y0 = static_cast<int>(vp[1] * winSize[1]);
  std::unique_ptr<float[]> zbuffer(window->GetZbufferData(x0, y0, x0 + vw - 1, y0 + vh - 1));
  if (!zbuffer)
  {
    return false;
  }
  DepthLimitsFromWindowDepth(
    zbuffer.get(), vw, vh, raySpacing, renderer->GetActiveCamera(), width, height, out);
  return true;
}

void PackTextureRGBA8(const Image& image, std::vector<unsigned char>& texture, int textureSize[2])
{
  const size_t count = 4 * static_cast<size_t>(image.Width) * image.Height;
  textureSize[0] = image.Width;
  textureSize[1] = image.Height;
  texture.resize(count);
  const float* src = image.RGBA.data();
  unsigned char* dst = texture.data();
  for (size_t k = 0; k < count; ++k)
  {
    // Rounded to the nearest 8-bit value; NaN (never produced) would give 0.
    const float v = src[k] > 0.0f ? (src[k] < 1.0f ? src[k] : 1.0f) : 0.0f;
    dst[k] = static_cast<unsigned char>(v * 255.0f + 0.5f);
  }
}

} // namespace bridge
} // namespace tetspan
