// SPDX-License-Identifier: BSD-3-Clause
// The scan conversion (ScanConvertFrontTriangle: in int64, each row's span stepped exactly from
// the edges' floor quotients; in WideInt, each row's ends estimated from the edges, or the pixels
// of a narrow triangle's box tested) against the fill rule evaluated at every pixel centre of the
// image: the same pixels, once each, in row order, for both integer widths. Vertices on a
// quarter-pixel lattice put pixel centres on edges and vertices (the tie-break decides); far
// vertices put the zero crossings of the edges far outside the rows.
#include "TetSpanRaster.h"
#include "TetSpanScreen.h"
#include "TetSpanTestChecks.h"

#include <cstdint>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

using namespace tetspan;

namespace
{
using Pixels = std::vector<std::pair<int, int>>;

/// The fill rule at every pixel centre of rows [y0, y1): all three directed edges have the front
/// sign, zeros resolved by TieSign.
Pixels Reference(const ProjectedVertex* pv, int width, int y0, int y1)
{
  Pixels out;
  if (TriangleArea2(pv, 0, 1, 2) <= 0)
  {
    return out;
  }
  auto side = [&](int32_t u, int32_t v, int64_t px, int64_t py) {
    const WideInt e = EdgeFunction(pv, u, v, px, py);
    return e > 0 || (e == 0 && TieSign(pv, u, v) > 0);
  };
  for (int j = y0; j < y1; ++j)
  {
    for (int i = 0; i < width; ++i)
    {
      const int64_t px = PixelCenterFixed(i), py = PixelCenterFixed(j);
      if (side(0, 1, px, py) && side(1, 2, px, py) && side(2, 0, px, py))
      {
        out.emplace_back(i, j);
      }
    }
  }
  return out;
}

template <typename Int>
Pixels Scanned(const ProjectedVertex* pv, int width, int y0, int y1)
{
  Pixels out;
  ScanConvertFrontTriangle<Int>(pv, 0, 1, 2, width, y0, y1,
    [&](int i, int j) { out.emplace_back(i, j); });
  return out;
}

/// The vertex whose snapped coordinates are (fx, fy), exact in double.
void SetVertex(ProjectedVertex& v, int64_t fx, int64_t fy)
{
  v = ProjectedVertex();
  v.XSub = double(fx);
  v.YSub = double(fy);
  TETSPAN_CHECK(v.FX() == fx && v.FY() == fy);
}
}

int main()
{
  std::mt19937_64 rng(7);
  const int width = 23, height = 19;
  const int64_t S = Frame::SubPixel;
  int64_t triangles = 0, pixels = 0, mismatches = 0;
  // Lattices: quarter pixels (centres on edges and vertices), 2^-18 (general position), and far
  // vertices (a triangle much larger than the image, and rows clipped on both sides).
  const int64_t steps[3] = { S / 4, 1, S / 4 };
  const int64_t ranges[3] = { 80, 28 * S, 4000 };
  for (int lattice = 0; lattice < 3; ++lattice)
  {
    std::uniform_int_distribution<int64_t> coord(-ranges[lattice] / 4, ranges[lattice]);
    for (int n = 0; n < 6000; ++n)
    {
      ProjectedVertex pv[3];
      for (int k = 0; k < 3; ++k)
      {
        int64_t x = coord(rng) * steps[lattice], y = coord(rng) * steps[lattice];
        if (lattice == 2 && k > 0)
        {
          x *= 64; // far away: spans cross the whole image, roots far outside it
        }
        SetVertex(pv[k], x, y);
      }
      if (n % 7 == 0)
      {
        // Slivers: the third vertex (nearly) on the line of the first two.
        const int64_t dx = pv[1].FX() - pv[0].FX(), dy = pv[1].FY() - pv[0].FY();
        SetVertex(pv[2], pv[0].FX() + 3 * dx + (n % 3) - 1, pv[0].FY() + 3 * dy);
      }
      if (TriangleArea2(pv, 0, 1, 2) < 0)
      {
        std::swap(pv[1], pv[2]); // the scan conversion draws counter-clockwise faces only
      }
      const int y0 = static_cast<int>(n % 5), y1 = height - static_cast<int>(n % 3);
      const Pixels ref = Reference(pv, width, y0, y1);
      const Pixels wide = Scanned<WideInt>(pv, width, y0, y1);
      // int64_t edge functions hold while differences stay below 2^30 (Frame::NarrowLimit).
      const bool narrow = lattice < 2 || ranges[lattice] * 64 * steps[lattice] < Frame::NarrowLimit;
      const Pixels nar = narrow ? Scanned<int64_t>(pv, width, y0, y1) : ref;
      ++triangles;
      pixels += static_cast<int64_t>(ref.size());
      if (wide != ref || nar != ref)
      {
        if (++mismatches <= 5)
        {
          std::fprintf(stderr,
            "lattice %d triangle %d: (%lld,%lld) (%lld,%lld) (%lld,%lld): %zu reference pixels, "
            "%zu wide, %zu narrow\n",
            lattice, n, static_cast<long long>(pv[0].FX()), static_cast<long long>(pv[0].FY()),
            static_cast<long long>(pv[1].FX()), static_cast<long long>(pv[1].FY()),
            static_cast<long long>(pv[2].FX()), static_cast<long long>(pv[2].FY()), ref.size(),
            wide.size(), nar.size());
        }
      }
    }
  }
  TETSPAN_CHECK(mismatches == 0);
  TETSPAN_CHECK(pixels > 100000); // the triangles did cover pixels, ties included
  std::printf("scan conversion: %lld triangles, %lld pixels, %lld mismatches\n",
    static_cast<long long>(triangles), static_cast<long long>(pixels),
    static_cast<long long>(mismatches));
  return tetspan_test::TestResult("TestCoreRaster");
}
