// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanRenderOptionTable.h"

#include "TetSpanRenderTransferFunction.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace tetspan
{
namespace tools
{
namespace
{
using Options = RenderToolOptions;

OptionSpec Switch(const char* flag, bool Options::*member, std::string help)
{
  return OptionSpec{ flag, flag, std::move(help), member, nullptr, nullptr };
}

OptionSpec Value(const char* flag, const char* shown, std::string help, OptionSetter set,
  const char* missing = nullptr)
{
  return OptionSpec{ flag, shown, std::move(help), nullptr, std::move(set), missing };
}

const struct
{
  const char* Key;
  VTKMapper Mapper;
} VTKMapperKeys[] = { { "vtk-bunyk", VTKMapper::Bunyk },
  { "vtk-bunyk-linear", VTKMapper::BunykLinear }, { "vtk-zsweep", VTKMapper::ZSweep },
  { "vtk-pt", VTKMapper::ProjectedTetrahedra } };

bool ParseDouble(const std::string& s, double& v)
{
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return !s.empty() && end && *end == '\0' && std::isfinite(v);
}

bool ParseInt(const std::string& s, int& v)
{
  char* end = nullptr;
  const long l = std::strtol(s.c_str(), &end, 10);
  v = static_cast<int>(l);
  return !s.empty() && end && *end == '\0' && l >= -(1L << 30) && l <= (1L << 30);
}

std::vector<std::string> Split(const std::string& s, char sep)
{
  std::vector<std::string> parts;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep))
  {
    parts.push_back(item);
  }
  return parts;
}

/// A core algorithm's key exactly as the vocabulary spells it: the name given is reported back
/// as the statistics' "algorithm", which scripts compare with the keys.
bool ParseCoreAlgorithmKey(const std::string& text, tetspan::Algorithm& out)
{
  tetspan::Algorithm a;
  if (!tetspan::ParseAlgorithm(text, a) || text != tetspan::AlgorithmKey(a))
  {
    return false;
  }
  out = a;
  return true;
}

std::string SetAlgorithm(const std::string& v, Options& o)
{
  VTKMapper mapper = VTKMapper::None;
  for (const auto& m : VTKMapperKeys)
  {
    mapper = v == m.Key ? m.Mapper : mapper;
  }
  if (mapper == VTKMapper::None && !ParseCoreAlgorithmKey(v, o.Method))
  {
    return "unknown --algorithm '" + v + "'";
  }
  o.Mapper = mapper;
  o.Algorithm = v;
  return "";
}

std::string SetSampling(const std::string& v, Options& o)
{
  const std::string error = "--sampling must be midpoint, equidistant:DT (DT > 0) or exact";
  const std::string equidistant =
    std::string(tetspan::SamplingModeKey(tetspan::SamplingMode::Equidistant)) + ":";
  tetspan::SamplingMode mode;
  if (v.rfind(equidistant, 0) == 0)
  {
    if (!ParseDouble(v.substr(equidistant.size()), o.SampleDistance) || o.SampleDistance <= 0)
    {
      return error;
    }
    mode = tetspan::SamplingMode::Equidistant;
  }
  // Equidistant needs its step, so only midpoint and exact stand alone.
  else if (!tetspan::ParseSamplingMode(v, mode) || mode == tetspan::SamplingMode::Equidistant ||
    v != tetspan::SamplingModeKey(mode))
  {
    return error;
  }
  o.Sampling = mode;
  o.SamplingText = v;
  return "";
}

std::string SetSize(const std::string& v, Options& o)
{
  const auto parts = Split(v, 'x');
  if (parts.size() != 2 || !ParseInt(parts[0], o.Width) || !ParseInt(parts[1], o.Height) ||
    o.Width < 1 || o.Height < 1 || o.Width > 16384 || o.Height > 16384)
  {
    return "--size must be WxH with 1 <= W, H <= 16384";
  }
  return "";
}

std::string SetCrop(const std::string& v, Options& o)
{
  const auto parts = Split(v, ',');
  bool ok = parts.size() == 6;
  for (size_t k = 0; ok && k < 6; ++k)
  {
    ok = ParseDouble(parts[k], o.CropBounds[k]);
  }
  for (int k = 0; ok && k < 3; ++k)
  {
    ok = o.CropBounds[2 * k] <= o.CropBounds[2 * k + 1];
  }
  if (!ok)
  {
    return "--crop must be XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX with each minimum at most its maximum";
  }
  o.Crop = true;
  return "";
}

std::string SetView(const std::string& v, Options& o)
{
  const auto parts = Split(v, ',');
  if (parts.size() != 3 || !ParseDouble(parts[0], o.View[0]) ||
    !ParseDouble(parts[1], o.View[1]) || !ParseDouble(parts[2], o.View[2]))
  {
    return "--view must be THETA,PHI,OMEGA in degrees";
  }
  return "";
}

std::string SetTetrahedra(const std::string& v, Options& o)
{
  if (v != "five" && v != "six" && v != "5" && v != "6")
  {
    return "--tetrahedra must be five or six";
  }
  o.Tetrahedra = (v == "six" || v == "6") ? 6 : 5;
  return "";
}

std::string SetRefine(const std::string& v, Options& o)
{
  const int r = std::atoi(v.c_str());
  if (r < 1 || r > 8)
  {
    return "--refine must be an integer in 1..8";
  }
  o.Refine = r;
  return "";
}

std::string SetInterleave(const std::string& v, Options& o)
{
  if (!ParseCoreAlgorithmKey(v, o.InterleaveMethod))
  {
    return "--interleave takes a TetSpan core algorithm (koyamada, sbrc, ... mc)";
  }
  o.Interleave = v;
  return "";
}

OptionSetter Text(std::string Options::*member, const char* flag)
{
  return [member, flag](const std::string& v, Options& o) {
    if (v.empty())
    {
      return std::string(flag) + " needs a value";
    }
    o.*member = v;
    return std::string();
  };
}

OptionSetter Integer(int Options::*member, int lo, int hi, const char* error)
{
  return [=](const std::string& v, Options& o) {
    return std::string(ParseInt(v, o.*member) && o.*member >= lo && o.*member <= hi ? "" : error);
  };
}

OptionSetter Number(double Options::*member, bool (*valid)(double), const char* error)
{
  return [=](const std::string& v, Options& o) {
    return std::string(ParseDouble(v, o.*member) && valid(o.*member) ? "" : error);
  };
}

constexpr int IntMax = 1 << 30;

std::string SamplingKeys()
{
  std::string keys;
  const tetspan::Vocabulary& v = tetspan::SamplingModeVocabulary();
  for (int i = 0; i < v.Size; ++i)
  {
    keys += (i ? " | " : "") + std::string(v.Entries[i].Key);
    if (v.Entries[i].Value == static_cast<int>(tetspan::SamplingMode::Equidistant))
    {
      keys += ":DT (DT in world units)";
    }
  }
  return keys;
}

std::string Format(const char* format, double a, double b)
{
  char buf[1024];
  std::snprintf(buf, sizeof(buf), format, a, b);
  return buf;
}

std::vector<OptionSpec> InputRows()
{
  return {
    Value("--input", "--input FILE",
      ".vtu (XML) or .vtk (legacy) unstructured grid; non-tetrahedral cells\n"
      "are split (vtkTetSpanTetrahedralConnectivity)",
      Text(&Options::Input, "--input")),
    Value("--xyz", "--xyz F --q F",
      "Plot3D grid and solution (binary, big-endian, single grid, no byte\n"
      "counts), tetrahedralized with vtkTetSpanStructuredToTetrahedra",
      Text(&Options::Xyz, "--xyz")),
    Value("--q", nullptr, "", Text(&Options::Q, "--q")),
    Switch("--iblanking", &Options::IBlanking,
      "the Plot3D grid file carries IBlank values (LOX Post)"),
    Value("--refine", "--refine R",
      "refine the Plot3D grid R times per axis (trilinear in index space:\n"
      "points and point data) before splitting; 2 turns the Blunt Fin's\n"
      "187k tets into 1.5M (the thesis's Delta Wing scale)",
      SetRefine),
    Value("--synthetic", "--synthetic N",
      "generate an N x N x N-point curvilinear grid on the unit cube\n"
      "(smoothly warped, point field 'Synthetic' = analytic function in\n"
      "[0.2, 1]) and split it like Plot3D input: 5 (N-1)^3 tets, e.g.\n"
      "170 -> 24.1M tets (about 6.5 GB peak while building the mesh)",
      Integer(&Options::Synthetic, 2, 256,
        "--synthetic must be an integer in 2..256 (points per axis)")),
    Value("--tetrahedra", "--tetrahedra five|six",
      "hexahedron split for Plot3D or synthetic input (default five)", SetTetrahedra),
    Value("--scalar", "--scalar NAME",
      "point (else cell) array; default: Density for Plot3D (other Plot3D\n"
      "function names such as Pressure, Temperature, VelocityMagnitude,\n"
      "StagnationEnergy, Entropy are computed on request), the active\n"
      "point scalars or first point array otherwise. Vector arrays are\n"
      "rendered by magnitude.",
      Text(&Options::Scalar, "--scalar")),
  };
}

std::vector<OptionSpec> RenderingRows()
{
  return {
    Value("--algorithm", "--algorithm A",
      tetspan::AlgorithmVocabulary().Keys() +
        " (TetSpan core; the core\n"
        "reports the algorithm it used) or vtk-bunyk (ray caster, default\n"
        "integrator = pre-integration for point scalars), vtk-bunyk-linear\n"
        "(vtkUnstructuredGridLinearRayIntegrator), vtk-zsweep, vtk-pt\n"
        "(projected tetrahedra). Default koyamada.",
      SetAlgorithm),
    Value("--sampling", "--sampling M",
      SamplingKeys() + "\n(default midpoint; TetSpan only)", SetSampling,
      "--sampling needs a value"),
    Value("--ert", "--ert A",
      "early ray termination opacity (default 0.99; >= 1 disables;\n"
      "TetSpan only: VTK's ray caster stops at 0.99 itself)",
      Number(&Options::Ert, [](double v) { return v > 0; }, "--ert must be a number > 0")),
    Value("--threads", "--threads N", "worker threads, 0 = all (default 0)",
      Integer(&Options::Threads, 0, IntMax, "--threads must be an integer >= 0")),
    Switch("--scanline-screen", &Options::ScanlineScreen,
      "build the Screen of ray segments one scanline at a time from an\n"
      "active list of front boundary faces (thesis 3.6.1): same image,\n"
      "a one-row Screen (TetSpan's ray casters)"),
    Value("--size", "--size WxH", "image size (default 600x600)", SetSize),
    Value("--view", "--view T,P,O",
      "thesis view model, degrees: rotate the volume about x by T, then y\n"
      "by P, then z by O, view along -z (tetspan::Camera::Orbit, bounding\n"
      "sphere fitted with a 2% margin). Default 0,0,0",
      SetView),
    Value("--perspective", "--perspective ANGLE",
      "vertical view angle in degrees, 0 = parallel (default 0)",
      Number(&Options::Perspective, [](double v) { return v >= 0 && v < 180; },
        "--perspective must be an angle in [0, 180) degrees")),
    Value("--cost", "--cost FILE", "H-SBRC cost model (delta kappa lambda mu, ns) to use",
      Text(&Options::CostFile, "--cost")),
    Value("--calibrate", "--calibrate FILE",
      "fit the H-SBRC cost model on this machine and scene (thesis Eqs.\n"
      "10-11, least squares over instrumented renders), write it to FILE",
      Text(&Options::CalibrateFile, "--calibrate")),
    Value("--crop", "--crop X0,X1,Y0,Y1,Z0,Z1",
      "TetSpan core only: integrate each ray only inside this world box\n"
      "(tetspan::RenderOptions::ClipBounds, as a rank's cut under sort-last\n"
      "compositing; boxes that tile the mesh composite into its image)",
      SetCrop),
    Switch("--vtk-pixel-convention", &Options::VTKPixelConvention,
      "TetSpan core only: cast ray i at pixel corner x = i as VTK's\n"
      "mappers do (Cx, Cy + 0.5) instead of at the pixel centre i + 0.5"),
  };
}

/// The rest of the rendering group: timing, per-algorithm settings, extra frames.
std::vector<OptionSpec> MeasurementRows()
{
  return {
    Value("--repeat", "--repeat N",
      "render N times (the per-frame work is redone each time); the\n"
      "median, min and max are reported (default 1)",
      Integer(&Options::Repeat, 1, IntMax, "--repeat must be an integer >= 1")),
    Value("--orbit", "--orbit DEG",
      "before each timed frame, turn the camera DEG degrees about its\n"
      "view up through the bounding box's centre (as a user orbiting the\n"
      "view: nothing view-dependent is reused); frame k is the --view\n"
      "turned by k DEG (with O = 0: the view T, P + k DEG, 0). --out writes\n"
      "the last frame's image; --dissect and --tf-edits use the --view\n"
      "camera. Default 0 (every frame at the --view camera)",
      Number(&Options::Orbit, [](double v) { return std::isfinite(v); },
        "--orbit must be a finite angle in degrees")),
    Value("--interleave", "--interleave A",
      "TetSpan core only: every repeat also renders with core algorithm A\n"
      "(same view, options and transfer function), alternating which goes\n"
      "first (A B, B A, ...): its times and the per-repeat time ratios\n"
      "(main / A) are reported, both measured under the same machine load",
      SetInterleave),
    Switch("--mc-sec", &Options::MeltingCellsSec,
      "Melting Cells: the memory variant of thesis 3.6.2 (no ray lists,\n"
      "one entry per pixel, SortedExternalCells; same image, falls back to\n"
      "the ray lists where it cannot order a pixel's segments)"),
    Value("--tf-edits", "--tf-edits N",
      "TetSpan core only: after the timed renders, render N frames of the\n"
      "same view, each with another transfer function (opacity about\n"
      "x1.25, x0.8, x1.25, ...), as when editing it, and time them (the\n"
      "first records the crossing cache, the others replay it)",
      Integer(&Options::TfEdits, 0, IntMax, "--tf-edits must be an integer >= 0")),
    Value("--crossing-cache", "--crossing-cache MB",
      "memory the crossing cache may take (default 512; 0 disables it)",
      Number(&Options::CrossingCacheMB, [](double v) { return v >= 0; },
        "--crossing-cache must be a number of megabytes >= 0")),
    Switch("--mc-no-cache", &Options::MeltingCellsNoCache,
      "Melting Cells: redo the visibility preprocessing every frame (with\n"
      "--repeat: full frames instead of cached re-renders)"),
    Value("--mc-tile-rows", "--mc-tile-rows N",
      "Melting Cells: rows per screen tile (default 0 = automatic)",
      Integer(&Options::MeltingCellsTileRows, 0, IntMax,
        "--mc-tile-rows must be a non-negative integer (0 = automatic)")),
    Switch("--mc-lifo", &Options::MeltingCellsLifo,
      "Melting Cells: depth-first CellQueue (LIFO) instead of FIFO"),
    Switch("--mc-scalar", &Options::MeltingCellsScalar,
      "Melting Cells: step back faces pixel by pixel, not eight (AVX-512)\n"
      "or four (AVX2) at a time (the same image, bit for bit)"),
    Switch("--mc-avx2", &Options::MeltingCellsAvx2,
      "Melting Cells: four pixels at a time (AVX2) even where the CPU has\n"
      "AVX-512's eight (the same image, bit for bit)"),
    Switch("--dissect", &Options::Dissect,
      "TetSpan core only: after the timed renders, render once more with\n"
      "the thesis's time dissection on (T_I, T_S, T_I', T_CA, T_SC; it\n"
      "slows that frame) and write its statistics as \"dissection\""),
  };
}

std::vector<OptionSpec> TransferFunctionRows()
{
  return {
    Value("--tf", "--tf FILE",
      "ParaView colormap preset JSON (an array of presets, the first one\n"
      "with RGBPoints is used, or one preset object): RGBPoints [x r g b\n"
      "...], optional Points [x a mid sharpness ...]. Both lists are\n"
      "rescaled onto the scalar range (as ParaView does when applying a\n"
      "preset) unless --tf-absolute is given. ParaView's other fields\n"
      "apply as ParaView applies them to a new colour map: ColorSpace\n"
      "(RGB, HSV, Lab, Diverging, Lab/CIEDE2000, Step; other names RGB;\n"
      "none Diverging), HSVWrap (default 0), NanColor (default 1 1 0),\n"
      "UseBelowRangeColor, BelowRangeColor, UseAboveRangeColor,\n"
      "AboveRangeColor.",
      Text(&Options::TfFile, "--tf")),
    Switch("--tf-absolute", &Options::TfAbsolute, "use the preset's x values as they are"),
    Value("--tf-tolerance", "--tf-tolerance X",
      "largest error of the TetSpan core's piecewise-linear model of a\n"
      "transfer function VTK does not interpolate linearly (colour spaces\n"
      "other than RGB, shaped nodes), as a fraction of each channel's\n"
      "full scale (colour 1, the opacity's value range); default 1/1024.\n"
      "Linear functions keep their nodes exactly; VTK mappers take VTK's\n"
      "functions as they are.",
      Number(&Options::TfTolerance,
        [](double v) { return v >= tetspan::MinimumTransferFunctionTolerance && v <= 1.0; },
        "--tf-tolerance must be a number in [1e-6, 1]")),
    Value("--opacity-scale", "--opacity-scale S", "multiplies tau (default 1)",
      Number(&Options::OpacityScale, [](double v) { return v >= 0; },
        "--opacity-scale must be a number >= 0")),
  };
}

std::string TransferFunctionEpilogue()
{
  return Format(
    "  Default (no --tf): colour blue (0,0,1) -> white (1,1,1) -> red (1,0,0), linear in RGB\n"
    "  over [smin, smax]; opacity a(s) = (s - smin) / (smax - smin). With both, the attenuation\n"
    "  per world unit is\n"
    "      tau(s) = S * %g * a(s) / D,\n"
    "  D = diagonal of the mesh's bounding box, S = --opacity-scale, so a ray crossing the whole\n"
    "  diagonal at opacity a has optical depth %g * S * a. VTK mappers get the same functions\n"
    "  (opacity node values = tau, ScalarOpacityUnitDistance = 1).\n",
    DefaultOpacityGain, DefaultOpacityGain);
}

std::vector<OptionSpec> OutputRows()
{
  return {
    Value("--out", "--out IMAGE",
      ".png (8-bit) or other 8-bit format: premultiplied RGB (= composited\n"
      "over black) plus alpha; .exr: raw premultiplied float RGBA",
      Text(&Options::Out, "--out")),
    Value("--stats", "--stats FILE.json",
      "statistics, mesh sizes, options, times per repeat and memory:\n"
      "resident set size after loading, before and after the renders,\n"
      "the peak during loading and during the renders (Linux: VmHWM,\n"
      "reset before the first render with /proc/self/clear_refs)",
      Text(&Options::Stats, "--stats")),
    // Listed only: the parser answers --help and --version before it looks flags up here.
    Value("--version", "--version",
      "print the VTK, ParaView, OpenImageIO and compiler versions", nullptr),
  };
}

} // namespace

const std::vector<OptionGroup>& RenderToolOptionTable()
{
  static const std::vector<OptionGroup> table = [] {
    std::vector<OptionSpec> rendering = RenderingRows();
    for (OptionSpec& row : MeasurementRows())
    {
      rendering.push_back(std::move(row));
    }
    return std::vector<OptionGroup>{ { "Input", InputRows(), "" },
      { "Rendering", std::move(rendering), "" },
      { "Transfer function", TransferFunctionRows(), TransferFunctionEpilogue() },
      { "Output", OutputRows(), "" } };
  }();
  return table;
}

} // namespace tools
} // namespace tetspan
