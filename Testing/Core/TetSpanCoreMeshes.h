// SPDX-License-Identifier: BSD-3-Clause
// Meshes and oracles for the core tests: tetrahedralized boxes (Kuhn split, conforming), unions of
// boxes (non-convex), and the exact chord length of a ray through axis-aligned boxes. Image
// comparison (MaxDiff) and the equivalence harness are TetSpanSameImage.h.
#ifndef TetSpanCoreMeshes_h
#define TetSpanCoreMeshes_h

#include "TetSpanRenderer.h"
#include "TetSpanSameImage.h"
#include "TetSpanScene.h"
#include "TetSpanTestChecks.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace tetspan_test
{

struct RawMesh
{
  std::vector<double> Points;
  std::vector<int64_t> Tets;
};

/// Box [lo, hi] split into nx*ny*nz cubes of 6 Kuhn tets each, optionally skipping cells.
template <typename Keep>
RawMesh MakeBoxGrid(const double lo[3], const double hi[3], int nx, int ny, int nz, Keep keep)
{
  RawMesh m;
  const int px = nx + 1, py = ny + 1, pz = nz + 1;
  for (int k = 0; k < pz; ++k)
    for (int j = 0; j < py; ++j)
      for (int i = 0; i < px; ++i)
      {
        m.Points.push_back(lo[0] + (hi[0] - lo[0]) * i / nx);
        m.Points.push_back(lo[1] + (hi[1] - lo[1]) * j / ny);
        m.Points.push_back(lo[2] + (hi[2] - lo[2]) * k / nz);
      }
  auto id = [&](int i, int j, int k) { return int64_t(i) + px * (int64_t(j) + py * int64_t(k)); };
  const int perms[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 },
    { 2, 1, 0 } };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
      {
        if (!keep(i, j, k))
        {
          continue;
        }
        for (const auto& p : perms)
        {
          int c[3] = { 0, 0, 0 };
          int64_t v[4];
          v[0] = id(i, j, k);
          c[p[0]] = 1;
          v[1] = id(i + c[0], j + c[1], k + c[2]);
          c[p[1]] = 1;
          v[2] = id(i + c[0], j + c[1], k + c[2]);
          v[3] = id(i + 1, j + 1, k + 1);
          m.Tets.insert(m.Tets.end(), v, v + 4);
        }
      }
  return m;
}

inline RawMesh MakeBox(const double lo[3], const double hi[3], int nx, int ny, int nz)
{
  return MakeBoxGrid(lo, hi, nx, ny, nz, [](int, int, int) { return true; });
}

inline std::shared_ptr<tetspan::Mesh> BuildMesh(const RawMesh& raw)
{
  auto mesh = std::make_shared<tetspan::Mesh>();
  std::string error;
  if (!mesh->Build(raw.Points.data(), static_cast<int64_t>(raw.Points.size() / 3),
        raw.Tets.data(), static_cast<int64_t>(raw.Tets.size() / 4), nullptr, nullptr, 0, &error))
  {
    return nullptr;
  }
  return mesh;
}

/// Parameters [t0, t1] where the line o + t d is inside the closed box [lo, hi] (slab method);
/// false when it misses the box.
inline bool BoxInterval(const double lo[3], const double hi[3], const double o[3],
  const double d[3], double& t0, double& t1)
{
  t0 = -std::numeric_limits<double>::infinity();
  t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k)
  {
    if (d[k] == 0.0)
    {
      if (o[k] < lo[k] || o[k] > hi[k])
      {
        return false;
      }
      continue;
    }
    double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
    if (a > b)
    {
      std::swap(a, b);
    }
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t1 > t0;
}

/// Chord length of the ray (o, d), t >= 0, through the closed box [lo, hi].
inline double BoxChord(const double lo[3], const double hi[3], const double o[3], const double d[3])
{
  double t0, t1;
  if (!BoxInterval(lo, hi, o, d, t0, t1))
  {
    return 0.0;
  }
  t0 = std::max(t0, 0.0);
  return t1 > t0 ? t1 - t0 : 0.0;
}

/// A transfer function with constant colour and attenuation over the scalar range.
inline tetspan::TransferFunction ConstantTF(double tau, double r = 1, double g = 1, double b = 1)
{
  tetspan::TransferFunction tf;
  tf.AddNode(-1e30, r, g, b, tau);
  tf.AddNode(1e30, r, g, b, tau);
  tf.Finalize();
  return tf;
}

/// Renders one frame; a failed render is reported and counted as a test failure.
inline tetspan::Image Render(tetspan::Renderer& r, const tetspan::Camera& cam,
  const tetspan::TransferFunction& tf, const tetspan::RenderOptions& opt,
  tetspan::RenderStatistics* statsOut = nullptr)
{
  tetspan::Image img;
  tetspan::RenderStatistics stats;
  std::string error;
  if (!r.Render(cam, tf, opt, img, stats, &error))
  {
    std::fprintf(stderr, "render failed: %s\n", error.c_str());
    ++tetspan_test::Failures();
  }
  if (statsOut)
  {
    *statsOut = stats;
  }
  return img;
}

} // namespace tetspan_test

#endif
