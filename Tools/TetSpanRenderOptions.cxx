// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanRenderOptions.h"

#include "TetSpanRenderOptionTable.h"

#include "vtkVersion.h"

#include <OpenImageIO/oiioversion.h>

#include <sstream>
#include <string>

namespace tetspan
{
namespace tools
{
namespace
{
using Options = RenderToolOptions;

const OptionSpec* FindOption(const std::string& flag)
{
  for (const OptionGroup& g : RenderToolOptionTable())
  {
    for (const OptionSpec& s : g.Rows)
    {
      if (flag == s.Flag && (s.Switch || s.Set))
      {
        return &s;
      }
    }
  }
  return nullptr;
}

/// "  --flag VALUE" in a 24-column margin (one that fills it gets two spaces), then the help.
void PrintRow(FILE* f, const OptionSpec& s)
{
  const std::string shown = s.Shown;
  const size_t width = shown.size() < 22 ? 22 : shown.size() + 2;
  const std::string indent(24, ' ');
  std::string text = "  " + shown + std::string(width - shown.size(), ' ');
  std::istringstream lines(s.Help);
  std::string line;
  for (bool first = true; std::getline(lines, line); first = false)
  {
    text += (first ? "" : indent) + line + "\n";
  }
  std::fputs(text.c_str(), f);
}

/// The combinations of flags that the table's rows cannot judge one by one.
std::string CheckCombinations(const Options& o)
{
  const bool plot3d = !o.Xyz.empty() || !o.Q.empty();
  const int inputs = (o.Input.empty() ? 0 : 1) + (plot3d ? 1 : 0) + (o.Synthetic > 0 ? 1 : 0);
  if (inputs != 1)
  {
    return "give one of --input FILE, --xyz FILE --q FILE or --synthetic N";
  }
  if (plot3d && (o.Xyz.empty() || o.Q.empty()))
  {
    return "Plot3D input needs both --xyz and --q";
  }
  const struct
  {
    bool Given;
    const char* Flag;
  } coreOnly[] = { { o.VTKPixelConvention, "--vtk-pixel-convention" }, { o.Crop, "--crop" },
    { o.Dissect, "--dissect" }, { o.TfEdits > 0, "--tf-edits" },
    { !o.Interleave.empty(), "--interleave" } };
  for (const auto& c : coreOnly)
  {
    if (c.Given && o.IsVTK())
    {
      return std::string(c.Flag) + " applies to the TetSpan core only";
    }
  }
  if ((o.MeltingCellsSec || o.MeltingCellsNoCache || o.MeltingCellsLifo ||
        o.MeltingCellsScalar || o.MeltingCellsAvx2 || o.MeltingCellsTileRows > 0) &&
    (o.IsVTK() || o.Method != tetspan::Algorithm::MeltingCells))
  {
    return "--mc-sec, --mc-no-cache, --mc-lifo, --mc-scalar, --mc-avx2 and --mc-tile-rows "
           "apply to --algorithm mc only";
  }
  if (o.Refine > 1 && !o.Input.empty())
  {
    return "--refine applies to Plot3D or synthetic input";
  }
  return "";
}

int Bad(const std::string& why)
{
  std::fprintf(stderr, "tetspan-render: %s (see --help)\n", why.c_str());
  return 2;
}
} // namespace

void PrintRenderToolUsage(FILE* f)
{
  std::fputs("usage: tetspan-render (--input FILE | --xyz FILE --q FILE [--iblanking] | "
             "--synthetic N)\n"
             "                      [options]\n",
    f);
  for (const OptionGroup& g : RenderToolOptionTable())
  {
    std::fprintf(f, "\n%s:\n", g.Title);
    for (const OptionSpec& s : g.Rows)
    {
      if (s.Shown)
      {
        PrintRow(f, s);
      }
    }
    std::fputs(g.Epilogue.c_str(), f);
  }
  std::fputs(
    "\n"
    "The vtk-* algorithms open an offscreen OpenGL window; Debian's VTK uses GLX, so they need an\n"
    "X display (DISPLAY), e.g. run under  xvfb-run -a -s \"-screen 0 1280x1024x24\" . VTK casts\n"
    "its rays at pixel corners and draws its image as a bilinearly filtered texture, so even with\n"
    "--vtk-pixel-convention TetSpan and VTK images are not expected to agree pixel for pixel.\n"
    "Exit status: 0 rendered, 1 failure, 2 bad usage.\n",
    f);
}

int ParseRenderToolArguments(int argc, char* argv[], RenderToolOptions& o)
{
  for (int i = 1; i < argc; ++i)
  {
    std::string arg = argv[i];
    const char* value = nullptr; // --flag=value
    const size_t eq = arg.find('=');
    if (arg.rfind("--", 0) == 0 && eq != std::string::npos)
    {
      value = argv[i] + eq + 1;
      arg.resize(eq);
    }
    if (arg == "-h" || arg == "--help")
    {
      PrintRenderToolUsage(stdout);
      return -1;
    }
    if (arg == "--version")
    {
      std::printf("tetspan-render: VTK %s, ParaView %s, OpenImageIO %s, compiler %s\n",
        vtkVersion::GetVTKVersion(), TETSPAN_TOOLS_PARAVIEW_VERSION, OIIO_VERSION_STRING,
        TETSPAN_TOOLS_COMPILER);
      return -1;
    }
    const OptionSpec* spec = FindOption(arg);
    if (!spec)
    {
      return Bad("unknown argument '" + arg + "'");
    }
    if (spec->Switch)
    {
      o.*(spec->Switch) = true;
      continue;
    }
    if (!value && i + 1 < argc)
    {
      value = argv[++i];
    }
    if (!value && spec->Missing)
    {
      return Bad(spec->Missing);
    }
    const std::string error = spec->Set(value ? value : "", o);
    if (!error.empty())
    {
      return Bad(error);
    }
  }
  const std::string error = CheckCombinations(o);
  return error.empty() ? 0 : Bad(error);
}

} // namespace tools
} // namespace tetspan
