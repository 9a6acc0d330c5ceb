// SPDX-License-Identifier: BSD-3-Clause
// tetspan-render: renders a tetrahedral grid (or a tetrahedralized Plot3D grid) with the TetSpan
// core directly (no window, no X), or with VTK's own unstructured-grid volume mappers offscreen
// for comparison, with the same mesh, scalars, transfer function and camera. See Usage() for the
// options and the default transfer function.
#include "TetSpanRenderer.h"
#include "TetSpanScene.h"
#include "TetSpanToolsImage.h"
#include "TetSpanToolsJson.h"
#include "TetSpanTransferFunction.h"
#include "TetSpanVTKBridge.h"

#ifdef TETSPAN_TOOLS_HAVE_FILTERS
#include "vtkTetSpanStructuredToTetrahedra.h"
#include "vtkTetSpanTetrahedralConnectivity.h"
#endif

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkDoubleArray.h"
#include "vtkImageData.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiBlockPLOT3DReader.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkProjectedTetrahedraMapper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkStructuredGrid.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridLinearRayIntegrator.h"
#include "vtkUnstructuredGridReader.h"
#include "vtkUnstructuredGridVolumeRayCastMapper.h"
#include "vtkUnstructuredGridVolumeZSweepMapper.h"
#include "vtkVersion.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtk_jsoncpp.h"

#include <OpenImageIO/oiioversion.h>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

using tetspan::tools::JsonNumber;
using tetspan::tools::JsonString;

namespace
{
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

/// Attenuation of the default (and preset) transfer function: tau = S * Gain * opacity / D.
constexpr double DefaultOpacityGain = 40.0;

void Usage(FILE* f)
{
  std::fprintf(f,
    "usage: tetspan-render (--input FILE | --xyz FILE --q FILE [--iblanking] | --synthetic N)\n"
    "                      [options]\n"
    "\n"
    "Input:\n"
    "  --input FILE          .vtu (XML) or .vtk (legacy) unstructured grid; non-tetrahedral cells\n"
    "                        are split (vtkTetSpanTetrahedralConnectivity, else\n"
    "                        vtkDataSetTriangleFilter)\n"
    "  --xyz F --q F         Plot3D grid and solution (binary, big-endian, single grid, no byte\n"
    "                        counts), tetrahedralized with vtkTetSpanStructuredToTetrahedra\n"
    "  --iblanking           the Plot3D grid file carries IBlank values (LOX Post)\n"
    "  --refine R            refine the Plot3D grid R times per axis (trilinear in index space:\n"
    "                        points and point data) before splitting; 2 turns the Blunt Fin's\n"
    "                        187k tets into 1.5M (the thesis's Delta Wing scale)\n"
    "  --synthetic N         generate an N x N x N-point curvilinear grid on the unit cube\n"
    "                        (smoothly warped, point field 'Synthetic' = analytic function in\n"
    "                        [0.2, 1]) and split it like Plot3D input: 5 (N-1)^3 tets, e.g.\n"
    "                        170 -> 24.1M tets (about 6.5 GB peak while building the mesh)\n"
    "  --tetrahedra five|six hexahedron split for Plot3D or synthetic input (default five)\n"
    "  --scalar NAME         point (else cell) array; default: Density for Plot3D (other Plot3D\n"
    "                        function names such as Pressure, Temperature, VelocityMagnitude,\n"
    "                        StagnationEnergy, Entropy are computed on request), the active\n"
    "                        point scalars or first point array otherwise. Vector arrays are\n"
    "                        rendered by magnitude.\n"
    "\n"
    "Rendering:\n"
    "  --algorithm A         koyamada|sbrc|hsbrc-ea|hsbrc-bba|mc|auto (TetSpan core; the core\n"
    "                        reports the algorithm it used) or vtk-bunyk (ray caster, default\n"
    "                        integrator = pre-integration for point scalars), vtk-bunyk-linear\n"
    "                        (vtkUnstructuredGridLinearRayIntegrator), vtk-zsweep, vtk-pt\n"
    "                        (projected tetrahedra). Default koyamada.\n"
    "  --sampling M          midpoint | equidistant:DT (DT in world units) | exact\n"
    "                        (default midpoint; TetSpan only)\n"
    "  --ert A               early ray termination opacity (default 0.99; >= 1 disables;\n"
    "                        TetSpan only: VTK's ray caster stops at 0.99 itself)\n"
    "  --threads N           worker threads, 0 = all (default 0)\n"
    "  --scanline-screen     build the Screen of ray segments one scanline at a time from an\n"
    "                        active list of front boundary faces (thesis 3.6.1): same image,\n"
    "                        a one-row Screen (TetSpan's ray casters)\n"
    "  --size WxH            image size (default 600x600)\n"
    "  --view T,P,O          thesis view model, degrees: rotate the volume about x by T, then y\n"
    "                        by P, then z by O, view along -z (tetspan::Camera::Orbit, bounding\n"
    "                        sphere fitted with a 2%% margin). Default 0,0,0\n"
    "  --perspective ANGLE   vertical view angle in degrees, 0 = parallel (default 0)\n"
    "  --cost FILE           H-SBRC cost model (delta kappa lambda mu, ns) to use\n"
    "  --calibrate FILE      fit the H-SBRC cost model on this machine and scene (thesis Eqs.\n"
    "                        10-11, least squares over instrumented renders), write it to FILE\n"
    "  --vtk-pixel-convention  TetSpan core only: cast ray i at pixel corner x = i as VTK's\n"
    "                        mappers do (Cx, Cy + 0.5) instead of at the pixel centre i + 0.5\n"
    "  --repeat N            render N times (the per-frame work is redone each time); the\n"
    "                        median, min and max are reported (default 1)\n"
    "  --interleave A        TetSpan core only: every repeat also renders with core algorithm A\n"
    "                        (same view, options and transfer function), alternating which goes\n"
    "                        first (A B, B A, ...): its times and the per-repeat time ratios\n"
    "                        (main / A) are reported, both measured under the same machine load\n"
    "  --mc-sec              Melting Cells: the memory variant of thesis 3.6.2 (no ray lists,\n"
    "                        one entry per pixel, SortedExternalCells; same image, falls back to\n"
    "                        the ray lists where it cannot order a pixel's segments)\n"
    "  --tf-edits N          TetSpan core only: after the timed renders, render N frames of the\n"
    "                        same view, each with another transfer function (opacity about\n"
    "                        x1.25, x0.8, x1.25, ...), as when editing it, and time them (the\n"
    "                        first records the crossing cache, the others replay it)\n"
    "  --crossing-cache MB   memory the crossing cache may take (default 512; 0 disables it)\n"
    "  --mc-no-cache         Melting Cells: redo the visibility preprocessing every frame (with\n"
    "                        --repeat: full frames instead of cached re-renders)\n"
    "  --mc-tile-rows N      Melting Cells: rows per screen tile (default 0 = automatic)\n"
    "  --mc-lifo             Melting Cells: depth-first CellQueue (LIFO) instead of FIFO\n"
    "  --mc-scalar           Melting Cells: step back faces pixel by pixel, not four at a time\n"
    "                        with AVX2 (the same image, bit for bit)\n"
    "  --dissect             TetSpan core only: after the timed renders, render once more with\n"
    "                        the thesis's time dissection on (T_I, T_S, T_I', T_CA, T_SC; it\n"
    "                        slows that frame) and write its statistics as \"dissection\"\n"
    "\n"
    "Transfer function:\n"
    "  --tf FILE             ParaView colormap preset JSON (an array of presets, the first one\n"
    "                        with RGBPoints is used, or one preset object): RGBPoints [x r g b\n"
    "                        ...], optional Points [x a mid sharpness ...], ColorSpace. Both\n"
    "                        lists are rescaled onto the scalar range (as ParaView does when\n"
    "                        applying a preset) unless --tf-absolute is given.\n"
    "  --tf-absolute         use the preset's x values as they are\n"
    "  --opacity-scale S     multiplies tau (default 1)\n"
    "  Default (no --tf): colour blue (0,0,1) -> white (1,1,1) -> red (1,0,0), linear in RGB\n"
    "  over [smin, smax]; opacity a(s) = (s - smin) / (smax - smin). With both, the attenuation\n"
    "  per world unit is\n"
    "      tau(s) = S * %g * a(s) / D,\n"
    "  D = diagonal of the mesh's bounding box, S = --opacity-scale, so a ray crossing the whole\n"
    "  diagonal at opacity a has optical depth %g * S * a. VTK mappers get the same functions\n"
    "  (opacity node values = tau, ScalarOpacityUnitDistance = 1).\n"
    "\n"
    "Output:\n"
    "  --out IMAGE           .png (8-bit) or other 8-bit format: premultiplied RGB (= composited\n"
    "                        over black) plus alpha; .exr: raw premultiplied float RGBA\n"
    "  --stats FILE.json     statistics, mesh sizes, options, times per repeat and memory:\n"
    "                        resident set size after loading, before and after the renders,\n"
    "                        the peak during loading and during the renders (Linux: VmHWM,\n"
    "                        reset before the first render with /proc/self/clear_refs)\n"
    "  --version             print the VTK, ParaView, OpenImageIO and compiler versions\n"
    "\n"
    "The vtk-* algorithms open an offscreen OpenGL window; Debian's VTK uses GLX, so they need an\n"
    "X display (DISPLAY), e.g. run under  xvfb-run -a -s \"-screen 0 1280x1024x24\" . VTK casts\n"
    "its rays at pixel corners and draws its image as a bilinearly filtered texture, so even with\n"
    "--vtk-pixel-convention TetSpan and VTK images are not expected to agree pixel for pixel.\n"
    "Exit status: 0 rendered, 1 failure, 2 bad usage.\n",
    DefaultOpacityGain, DefaultOpacityGain);
}

struct Options
{
  std::string Input, Xyz, Q, Scalar, TfFile, Out, Stats;
  bool IBlanking = false;
  bool TfAbsolute = false;
  int Tetrahedra = 5;
  int Refine = 1; // --refine R: structured grid refined R times per axis before splitting
  int Synthetic = 0; // --synthetic N: generated N^3-point curvilinear grid
  bool Dissect = false;
  bool MeltingCellsSec = false;
  bool MeltingCellsNoCache = false;
  bool MeltingCellsLifo = false;
  bool MeltingCellsScalar = false;
  int MeltingCellsTileRows = 0;
  std::string Algorithm = "koyamada";
  int Width = 600, Height = 600;
  double View[3] = { 0, 0, 0 };
  double Perspective = 0.0;
  std::string SamplingText = "midpoint";
  tetspan::SamplingMode Sampling = tetspan::SamplingMode::MidPoint;
  double SampleDistance = 0.0;
  double OpacityScale = 1.0;
  double Ert = 0.99;
  int Threads = 0;
  bool ScanlineScreen = false;
  int Repeat = 1;
  int TfEdits = 0;                // --tf-edits
  std::string Interleave;         // --interleave: a second core algorithm, frame by frame
  tetspan::Algorithm InterleaveMethod = tetspan::Algorithm::Koyamada;
  double CrossingCacheMB = 512.0; // --crossing-cache
  bool VTKPixelConvention = false;
  std::string CostFile;      // H-SBRC cost model to use (--cost)
  std::string CalibrateFile; // fit the cost model here and write it (--calibrate)

  bool IsVTK() const { return this->Algorithm.rfind("vtk-", 0) == 0; }
};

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

bool ParseCoreAlgorithm(const std::string& name, tetspan::Algorithm& a);

/// Returns 0 on success, 2 (with a message) on bad usage, -1 when help/version was printed.
int ParseArguments(int argc, char* argv[], Options& o)
{
  static const char* const algorithms[] = { "koyamada", "sbrc", "hsbrc-ea", "hsbrc-bba", "mc",
    "auto", "vtk-bunyk", "vtk-bunyk-linear", "vtk-zsweep", "vtk-pt" };
  auto bad = [](const std::string& why) {
    std::fprintf(stderr, "tetspan-render: %s (see --help)\n", why.c_str());
    return 2;
  };
  for (int i = 1; i < argc; ++i)
  {
    std::string arg = argv[i];
    std::string value;
    bool hasValue = false;
    const size_t eq = arg.find('=');
    if (arg.rfind("--", 0) == 0 && eq != std::string::npos)
    {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
      hasValue = true;
    }
    auto next = [&](std::string& out) {
      if (hasValue)
      {
        out = value;
        return true;
      }
      if (i + 1 >= argc)
      {
        return false;
      }
      out = argv[++i];
      return true;
    };
    std::string v;
    if (arg == "-h" || arg == "--help")
    {
      Usage(stdout);
      return -1;
    }
    else if (arg == "--version")
    {
      std::printf("tetspan-render: VTK %s, ParaView %s, OpenImageIO %s, compiler %s\n",
        vtkVersion::GetVTKVersion(), TETSPAN_TOOLS_PARAVIEW_VERSION, OIIO_VERSION_STRING,
        TETSPAN_TOOLS_COMPILER);
      return -1;
    }
    else if (arg == "--iblanking")
    {
      o.IBlanking = true;
    }
    else if (arg == "--tf-absolute")
    {
      o.TfAbsolute = true;
    }
    else if (arg == "--vtk-pixel-convention")
    {
      o.VTKPixelConvention = true;
    }
    else if (arg == "--dissect")
    {
      o.Dissect = true;
    }
    else if (arg == "--mc-sec")
    {
      o.MeltingCellsSec = true;
    }
    else if (arg == "--mc-no-cache")
    {
      o.MeltingCellsNoCache = true;
    }
    else if (arg == "--mc-lifo")
    {
      o.MeltingCellsLifo = true;
    }
    else if (arg == "--mc-scalar")
    {
      o.MeltingCellsScalar = true;
    }
    else if (arg == "--mc-tile-rows")
    {
      if (!next(v) || !ParseInt(v, o.MeltingCellsTileRows) || o.MeltingCellsTileRows < 0)
      {
        return bad("--mc-tile-rows must be a non-negative integer (0 = automatic)");
      }
    }
    else if (arg == "--synthetic")
    {
      if (!next(v) || !ParseInt(v, o.Synthetic) || o.Synthetic < 2 || o.Synthetic > 256)
      {
        return bad("--synthetic must be an integer in 2..256 (points per axis)");
      }
    }
    else if (arg == "--input" || arg == "--xyz" || arg == "--q" || arg == "--scalar" ||
      arg == "--tf" || arg == "--out" || arg == "--stats" || arg == "--cost" ||
      arg == "--calibrate")
    {
      if (!next(v) || v.empty())
      {
        return bad(arg + " needs a value");
      }
      std::string& dst = arg == "--input" ? o.Input
        : arg == "--xyz"                  ? o.Xyz
        : arg == "--q"                    ? o.Q
        : arg == "--scalar"               ? o.Scalar
        : arg == "--tf"                   ? o.TfFile
        : arg == "--out"                  ? o.Out
        : arg == "--cost"                 ? o.CostFile
        : arg == "--calibrate"            ? o.CalibrateFile
                                          : o.Stats;
      dst = v;
    }
    else if (arg == "--refine")
    {
      if (!next(v) || std::atoi(v.c_str()) < 1 || std::atoi(v.c_str()) > 8)
      {
        return bad("--refine must be an integer in 1..8");
      }
      o.Refine = std::atoi(v.c_str());
    }
    else if (arg == "--tetrahedra")
    {
      if (!next(v) || (v != "five" && v != "six" && v != "5" && v != "6"))
      {
        return bad("--tetrahedra must be five or six");
      }
      o.Tetrahedra = (v == "six" || v == "6") ? 6 : 5;
    }
    else if (arg == "--algorithm")
    {
      if (!next(v) ||
        std::find_if(std::begin(algorithms), std::end(algorithms),
          [&](const char* a) { return v == a; }) == std::end(algorithms))
      {
        return bad("unknown --algorithm '" + v + "'");
      }
      o.Algorithm = v;
    }
    else if (arg == "--size")
    {
      const auto parts = next(v) ? Split(v, 'x') : std::vector<std::string>();
      if (parts.size() != 2 || !ParseInt(parts[0], o.Width) || !ParseInt(parts[1], o.Height) ||
        o.Width < 1 || o.Height < 1 || o.Width > 16384 || o.Height > 16384)
      {
        return bad("--size must be WxH with 1 <= W, H <= 16384");
      }
    }
    else if (arg == "--view")
    {
      const auto parts = next(v) ? Split(v, ',') : std::vector<std::string>();
      if (parts.size() != 3 || !ParseDouble(parts[0], o.View[0]) ||
        !ParseDouble(parts[1], o.View[1]) || !ParseDouble(parts[2], o.View[2]))
      {
        return bad("--view must be THETA,PHI,OMEGA in degrees");
      }
    }
    else if (arg == "--perspective")
    {
      if (!next(v) || !ParseDouble(v, o.Perspective) || o.Perspective < 0 ||
        o.Perspective >= 180)
      {
        return bad("--perspective must be an angle in [0, 180) degrees");
      }
    }
    else if (arg == "--sampling")
    {
      if (!next(v))
      {
        return bad("--sampling needs a value");
      }
      o.SamplingText = v;
      if (v == "midpoint")
      {
        o.Sampling = tetspan::SamplingMode::MidPoint;
      }
      else if (v == "exact")
      {
        o.Sampling = tetspan::SamplingMode::Exact;
      }
      else if (v.rfind("equidistant:", 0) == 0 &&
        ParseDouble(v.substr(std::strlen("equidistant:")), o.SampleDistance) &&
        o.SampleDistance > 0)
      {
        o.Sampling = tetspan::SamplingMode::Equidistant;
      }
      else
      {
        return bad("--sampling must be midpoint, equidistant:DT (DT > 0) or exact");
      }
    }
    else if (arg == "--opacity-scale")
    {
      if (!next(v) || !ParseDouble(v, o.OpacityScale) || o.OpacityScale < 0)
      {
        return bad("--opacity-scale must be a number >= 0");
      }
    }
    else if (arg == "--ert")
    {
      if (!next(v) || !ParseDouble(v, o.Ert) || o.Ert <= 0)
      {
        return bad("--ert must be a number > 0");
      }
    }
    else if (arg == "--scanline-screen")
    {
      o.ScanlineScreen = true;
    }
    else if (arg == "--threads")
    {
      if (!next(v) || !ParseInt(v, o.Threads) || o.Threads < 0)
      {
        return bad("--threads must be an integer >= 0");
      }
    }
    else if (arg == "--interleave")
    {
      if (!next(v) || !ParseCoreAlgorithm(v, o.InterleaveMethod))
      {
        return bad("--interleave takes a TetSpan core algorithm (koyamada, sbrc, ... mc)");
      }
      o.Interleave = v;
    }
    else if (arg == "--tf-edits")
    {
      if (!next(v) || !ParseInt(v, o.TfEdits) || o.TfEdits < 0)
      {
        return bad("--tf-edits must be an integer >= 0");
      }
    }
    else if (arg == "--crossing-cache")
    {
      if (!next(v) || !ParseDouble(v, o.CrossingCacheMB) || o.CrossingCacheMB < 0)
      {
        return bad("--crossing-cache must be a number of megabytes >= 0");
      }
    }
    else if (arg == "--repeat")
    {
      if (!next(v) || !ParseInt(v, o.Repeat) || o.Repeat < 1)
      {
        return bad("--repeat must be an integer >= 1");
      }
    }
    else
    {
      return bad("unknown argument '" + arg + "'");
    }
  }
  const bool plot3d = !o.Xyz.empty() || !o.Q.empty();
  const int inputs = (o.Input.empty() ? 0 : 1) + (plot3d ? 1 : 0) + (o.Synthetic > 0 ? 1 : 0);
  if (inputs != 1)
  {
    return bad("give one of --input FILE, --xyz FILE --q FILE or --synthetic N");
  }
  if (plot3d && (o.Xyz.empty() || o.Q.empty()))
  {
    return bad("Plot3D input needs both --xyz and --q");
  }
  if (o.VTKPixelConvention && o.IsVTK())
  {
    return bad("--vtk-pixel-convention applies to the TetSpan core only");
  }
  if (o.Dissect && o.IsVTK())
  {
    return bad("--dissect applies to the TetSpan core only");
  }
  if (o.TfEdits > 0 && o.IsVTK())
  {
    return bad("--tf-edits applies to the TetSpan core only");
  }
  if (!o.Interleave.empty() && o.IsVTK())
  {
    return bad("--interleave applies to the TetSpan core only");
  }
  if ((o.MeltingCellsSec || o.MeltingCellsNoCache || o.MeltingCellsLifo ||
        o.MeltingCellsScalar || o.MeltingCellsTileRows > 0) &&
    o.Algorithm != "mc")
  {
    return bad("--mc-sec, --mc-no-cache, --mc-lifo, --mc-scalar and --mc-tile-rows apply to "
               "--algorithm mc only");
  }
  if (o.Refine > 1 && !o.Input.empty())
  {
    return bad("--refine applies to Plot3D or synthetic input");
  }
  return 0;
}

// ---------------------------------------------------------------------------------------------
// Input

bool EndsWith(const std::string& s, const std::string& suffix)
{
  if (s.size() < suffix.size())
  {
    return false;
  }
  return std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
    [](unsigned char a, unsigned char b) { return std::tolower(a) == std::tolower(b); });
}

bool AllTetrahedra(vtkUnstructuredGrid* grid)
{
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    if (grid->GetCellType(c) != VTK_TETRA)
    {
      return false;
    }
  }
  return true;
}

/// Plot3D function numbers of vtkMultiBlockPLOT3DReader, by the array name the reader gives.
int Plot3DFunctionNumber(const std::string& name)
{
  static const std::map<std::string, int> functions = { { "Density", 100 }, { "Pressure", 110 },
    { "Temperature", 120 }, { "Enthalpy", 130 }, { "InternalEnergy", 140 },
    { "KineticEnergy", 144 }, { "VelocityMagnitude", 153 }, { "StagnationEnergy", 163 },
    { "Entropy", 170 }, { "Swirl", 184 }, { "VorticityMagnitude", 211 } };
  const auto it = functions.find(name);
  return it == functions.end() ? -1 : it->second;
}

/// Defined below, next to the other scene helpers.
vtkSmartPointer<vtkStructuredGrid> RefineStructuredGrid(vtkStructuredGrid* in, int r);
vtkSmartPointer<vtkStructuredGrid> MakeSyntheticGrid(int n);

vtkSmartPointer<vtkUnstructuredGrid> LoadGrid(Options& o, std::string* error)
{
  auto fail = [&](const std::string& why) {
    *error = why;
    return vtkSmartPointer<vtkUnstructuredGrid>();
  };
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  if (!o.Xyz.empty() || o.Synthetic > 0)
  {
    vtkSmartPointer<vtkDataObject> structured;
    if (o.Synthetic > 0)
    {
      structured = MakeSyntheticGrid(o.Synthetic);
    }
    else
    {
      // The settings of /work/shared/data/README.md: binary, big-endian, one grid, no records.
      vtkNew<vtkMultiBlockPLOT3DReader> reader;
      reader->SetXYZFileName(o.Xyz.c_str());
      reader->SetQFileName(o.Q.c_str());
      reader->SetBinaryFile(1);
      reader->SetMultiGrid(0);
      reader->SetHasByteCount(0);
      reader->SetByteOrderToBigEndian();
      reader->SetIBlanking(o.IBlanking ? 1 : 0);
      reader->SetTwoDimensionalGeometry(0);
      reader->SetForceRead(1);
      reader->SetScalarFunctionNumber(100);
      reader->SetVectorFunctionNumber(202);
      if (o.Scalar.empty())
      {
        o.Scalar = "Density";
      }
      const int fn = Plot3DFunctionNumber(o.Scalar);
      if (fn > 0 && fn != 100)
      {
        reader->AddFunction(fn);
      }
      reader->Update();
      vtkMultiBlockDataSet* blocks = reader->GetOutput();
      if (!blocks || blocks->GetNumberOfBlocks() == 0 || !blocks->GetBlock(0))
      {
        return fail("cannot read the Plot3D files " + o.Xyz + " and " + o.Q);
      }
      structured = blocks->GetBlock(0);
    }
    if (o.Refine > 1)
    {
      auto* sg = vtkStructuredGrid::SafeDownCast(structured);
      if (!sg)
      {
        return fail("--refine needs a structured grid");
      }
      structured = RefineStructuredGrid(sg, o.Refine);
    }
#ifdef TETSPAN_TOOLS_HAVE_FILTERS
    vtkNew<vtkTetSpanStructuredToTetrahedra> tetra;
    tetra->SetInputData(structured);
    tetra->SetMode(o.Tetrahedra == 6 ? vtkTetSpanStructuredToTetrahedra::SIX_TETRAHEDRA
                                     : vtkTetSpanStructuredToTetrahedra::FIVE_TETRAHEDRA);
    tetra->SetNumberOfThreads(o.Threads);
    tetra->Update();
    grid = tetra->GetOutput();
#else
    if (o.Tetrahedra == 6)
    {
      return fail("--tetrahedra six needs vtkTetSpanStructuredToTetrahedra (TetSpan::Filters)");
    }
    vtkNew<vtkDataSetTriangleFilter> tetra;
    tetra->SetInputData(structured);
    tetra->TetrahedraOnlyOn();
    tetra->Update();
    grid = tetra->GetOutput();
#endif
  }
  else
  {
    if (EndsWith(o.Input, ".vtu"))
    {
      vtkNew<vtkXMLUnstructuredGridReader> reader;
      reader->SetFileName(o.Input.c_str());
      reader->Update();
      grid = reader->GetOutput();
    }
    else if (EndsWith(o.Input, ".vtk"))
    {
      vtkNew<vtkUnstructuredGridReader> reader;
      reader->SetFileName(o.Input.c_str());
      reader->Update();
      grid = reader->GetOutput();
    }
    else
    {
      return fail("--input must be a .vtu or .vtk unstructured grid: " + o.Input);
    }
    if (!grid || grid->GetNumberOfCells() == 0)
    {
      return fail("cannot read an unstructured grid from " + o.Input);
    }
    if (!AllTetrahedra(grid))
    {
#ifdef TETSPAN_TOOLS_HAVE_FILTERS
      vtkNew<vtkTetSpanTetrahedralConnectivity> split;
      split->SetNumberOfThreads(o.Threads);
#else
      vtkNew<vtkDataSetTriangleFilter> split;
      split->TetrahedraOnlyOn();
#endif
      split->SetInputData(grid);
      split->Update();
      grid = split->GetOutput();
    }
  }
  if (!grid || grid->GetNumberOfCells() == 0 || grid->GetNumberOfPoints() == 0)
  {
    return fail("the tetrahedralized input is empty");
  }
  return grid;
}

struct ScalarField
{
  std::string Name;      ///< the array rendered (a derived magnitude array for vectors)
  bool CellData = false;
  std::vector<double> Values;
  double Range[2] = { 0, 1 };
};

bool SelectScalars(vtkUnstructuredGrid* grid, const std::string& requested, ScalarField& out,
  std::string* error)
{
  vtkDataArray* array = nullptr;
  bool cell = false;
  if (!requested.empty())
  {
    array = grid->GetPointData()->GetArray(requested.c_str());
    if (!array)
    {
      array = grid->GetCellData()->GetArray(requested.c_str());
      cell = array != nullptr;
    }
    if (!array)
    {
      *error = "no point or cell array named '" + requested + "'";
      return false;
    }
  }
  else
  {
    array = grid->GetPointData()->GetScalars();
    for (int i = 0; !array && i < grid->GetPointData()->GetNumberOfArrays(); ++i)
    {
      array = grid->GetPointData()->GetArray(i);
    }
    for (int i = 0; !array && i < grid->GetCellData()->GetNumberOfArrays(); ++i)
    {
      array = grid->GetCellData()->GetArray(i);
      cell = array != nullptr;
    }
    if (!array || !array->GetName())
    {
      *error = "the input has no named point or cell array to render";
      return false;
    }
  }
  const vtkIdType n = array->GetNumberOfTuples();
  const int nc = array->GetNumberOfComponents();
  out.CellData = cell;
  out.Values.resize(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    if (nc == 1)
    {
      out.Values[i] = array->GetComponent(i, 0);
    }
    else
    {
      double s = 0.0;
      for (int c = 0; c < nc; ++c)
      {
        const double v = array->GetComponent(i, c);
        s += v * v;
      }
      out.Values[i] = std::sqrt(s);
    }
  }
  out.Name = array->GetName();
  if (nc != 1)
  {
    // VTK's mappers get the same magnitude the core renders.
    vtkNew<vtkDoubleArray> magnitude;
    out.Name += "_Magnitude";
    magnitude->SetName(out.Name.c_str());
    magnitude->SetNumberOfTuples(n);
    std::copy(out.Values.begin(), out.Values.end(), magnitude->GetPointer(0));
    auto* data = cell ? static_cast<vtkDataSetAttributes*>(grid->GetCellData())
                      : static_cast<vtkDataSetAttributes*>(grid->GetPointData());
    data->AddArray(magnitude);
  }
  double lo = INFINITY, hi = -INFINITY;
  for (const double v : out.Values)
  {
    if (std::isfinite(v))
    {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!(lo <= hi))
  {
    *error = "array '" + out.Name + "' has no finite value";
    return false;
  }
  out.Range[0] = lo;
  out.Range[1] = hi;
  return true;
}

// ---------------------------------------------------------------------------------------------
// Transfer function

/// Fills the VTK functions (opacity node values are tau per world unit) that both renderers use.
bool BuildTransferFunctions(const Options& o, const double range[2], double diagonal,
  vtkColorTransferFunction* ctf, vtkPiecewiseFunction* pwf, std::string& description,
  std::string* error)
{
  const double lo = range[0];
  const double hi = range[1] > range[0] ? range[1] : range[0] + 1.0;
  const double tauMax = o.OpacityScale * DefaultOpacityGain / std::max(diagonal, 1e-300);
  ctf->RemoveAllPoints();
  pwf->RemoveAllPoints();
  if (o.TfFile.empty())
  {
    ctf->SetColorSpaceToRGB();
    ctf->AddRGBPoint(lo, 0, 0, 1);
    ctf->AddRGBPoint(0.5 * (lo + hi), 1, 1, 1);
    ctf->AddRGBPoint(hi, 1, 0, 0);
    pwf->AddPoint(lo, 0.0);
    pwf->AddPoint(hi, tauMax);
    description = "default";
    return true;
  }
  std::ifstream in(o.TfFile);
  if (!in)
  {
    *error = "cannot open the transfer function " + o.TfFile;
    return false;
  }
  Json::Value root;
  Json::CharReaderBuilder builder;
  std::string parseErrors;
  if (!Json::parseFromStream(builder, in, &root, &parseErrors))
  {
    *error = "cannot parse " + o.TfFile + ": " + parseErrors;
    return false;
  }
  const Json::Value* preset = nullptr;
  if (root.isArray())
  {
    for (const Json::Value& p : root)
    {
      if (p.isObject() && p.isMember("RGBPoints"))
      {
        preset = &p;
        break;
      }
    }
  }
  else if (root.isObject() && root.isMember("RGBPoints"))
  {
    preset = &root;
  }
  if (!preset || !(*preset)["RGBPoints"].isArray() || (*preset)["RGBPoints"].size() < 4 ||
    (*preset)["RGBPoints"].size() % 4 != 0)
  {
    *error = o.TfFile + " has no preset with RGBPoints [x r g b ...]";
    return false;
  }
  auto numbers = [](const Json::Value& list) {
    std::vector<double> v;
    for (const Json::Value& x : list)
    {
      v.push_back(x.isNumeric() ? x.asDouble() : NAN);
    }
    return v;
  };
  // Maps a preset's x span onto the scalar range (ParaView's "apply preset" with rescaling).
  auto remap = [&](std::vector<double>& v, int stride) {
    if (o.TfAbsolute || v.size() < static_cast<size_t>(stride))
    {
      return;
    }
    double x0 = INFINITY, x1 = -INFINITY;
    for (size_t i = 0; i < v.size(); i += stride)
    {
      x0 = std::min(x0, v[i]);
      x1 = std::max(x1, v[i]);
    }
    for (size_t i = 0; i < v.size(); i += stride)
    {
      v[i] = x1 > x0 ? lo + (v[i] - x0) * (hi - lo) / (x1 - x0) : lo;
    }
  };
  std::vector<double> rgb = numbers((*preset)["RGBPoints"]);
  if (std::any_of(rgb.begin(), rgb.end(), [](double x) { return !std::isfinite(x); }))
  {
    *error = o.TfFile + ": RGBPoints must be numbers";
    return false;
  }
  remap(rgb, 4);
  const std::string space = (*preset).get("ColorSpace", "RGB").asString();
  if (space == "HSV")
  {
    ctf->SetColorSpaceToHSV();
  }
  else if (space == "Lab")
  {
    ctf->SetColorSpaceToLab();
  }
  else if (space == "Lab/CIEDE2000")
  {
    ctf->SetColorSpaceToLabCIEDE2000();
  }
  else if (space == "Diverging")
  {
    ctf->SetColorSpaceToDiverging();
  }
  else if (space == "Step")
  {
    ctf->SetColorSpaceToStep();
  }
  else
  {
    ctf->SetColorSpaceToRGB();
  }
  for (size_t i = 0; i + 3 < rgb.size(); i += 4)
  {
    ctf->AddRGBPoint(rgb[i], rgb[i + 1], rgb[i + 2], rgb[i + 3]);
  }
  if ((*preset).isMember("Points") && (*preset)["Points"].isArray() &&
    (*preset)["Points"].size() >= 4 && (*preset)["Points"].size() % 4 == 0)
  {
    std::vector<double> pts = numbers((*preset)["Points"]);
    if (std::any_of(pts.begin(), pts.end(), [](double x) { return !std::isfinite(x); }))
    {
      *error = o.TfFile + ": Points must be numbers";
      return false;
    }
    remap(pts, 4);
    for (size_t i = 0; i + 3 < pts.size(); i += 4)
    {
      pwf->AddPoint(pts[i], pts[i + 1] * tauMax, pts[i + 2], pts[i + 3]);
    }
  }
  else
  {
    pwf->AddPoint(lo, 0.0);
    pwf->AddPoint(hi, tauMax);
  }
  description = o.TfFile;
  if ((*preset).isMember("Name") && (*preset)["Name"].isString())
  {
    description += " (" + (*preset)["Name"].asString() + ")";
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Rendering

/// Resident set size and its high-water mark in bytes (Linux /proc/self/status), -1 if unknown.
struct MemorySample
{
  int64_t Rss = -1;
  int64_t Peak = -1;
};

MemorySample ReadMemory()
{
  MemorySample m;
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
  {
    long long kb = 0;
    if (std::sscanf(line.c_str(), "VmRSS: %lld kB", &kb) == 1)
    {
      m.Rss = 1024LL * kb;
    }
    else if (std::sscanf(line.c_str(), "VmHWM: %lld kB", &kb) == 1)
    {
      m.Peak = 1024LL * kb;
    }
  }
  return m;
}

/// Resets the high-water mark to the current resident set size (Linux >= 4.0).
bool ResetPeakMemory()
{
  std::ofstream f("/proc/self/clear_refs");
  f << "5";
  f.close();
  return static_cast<bool>(f);
}

struct RunResult
{
  std::vector<double> Times;
  std::vector<float> RGBA; // bottom row first, premultiplied
  tetspan::RenderStatistics Stats;
  bool HaveStats = false;
  tetspan::RenderStatistics DissectStats; // --dissect: one more frame with Dissect on
  bool HaveDissect = false;
  int64_t CoveredPixels = 0;
  std::string AlgorithmUsed;
  MemorySample BeforeRender; // just before the first timed render, peak reset
  MemorySample AfterRender;  // after the timed renders (Peak: their high-water mark)
  bool PeakReset = false;
  std::vector<double> TfEditTimes;      // --tf-edits
  std::vector<double> InterleaveTimes;  // --interleave: the second algorithm's, per repeat
  std::string InterleaveUsed;
  std::vector<std::string> TfEditModes; // full, recorded, replayed
  int64_t CrossingCacheBytes = 0;
};

/// Starts the render-phase memory measurement: the peak so far is the loading peak. The heap
/// pages that loading freed go back to the system first, or the renders would reuse them
/// without growing the resident set.
void StartMemory(RunResult& r)
{
#ifdef __GLIBC__
  malloc_trim(0);
#endif
  r.PeakReset = ResetPeakMemory();
  r.BeforeRender = ReadMemory();
}

/// The grid refined r times per axis: points and point data trilinear in index space (a
/// curvilinear grid stays curvilinear), blanking dropped.
vtkSmartPointer<vtkStructuredGrid> RefineStructuredGrid(vtkStructuredGrid* in, int r)
{
  int d[3];
  in->GetDimensions(d);
  const int n[3] = { (d[0] - 1) * r + 1, (d[1] - 1) * r + 1, (d[2] - 1) * r + 1 };
  auto out = vtkSmartPointer<vtkStructuredGrid>::New();
  out->SetDimensions(n);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(vtkIdType(n[0]) * n[1] * n[2]);
  vtkPointData* inPD = in->GetPointData();
  vtkPointData* outPD = out->GetPointData();
  std::vector<vtkDataArray*> arrays;
  for (int a = 0; a < inPD->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* src = inPD->GetArray(a);
    if (!src || std::string(src->GetName() ? src->GetName() : "") == "IBlank")
    {
      continue;
    }
    vtkSmartPointer<vtkDataArray> dst;
    dst.TakeReference(vtkDataArray::CreateDataArray(VTK_DOUBLE));
    dst->SetName(src->GetName());
    dst->SetNumberOfComponents(src->GetNumberOfComponents());
    dst->SetNumberOfTuples(points->GetNumberOfPoints());
    outPD->AddArray(dst);
    arrays.push_back(src);
  }
  if (inPD->GetScalars() && inPD->GetScalars()->GetName())
  {
    outPD->SetActiveScalars(inPD->GetScalars()->GetName());
  }
  auto id = [](const int* dims, int i, int j, int k) {
    return vtkIdType(i) + dims[0] * (vtkIdType(j) + dims[1] * vtkIdType(k));
  };
  int maxComponents = 1;
  for (vtkDataArray* a : arrays)
  {
    maxComponents = std::max(maxComponents, a->GetNumberOfComponents());
  }
  std::vector<double> acc(maxComponents);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
      {
        // The 8 corners of the source cell and their trilinear weights, shared by the point and
        // by every point-data array.
        const int c[3] = { i, j, k };
        int lo[3];
        double w[3];
        for (int a = 0; a < 3; ++a)
        {
          lo[a] = std::min(c[a] / r, d[a] - 2 < 0 ? 0 : d[a] - 2);
          w[a] = double(c[a] - lo[a] * r) / r;
        }
        vtkIdType cornerId[8];
        double cornerWeight[8];
        for (int corner = 0; corner < 8; ++corner)
        {
          const int o[3] = { corner & 1, (corner >> 1) & 1, (corner >> 2) & 1 };
          cornerWeight[corner] = (o[0] ? w[0] : 1 - w[0]) * (o[1] ? w[1] : 1 - w[1]) *
            (o[2] ? w[2] : 1 - w[2]);
          cornerId[corner] = id(d, std::min(lo[0] + o[0], d[0] - 1),
            std::min(lo[1] + o[1], d[1] - 1), std::min(lo[2] + o[2], d[2] - 1));
        }
        const vtkIdType target = id(n, i, j, k);
        double p[3] = { 0, 0, 0 };
        for (int corner = 0; corner < 8; ++corner)
        {
          double x[3];
          in->GetPoint(cornerId[corner], x);
          for (int a = 0; a < 3; ++a)
          {
            p[a] += cornerWeight[corner] * x[a];
          }
        }
        points->SetPoint(target, p);
        for (size_t a = 0; a < arrays.size(); ++a)
        {
          const int nc = arrays[a]->GetNumberOfComponents();
          std::fill(acc.begin(), acc.begin() + nc, 0.0);
          for (int corner = 0; corner < 8; ++corner)
          {
            for (int q = 0; q < nc; ++q)
            {
              acc[q] += cornerWeight[corner] * arrays[a]->GetComponent(cornerId[corner], q);
            }
          }
          for (int q = 0; q < nc; ++q)
          {
            outPD->GetArray(static_cast<int>(a))->SetComponent(target, q, acc[q]);
          }
        }
      }
  out->SetPoints(points);
  return out;
}

/// --synthetic: an n x n x n-point curvilinear grid on the unit cube, each coordinate warped by
/// 0.04 sin(2 pi a) sin(2 pi b) of the other two (the Jacobian stays above 0.6, so every hexahedron
/// splits into positive tets), with the point field
///   Synthetic = 0.6 + 0.2 sin(3 pi u) sin(2 pi v) cos(2 pi w) + 0.2 exp(-12 r^2) - 0.2 [r > 0.45]
/// (smooth but for one spherical jump; r = |p - c|, c the centre), in [0.2, 1].
vtkSmartPointer<vtkStructuredGrid> MakeSyntheticGrid(int n)
{
  auto out = vtkSmartPointer<vtkStructuredGrid>::New();
  out->SetDimensions(n, n, n);
  const vtkIdType count = vtkIdType(n) * n * n;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(count);
  vtkNew<vtkDoubleArray> field;
  field->SetName("Synthetic");
  field->SetNumberOfTuples(count);
  auto* xyz = static_cast<double*>(points->GetVoidPointer(0));
  double* f = field->GetPointer(0);
  const double pi = 3.14159265358979323846;
  const double h = 1.0 / (n - 1);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const double u = i * h, v = j * h, w = k * h;
        const double su = std::sin(2 * pi * u), sv = std::sin(2 * pi * v),
                     sw = std::sin(2 * pi * w);
        const vtkIdType id = i + vtkIdType(n) * (j + vtkIdType(n) * k);
        const double x = u + 0.04 * sv * sw, y = v + 0.04 * sw * su, z = w + 0.04 * su * sv;
        xyz[3 * id] = x;
        xyz[3 * id + 1] = y;
        xyz[3 * id + 2] = z;
        const double r2 = (x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5) + (z - 0.5) * (z - 0.5);
        f[id] = 0.6 + 0.2 * std::sin(3 * pi * u) * std::sin(2 * pi * v) * std::cos(2 * pi * w) +
          0.2 * std::exp(-12.0 * r2) - (r2 > 0.45 * 0.45 ? 0.2 : 0.0);
      }
  out->SetPoints(points);
  out->GetPointData()->AddArray(field);
  out->GetPointData()->SetActiveScalars("Synthetic");
  return out;
}

bool ParseCoreAlgorithm(const std::string& name, tetspan::Algorithm& a)
{
  static const std::map<std::string, tetspan::Algorithm> names = {
    { "koyamada", tetspan::Algorithm::Koyamada }, { "sbrc", tetspan::Algorithm::SBRC },
    { "hsbrc-ea", tetspan::Algorithm::HSBRC_EA }, { "hsbrc-bba", tetspan::Algorithm::HSBRC_BBA },
    { "mc", tetspan::Algorithm::MeltingCells }, { "auto", tetspan::Algorithm::Auto }
  };
  const auto it = names.find(name);
  if (it == names.end())
  {
    return false;
  }
  a = it->second;
  return true;
}

bool RenderWithCore(const Options& o, std::shared_ptr<tetspan::Mesh> mesh,
  const ScalarField& scalars, const tetspan::TransferFunction& tf, const tetspan::Camera& camera,
  RunResult& result, std::string* error)
{
  tetspan::Renderer renderer;
  renderer.SetMesh(mesh);
  if (!renderer.SetScalars(scalars.Values.data(), static_cast<int64_t>(scalars.Values.size()),
        scalars.CellData, error))
  {
    return false;
  }
  tetspan::RenderOptions options;
  ParseCoreAlgorithm(o.Algorithm, options.Method);
  options.Sampling = o.Sampling;
  options.SampleDistance = o.SampleDistance;
  options.EarlyRayTermination = o.Ert;
  options.NumberOfThreads = o.Threads;
  options.ScanlineScreen = o.ScanlineScreen;
  options.MeltingCells.SortedExternalCells = o.MeltingCellsSec;
  options.CrossingCacheBytes = static_cast<int64_t>(o.CrossingCacheMB * 1048576.0);
  options.MeltingCells.CachePreprocessing = !o.MeltingCellsNoCache;
  options.MeltingCells.Lifo = o.MeltingCellsLifo;
  options.MeltingCells.Vectorized = !o.MeltingCellsScalar;
  options.MeltingCells.TileRows = o.MeltingCellsTileRows;
  if (!o.CostFile.empty() && !options.Cost.Load(o.CostFile))
  {
    *error = "cannot read the H-SBRC cost model " + o.CostFile;
    return false;
  }
  if (!o.CalibrateFile.empty())
  {
    std::string report;
    const tetspan::HybridCost cost =
      tetspan::CalibrateHybridCost(renderer, camera, tf, options, &report);
    std::printf("%s", report.c_str());
    if (!cost.Save(o.CalibrateFile))
    {
      *error = "cannot write " + o.CalibrateFile;
      return false;
    }
    std::printf("tetspan-render: H-SBRC cost model written to %s\n", o.CalibrateFile.c_str());
    options.Cost = cost;
  }
  tetspan::Image image;
  StartMemory(result);
  tetspan::RenderOptions other = options;
  other.Method = o.InterleaveMethod;
  tetspan::Image otherImage;
  tetspan::RenderStatistics otherStats;
  auto renderOther = [&]() {
    const auto t0 = Clock::now();
    if (!renderer.Render(camera, tf, other, otherImage, otherStats, error))
    {
      return false;
    }
    result.InterleaveTimes.push_back(Seconds(t0, Clock::now()));
    result.InterleaveUsed = otherStats.AlgorithmUsed;
    return true;
  };
  for (int r = 0; r < o.Repeat; ++r)
  {
    const bool otherFirst = !o.Interleave.empty() && r % 2 == 1;
    if (otherFirst && !renderOther())
    {
      return false;
    }
    const auto t0 = Clock::now();
    if (!renderer.Render(camera, tf, options, image, result.Stats, error))
    {
      return false;
    }
    result.Times.push_back(Seconds(t0, Clock::now()));
    if (!o.Interleave.empty() && !otherFirst && !renderOther())
    {
      return false;
    }
  }
  result.AfterRender = ReadMemory();
  if (o.Dissect)
  {
    tetspan::RenderOptions dissect = options;
    dissect.Dissect = true;
    tetspan::Image scratch;
    if (!renderer.Render(camera, tf, dissect, scratch, result.DissectStats, error))
    {
      return false;
    }
    result.HaveDissect = true;
  }
  for (int k = 1; k <= o.TfEdits; ++k)
  {
    // A transfer-function edit: the same nodes with the opacity scaled, alternately up and down
    // (rays end earlier or later than in the timed frames) and never twice the same.
    const double factor = (k % 2 ? 1.25 : 0.8) * (1.0 + 0.01 * k);
    tetspan::TransferFunction edited;
    for (const auto& n : tf.GetNodes())
    {
      edited.AddNode(n.S, n.R, n.G, n.B, n.Tau * factor);
    }
    edited.SetClamping(tf.GetClamping());
    edited.Finalize();
    tetspan::Image scratch;
    tetspan::RenderStatistics st;
    const auto t0 = Clock::now();
    if (!renderer.Render(camera, edited, options, scratch, st, error))
    {
      return false;
    }
    result.TfEditTimes.push_back(Seconds(t0, Clock::now()));
    result.TfEditModes.push_back(st.CrossingCache.empty() ? "full" : st.CrossingCache);
    result.CrossingCacheBytes = st.CrossingCacheBytes;
  }
  result.HaveStats = true;
  result.AlgorithmUsed = result.Stats.AlgorithmUsed;
  result.RGBA = std::move(image.RGBA);
  for (size_t p = 3; p < result.RGBA.size(); p += 4)
  {
    result.CoveredPixels += result.RGBA[p] > 0.0f ? 1 : 0;
  }
  return true;
}

/// VTK camera that reproduces tetspan::Camera::Orbit (parallel or perspective, pixel centres).
void SetVTKCamera(const tetspan::Camera& cam, const double center[3], double perspectiveAngle,
  vtkCamera* vcam)
{
  const double* m = cam.EyeFromWorld;
  // The eye looks down -z_eye: the world direction of +z_eye is row 2, of +y_eye row 1.
  const double zAxis[3] = { m[8], m[9], m[10] };
  const double yAxis[3] = { m[4], m[5], m[6] };
  // t_z = -row2 . center - eyeDistance.
  const double distance =
    -(m[11] + zAxis[0] * center[0] + zAxis[1] * center[1] + zAxis[2] * center[2]);
  vcam->SetFocalPoint(center[0], center[1], center[2]);
  vcam->SetPosition(center[0] + distance * zAxis[0], center[1] + distance * zAxis[1],
    center[2] + distance * zAxis[2]);
  vcam->SetViewUp(yAxis[0], yAxis[1], yAxis[2]);
  vcam->SetWindowCenter(0.0, 0.0);
  if (perspectiveAngle > 0.0)
  {
    vcam->SetParallelProjection(0);
    vcam->SetUseHorizontalViewAngle(0);
    vcam->SetViewAngle(perspectiveAngle);
  }
  else
  {
    vcam->SetParallelProjection(1);
    vcam->SetParallelScale(0.5 * cam.Height / cam.Fy);
  }
}

bool RenderWithVTK(const Options& o, vtkUnstructuredGrid* grid, const ScalarField& scalars,
  vtkColorTransferFunction* ctf, vtkPiecewiseFunction* pwf, const tetspan::Camera& camera,
  const double center[3], RunResult& result, std::string* error)
{
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display)
  {
    *error = "the vtk-* algorithms need an X display (Debian's VTK renders offscreen through "
             "GLX): set DISPLAY or run under xvfb-run -a -s \"-screen 0 1280x1024x24\"";
    return false;
  }
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(ctf);
  property->SetScalarOpacity(pwf);
  property->SetScalarOpacityUnitDistance(1.0);
  property->SetInterpolationTypeToLinear();
  property->ShadeOff();

  vtkSmartPointer<vtkUnstructuredGridVolumeMapper> mapper;
  if (o.Algorithm == "vtk-bunyk" || o.Algorithm == "vtk-bunyk-linear")
  {
    vtkNew<vtkUnstructuredGridVolumeRayCastMapper> rc;
    rc->AutoAdjustSampleDistancesOff();
    rc->SetImageSampleDistance(1.0);
    rc->SetMinimumImageSampleDistance(1.0);
    rc->SetMaximumImageSampleDistance(1.0);
    if (o.Threads > 0)
    {
      rc->SetNumberOfThreads(o.Threads);
    }
    if (o.Algorithm == "vtk-bunyk-linear")
    {
      vtkNew<vtkUnstructuredGridLinearRayIntegrator> linear;
      rc->SetRayIntegrator(linear);
    }
    mapper = rc;
  }
  else if (o.Algorithm == "vtk-zsweep")
  {
    vtkNew<vtkUnstructuredGridVolumeZSweepMapper> zs;
    zs->AutoAdjustSampleDistancesOff();
    zs->SetImageSampleDistance(1.0);
    zs->SetMinimumImageSampleDistance(1.0);
    zs->SetMaximumImageSampleDistance(1.0);
    mapper = zs;
  }
  else
  {
    mapper = vtkSmartPointer<vtkProjectedTetrahedraMapper>::New();
  }
  mapper->SetInputData(grid);
  mapper->SelectScalarArray(scalars.Name.c_str());
  if (scalars.CellData)
  {
    mapper->SetScalarModeToUseCellFieldData();
  }
  else
  {
    mapper->SetScalarModeToUsePointFieldData();
  }

  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);

  vtkNew<vtkRenderer> ren;
  ren->SetBackground(0, 0, 0);
  ren->SetBackgroundAlpha(0.0);
  ren->AddVolume(volume);
  vtkNew<vtkCamera> vcam;
  SetVTKCamera(camera, center, o.Perspective, vcam);
  ren->SetActiveCamera(vcam);
  ren->ResetCameraClippingRange();

  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->SetAlphaBitPlanes(1);
  win->SetMultiSamples(0);
  win->SetSize(o.Width, o.Height);
  win->AddRenderer(ren);

  StartMemory(result);
  for (int r = 0; r < o.Repeat; ++r)
  {
    const auto t0 = Clock::now();
    win->Render();
    win->WaitForCompletion();
    result.Times.push_back(Seconds(t0, Clock::now()));
    if (r == 0)
    {
      auto* pt = vtkProjectedTetrahedraMapper::SafeDownCast(mapper);
      if (pt && !pt->IsSupported(win))
      {
        *error = "vtkProjectedTetrahedraMapper is not supported by this OpenGL context";
        return false;
      }
    }
  }

  result.AfterRender = ReadMemory();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(win);
  grab->SetInputBufferTypeToRGBA();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->Update();
  vtkImageData* img = grab->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  auto* bytes = vtkUnsignedCharArray::SafeDownCast(img->GetPointData()->GetScalars());
  if (!bytes || dims[0] != o.Width || dims[1] != o.Height || bytes->GetNumberOfComponents() != 4)
  {
    *error = "could not read back the RGBA framebuffer";
    return false;
  }
  // The framebuffer holds VTK's premultiplied RGBA8 (blended with ONE, ONE_MINUS_SRC_ALPHA over
  // a transparent black background), bottom row first like the core's image.
  const size_t n = static_cast<size_t>(o.Width) * o.Height;
  result.RGBA.resize(4 * n);
  const unsigned char* src = bytes->GetPointer(0);
  for (size_t k = 0; k < 4 * n; ++k)
  {
    result.RGBA[k] = src[k] / 255.0f;
  }
  for (size_t p = 0; p < n; ++p)
  {
    result.CoveredPixels += src[4 * p + 3] > 0 ? 1 : 0;
  }
  result.AlgorithmUsed = o.Algorithm;
  return true;
}

// ---------------------------------------------------------------------------------------------
// Statistics

std::string JsonNumbers(const std::vector<double>& v)
{
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i)
  {
    s += (i ? ", " : "") + JsonNumber(v[i]);
  }
  return s + "]";
}

struct Summary
{
  double Median = 0, Min = 0, Max = 0;
};

Summary Summarize(std::vector<double> t)
{
  Summary s;
  if (t.empty())
  {
    return s;
  }
  std::sort(t.begin(), t.end());
  const size_t n = t.size();
  s.Median = n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
  s.Min = t.front();
  s.Max = t.back();
  return s;
}

/// One RenderStatistics as a JSON object body (the fields of tetspan::RenderStatistics).
bool WriteStats(const std::string& path, const Options& o, const ScalarField& scalars,
  const tetspan::Mesh& mesh, const double worldBounds[6], const std::string& tfDescription,
  const tetspan::TransferFunction& tf, double loadSeconds, double meshSeconds,
  const MemorySample& loaded, const RunResult& r, std::string* error)
{
  const Summary s = Summarize(r.Times);
  const tetspan::RenderStatistics& st = r.Stats;
  std::ostringstream j;
  j << "{\n";
  j << "  \"tool\": \"tetspan-render\",\n";
  j << "  \"renderer\": " << JsonString(o.IsVTK() ? "vtk" : "tetspan") << ",\n";
  j << "  \"algorithm\": " << JsonString(o.Algorithm) << ",\n";
  j << "  \"algorithm_used\": " << JsonString(r.AlgorithmUsed) << ",\n";
  j << "  \"sampling\": " << JsonString(o.IsVTK() ? "n/a" : o.SamplingText) << ",\n";
  j << "  \"sample_distance\": " << JsonNumber(o.SampleDistance) << ",\n";
  j << "  \"ert\": " << JsonNumber(o.Ert) << ",\n";
  j << "  \"opacity_scale\": " << JsonNumber(o.OpacityScale) << ",\n";
  j << "  \"threads_requested\": " << o.Threads << ",\n";
  j << "  \"scanline_screen\": " << (o.ScanlineScreen ? "true" : "false") << ",\n";
  j << "  \"vtk_pixel_convention\": " << (o.VTKPixelConvention ? "true" : "false") << ",\n";
  j << "  \"mc_sec\": " << (o.MeltingCellsSec ? "true" : "false") << ",\n";
  j << "  \"mc_no_cache\": " << (o.MeltingCellsNoCache ? "true" : "false") << ",\n";
  j << "  \"mc_lifo\": " << (o.MeltingCellsLifo ? "true" : "false") << ",\n";
  j << "  \"mc_scalar\": " << (o.MeltingCellsScalar ? "true" : "false") << ",\n";
  j << "  \"mc_tile_rows\": " << o.MeltingCellsTileRows << ",\n";
  j << "  \"input\": {";
  if (!o.Input.empty())
  {
    j << "\"file\": " << JsonString(o.Input);
  }
  else if (o.Synthetic > 0)
  {
    j << "\"synthetic\": " << o.Synthetic << ", \"refine\": " << o.Refine
      << ", \"tetrahedra\": " << o.Tetrahedra;
  }
  else
  {
    j << "\"xyz\": " << JsonString(o.Xyz) << ", \"q\": " << JsonString(o.Q)
      << ", \"iblanking\": " << (o.IBlanking ? "true" : "false") << ", \"refine\": " << o.Refine
      << ", \"tetrahedra\": " << o.Tetrahedra;
  }
  j << "},\n";
  j << "  \"scalar\": {\"name\": " << JsonString(scalars.Name)
    << ", \"association\": " << JsonString(scalars.CellData ? "cell" : "point")
    << ", \"range\": [" << JsonNumber(scalars.Range[0]) << ", " << JsonNumber(scalars.Range[1])
    << "]},\n";
  j << "  \"transfer_function\": {\"source\": " << JsonString(tfDescription)
    << ", \"nodes\": " << tf.GetNodes().size() << ", \"max_tau\": " << JsonNumber(tf.GetMaxTau())
    << "},\n";
  j << "  \"mesh\": {\"N\": " << mesh.NumPoints << ", \"C\": " << mesh.NumTets
    << ", \"boundary_faces\": " << mesh.BoundaryFaces.size()
    << ", \"flipped_tets\": " << mesh.FlippedTets
    << ", \"degenerate_tets\": " << mesh.DegenerateTets
    << ", \"duplicate_points\": " << mesh.DuplicatePoints
    << ", \"collapsed_tets\": " << mesh.CollapsedTets
    << ", \"non_finite_tets\": " << mesh.NonFiniteTets
    << ", \"non_manifold_faces\": " << mesh.NonManifoldFaces
    << ", \"core_bytes\": " << mesh.CoreBytes() << ", \"bounds\": [";
  for (int k = 0; k < 6; ++k)
  {
    j << (k ? ", " : "") << JsonNumber(worldBounds[k]);
  }
  j << "]},\n";
  j << "  \"image\": {\"width\": " << o.Width << ", \"height\": " << o.Height
    << ", \"covered_pixels\": " << r.CoveredPixels << "},\n";
  j << "  \"view\": [" << JsonNumber(o.View[0]) << ", " << JsonNumber(o.View[1]) << ", "
    << JsonNumber(o.View[2]) << "],\n";
  j << "  \"perspective\": " << JsonNumber(o.Perspective) << ",\n";
  j << "  \"load_seconds\": " << JsonNumber(loadSeconds) << ",\n";
  j << "  \"mesh_build_seconds\": " << JsonNumber(meshSeconds) << ",\n";
  j << "  \"repeat\": " << o.Repeat << ",\n";
  j << "  \"times\": " << JsonNumbers(r.Times) << ",\n";
  j << "  \"median\": " << JsonNumber(s.Median) << ",\n";
  j << "  \"min\": " << JsonNumber(s.Min) << ",\n";
  j << "  \"max\": " << JsonNumber(s.Max) << ",\n";
  if (r.HaveStats)
  {
    j << "  \"statistics\": {\n";
    tetspan::WriteStatisticsJSON(j, st, "    ");
    j << "  },\n";
  }
  else
  {
    j << "  \"statistics\": null,\n";
  }
  if (!r.TfEditTimes.empty())
  {
    // --tf-edits: seconds and how each frame was made (recorded / replayed / full).
    j << "  \"tf_edits\": {\"times\": " << JsonNumbers(r.TfEditTimes) << ", \"crossing_cache\": [";
    for (size_t k = 0; k < r.TfEditModes.size(); ++k)
    {
      j << (k ? ", " : "") << "\"" << r.TfEditModes[k] << "\"";
    }
    j << "], \"crossing_cache_bytes\": " << r.CrossingCacheBytes << "},\n";
  }
  if (!r.InterleaveTimes.empty())
  {
    j << "  \"interleave\": {\"algorithm\": \"" << o.Interleave << "\", \"algorithm_used\": \""
      << r.InterleaveUsed << "\", \"times\": " << JsonNumbers(r.InterleaveTimes) << "},\n";
  }
  if (r.HaveDissect)
  {
    j << "  \"dissection\": {\n";
    tetspan::WriteStatisticsJSON(j, r.DissectStats, "    ");
    j << "  },\n";
  }
  // Bytes; -1 where /proc/self/status is not available. render_peak_rss is the high-water mark
  // of the timed renders (reset before the first: render_peak_reset), load_peak_rss the one of
  // reading, tetrahedralizing and building the mesh.
  j << "  \"memory\": {\"rss_after_load\": " << loaded.Rss << ", \"load_peak_rss\": " << loaded.Peak
    << ", \"rss_before_render\": " << r.BeforeRender.Rss
    << ", \"rss_after_render\": " << r.AfterRender.Rss
    << ", \"render_peak_rss\": " << (r.PeakReset ? r.AfterRender.Peak : -1)
    << ", \"render_peak_reset\": " << (r.PeakReset ? "true" : "false")
    << ", \"peak_rss\": " << std::max(loaded.Peak, r.AfterRender.Peak) << "}\n";
  j << "}\n";
  std::ofstream out(path);
  out << j.str();
  out.close();
  if (!out)
  {
    *error = "cannot write " + path;
    return false;
  }
  return true;
}
}

int main(int argc, char* argv[])
{
  Options o;
  const int parsed = ParseArguments(argc, argv, o);
  if (parsed != 0)
  {
    return parsed < 0 ? 0 : parsed;
  }
  std::string error;
  auto die = [&](const std::string& why) {
    std::fprintf(stderr, "tetspan-render: %s\n", why.c_str());
    return 1;
  };

  const auto tLoad = Clock::now();
  vtkSmartPointer<vtkUnstructuredGrid> grid = LoadGrid(o, &error);
  if (!grid)
  {
    return die(error);
  }
  ScalarField scalars;
  if (!SelectScalars(grid, o.Scalar, scalars, &error))
  {
    return die(error);
  }
  const auto tMesh = Clock::now();
  std::shared_ptr<tetspan::Mesh> mesh = tetspan::bridge::BuildMesh(grid, o.Threads, &error);
  if (!mesh)
  {
    return die(error);
  }
  const auto tReady = Clock::now();
  const MemorySample loaded = ReadMemory();

  double worldBounds[6];
  for (int k = 0; k < 3; ++k)
  {
    worldBounds[2 * k] = mesh->Bounds[2 * k] + mesh->Origin[k];
    worldBounds[2 * k + 1] = mesh->Bounds[2 * k + 1] + mesh->Origin[k];
  }
  const double center[3] = { 0.5 * (worldBounds[0] + worldBounds[1]),
    0.5 * (worldBounds[2] + worldBounds[3]), 0.5 * (worldBounds[4] + worldBounds[5]) };
  const double diagonal = std::sqrt(std::pow(worldBounds[1] - worldBounds[0], 2) +
    std::pow(worldBounds[3] - worldBounds[2], 2) + std::pow(worldBounds[5] - worldBounds[4], 2));

  vtkNew<vtkColorTransferFunction> ctf;
  vtkNew<vtkPiecewiseFunction> pwf;
  std::string tfDescription;
  if (!BuildTransferFunctions(o, scalars.Range, diagonal, ctf, pwf, tfDescription, &error))
  {
    return die(error);
  }
  tetspan::TransferFunction tf;
  tetspan::bridge::BuildTransferFunction(ctf, nullptr, pwf, 1.0, tf);

  tetspan::Camera camera = tetspan::Camera::Orbit(worldBounds, o.View[0], o.View[1], o.View[2],
    o.Width, o.Height, o.Perspective);
  RunResult result;
  bool ok;
  if (o.IsVTK())
  {
    ok = RenderWithVTK(o, grid, scalars, ctf, pwf, camera, center, result, &error);
  }
  else
  {
    if (o.VTKPixelConvention)
    {
      // Ray i through x = i, where VTK's ray caster and ZSweep put it.
      camera.Cx += 0.5;
      camera.Cy += 0.5;
    }
    ok = RenderWithCore(o, mesh, scalars, tf, camera, result, &error);
  }
  if (!ok)
  {
    return die(error);
  }

  const Summary s = Summarize(result.Times);
  if (o.IsVTK())
  {
    std::printf("%s %dx%d: median %.4f s (min %.4f, max %.4f, %d repeats); covered pixels %lld; "
                "N=%lld C=%lld\n",
      o.Algorithm.c_str(), o.Width, o.Height, s.Median, s.Min, s.Max, o.Repeat,
      static_cast<long long>(result.CoveredPixels), static_cast<long long>(mesh->NumPoints),
      static_cast<long long>(mesh->NumTets));
  }
  else
  {
    const tetspan::RenderStatistics& st = result.Stats;
    std::printf("%s (%s) %s %dx%d: median %.4f s (min %.4f, max %.4f, %d repeats, %d threads); "
                "P=%lld R=%lld I=%lld; N=%lld C=%lld\n",
      o.Algorithm.c_str(), st.AlgorithmUsed.c_str(), o.SamplingText.c_str(), o.Width, o.Height,
      s.Median, s.Min, s.Max, o.Repeat, st.Threads, static_cast<long long>(st.Pixels),
      static_cast<long long>(st.RaySegments), static_cast<long long>(st.Intersections),
      static_cast<long long>(mesh->NumPoints), static_cast<long long>(mesh->NumTets));
    if (!result.InterleaveTimes.empty())
    {
      const Summary b = Summarize(result.InterleaveTimes);
      std::vector<double> ratios;
      for (size_t k = 0; k < result.Times.size(); ++k)
      {
        ratios.push_back(result.Times[k] / result.InterleaveTimes[k]);
      }
      const Summary q = Summarize(ratios);
      std::printf("  interleaved %s (%s): median %.4f s (min %.4f); time ratio %s / %s per "
                  "repeat: median %.3f (min %.3f, max %.3f)\n",
        o.Interleave.c_str(), result.InterleaveUsed.c_str(), b.Median, b.Min,
        o.Algorithm.c_str(), o.Interleave.c_str(), q.Median, q.Min, q.Max);
    }
    if (!result.TfEditTimes.empty())
    {
      std::vector<double> later(result.TfEditTimes.begin() + 1, result.TfEditTimes.end());
      const double rest = later.empty() ? 0.0 : Summarize(later).Median;
      std::printf("  tf edits: %zu frames after transfer-function changes: first %.4f s (%s)",
        result.TfEditTimes.size(), result.TfEditTimes[0], result.TfEditModes[0].c_str());
      if (!later.empty())
      {
        std::printf(", then median %.4f s (%s): %.2fx faster than a full frame", rest,
          result.TfEditModes.back().c_str(), s.Median / rest);
      }
      std::printf("; crossing cache %.1f MB\n", result.CrossingCacheBytes / 1048576.0);
    }
    if (st.AlgorithmUsed == "MeltingCells")
    {
      std::printf("  MC memory: Screen %.2f MB, MC arrays %.2f MB; 3.6.2: %lld passes, %lld "
                  "next-entry passes, %lld fallbacks\n",
        st.ScreenBytes / 1048576.0, st.MeltingCellsBytes / 1048576.0,
        static_cast<long long>(st.SecPasses), static_cast<long long>(st.SecRecomputes),
        static_cast<long long>(st.SecFallbacks));
    }
  }

  if (!o.Out.empty() &&
    !tetspan::tools::WriteImage(o.Out, o.Width, o.Height, result.RGBA.data(), &error))
  {
    return die(error);
  }
  if (!o.Stats.empty() &&
    !WriteStats(o.Stats, o, scalars, *mesh, worldBounds, tfDescription, tf,
      Seconds(tLoad, tMesh), Seconds(tMesh, tReady), loaded, result, &error))
  {
    return die(error);
  }
  return 0;
}
