// SPDX-License-Identifier: BSD-3-Clause
// Unit test of TetSpanTopology: adjacency (shared face, hex grid, non-manifold), orientation,
// degeneracy, non-finite points, for int32 and int64 indices.
#include "TetSpanTestChecks.h"
#include "TetSpanTopology.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <vector>

namespace
{

template <typename IndexT>
struct Adjacency
{
  std::vector<IndexT> Nb;
  std::vector<uint8_t> NbFace;
  tetspan::AdjacencyReport Report;
};

template <typename IndexT>
Adjacency<IndexT> Build(const std::vector<IndexT>& tets, int64_t numPoints, int threads)
{
  Adjacency<IndexT> a;
  const int64_t n = static_cast<int64_t>(tets.size() / 4);
  a.Nb.assign(4 * n, IndexT(-7));
  a.NbFace.assign(4 * n, 77);
  a.Report =
    tetspan::BuildTetAdjacency<IndexT>(tets.data(), n, numPoints, a.Nb.data(), a.NbFace.data(),
      threads);
  return a;
}

template <typename IndexT>
std::array<IndexT, 3> SortedFace(const std::vector<IndexT>& tets, int64_t t, int f)
{
  std::array<IndexT, 3> k = { tets[4 * t + tetspan::TetFaceVertices[f][0]],
    tets[4 * t + tetspan::TetFaceVertices[f][1]], tets[4 * t + tetspan::TetFaceVertices[f][2]] };
  std::sort(k.begin(), k.end());
  return k;
}

// Independent reference: a std::map from sorted face to its users; checks every neighbour entry.
template <typename IndexT>
void CheckAgainstMap(const std::vector<IndexT>& tets, const Adjacency<IndexT>& a)
{
  const int64_t n = static_cast<int64_t>(tets.size() / 4);
  std::map<std::array<IndexT, 3>, std::vector<int64_t>> users;
  for (int64_t t = 0; t < n; ++t)
  {
    for (int f = 0; f < 4; ++f)
    {
      users[SortedFace(tets, t, f)].push_back(4 * t + f);
    }
  }
  int64_t boundary = 0, interior = 0, nonManifold = 0;
  for (const auto& kv : users)
  {
    const auto& u = kv.second;
    if (u.size() == 2)
    {
      ++interior;
      TETSPAN_CHECK(a.Nb[u[0]] == static_cast<IndexT>(u[1] / 4));
      TETSPAN_CHECK(a.NbFace[u[0]] == u[1] % 4);
      TETSPAN_CHECK(a.Nb[u[1]] == static_cast<IndexT>(u[0] / 4));
      TETSPAN_CHECK(a.NbFace[u[1]] == u[0] % 4);
    }
    else
    {
      boundary += static_cast<int64_t>(u.size());
      nonManifold += u.size() > 2 ? 1 : 0;
      for (int64_t f : u)
      {
        TETSPAN_CHECK(a.Nb[f] == IndexT(-1));
        TETSPAN_CHECK(a.NbFace[f] == 255);
      }
    }
  }
  TETSPAN_CHECK(a.Report.InteriorFaces == interior);
  TETSPAN_CHECK(a.Report.BoundaryFaces == boundary);
  TETSPAN_CHECK(a.Report.NonManifoldFaces == nonManifold);
}

template <typename IndexT>
void CheckSymmetric(const Adjacency<IndexT>& a)
{
  const int64_t n = static_cast<int64_t>(a.Nb.size() / 4);
  for (int64_t t = 0; t < n; ++t)
  {
    for (int f = 0; f < 4; ++f)
    {
      const IndexT nb = a.Nb[4 * t + f];
      if (nb < 0)
      {
        TETSPAN_CHECK(a.NbFace[4 * t + f] == 255);
        continue;
      }
      const int g = a.NbFace[4 * t + f];
      TETSPAN_CHECK(g < 4);
      TETSPAN_CHECK(a.Nb[4 * static_cast<int64_t>(nb) + g] == static_cast<IndexT>(t));
      TETSPAN_CHECK(a.NbFace[4 * static_cast<int64_t>(nb) + g] == f);
    }
  }
}

// Two positive unit tets glued on the face {1,2,3}.
template <typename IndexT>
void TestTwoTets()
{
  // Point 4 is the mirror image of point 0 through the plane x + y + z = 1.
  const std::vector<IndexT> tets = { 0, 1, 2, 3, 4, 1, 3, 2 };
  const double pts[] = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 2.0 / 3, 2.0 / 3, 2.0 / 3 };
  TETSPAN_CHECK(tetspan::TetSignedVolume(pts + 0, pts + 3, pts + 6, pts + 9) > 0);
  TETSPAN_CHECK(tetspan::TetSignedVolume(pts + 12, pts + 3, pts + 9, pts + 6) > 0);

  for (int threads : { 1, 2, 0 })
  {
    const Adjacency<IndexT> a = Build(tets, 5, threads);
    TETSPAN_CHECK(a.Report.InteriorFaces == 1);
    TETSPAN_CHECK(a.Report.BoundaryFaces == 6);
    TETSPAN_CHECK(a.Report.NonManifoldFaces == 0);
    // Face 0 of tet 0 is {1,2,3}; in tet 1 the vertex opposite that face is local 0 as well.
    TETSPAN_CHECK(a.Nb[0] == 1 && a.NbFace[0] == 0);
    TETSPAN_CHECK(a.Nb[4] == 0 && a.NbFace[4] == 0);
    for (int f = 1; f < 4; ++f)
    {
      TETSPAN_CHECK(a.Nb[f] == IndexT(-1) && a.NbFace[f] == 255);
      TETSPAN_CHECK(a.Nb[4 + f] == IndexT(-1) && a.NbFace[4 + f] == 255);
    }
  }
}

// The face table: every face normal (right-hand rule) points away from the opposite vertex.
void TestFaceOrientation()
{
  const double p[4][3] = { { 0.1, 0.2, 0.0 }, { 1.3, 0.1, 0.2 }, { 0.2, 1.1, 0.1 },
    { 0.3, 0.2, 0.9 } };
  TETSPAN_CHECK(tetspan::TetSignedVolume(p[0], p[1], p[2], p[3]) > 0);
  for (int f = 0; f < 4; ++f)
  {
    const int* fv = tetspan::TetFaceVertices[f];
    TETSPAN_CHECK(fv[0] != f && fv[1] != f && fv[2] != f);
    // Opposite vertex seen from the oriented face: negative volume means it is behind it.
    TETSPAN_CHECK(tetspan::TetSignedVolume(p[fv[0]], p[fv[1]], p[fv[2]], p[f]) < 0);
  }
  TETSPAN_CHECK_NEAR(tetspan::TetSignedVolume(p[0], p[1], p[2], p[3]),
    -tetspan::TetSignedVolume(p[0], p[1], p[3], p[2]), 1e-15);
  const double o[3] = { 0, 0, 0 }, x[3] = { 1, 0, 0 }, y[3] = { 0, 1, 0 }, z[3] = { 0, 0, 1 };
  TETSPAN_CHECK_NEAR(tetspan::TetSignedVolume(o, x, y, z), 1.0 / 6.0, 1e-15);
}

// n x n x n hexes, each split into the 6 Kuhn tets (conforming by construction).
template <typename IndexT>
void MakeKuhnGrid(int n, std::vector<double>& pts, std::vector<IndexT>& tets)
{
  const int np = n + 1;
  pts.clear();
  tets.clear();
  for (int k = 0; k < np; ++k)
    for (int j = 0; j < np; ++j)
      for (int i = 0; i < np; ++i)
      {
        pts.push_back(i);
        pts.push_back(j);
        pts.push_back(k);
      }
  auto id = [np](int i, int j, int k) { return static_cast<IndexT>(i + np * (j + np * k)); };
  const int perms[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 },
    { 2, 1, 0 } };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& p : perms)
        {
          int c[3] = { i, j, k };
          tets.push_back(id(c[0], c[1], c[2]));
          c[p[0]]++;
          tets.push_back(id(c[0], c[1], c[2]));
          c[p[1]]++;
          tets.push_back(id(c[0], c[1], c[2]));
          c[p[2]]++;
          tets.push_back(id(c[0], c[1], c[2]));
        }
}

template <typename IndexT>
void TestHexGrid()
{
  std::vector<double> pts;
  std::vector<IndexT> tets;
  MakeKuhnGrid<IndexT>(2, pts, tets);
  const int64_t numTets = static_cast<int64_t>(tets.size() / 4);
  const int64_t numPoints = static_cast<int64_t>(pts.size() / 3);
  TETSPAN_CHECK(numTets == 48 && numPoints == 27);

  // Half of the Kuhn tets are left-handed; orientation fixes exactly those and keeps the volume.
  const tetspan::OrientationReport o =
    tetspan::OrientTetsPositive<IndexT>(pts.data(), numPoints, tets.data(), numTets);
  TETSPAN_CHECK(o.Flipped == 24);
  TETSPAN_CHECK(o.Degenerate == 0 && o.NonFinite == 0);
  double volume = 0.0;
  for (int64_t t = 0; t < numTets; ++t)
  {
    const double v = tetspan::TetSignedVolume(&pts[3 * tets[4 * t]], &pts[3 * tets[4 * t + 1]],
      &pts[3 * tets[4 * t + 2]], &pts[3 * tets[4 * t + 3]]);
    TETSPAN_CHECK_NEAR(v, 1.0 / 6.0, 1e-14);
    volume += v;
  }
  TETSPAN_CHECK_NEAR(volume, 8.0, 1e-12);

  for (int threads : { 1, 2, 4 })
  {
    const Adjacency<IndexT> a = Build(tets, numPoints, threads);
    // The boundary is 6 sides x 4 quads x 2 triangles; 4 * 48 = 192 face slots in all.
    TETSPAN_CHECK(a.Report.BoundaryFaces == 48);
    TETSPAN_CHECK(a.Report.InteriorFaces == (192 - 48) / 2);
    TETSPAN_CHECK(a.Report.NonManifoldFaces == 0);
    CheckSymmetric(a);
    CheckAgainstMap(tets, a);
  }

  // Large enough to use several threads; threaded and serial results must be identical.
  MakeKuhnGrid<IndexT>(24, pts, tets);
  const int64_t bigPoints = static_cast<int64_t>(pts.size() / 3);
  const Adjacency<IndexT> serial = Build(tets, bigPoints, 1);
  const Adjacency<IndexT> threaded = Build(tets, bigPoints, 4);
  TETSPAN_CHECK(serial.Nb == threaded.Nb);
  TETSPAN_CHECK(serial.NbFace == threaded.NbFace);
  TETSPAN_CHECK(serial.Report.BoundaryFaces == 6 * 24 * 24 * 2);
  TETSPAN_CHECK(threaded.Report.InteriorFaces == serial.Report.InteriorFaces);
  CheckSymmetric(threaded);
  CheckAgainstMap(tets, threaded);
}

// Three tets on the face {0,1,2}: that face is non-manifold and must be boundary everywhere.
template <typename IndexT>
void TestNonManifold()
{
  const std::vector<IndexT> tets = { 0, 1, 2, 3, 0, 2, 1, 4, 0, 1, 2, 5, 3, 1, 2, 6 };
  const Adjacency<IndexT> a = Build(tets, 7, 0);
  TETSPAN_CHECK(a.Report.NonManifoldFaces == 1);
  // Tet 0 face 0 {1,2,3} is tet 3's face 3 {3,2,1}: an ordinary interior face.
  TETSPAN_CHECK(a.Nb[0] == 3 && a.NbFace[0] == 3);
  TETSPAN_CHECK(a.Nb[12 + 3] == 0 && a.NbFace[12 + 3] == 0);
  // The face {0,1,2} is face 3 of tets 0, 1 and 2.
  TETSPAN_CHECK(a.Nb[3] == IndexT(-1) && a.Nb[4 + 3] == IndexT(-1) && a.Nb[8 + 3] == IndexT(-1));
  TETSPAN_CHECK(a.Report.InteriorFaces == 1);
  TETSPAN_CHECK(a.Report.BoundaryFaces == 16 - 2);
  CheckSymmetric(a);
  CheckAgainstMap(tets, a);

  // Out-of-range ids: the tet is isolated instead of corrupting memory.
  const std::vector<IndexT> bad = { 0, 1, 2, 3, 1, 2, 3, 99 };
  const Adjacency<IndexT> b = Build(bad, 5, 1);
  TETSPAN_CHECK(b.Report.BoundaryFaces == 8 && b.Report.InteriorFaces == 0);
  for (IndexT nb : b.Nb)
  {
    TETSPAN_CHECK(nb == IndexT(-1));
  }
}

template <typename IndexT>
void TestOrientation()
{
  // 0: positive, 1: negative (swap of 2/3), 2: flat, 3: touches the NaN point 5, 4: ids out of
  // range.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double pts[] = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 0, nan, 0, 0 };
  std::vector<IndexT> tets = { 0, 1, 2, 3, 0, 1, 3, 2, 0, 1, 2, 4, 0, 1, 2, 5, 0, 1, 2, 9 };
  const tetspan::OrientationReport r =
    tetspan::OrientTetsPositive<IndexT>(pts, 6, tets.data(), 5);
  TETSPAN_CHECK(r.Flipped == 1);
  TETSPAN_CHECK(r.Degenerate == 1);
  TETSPAN_CHECK(r.NonFinite == 2);
  TETSPAN_CHECK(tets[4] == 0 && tets[5] == 1 && tets[6] == 2 && tets[7] == 3);
  TETSPAN_CHECK(tets[8] == 0 && tets[11] == 4);  // degenerate left as it was
  TETSPAN_CHECK(tets[12] == 0 && tets[15] == 5); // non-finite left as it was

  // The threshold is relative to the bounding box: a tiny but well-shaped tet on its own is
  // not degenerate, a sliver 1e-14 of the box is.
  const double small[] = { 0, 0, 0, 1e-9, 0, 0, 0, 1e-9, 0, 0, 0, -1e-9 };
  std::vector<IndexT> one = { 0, 1, 2, 3 };
  const tetspan::OrientationReport s = tetspan::OrientTetsPositive<IndexT>(small, 4, one.data(), 1);
  TETSPAN_CHECK(s.Flipped == 1 && s.Degenerate == 0);
  const double sliver[] = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.3, 0.3, 1e-15 };
  std::vector<IndexT> two = { 0, 1, 2, 3 };
  const tetspan::OrientationReport d =
    tetspan::OrientTetsPositive<IndexT>(sliver, 4, two.data(), 1);
  TETSPAN_CHECK(d.Degenerate == 1 && d.Flipped == 0);
}

template <typename IndexT>
void RunAll()
{
  TestTwoTets<IndexT>();
  TestHexGrid<IndexT>();
  TestNonManifold<IndexT>();
  TestOrientation<IndexT>();
}

} // namespace

int main()
{
  TestFaceOrientation();
  RunAll<int32_t>();
  RunAll<int64_t>();
  // Empty input is a no-op, not a crash.
  const tetspan::AdjacencyReport e =
    tetspan::BuildTetAdjacency<int32_t>(nullptr, 0, 0, nullptr, nullptr, 0);
  TETSPAN_CHECK(e.BoundaryFaces == 0 && e.InteriorFaces == 0 && e.NonManifoldFaces == 0);
  return tetspan_test::TestResult("TestCoreTopology");
}
