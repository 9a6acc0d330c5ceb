// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanToolsImage.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>

namespace tetspan
{
namespace tools
{

bool IsFloatImagePath(const std::string& path)
{
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos)
  {
    return false;
  }
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == "exr";
}

bool WriteImage(const std::string& path, int width, int height, const float* rgbaBottomUp,
  std::string* error)
{
  auto fail = [&](const std::string& why) {
    if (error)
    {
      *error = why;
    }
    return false;
  };
  if (width <= 0 || height <= 0 || !rgbaBottomUp)
  {
    return fail("empty image");
  }
  auto out = OIIO::ImageOutput::create(path);
  if (!out)
  {
    return fail("cannot create an image writer for " + path + ": " + OIIO::geterror());
  }
  const bool isFloat = IsFloatImagePath(path);
  OIIO::ImageSpec spec(width, height, 4, isFloat ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  spec.alpha_channel = 3;
  // Keep the premultiplied colour: the PNG writer would otherwise divide by alpha.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  if (!out->open(path, spec))
  {
    return fail("cannot open " + path + ": " + out->geterror());
  }
  const size_t row = 4 * static_cast<size_t>(width);
  bool ok;
  if (isFloat)
  {
    std::vector<float> flipped(row * height);
    for (int j = 0; j < height; ++j)
    {
      std::copy(rgbaBottomUp + row * (height - 1 - j), rgbaBottomUp + row * (height - j),
        flipped.begin() + row * j);
    }
    ok = out->write_image(OIIO::TypeDesc::FLOAT, flipped.data());
  }
  else
  {
    std::vector<uint8_t> bytes(row * height);
    for (int j = 0; j < height; ++j)
    {
      const float* src = rgbaBottomUp + row * (height - 1 - j);
      uint8_t* dst = bytes.data() + row * j;
      for (size_t k = 0; k < row; ++k)
      {
        const float v = std::isfinite(src[k]) ? std::min(1.0f, std::max(0.0f, src[k])) : 0.0f;
        dst[k] = static_cast<uint8_t>(std::lround(v * 255.0f));
      }
    }
    ok = out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
  }
  if (!ok)
  {
    return fail("cannot write " + path + ": " + out->geterror());
  }
  if (!out->close())
  {
    return fail("cannot close " + path + ": " + out->geterror());
  }
  return true;
}

bool ReadImage(const std::string& path, int& width, int& height, int& channelsInFile,
  std::vector<float>& rgba, std::string* error)
{
  auto fail = [&](const std::string& why) {
    if (error)
    {
      *error = why;
    }
    return false;
  };
  OIIO::ImageSpec config;
  // Values as stored: no multiplication of PNG colour by alpha on read.
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in)
  {
    return fail("cannot read " + path + ": " + OIIO::geterror());
  }
  const OIIO::ImageSpec& spec = in->spec();
  width = spec.width;
  height = spec.height;
  const int nch = spec.nchannels;
  channelsInFile = nch;
  if (width <= 0 || height <= 0 || nch <= 0)
  {
    return fail(path + " is empty");
  }
  std::vector<float> raw(static_cast<size_t>(width) * height * nch);
  if (!in->read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, raw.data()))
  {
    return fail("cannot read the pixels of " + path + ": " + in->geterror());
  }
  in->close();
  const int alpha =
    spec.alpha_channel >= 0 ? spec.alpha_channel : (nch == 2 || nch >= 4 ? nch - 1 : -1);
  const bool gray = nch <= 2;
  const size_t n = static_cast<size_t>(width) * height;
  rgba.resize(4 * n);
  for (size_t p = 0; p < n; ++p)
  {
    const float* s = raw.data() + p * nch;
    float* d = rgba.data() + 4 * p;
    d[0] = s[0];
    d[1] = gray ? s[0] : s[1];
    d[2] = gray ? s[0] : s[2];
    d[3] = alpha >= 0 ? s[alpha] : 1.0f;
  }
  return true;
}

} // namespace tools
} // namespace tetspan
