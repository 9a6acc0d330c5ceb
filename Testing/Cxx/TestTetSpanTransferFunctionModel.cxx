// SPDX-License-Identifier: BSD-3-Clause
// tetspan::bridge::BuildTransferFunction against VTK's own evaluation
// (vtkColorTransferFunction::GetColor, vtkPiecewiseFunction::GetValue / unit distance) at random
// scalars inside and outside the nodes' range, at every node and at its neighbouring doubles:
// every colour space (RGB, HSV with and without HSVWrap, Lab, Diverging, Lab/CIEDE2000, Step),
// ParaView-like maps (Cool to Warm, a 256-node Viridis-like map, Jet), opacity ramps, edited
// opacities and shaped ones (midpoint, sharpness, a step) over a wider range than the colours,
// each function's Clamping on and off, the below- and above-range colours, a gray function.
// Each model stays within the tolerance (Lab/CIEDE2000: plus 1.5 of VTK's 8-bit steps), reports
// the error these points measure, keeps a linear function's nodes exactly (error 0), and gives
// NaN the NaN colour with tau 0. Prints the node counts, errors and build times of the
// ParaView-like maps at the default tolerance.
#include "TetSpanTestChecks.h"
#include "TetSpanTransferFunction.h"
#include "TetSpanVTKBridge.h"

#include "vtkColorTransferFunction.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkSmartPointer.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace
{
using tetspan::TransferFunction;
using Points = std::vector<std::array<double, 4>>; // x r g b

Points CoolToWarm()
{
  return { { 0.0, 0.23, 0.299, 0.754 }, { 0.5, 0.865, 0.865, 0.865 },
    { 1.0, 0.706, 0.016, 0.150 } };
}

/// 256 nodes on a polynomial fit of matplotlib's viridis (as ParaView's 256-node preset).
Points ViridisLike()
{
  const double c[7][3] = { { 0.2777273272234177, 0.005407344544966578, 0.3340998053353061 },
    { 0.1050930431085774, 1.404613529898575, 1.384590162594685 },
    { -0.3308618287255563, 0.214847559468213, 0.09509516302823659 },
    { -4.634230498983486, -5.799100973351585, -19.33244095627987 },
    { 6.228269936347081, 14.17993336680509, 56.69055260068105 },
    { 4.776384997670288, -13.74514537774601, -65.35303263337234 },
    { -5.435455855934631, 4.645852612178535, 26.3124352495832 } };
  Points p;
  for (int i = 0; i < 256; ++i)
  {
    const double t = i / 255.0;
    std::array<double, 4> n = { t, 0, 0, 0 };
    for (int k = 0; k < 3; ++k)
    {
      double v = c[6][k];
      for (int d = 5; d >= 0; --d)
      {
        v = c[d][k] + t * v;
      }
      n[k + 1] = std::min(std::max(v, 0.0), 1.0);
    }
    p.push_back(n);
  }
  return p;
}

/// ParaView's "Jet" preset (RGB), mapped onto [0, 1].
Points Jet()
{
  const double v[7][4] = { { -1, 0, 0, 0.5625 }, { -0.777778, 0, 0, 1 }, { -0.269841, 0, 1, 1 },
    { -0.015873, 0.5, 1, 0.5 }, { 0.238095, 1, 1, 0 }, { 0.746032, 1, 0, 0 }, { 1, 0.5, 0, 0 } };
  Points p;
  for (const auto& n : v)
  {
    p.push_back({ 0.5 * (n[0] + 1.0), n[1], n[2], n[3] });
  }
  return p;
}

Points ThreeNodeRGB()
{
  return { { 0.0, 0.0, 0.0, 1.0 }, { 0.5, 1.0, 1.0, 1.0 }, { 1.0, 1.0, 0.0, 0.0 } };
}

vtkSmartPointer<vtkColorTransferFunction> MakeColor(const Points& points, int space)
{
  auto f = vtkSmartPointer<vtkColorTransferFunction>::New();
  f->SetColorSpace(space == -1 ? VTK_CTF_HSV : space);
  f->SetHSVWrap(space == -1 ? 1 : 0); // -1: HSV with HSVWrap
  for (const auto& n : points)
  {
    f->AddRGBPoint(n[0], n[1], n[2], n[3]);
  }
  return f;
}

/// The opacities: a ramp, a linear one edited node by node, and a shaped one (a midpoint kink,
/// a Hermite curve, a step) over a wider range than the colours' [0, 1].
enum class OpacityKind
{
  Ramp,
  Edited,
  Shaped
};

vtkSmartPointer<vtkPiecewiseFunction> MakeOpacity(OpacityKind kind)
{
  auto f = vtkSmartPointer<vtkPiecewiseFunction>::New();
  switch (kind)
  {
    case OpacityKind::Ramp:
      f->AddPoint(0.0, 0.0);
      f->AddPoint(1.0, 0.8);
      break;
    case OpacityKind::Edited:
      f->AddPoint(0.0, 0.1);
      f->AddPoint(0.2, 0.6);
      f->AddPoint(0.45, 0.05);
      f->AddPoint(0.7, 0.9);
      f->AddPoint(1.0, 0.3);
      break;
    case OpacityKind::Shaped:
      f->AddPoint(-0.1, 0.2, 0.3, 0.0);
      f->AddPoint(0.3, 0.9, 0.5, 0.6);
      f->AddPoint(0.55, 0.1, 0.4, 1.0);
      f->AddPoint(0.8, 0.7, 0.5, 0.0);
      f->AddPoint(1.15, 0.4);
      break;
  }
  return f;
}

/// The opacity's full scale as the bridge takes it: the range of its values over [lo, hi].
double OpacityScale(vtkPiecewiseFunction* f, double lo, double hi)
{
  double mn = std::min(f->GetValue(lo), f->GetValue(hi)), mx = mn;
  for (int i = 0; i < f->GetSize(); ++i)
  {
    double v[4];
    f->GetNodeValue(i, v);
    mn = std::min(mn, v[1]);
    mx = std::max(mx, v[1]);
  }
  return mx > mn ? mx - mn : 1.0;
}

struct Errors
{
  double Color = 0.0, Opacity = 0.0; // colour absolute, opacity as a fraction of its scale
  double Max() const { return std::max(this->Color, this->Opacity); }
};

struct Case
{
  std::string Name;
  vtkColorTransferFunction* Color = nullptr;
  vtkPiecewiseFunction* Gray = nullptr;
  vtkPiecewiseFunction* Opacity = nullptr;
  double Tolerance = tetspan::DefaultTransferFunctionTolerance;
  bool ColorLinear = false, OpacityLinear = false;
};

/// The scalars to compare at: random ones over the range and a quarter of it beyond each end,
/// every node of the VTK functions and of the model, each with its neighbouring doubles.
std::vector<double> ComparisonScalars(const Case& c, const TransferFunction& tf, double lo,
  double hi, int count)
{
  std::mt19937_64 rng(2024);
  const double span = hi - lo;
  std::uniform_real_distribution<double> u(lo - 0.25 * span, hi + 0.25 * span);
  std::vector<double> xs;
  for (int i = 0; i < count; ++i)
  {
    xs.push_back(u(rng));
  }
  auto withNeighbours = [&](double x) {
    xs.push_back(std::nextafter(x, -HUGE_VAL));
    xs.push_back(x);
    xs.push_back(std::nextafter(x, HUGE_VAL));
  };
  double v[6];
  for (int i = 0; c.Color && i < c.Color->GetSize(); ++i)
  {
    c.Color->GetNodeValue(i, v);
    withNeighbours(v[0]);
  }
  for (vtkPiecewiseFunction* f : { c.Gray, c.Opacity })
  {
    for (int i = 0; f && i < f->GetSize(); ++i)
    {
      f->GetNodeValue(i, v);
      withNeighbours(v[0]);
    }
  }
  for (const auto& n : tf.GetNodes())
  {
    withNeighbours(n.S);
  }
  std::sort(xs.begin(), xs.end());
  return xs;
}

/// VTK's colours at ascending scalars xs. Lab/CIEDE2000 recomputes its colour path on every
/// GetColor (about 0.1 s); one GetTable per node interval holds the same values at uniform
/// scalars, so those are compared instead there (none of them where the model was measured).
void VTKColors(const Case& c, std::vector<double>& xs, std::vector<double>& rgb)
{
  rgb.clear();
  if (c.Color && c.Color->GetColorSpace() == VTK_CTF_LAB_CIEDE2000 && c.Color->GetSize() > 1)
  {
    std::vector<double> kept;
    double a[6], b[6];
    for (int i = 0; i + 1 < c.Color->GetSize(); ++i)
    {
      c.Color->GetNodeValue(i, a);
      c.Color->GetNodeValue(i + 1, b);
      const int n = 389; // prime, unlike the bridge's table size
      const double h = (b[0] - a[0]) / n, start = a[0] + 0.37 * h, end = b[0] - 0.29 * h;
      std::vector<double> table(3 * n);
      c.Color->GetTable(start, end, n, table.data());
      for (int j = 0; j < n; ++j)
      {
        kept.push_back(start + (static_cast<double>(j) / (n - 1)) * (end - start));
        rgb.insert(rgb.end(), &table[3 * j], &table[3 * j] + 3);
      }
    }
    double range[2];
    c.Color->GetRange(range);
    for (const double x : xs)
    {
      if (x < range[0] || x > range[1])
      {
        double v[3];
        c.Color->GetColor(x, v); // outside the nodes: no colour path
        kept.push_back(x);
        rgb.insert(rgb.end(), v, v + 3);
      }
    }
    xs.swap(kept);
    return;
  }
  for (const double x : xs)
  {
    double v[3] = { 1.0, 1.0, 1.0 };
    if (c.Color)
    {
      c.Color->GetColor(x, v);
    }
    else if (c.Gray)
    {
      v[0] = v[1] = v[2] = c.Gray->GetValue(x);
    }
    rgb.insert(rgb.end(), v, v + 3);
  }
}

Errors Compare(const Case& c, const TransferFunction& tf, double unit, double opacityScale,
  const std::vector<double>& xs, const std::vector<double>& rgb)
{
  Errors e;
  for (size_t i = 0; i < xs.size(); ++i)
  {
    double v[4];
    tf.Evaluate(xs[i], v);
    for (int k = 0; k < 3; ++k)
    {
      e.Color = std::max(e.Color, std::fabs(v[k] - rgb[3 * i + k]));
    }
    const double tau = c.Opacity->GetValue(xs[i]) / unit;
    e.Opacity = std::max(e.Opacity, std::fabs(v[3] - tau) * unit / opacityScale);
  }
  return e;
}

struct Result
{
  size_t Nodes = 0;
  double Reported = 0.0;
  Errors Measured;
  double Seconds = 0.0;
};

Result RunCase(const Case& c, bool verbose)
{
  const int failuresBefore = tetspan_test::Failures();
  const double unit = 0.5;
  TransferFunction tf;
  const auto t0 = std::chrono::steady_clock::now();
  tetspan::bridge::BuildTransferFunction(c.Color, c.Gray, c.Opacity, unit, c.Tolerance, tf);
  Result r;
  r.Seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.Nodes = tf.GetNodes().size();
  r.Reported = tf.GetModelError();
  double lo = c.Opacity->GetRange()[0], hi = c.Opacity->GetRange()[1];
  vtkPiecewiseFunction* grayOrNull = c.Color ? nullptr : c.Gray;
  if (c.Color && c.Color->GetSize() > 0)
  {
    lo = std::min(lo, c.Color->GetRange()[0]);
    hi = std::max(hi, c.Color->GetRange()[1]);
  }
  else if (grayOrNull && grayOrNull->GetSize() > 0)
  {
    lo = std::min(lo, grayOrNull->GetRange()[0]);
    hi = std::max(hi, grayOrNull->GetRange()[1]);
  }
  // Fewer random scalars for the matrix of cases: VTK finds a scalar's colour by a scan of the
  // nodes, 256 of them for the Viridis-like map.
  std::vector<double> xs = ComparisonScalars(c, tf, lo, hi, verbose ? 20000 : 4000), rgb;
  VTKColors(c, xs, rgb);
  r.Measured = Compare(c, tf, unit, OpacityScale(c.Opacity, lo, hi), xs, rgb);
  const bool cie = c.Color && c.Color->GetColorSpace() == VTK_CTF_LAB_CIEDE2000;
  const double allowedColor = c.Tolerance + (cie ? 1.5 / 255 : 0.0);
  const bool exact = c.ColorLinear && c.OpacityLinear;
  if (verbose || r.Measured.Color > allowedColor || r.Measured.Opacity > c.Tolerance)
  {
    std::printf("  %-48s %5zu nodes, error %.3g reported, %.3g measured (colour %.3g, opacity "
                "%.3g), %.2f ms\n",
      c.Name.c_str(), r.Nodes, r.Reported, r.Measured.Max(), r.Measured.Color, r.Measured.Opacity,
      1e3 * r.Seconds);
  }
  TETSPAN_CHECK(r.Measured.Color <= allowedColor);
  TETSPAN_CHECK(r.Measured.Opacity <= c.Tolerance);
  TETSPAN_CHECK(r.Reported <= std::max(allowedColor, c.Tolerance));
  // The reported error is the largest one measured: the comparison points find no more than
  // it (they lie between the bridge's check points, where the error varies by a small fraction
  // of the tolerance), and do find it where it is the fit's (not the quantization's).
  TETSPAN_CHECK(r.Measured.Max() <= r.Reported + 0.05 * c.Tolerance + (cie ? 1.0 / 255 : 0.0));
  if (!cie)
  {
    TETSPAN_CHECK(r.Measured.Max() >= r.Reported - 0.05 * c.Tolerance);
  }
  if (exact)
  {
    TETSPAN_CHECK(r.Reported == 0.0);
    TETSPAN_CHECK(r.Measured.Max() <= 1e-12);
  }
  if (c.OpacityLinear)
  {
    // Every opacity node is a node of the model, and the opacity is VTK's.
    TETSPAN_CHECK(r.Measured.Opacity <= 1e-12);
    size_t found = 0;
    for (int i = 0; i < c.Opacity->GetSize(); ++i)
    {
      double v[4];
      c.Opacity->GetNodeValue(i, v);
      found += std::any_of(tf.GetNodes().begin(), tf.GetNodes().end(),
        [&](const TransferFunction::Node& n) { return n.S == v[0]; });
    }
    TETSPAN_CHECK(found == static_cast<size_t>(c.Opacity->GetSize()));
  }
  if (c.ColorLinear)
  {
    TETSPAN_CHECK(r.Measured.Color <= 1e-12);
  }
  // NaN: the colour function's NaN colour, transparent.
  double v[4];
  tf.Evaluate(NAN, v);
  const double* nan = c.Color ? c.Color->GetNanColor() : nullptr;
  TETSPAN_CHECK(v[3] == 0.0);
  TETSPAN_CHECK(!nan || (v[0] == nan[0] && v[1] == nan[1] && v[2] == nan[2]));
  if (tetspan_test::Failures() != failuresBefore)
  {
    std::fprintf(stderr, "  ^ in case %s: %zu nodes, error %.3g reported, %.3g measured\n",
      c.Name.c_str(), r.Nodes, r.Reported, r.Measured.Max());
  }
  return r;
}

/// The node counts of linear functions: their nodes, merged, and no more.
void TestExactNodeCounts()
{
  auto color = MakeColor(Jet(), VTK_CTF_RGB);
  auto opacity = MakeOpacity(OpacityKind::Edited);
  TransferFunction tf;
  tetspan::bridge::BuildTransferFunction(color, nullptr, opacity, 1.0, 1.0 / 1024, tf);
  std::vector<double> xs;
  double v[6];
  for (int i = 0; i < color->GetSize(); ++i)
  {
    color->GetNodeValue(i, v);
    xs.push_back(v[0]);
  }
  for (int i = 0; i < opacity->GetSize(); ++i)
  {
    opacity->GetNodeValue(i, v);
    xs.push_back(v[0]);
  }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::printf("Jet (RGB) with an edited opacity: %zu nodes for %zu distinct node scalars, error "
              "%g\n",
    tf.GetNodes().size(), xs.size(), tf.GetModelError());
  TETSPAN_CHECK(tf.GetNodes().size() == xs.size());
  TETSPAN_CHECK(tf.GetModelError() == 0.0);
  TETSPAN_CHECK(tf.GetClamping());
  // Through the volume property, with the default tolerance.
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  TransferFunction viaProperty;
  tetspan::bridge::BuildTransferFunction(property, viaProperty);
  TETSPAN_CHECK(viaProperty.GetNodes().size() == xs.size());
}
} // namespace

int TestTetSpanTransferFunctionModel(int, char*[])
{
  // The ParaView-like maps at the default tolerance, with a ramp of opacity.
  std::printf("ParaView-like maps, opacity ramp, default tolerance 1/1024:\n");
  struct Named
  {
    const char* Name;
    Points P;
    int Space;
  } maps[] = { { "Cool to Warm (Diverging)", CoolToWarm(), VTK_CTF_DIVERGING },
    { "Viridis-like, 256 nodes (Diverging)", ViridisLike(), VTK_CTF_DIVERGING },
    { "Jet (RGB)", Jet(), VTK_CTF_RGB }, { "3-node RGB", ThreeNodeRGB(), VTK_CTF_RGB } };
  auto ramp = MakeOpacity(OpacityKind::Ramp);
  for (const auto& m : maps)
  {
    auto color = MakeColor(m.P, m.Space);
    Case c;
    c.Name = m.Name;
    c.Color = color;
    c.Opacity = ramp;
    c.ColorLinear = m.Space == VTK_CTF_RGB;
    c.OpacityLinear = true;
    RunCase(c, true);
    // The build time: the median of 7 builds.
    std::vector<double> times;
    for (int k = 0; k < 7; ++k)
    {
      times.push_back(RunCase(c, false).Seconds);
    }
    std::sort(times.begin(), times.end());
    std::printf("  %-48s build time (median of 7) %.2f ms\n", m.Name, 1e3 * times[3]);
  }
  std::printf("Cool to Warm at other tolerances:\n");
  for (const double tol : { 1.0 / 128, 1.0 / 8192 })
  {
    auto color = MakeColor(CoolToWarm(), VTK_CTF_DIVERGING);
    Case c;
    c.Name = "Cool to Warm, tolerance 1/" + std::to_string(static_cast<int>(1.0 / tol));
    c.Color = color;
    c.Opacity = ramp;
    c.OpacityLinear = true;
    c.Tolerance = tol;
    RunCase(c, true);
  }

  // Every colour space, map, opacity shape, clamping of each function, range colours.
  std::printf("every colour space x map x opacity x clamping x range colours:\n");
  const struct
  {
    int Space;
    const char* Name;
  } spaces[] = { { VTK_CTF_RGB, "RGB" }, { VTK_CTF_HSV, "HSV" }, { -1, "HSV wrap" },
    { VTK_CTF_LAB, "Lab" }, { VTK_CTF_DIVERGING, "Diverging" },
    { VTK_CTF_LAB_CIEDE2000, "Lab/CIEDE2000" }, { VTK_CTF_STEP, "Step" } };
  int cases = 0;
  for (const auto& space : spaces)
  {
    const bool cie = space.Space == VTK_CTF_LAB_CIEDE2000;
    for (const auto& m : maps)
    {
      if (cie && m.P != CoolToWarm())
      {
        continue; // VTK computes a colour path per node interval, 0.1 s each
      }
      for (const OpacityKind kind : { OpacityKind::Ramp, OpacityKind::Edited, OpacityKind::Shaped })
      {
        // Lab/CIEDE2000: all clamped; the colour's off; the opacity's off with range colours.
        const std::vector<int> variants =
          cie ? std::vector<int>{ 0, 1, 6 } : std::vector<int>{ 0, 1, 2, 3, 4, 5, 6, 7 };
        for (const int variant : variants)
        {
          auto color = MakeColor(m.P, space.Space);
          auto opacity = MakeOpacity(kind);
          color->SetClamping((variant & 1) == 0);
          opacity->SetClamping((variant & 2) == 0);
          if (variant & 4)
          {
            color->SetUseBelowRangeColor(1);
            color->SetBelowRangeColor(0.1, 0.9, 0.3);
            color->SetUseAboveRangeColor(1);
            color->SetAboveRangeColor(0.8, 0.2, 0.6);
          }
          color->SetNanColor(0.25, 0.5, 0.75);
          Case c;
          const char* shape =
            kind == OpacityKind::Ramp ? "ramp" : kind == OpacityKind::Edited ? "edited" : "shaped";
          c.Name = std::string(space.Name) + ", " + m.Name + ", opacity " + shape +
            ", clamping " + ((variant & 1) ? "off" : "on") + "/" + ((variant & 2) ? "off" : "on") +
            ((variant & 4) ? ", range colours" : "");
          c.Color = color;
          c.Opacity = opacity;
          c.ColorLinear = space.Space == VTK_CTF_RGB;
          c.OpacityLinear = kind != OpacityKind::Shaped;
          RunCase(c, false);
          ++cases;
        }
      }
    }
  }
  std::printf("  %d cases compared\n", cases);

  // A gray function, linear and shaped.
  for (const bool shaped : { false, true })
  {
    vtkNew<vtkPiecewiseFunction> gray;
    gray->AddPoint(0.0, 0.2, 0.5, shaped ? 0.7 : 0.0);
    gray->AddPoint(0.6, 0.9, shaped ? 0.2 : 0.5, 0.0);
    gray->AddPoint(1.0, 0.4);
    auto opacity = MakeOpacity(OpacityKind::Edited);
    Case c;
    c.Name = shaped ? "gray, shaped" : "gray, linear";
    c.Gray = gray;
    c.Opacity = opacity;
    c.ColorLinear = !shaped;
    c.OpacityLinear = true;
    RunCase(c, true);
  }
  // No colour function: white.
  {
    auto opacity = MakeOpacity(OpacityKind::Shaped);
    Case c;
    c.Name = "no colour function, shaped opacity";
    c.Opacity = opacity;
    c.ColorLinear = true;
    RunCase(c, true);
  }
  TestExactNodeCounts();
  return tetspan_test::TestResult("TestTetSpanTransferFunctionModel");
}
