// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanRenderTransferFunction.h"

#include "TetSpanRenderOptions.h"
#include "TetSpanVTKBridge.h"

#include "vtk_jsoncpp.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <vector>

namespace tetspan
{
namespace tools
{
namespace
{

/// Blue -> white -> red, linear in RGB; opacity ramping from 0 to tauMax over the range.
void SetDefault(vtkColorTransferFunction* ctf, vtkPiecewiseFunction* pwf, double lo, double hi,
  double tauMax)
{
  ctf->SetColorSpaceToRGB();
  ctf->AddRGBPoint(lo, 0, 0, 1);
  ctf->AddRGBPoint(0.5 * (lo + hi), 1, 1, 1);
  ctf->AddRGBPoint(hi, 1, 0, 0);
  pwf->AddPoint(lo, 0.0);
  pwf->AddPoint(hi, tauMax);
}

/// The first preset with RGBPoints in the file (an array of presets or one preset object).
bool ReadPreset(const std::string& path, Json::Value& root, const Json::Value*& preset,
  std::string* error)
{
  std::ifstream in(path);
  if (!in)
  {
    *error = "cannot open the transfer function " + path;
    return false;
  }
  Json::CharReaderBuilder builder;
  std::string parseErrors;
  if (!Json::parseFromStream(builder, in, &root, &parseErrors))
  {
    *error = "cannot parse " + path + ": " + parseErrors;
    return false;
  }
  preset = nullptr;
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
    *error = path + " has no preset with RGBPoints [x r g b ...]";
    return false;
  }
  return true;
}

/// The list's numbers, NaN for anything else; false if any is not a finite number.
bool Numbers(const Json::Value& list, std::vector<double>& v)
{
  v.clear();
  for (const Json::Value& x : list)
  {
    v.push_back(x.isNumeric() ? x.asDouble() : NAN);
  }
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

/// Maps a preset's x span (every stride-th value) onto [lo, hi], as ParaView's "apply preset"
/// with rescaling does.
void Remap(std::vector<double>& v, size_t stride, double lo, double hi)
{
  if (v.size() < stride)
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
}

void SetColorSpace(vtkColorTransferFunction* ctf, const std::string& space)
{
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
}

/// The preset's colours and opacities (scaled to tauMax); without Points the default ramp.
bool ApplyPreset(const RenderToolOptions& o, const Json::Value& preset, double lo, double hi,
  double tauMax, vtkColorTransferFunction* ctf, vtkPiecewiseFunction* pwf, std::string* error)
{
  std::vector<double> rgb;
  if (!Numbers(preset["RGBPoints"], rgb))
  {
    *error = o.TfFile + ": RGBPoints must be numbers";
    return false;
  }
  if (!o.TfAbsolute)
  {
    Remap(rgb, 4, lo, hi);
  }
  SetColorSpace(ctf, preset.get("ColorSpace", "RGB").asString());
  for (size_t i = 0; i + 3 < rgb.size(); i += 4)
  {
    ctf->AddRGBPoint(rgb[i], rgb[i + 1], rgb[i + 2], rgb[i + 3]);
  }
  if (!preset.isMember("Points") || !preset["Points"].isArray() || preset["Points"].size() < 4 ||
    preset["Points"].size() % 4 != 0)
  {
    pwf->AddPoint(lo, 0.0);
    pwf->AddPoint(hi, tauMax);
    return true;
  }
  std::vector<double> pts;
  if (!Numbers(preset["Points"], pts))
  {
    *error = o.TfFile + ": Points must be numbers";
    return false;
  }
  if (!o.TfAbsolute)
  {
    Remap(pts, 4, lo, hi);
  }
  for (size_t i = 0; i + 3 < pts.size(); i += 4)
  {
    pwf->AddPoint(pts[i], pts[i + 1] * tauMax, pts[i + 2], pts[i + 3]);
  }
  return true;
}

/// Fills the VTK functions (opacity node values are tau per world unit).
bool BuildVTKFunctions(const RenderToolOptions& o, const double range[2], double diagonal,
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
    SetDefault(ctf, pwf, lo, hi, tauMax);
    description = "default";
    return true;
  }
  Json::Value root;
  const Json::Value* preset = nullptr;
  if (!ReadPreset(o.TfFile, root, preset, error) ||
    !ApplyPreset(o, *preset, lo, hi, tauMax, ctf, pwf, error))
  {
    return false;
  }
  description = o.TfFile;
  if (preset->isMember("Name") && (*preset)["Name"].isString())
  {
    description += " (" + (*preset)["Name"].asString() + ")";
  }
  return true;
}
} // namespace

bool BuildTransferFunctions(const RenderToolOptions& o, const double range[2], double diagonal,
  RenderTransferFunctions& out, std::string* error)
{
  if (!BuildVTKFunctions(o, range, diagonal, out.Color, out.Opacity, out.Description, error))
  {
    return false;
  }
  tetspan::bridge::BuildTransferFunction(out.Color, nullptr, out.Opacity, 1.0, out.Core);
  return true;
}

} // namespace tools
} // namespace tetspan
