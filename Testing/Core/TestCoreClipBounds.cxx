// SPDX-License-Identifier: BSD-3-Clause
// RenderOptions::ClipBounds, the sort-last cut: boxes that tile the mesh's bounds render pieces
// whose front-to-back composite (premultiplied "over", each pixel's boxes in the order its ray
// enters them) is the image of the whole mesh. Every frame algorithm, Exact sampling, early ray
// termination off, parallel and perspective cameras, on a box grid with a non-convex hole and a
// multi-node transfer function (pieces that cross nodes on both sides of a cut):
// - two boxes cut at x = 0.37 (through cells), four boxes (a kd split: x = 0.37, then y = 0.61
//   and y = 0.29 on either side), and two boxes cut on a grid plane (x = 0.5, faces on the cut):
//   the composite is within 1e-6 of the whole image in every channel (measured: 5.2e-7);
// - a negative control: compositing the pieces in the reverse order is more than 0.05 off;
// - with WholeBounds (the tiling's union), Image::Behind marks exactly the pixels whose ray
//   enters another of the tiling's boxes first (the reference sorts the boxes along the ray),
//   for every box of every tiling; without WholeBounds it is empty;
// - a box around the whole mesh gives the unclipped image bit for bit;
// - a box that holds no cell gives an empty image; invalid bounds are refused with a message.
#include "TetSpanCoreMeshes.h"

#include <array>

using namespace tetspan;
using namespace tetspan_test;

namespace
{
using Box = std::array<double, 6>;

/// Each pixel's boxes composited front to back, in the order the pixel-centre ray enters them
/// (reverse: back to front, the wrong order).
Image Composite(const Camera& cam, const std::vector<Box>& boxes, const std::vector<Image>& parts,
  bool reverse)
{
  Image out = parts[0];
  std::fill(out.RGBA.begin(), out.RGBA.end(), 0.0f);
  for (int j = 0; j < cam.Height; ++j)
  {
    for (int i = 0; i < cam.Width; ++i)
    {
      double o[3], d[3];
      cam.PixelRay(i + 0.5, j + 0.5, o, d);
      std::vector<std::pair<double, size_t>> order;
      for (size_t b = 0; b < boxes.size(); ++b)
      {
        const double lo[3] = { boxes[b][0], boxes[b][2], boxes[b][4] };
        const double hi[3] = { boxes[b][1], boxes[b][3], boxes[b][5] };
        double t0, t1;
        if (BoxInterval(lo, hi, o, d, t0, t1))
        {
          order.emplace_back(t0, b);
        }
      }
      std::sort(order.begin(), order.end());
      if (reverse)
      {
        std::reverse(order.begin(), order.end());
      }
      float* px = &out.RGBA[4 * (static_cast<size_t>(j) * cam.Width + i)];
      for (const auto& entry : order)
      {
        const float* q = &parts[entry.second].RGBA[4 * (static_cast<size_t>(j) * cam.Width + i)];
        const float keep = 1.0f - px[3];
        for (int c = 0; c < 4; ++c)
        {
          px[c] += keep * q[c];
        }
      }
    }
  }
  return out;
}

/// Pixels whose ray hits box `b` where Image::Behind disagrees with the reference (behind where
/// the ray enters another box of the tiling first); `marked` counts the reference's behind.
int64_t BehindMismatches(const Camera& cam, const std::vector<Box>& boxes, size_t b,
  const Image& part, int64_t& marked)
{
  int64_t wrong = 0;
  for (int j = 0; j < cam.Height; ++j)
  {
    for (int i = 0; i < cam.Width; ++i)
    {
      double o[3], d[3];
      cam.PixelRay(i + 0.5, j + 0.5, o, d);
      double first = HUGE_VAL, own = HUGE_VAL;
      for (size_t k = 0; k < boxes.size(); ++k)
      {
        const double lo[3] = { boxes[k][0], boxes[k][2], boxes[k][4] };
        const double hi[3] = { boxes[k][1], boxes[k][3], boxes[k][5] };
        double t0, t1;
        if (BoxInterval(lo, hi, o, d, t0, t1))
        {
          first = std::min(first, t0);
          own = k == b ? t0 : own;
        }
      }
      if (own != HUGE_VAL)
      {
        const bool behind = own > first;
        marked += behind ? 1 : 0;
        wrong += (part.Behind[static_cast<size_t>(j) * cam.Width + i] != 0) != behind ? 1 : 0;
      }
    }
  }
  return wrong;
}

/// The two halves of `box` at coordinate `value` of axis `axis`.
std::pair<Box, Box> Split(const Box& box, int axis, double value)
{
  Box a = box, b = box;
  a[2 * axis + 1] = value;
  b[2 * axis] = value;
  return { a, b };
}
}

int main()
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  // 5 x 5 x 5 cells with a tunnel along z through (1..2, 2): a non-convex mesh.
  const RawMesh raw = MakeBoxGrid(
    lo, hi, 5, 5, 5, [](int i, int j, int) { return !((i == 1 || i == 2) && j == 2); });
  auto mesh = BuildMesh(raw);
  TETSPAN_CHECK(mesh != nullptr);
  if (!mesh)
  {
    return TestResult("TestCoreClipBounds");
  }
  std::vector<double> scalars(raw.Points.size() / 3);
  for (size_t p = 0; p < scalars.size(); ++p)
  {
    const double* x = &raw.Points[3 * p];
    scalars[p] = 0.8 * x[0] + 0.5 * std::sin(3.0 * x[1]) - 0.4 * x[2] * x[0];
  }
  TransferFunction tf;
  tf.AddNode(-0.6, 0.1, 0.2, 0.9, 0.5);
  tf.AddNode(-0.1, 0.9, 0.9, 0.2, 3.0);
  tf.AddNode(0.25, 0.2, 0.8, 0.3, 0.2);
  tf.AddNode(0.6, 0.9, 0.1, 0.1, 4.0);
  tf.AddNode(1.0, 0.5, 0.5, 0.5, 1.0);
  tf.Finalize();

  const Box whole = { 0, 1, 0, 1, 0, 1 };
  const auto halves = Split(whole, 0, 0.37);
  const auto left = Split(halves.first, 1, 0.61), right = Split(halves.second, 1, 0.29);
  const auto onGrid = Split(whole, 0, 0.5);
  const std::vector<std::pair<const char*, std::vector<Box>>> tilings = {
    { "two boxes, x = 0.37", { halves.first, halves.second } },
    { "four boxes (kd)", { left.first, left.second, right.first, right.second } },
    { "two boxes on a grid plane, x = 0.5", { onGrid.first, onGrid.second } },
  };
  const Camera cameras[2] = { Camera::Orbit(whole.data(), 30, 40, 10, 48, 40),
    Camera::Orbit(whole.data(), -25, 130, 0, 40, 48, 35.0) };
  double worst = 0.0, worstReversed = HUGE_VAL;
  for (Algorithm method : { Algorithm::Koyamada, Algorithm::SBRC, Algorithm::HSBRC_EA,
         Algorithm::HSBRC_BBA, Algorithm::MeltingCells })
  {
    RenderOptions opt;
    opt.Method = method;
    opt.Sampling = SamplingMode::Exact;
    opt.EarlyRayTermination = 1.0;
    opt.NumberOfThreads = 2;
    for (const Camera& cam : cameras)
    {
      Renderer r;
      r.SetMesh(mesh);
      std::string error;
      TETSPAN_CHECK(r.SetScalars(scalars.data(), static_cast<int64_t>(scalars.size()), false,
        &error));
      const Image full = Render(r, cam, tf, opt);
      for (const auto& tiling : tilings)
      {
        std::vector<Image> parts;
        int64_t wrong = 0, marked = 0;
        for (const Box& box : tiling.second)
        {
          RenderOptions clipped = opt;
          clipped.ClipBounds = box.data();
          RenderStatistics stats;
          parts.push_back(Render(r, cam, tf, clipped, &stats));
          TETSPAN_CHECK(stats.AlgorithmUsed == AlgorithmName(opt.Method));
          TETSPAN_CHECK(parts.back().Behind.empty());
          clipped.WholeBounds = whole.data();
          const Image marking = Render(r, cam, tf, clipped);
          TETSPAN_CHECK(marking.Behind.size() == marking.RGBA.size() / 4);
          TETSPAN_CHECK(MaxDiff(marking, parts.back()) == 0.0);
          if (marking.Behind.size() == marking.RGBA.size() / 4)
          {
            wrong += BehindMismatches(cam, tiling.second, parts.size() - 1, marking, marked);
          }
        }
        TETSPAN_CHECK(wrong == 0 && marked > 0);
        const double d = MaxDiff(full, Composite(cam, tiling.second, parts, false));
        const double reversed = MaxDiff(full, Composite(cam, tiling.second, parts, true));
        std::printf("%s, %s, %s: composite %.3g from the whole image, reversed order %.3g; "
                    "%lld pixels behind another box, %lld marked otherwise\n",
          AlgorithmName(opt.Method), cam.Perspective ? "perspective" : "parallel",
          tiling.first, d, reversed, static_cast<long long>(marked),
          static_cast<long long>(wrong));
        TETSPAN_CHECK(d <= 1e-6);
        TETSPAN_CHECK(reversed > 0.05);
        worst = std::max(worst, d);
        worstReversed = std::min(worstReversed, reversed);
      }
      // A box around everything: no clip takes effect, the same bits.
      const Box around = { -0.5, 1.5, -0.5, 1.5, -0.5, 1.5 };
      RenderOptions clipped = opt;
      clipped.ClipBounds = around.data();
      TETSPAN_CHECK(MaxDiff(full, Render(r, cam, tf, clipped)) == 0.0);
      // A box beside the mesh: nothing.
      const Box beside = { 2, 3, 0, 1, 0, 1 };
      clipped.ClipBounds = beside.data();
      const Image empty = Render(r, cam, tf, clipped);
      TETSPAN_CHECK(*std::max_element(empty.RGBA.begin(), empty.RGBA.end()) == 0.0f);
    }
  }
  // Invalid bounds: a clear refusal, no image.
  {
    Renderer r;
    r.SetMesh(mesh);
    std::string error;
    r.SetScalars(scalars.data(), static_cast<int64_t>(scalars.size()), false, &error);
    const Box inverted = { 0, 1, 0.7, 0.2, 0, 1 };
    RenderOptions opt;
    opt.ClipBounds = inverted.data();
    Image img;
    RenderStatistics stats;
    TETSPAN_CHECK(!r.Render(cameras[0], tf, opt, img, stats, &error));
    std::printf("inverted bounds: %s\n", error.c_str());
    TETSPAN_CHECK(error.find("clip bounds") != std::string::npos);
    // Whole bounds need the clip bounds they contain.
    opt.ClipBounds = nullptr;
    opt.WholeBounds = whole.data();
    TETSPAN_CHECK(!r.Render(cameras[0], tf, opt, img, stats, &error));
    std::printf("whole bounds alone: %s\n", error.c_str());
    TETSPAN_CHECK(error.find("whole bounds") != std::string::npos);
  }
  std::printf("largest composite difference %.3g (at most 1e-6), smallest reversed %.3g\n", worst,
    worstReversed);
  return TestResult("TestCoreClipBounds");
}
