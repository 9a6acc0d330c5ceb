// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanToolsImage.h
 * @brief Image files for the command-line tools (OpenImageIO), shared by tetspan-render and
 * tetspan-compare so that both agree on channel layout, orientation and alpha.
 *
 * Pixels are premultiplied RGBA. Files store the premultiplied colour as it is (the image
 * composited over black) plus alpha: OpenImageIO's automatic (de)association of alpha for PNG is
 * switched off on write and on read, so a value written is the value read back.
 * - .exr: 32-bit float, the raw premultiplied values;
 * - any other extension (.png, .tif, ...): 8 bits per channel, round(clamp(v, 0, 1) * 255).
 */
#ifndef TetSpanToolsImage_h
#define TetSpanToolsImage_h

#include <string>
#include <vector>

namespace tetspan
{
namespace tools
{

/// Writes width x height RGBA floats given bottom row first (the renderer's and OpenGL's order).
bool WriteImage(const std::string& path, int width, int height, const float* rgbaBottomUp,
  std::string* error);

/**
 * Reads an image as normalized float RGBA, top row first (file order). Gray expands to RGB and a
 * missing alpha channel reads as 1. channelsInFile receives the file's channel count.
 */
bool ReadImage(const std::string& path, int& width, int& height, int& channelsInFile,
  std::vector<float>& rgba, std::string* error);

/// True when the path ends in .exr (case-insensitive).
bool IsFloatImagePath(const std::string& path);

} // namespace tools
} // namespace tetspan

#endif
