// SPDX-License-Identifier: BSD-3-Clause
// tetspan::bridge::PackTextureRGBA8 (the mapper's 8-bit image, SSE2 sixteen channels at a time
// with a scalar tail) against the rule it documents, channel by channel: clamp to [0, 1] (NaN
// and -0 give 0, infinities the nearest end) and round to the nearest level, v * 255 + 0.5
// truncated. Floats from a sweep over every 997th bit pattern (both signs, subnormals, NaNs,
// infinities), every level boundary of [0, 1] at 64 points per level, and the values around
// 0, 1 and the rounding points; image sizes whose channel counts leave every remainder of 16.
// With Image::Behind (a part under another in a truncating 8-bit composite), the marked pixels
// that have alpha are rounded half a level up, v * 255 + 1 truncated (at most 255), every
// channel; marked pixels without alpha and unmarked ones keep the rule.
#include "TetSpanTestChecks.h"
#include "TetSpanTypes.h"
#include "TetSpanVTKBridge.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

namespace
{
unsigned char Level(float v, float offset = 0.5f)
{
  const float c = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;
  return static_cast<unsigned char>(std::fmin(255.0f, c * 255.0f + offset));
}
}

int TestTetSpanTexturePacking(int, char*[])
{
  std::vector<float> values;
  for (uint64_t bits = 0; bits < (uint64_t(1) << 32); bits += 997)
  {
    const uint32_t u = static_cast<uint32_t>(bits);
    float f;
    std::memcpy(&f, &u, sizeof f);
    values.push_back(f);
  }
  for (int i = 0; i <= 255 * 64; ++i)
  {
    values.push_back(i / (255.0f * 64.0f));
  }
  for (int level = 0; level < 256; ++level)
  {
    const float boundary = (level + 0.5f) / 255.0f;
    values.push_back(std::nextafter(boundary, 0.0f));
    values.push_back(boundary);
    values.push_back(std::nextafter(boundary, 2.0f));
  }
  const float special[] = { NAN, -NAN, INFINITY, -INFINITY, 0.0f, -0.0f, 1.0f,
    std::nextafter(1.0f, 2.0f), std::nextafter(1.0f, 0.0f), std::nextafter(0.0f, 1.0f),
    std::nextafter(0.0f, -1.0f) };
  values.insert(values.end(), std::begin(special), std::end(special));

  int wrong = 0, images = 0;
  // Widths 1..9 with height 1 give channel counts 4..36: every remainder of 16 and none.
  for (int width = 1; width <= 9; ++width)
  {
    tetspan::Image image;
    image.Width = width;
    image.Height = 1;
    std::vector<unsigned char> texture;
    int size[2] = { 0, 0 };
    for (size_t start = 0; start < values.size(); start += 4 * width)
    {
      image.RGBA.assign(4 * width, 0.0f);
      for (int c = 0; c < 4 * width && start + c < values.size(); ++c)
      {
        image.RGBA[c] = values[start + c];
      }
      tetspan::bridge::PackTextureRGBA8(image, texture, size);
      for (int c = 0; c < 4 * width; ++c)
      {
        wrong += texture[c] != Level(image.RGBA[c]) ? 1 : 0;
      }
      ++images;
      if (width > 1 && start > 4096)
      {
        break; // the sweep once at width 1 (all remainders are reached at the start)
      }
    }
    TETSPAN_CHECK(size[0] == width && size[1] == 1);
  }
  // One image of the whole sweep: the vector loop over most of it.
  tetspan::Image big;
  big.Width = static_cast<int>(values.size() / 4);
  big.Height = 1;
  big.RGBA.assign(values.begin(), values.begin() + 4 * big.Width);
  std::vector<unsigned char> texture;
  int size[2] = { 0, 0 };
  tetspan::bridge::PackTextureRGBA8(big, texture, size);
  for (size_t c = 0; c < big.RGBA.size(); ++c)
  {
    wrong += texture[c] != Level(big.RGBA[c]) ? 1 : 0;
  }
  TETSPAN_CHECK(texture.size() == big.RGBA.size());
  std::printf("%zu values in %d images and one of %d pixels: %d channels differ from the rule\n",
    values.size(), images, big.Width, wrong);
  TETSPAN_CHECK(wrong == 0);

  // The same image with every third pixel behind another part.
  big.Behind.assign(big.Width, 0);
  for (size_t p = 0; p < big.Behind.size(); p += 3)
  {
    big.Behind[p] = 1;
  }
  tetspan::bridge::PackTextureRGBA8(big, texture, size);
  int wrongBehind = 0, raised = 0;
  for (size_t c = 0; c < big.RGBA.size(); ++c)
  {
    const size_t p = c / 4;
    const bool up = big.Behind[p] && big.RGBA[4 * p + 3] > 0.0f;
    const unsigned char want = Level(big.RGBA[c], up ? 1.0f : 0.5f);
    wrongBehind += texture[c] != want ? 1 : 0;
    raised += want != Level(big.RGBA[c]) ? 1 : 0;
  }
  std::printf("behind other parts: %d channels raised half a level into the next, %d differ from "
              "the rule\n", raised, wrongBehind);
  TETSPAN_CHECK(wrongBehind == 0 && raised > 1000);
  return tetspan_test::TestResult("TestTetSpanTexturePacking");
}
