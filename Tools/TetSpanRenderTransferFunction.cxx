// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanRenderTransferFunction.h"

#include "TetSpanRenderOptions.h"
#include "TetSpanVTKBridge.h"

#include "vtk_jsoncpp.h"

#include <algorithm>
#include <array>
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

/**
 * Maps a preset's points [x a b c ...] onto [lo, hi] as ParaView's "apply preset" with rescaling
 * does (vtkSMTransferFunctionProxy::ApplyPreset): one point becomes two at the ends; the points
 * are sorted by x with std::sort as ParaView sorts them (two points at one x may change places,
 * which decides the side of their step), normalised to [0, 1] and scaled onto [lo, hi] with
 * ParaView's arithmetic.
 */
void Remap(std::vector<double>& v, double lo, double hi)
{
  std::vector<std::array<double, 4>> p(v.size() / 4);
  for (size_t i = 0; i < p.size(); ++i)
  {
    std::copy(&v[4 * i], &v[4 * i] + 4, p[i].begin());
  }
  if (p.size() == 1)
  {
    p.push_back(p[0]);
    p[0][0] = 0.0;
    p[1][0] = 1.0;
  }
  else if (p.size() > 1)
  {
    std::sort(p.begin(), p.end(),
      [](const std::array<double, 4>& a, const std::array<double, 4>& b) { return a[0] < b[0]; });
    const double r0 = p.front()[0], r1 = p.back()[0];
    if (!(r0 == 0.0 && r1 == 1.0))
    {
      const double d = r1 - r0;
      for (auto& q : p)
      {
        q[0] = d > 0.0 ? (q[0] - r0) / d : 0.0;
      }
    }
  }
  v.clear();
  for (auto& q : p)
  {
    q[0] = q[0] * (hi - lo) + lo;
    v.insert(v.end(), q.begin(), q.end());
  }
}

/// ParaView's ColorSpace names (its enumeration); a name it does not know reads as 0 = RGB.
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

/// A colour member [r, g, b] of the preset into rgb (untouched if absent); false with a message
/// if it is not three numbers.
bool PresetColor(const Json::Value& preset, const char* name, double rgb[3], std::string* error,
  const std::string& file)
{
  if (!preset.isMember(name))
  {
    return true;
  }
  std::vector<double> v;
  if (!preset[name].isArray() || !Numbers(preset[name], v) || v.size() != 3)
  {
    *error = file + ": " + name + " must be three numbers";
    return false;
  }
  std::copy(v.begin(), v.end(), rgb);
  return true;
}

/**
 * The fields ParaView's ApplyPreset sets on a colour map besides its points, with the values a
 * new ParaView colour map has where the preset has none (HSVWrap is reset to 0 by ApplyPreset
 * itself).
 */
bool ApplyColorMapFields(
  const RenderToolOptions& o, const Json::Value& preset, vtkColorTransferFunction* ctf,
  std::string* error)
{
  SetColorSpace(ctf, preset.get("ColorSpace", "Diverging").asString());
  ctf->SetHSVWrap(preset.get("HSVWrap", 0).asBool());
  // ParaView's colour maps keep two points at one scalar (a sharp step), as its presets have.
  ctf->SetAllowDuplicateScalars(1);
  double nan[3] = { 1.0, 1.0, 0.0 }, below[3] = { 0.0, 0.0, 0.0 }, above[3] = { 0.5, 0.5, 0.5 };
  if (!PresetColor(preset, "NanColor", nan, error, o.TfFile) ||
    !PresetColor(preset, "BelowRangeColor", below, error, o.TfFile) ||
    !PresetColor(preset, "AboveRangeColor", above, error, o.TfFile))
  {
    return false;
  }
  ctf->SetNanColor(nan);
  ctf->SetBelowRangeColor(below);
  ctf->SetAboveRangeColor(above);
  ctf->SetUseBelowRangeColor(preset.get("UseBelowRangeColor", 0).asBool());
  ctf->SetUseAboveRangeColor(preset.get("UseAboveRangeColor", 0).asBool());
  return true;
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
    Remap(rgb, lo, hi);
  }
  if (!ApplyColorMapFields(o, preset, ctf, error))
  {
    return false;
  }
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
  pwf->SetAllowDuplicateScalars(1); // as ParaView's opacity functions
  std::vector<double> pts;
  if (!Numbers(preset["Points"], pts))
  {
    *error = o.TfFile + ": Points must be numbers";
    return false;
  }
  if (!o.TfAbsolute)
  {
    Remap(pts, lo, hi);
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
  tetspan::bridge::BuildTransferFunction(
    out.Color, nullptr, out.Opacity, 1.0, o.TfTolerance, out.Core);
  return true;
}

} // namespace tools
} // namespace tetspan
