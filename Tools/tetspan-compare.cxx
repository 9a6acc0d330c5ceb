// SPDX-License-Identifier: BSD-3-Clause
// tetspan-compare [--channels rgba|rgb|a] [--json] A B
//
// Error metrics between two images of equal size, on normalized channel values (8-bit files are
// divided by 255): RMSE over all selected channels of all pixels, PSNR = 20 log10(1 / RMSE) dB
// (peak 1.0; inf for identical images) and the maximum absolute difference. Values are compared as
// stored (premultiplied colour and alpha, no alpha association on read). A file without alpha
// reads as alpha 1. Exit status: 0 compared, 2 bad usage, unreadable file or unequal sizes.
#include "TetSpanToolsImage.h"
#include "TetSpanTypes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

using tetspan::JSONNumber;
using tetspan::JSONString;

namespace
{
void Usage(FILE* f)
{
  std::fprintf(f,
    "usage: tetspan-compare [--channels rgba|rgb|a] [--json] IMAGE_A IMAGE_B\n"
    "Prints RMSE, PSNR (dB, peak 1.0 on normalized channels; inf when identical) and the\n"
    "maximum absolute error over the selected channels (default rgba) of two images of equal\n"
    "size. --json prints one JSON object instead (psnr is null when the images are identical).\n"
    "Exit status 2 on bad usage, unreadable files or images of different sizes.\n");
}


}

int main(int argc, char* argv[])
{
  std::string channels = "rgba";
  bool json = false;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help")
    {
      Usage(stdout);
      return 0;
    }
    else if (arg == "--json")
    {
      json = true;
    }
    else if (arg == "--channels" || arg.rfind("--channels=", 0) == 0)
    {
      if (arg == "--channels")
      {
        if (i + 1 >= argc)
        {
          Usage(stderr);
          return 2;
        }
        channels = argv[++i];
      }
      else
      {
        channels = arg.substr(std::strlen("--channels="));
      }
      if (channels != "rgba" && channels != "rgb" && channels != "a")
      {
        std::fprintf(stderr, "tetspan-compare: --channels must be rgba, rgb or a\n");
        return 2;
      }
    }
    else if (arg.size() > 1 && arg[0] == '-')
    {
      std::fprintf(stderr, "tetspan-compare: unknown option %s\n", arg.c_str());
      Usage(stderr);
      return 2;
    }
    else
    {
      files.push_back(arg);
    }
  }
  if (files.size() != 2)
  {
    Usage(stderr);
    return 2;
  }

  int w[2], h[2], nch[2];
  std::vector<float> img[2];
  for (int k = 0; k < 2; ++k)
  {
    std::string error;
    if (!tetspan::tools::ReadImage(files[k], w[k], h[k], nch[k], img[k], &error))
    {
      std::fprintf(stderr, "tetspan-compare: %s\n", error.c_str());
      return 2;
    }
  }
  if (w[0] != w[1] || h[0] != h[1])
  {
    std::fprintf(stderr, "tetspan-compare: image sizes differ: %s is %dx%d, %s is %dx%d\n",
      files[0].c_str(), w[0], h[0], files[1].c_str(), w[1], h[1]);
    return 2;
  }

  int first = 0, last = 4;
  if (channels == "rgb")
  {
    last = 3;
  }
  else if (channels == "a")
  {
    first = 3;
  }
  const size_t n = static_cast<size_t>(w[0]) * h[0];
  double sum2[4] = { 0, 0, 0, 0 };
  double maxAbs = 0.0;
  size_t differing = 0;
  for (size_t p = 0; p < n; ++p)
  {
    bool differs = false;
    for (int c = first; c < last; ++c)
    {
      const double d = double(img[0][4 * p + c]) - double(img[1][4 * p + c]);
      sum2[c] += d * d;
      maxAbs = std::max(maxAbs, std::fabs(d));
      differs = differs || d != 0.0;
    }
    differing += differs ? 1 : 0;
  }
  double total = 0.0;
  double rmsePerChannel[4] = { 0, 0, 0, 0 };
  for (int c = first; c < last; ++c)
  {
    total += sum2[c];
    rmsePerChannel[c] = std::sqrt(sum2[c] / double(n));
  }
  const double rmse = std::sqrt(total / (double(n) * (last - first)));
  const double psnr = rmse > 0.0 ? 20.0 * std::log10(1.0 / rmse) : INFINITY;

  if (json)
  {
    std::printf("{\"a\": %s, \"b\": %s, \"width\": %d, \"height\": %d, \"channels\": %s, "
                "\"rmse\": %s, \"psnr\": %s, \"identical\": %s, \"max_abs_error\": %s, "
                "\"differing_pixels\": %zu, \"rmse_per_channel\": {",
      JSONString(files[0]).c_str(), JSONString(files[1]).c_str(), w[0], h[0],
      JSONString(channels).c_str(), JSONNumber(rmse).c_str(), JSONNumber(psnr).c_str(),
      rmse == 0.0 ? "true" : "false", JSONNumber(maxAbs).c_str(), differing);
    const char* names = "rgba";
    for (int c = first; c < last; ++c)
    {
      std::printf("%s\"%c\": %s", c == first ? "" : ", ", names[c],
        JSONNumber(rmsePerChannel[c]).c_str());
    }
    std::printf("}}\n");
  }
  else
  {
    if (std::isfinite(psnr))
    {
      std::printf("RMSE %.6g  PSNR %.2f dB  max abs error %.6g  (%s, %dx%d, %zu pixels differ)\n",
        rmse, psnr, maxAbs, channels.c_str(), w[0], h[0], differing);
    }
    else
    {
      std::printf("RMSE 0  PSNR inf dB  max abs error 0  (%s, %dx%d, identical)\n",
        channels.c_str(), w[0], h[0]);
    }
  }
  return 0;
}
