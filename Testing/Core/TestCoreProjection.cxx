// SPDX-License-Identifier: BSD-3-Clause
// The projected vertex keeps its pixel coordinates in sub-pixel units (times Frame::SubPixel).
// Checked here: X() and Y() give back the pixel coordinates exactly; FX() is x * SubPixel rounded
// to nearest, ties to even, across the guard band and on exact ties; and InterpolateExit, which
// works in sub-pixel units, gives the same depth, scalar and answer, to the bit, as the same
// arithmetic in pixels (the scale is a power of two), parallel and perspective, slivers included.
#include "TetSpanTestChecks.h"
#include "TetSpanWalk.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>

using namespace tetspan;

namespace
{
bool SameBits(double a, double b)
{
  return std::memcmp(&a, &b, sizeof(double)) == 0;
}

/// InterpolateExit's operations on pixel coordinates (the form before sub-pixel units).
bool ExitInPixels(const Frame& frame, const ExitTriangle& tri, double x, double y, double& depth,
  double& scalar)
{
  const ProjectedVertex* pv = frame.Vertices.data();
  const ProjectedVertex &p = pv[tri.Apex], &u = pv[tri.U], &v = pv[tri.V];
  const double dx = x - p.X(), dy = y - p.Y();
  const double ux = u.X() - p.X(), uy = u.Y() - p.Y(), vx = v.X() - p.X(), vy = v.Y() - p.Y();
  const double area = ux * vy - uy * vx;
  if (!(std::fabs(area) >= SliverLimit * (std::fabs(ux * vy) + std::fabs(uy * vx))))
  {
    return false;
  }
  const double wv = ux * dy - uy * dx, wu = dx * vy - dy * vx;
  return BlendOnFace(
    frame, frame.Perspective, tri.Apex, tri.U, tri.V, area - wu - wv, wu, wv, area, depth, scalar);
}
}

int main()
{
  std::mt19937_64 rng(11);
  const double S = static_cast<double>(Frame::SubPixel);

  // Snapping: random coordinates at every scale of the guard band, and exact half-sub-pixel ties.
  int64_t snaps = 0, snapErrors = 0, ties = 0;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int n = 0; n < 200000; ++n)
  {
    const double scale = std::ldexp(1.0, static_cast<int>(n % 42)); // 1 to 2^41 pixels
    double x = unit(rng) * scale;
    const bool tie = n % 5 == 0;
    int64_t k = 0;
    if (tie)
    {
      // (k + 1/2) / SubPixel: a tie, which goes to the even one of k and k + 1.
      k = static_cast<int64_t>(unit(rng) * 1e9);
      x = (static_cast<double>(k) + 0.5) / S;
      ++ties;
    }
    const ProjectedVertex v{ x * S, -x * S, 0.0 };
    const double exact = std::nearbyint(x * S); // the default rounding: to nearest, ties to even
    ++snaps;
    bool ok = v.X() == x && v.Y() == -x && v.FX() == static_cast<int64_t>(exact) &&
      v.FY() == static_cast<int64_t>(std::nearbyint(-x * S));
    if (tie)
    {
      ok = ok && (v.FX() == k || v.FX() == k + 1) && v.FX() % 2 == 0 && v.FY() == -v.FX();
    }
    snapErrors += ok ? 0 : 1;
  }
  TETSPAN_CHECK_EQUAL(snapErrors, 0);

  // The exit interpolation: random triangles (some nearly degenerate) and pixel centres, in a
  // parallel and a perspective frame.
  int64_t exits = 0, declined = 0, exitErrors = 0;
  std::uniform_real_distribution<double> coord(-50.0, 650.0), depthDist(1.0, 9.0),
    scalarDist(-3.0, 3.0);
  double scalars[3];
  for (int perspective = 0; perspective < 2; ++perspective)
  {
    Frame frame;
    frame.Perspective = perspective != 0;
    frame.Vertices.resize(3);
    frame.InvDepth.assign(3, 1.0);
    frame.Scalars = scalars;
    for (int n = 0; n < 100000; ++n)
    {
      double x[3], y[3];
      for (int k = 0; k < 3; ++k)
      {
        x[k] = coord(rng);
        y[k] = coord(rng);
      }
      if (n % 4 == 0)
      {
        // A sliver: the third vertex near the line of the first two.
        const double t = unit(rng) * 3.0;
        x[2] = x[0] + t * (x[1] - x[0]) + 1e-7 * unit(rng);
        y[2] = y[0] + t * (y[1] - y[0]);
      }
      for (int k = 0; k < 3; ++k)
      {
        const double depth = depthDist(rng);
        frame.Vertices[k] = ProjectedVertex{ x[k] * S, y[k] * S, depth };
        frame.InvDepth[k] = 1.0 / depth;
        scalars[k] = scalarDist(rng);
      }
      const double px = std::floor(coord(rng)) + 0.5, py = std::floor(coord(rng)) + 0.5;
      const ExitTriangle tri{ 0, 1, 2 };
      double z0 = 0, s0 = 0, z1 = 0, s1 = 0;
      const bool sub = InterpolateExit(frame, frame.Perspective, tri, px * S, py * S, z0, s0);
      const bool pix = ExitInPixels(frame, tri, px, py, z1, s1);
      ++exits;
      declined += sub ? 0 : 1;
      if (sub != pix || (sub && (!SameBits(z0, z1) || !SameBits(s0, s1))))
      {
        if (++exitErrors <= 5)
        {
          std::fprintf(stderr, "exit %d (perspective %d): %d/%d, depth %.17g/%.17g\n", n,
            perspective, int(sub), int(pix), z0, z1);
        }
      }
    }
  }
  TETSPAN_CHECK_EQUAL(exitErrors, 0);
  TETSPAN_CHECK(declined > 1000 && declined < exits / 2); // slivers were declined, not all

  std::printf("projection: %lld snaps (%lld ties), %lld errors; %lld exits (%lld declined as "
              "slivers), %lld differ from the arithmetic in pixels\n",
    static_cast<long long>(snaps), static_cast<long long>(ties),
    static_cast<long long>(snapErrors), static_cast<long long>(exits),
    static_cast<long long>(declined), static_cast<long long>(exitErrors));
  return tetspan_test::TestResult("TestCoreProjection");
}
