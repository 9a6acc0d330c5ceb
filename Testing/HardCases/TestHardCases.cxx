// SPDX-License-Identifier: BSD-3-Clause
// The hard-case suite: every case is generated here with an oracle and rendered with Koyamada
// and every variant of the equivalence harness (TetSpanSameImage.h: every algorithm and memory
// variant), compared with the oracle (1e-5) and with Koyamada's image (1e-6). Run one case with
// `TestHardCases <case>`, all with `TestHardCases all`, the names with `TestHardCases --list`
// (ctest registers one test per name from it). Each case prints one line per sub-case and a
// markdown table at the end (the source of RESULTS-hardcases.md).
#include "TetSpanHardCases.h"

#include <array>
#include <chrono>
#include <cstring>
#include <map>

using namespace tetspan;
using namespace hardcases;
using tetspan_test::ConstantTF;

namespace
{
const double Inf = std::numeric_limits<double>::infinity();
const double NaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> Zeros(const RawMesh& m)
{
  return std::vector<double>(m.Points.size() / 3, 0.0);
}

std::vector<double> LinearField(const RawMesh& m, double a, double b, double c)
{
  std::vector<double> s(m.Points.size() / 3);
  for (size_t i = 0; i < s.size(); ++i)
  {
    s[i] = a * m.Points[3 * i] + b * m.Points[3 * i + 1] + c * m.Points[3 * i + 2];
  }
  return s;
}

TransferFunction LinearTF()
{
  TransferFunction tf;
  tf.AddNode(-4.0, 0.1, 0.9, 0.2, 0.1);
  tf.AddNode(0.5, 0.9, 0.5, 0.1, 0.9);
  tf.AddNode(4.0, 0.9, 0.2, 0.7, 0.4);
  tf.Finalize();
  return tf;
}

/// Renders a constant-density mesh with every algorithm and checks it against the chord oracle.
void CheckChords(const std::string& sub, const RawMesh& raw, const Camera& cam, double tau,
  SamplingMode mode = SamplingMode::Exact, bool cleanWalk = true, bool eyeInside = false)
{
  Renderer r;
  if (!Setup(r, raw, Zeros(raw)))
  {
    return;
  }
  const std::vector<double> expected = ChordOracle(raw, cam, tau);
  CheckSpec spec;
  spec.Expected = &expected;
  spec.RequireCleanWalk = cleanWalk;
  spec.AllowKoyamadaFallback = eyeInside;
  RenderAll(sub, r, cam, ConstantTF(tau), OracleOptions(mode), spec);
}

Camera IntegerAxisView(const double b[6], double th, double ph, double om, int size, double f)
{
  Camera cam = Camera::Orbit(b, th, ph, om, size, size, 0.0, 0.0);
  cam.Fx = cam.Fy = f;
  cam.Cx = cam.Cy = 0.5 * size; // size odd: the centre is a pixel centre
  return cam;
}

// ---------------------------------------------------------------------------------------------
// Rays through vertices and along edges: integer grids, pixel centres exactly on projected
// vertices and edges; views along the cube axes, the face diagonals (1,1,0) and the Kuhn main
// diagonal (1,1,1), where every ray through a vertex runs along a chain of mesh edges.
void CaseVertexEdgeParallel()
{
  const RawMesh grid = MakeIntGrid(4, 4, 4, -2, -2, -2);
  const double gb[6] = { -2, 2, -2, 2, -2, 2 };
  const double axis[4][3] = { { 0, 0, 0 }, { 0, 90, 0 }, { 90, 0, 0 }, { 0, 0, 90 } };
  for (const auto& v : axis)
  {
    for (double f : { 1.0, 2.0, 3.0 })
    {
      const Camera cam = IntegerAxisView(gb, v[0], v[1], v[2], 15, f);
      char name[96];
      std::snprintf(name, sizeof(name), "axis view (%g,%g,%g) %g px/unit", v[0], v[1], v[2], f);
      CheckChords(name, grid, cam, 0.7);
    }
  }
  // Along (1,1,0) and (1,1,1): x_eye and y_eye are integer combinations of the coordinates
  // scaled by 1/sqrt(2), 1/sqrt(6); Fx, Fy undo that so vertices land on pixel centres.
  const double target[3] = { 0, 0, 0 };
  {
    const double eye[3] = { 10, 10, 0 }, up[3] = { 0, 0, 1 };
    const Camera cam = LookAt(eye, target, up, 13, 11, false, std::sqrt(2.0), 1.0, 6.5, 5.5);
    CheckChords("face-diagonal view (1,1,0)", grid, cam, 0.7);
  }
  {
    const double eye[3] = { 10, 10, 10 }, up[3] = { 0, 0, 1 };
    const Camera cam =
      LookAt(eye, target, up, 13, 21, false, std::sqrt(2.0), std::sqrt(6.0), 6.5, 10.5);
    CheckChords("main-diagonal view (1,1,1), 1 px", grid, cam, 0.7);
    const Camera cam2 =
      LookAt(eye, target, up, 25, 41, false, 2 * std::sqrt(2.0), 2 * std::sqrt(6.0), 12.5, 20.5);
    CheckChords("main-diagonal view (1,1,1), 2 px", grid, cam2, 0.7);
  }
}

void CaseVertexEdgePerspective()
{
  const RawMesh grid = MakeIntGrid(4, 4, 4, -2, -2, -2);
  const double target[3] = { 0, 0, 0 };
  {
    // Eye on the z axis: the pixel column/row through the centre lies in the grid planes x = 0,
    // y = 0 (faces edge-on), the centre ray runs along the z edges, the diagonal pixels lie in
    // the Kuhn planes x = y; vertices at z = 0 land on pixel centres.
    const double eye[3] = { 0, 0, 10 }, up[3] = { 0, 1, 0 };
    const Camera cam = LookAt(eye, target, up, 31, 31, true, 10, 10, 15.5, 15.5);
    CheckChords("eye (0,0,10) on the grid axis", grid, cam, 0.7);
    const Camera cam2 = LookAt(eye, target, up, 31, 31, true, 5, 5, 15.5, 15.5);
    CheckChords("eye (0,0,10), 0.5 px/unit at z=0", grid, cam2, 0.7);
  }
  {
    // Eye on the main diagonal: the centre ray runs along the Kuhn diagonals through the grid.
    const double eye[3] = { 6, 6, 6 }, up[3] = { 0, 0, 1 };
    const Camera cam = LookAt(eye, target, up, 31, 31, true, 12, 12, 15.5, 15.5);
    CheckChords("eye (6,6,6) on the main diagonal", grid, cam, 0.7);
  }
  {
    // Eye in the interior grid plane x = 1 (outside the mesh).
    const double eye[3] = { 1, 0, 9 }, t2[3] = { 1, 0, 0 }, up[3] = { 0, 1, 0 };
    const Camera cam = LookAt(eye, t2, up, 33, 33, true, 9, 9, 16.5, 16.5);
    CheckChords("eye (1,0,9) in grid plane x=1", grid, cam, 0.7);
  }
}

// Faces seen edge-on: axis views of a non-cubic axis-aligned grid, generic scale and integer
// scale, parallel and perspective, and views 1e-7 degrees off the axis (faces of almost no area).
void CaseEdgeOnFaces()
{
  const double lo[3] = { -1.0, -0.4, -0.7 }, hi[3] = { 1.2, 0.5, 0.9 };
  const RawMesh box = tetspan_test::MakeBox(lo, hi, 5, 3, 4);
  const double b[6] = { lo[0], hi[0], lo[1], hi[1], lo[2], hi[2] };
  const double views[][3] = { { 0, 90, 0 }, { 90, 0, 0 }, { 0, 90 + 1e-7, 0 },
    { 1e-7, 90, 0 }, { 90, 1e-7, 1e-7 } };
  for (const auto& v : views)
  {
    for (int persp = 0; persp < 2; ++persp)
    {
      const Camera cam = Camera::Orbit(b, v[0], v[1], v[2], 41, 37, persp ? 25.0 : 0.0, 0.05);
      char name[96];
      std::snprintf(name, sizeof(name), "(%g,%g,%g) %s", v[0], v[1], v[2],
        persp ? "perspective" : "parallel");
      CheckChords(name, box, cam, 1.1);
    }
  }
  // Integer-scale: the face planes of a 0.2-spaced grid fall exactly on pixel centres.
  const double glo[3] = { -1, -1, -1 }, ghi[3] = { 1, 1, 1 };
  const RawMesh grid = tetspan_test::MakeBox(glo, ghi, 5, 5, 5);
  const double gb[6] = { -1, 1, -1, 1, -1, 1 };
  for (const auto& v : { std::array<double, 3>{ 0, 90, 0 }, std::array<double, 3>{ 90, 0, 0 } })
  {
    const Camera cam = IntegerAxisView(gb, v[0], v[1], v[2], 25, 10.0);
    char name[96];
    std::snprintf(name, sizeof(name), "(%g,%g,%g) planes on pixel centres", v[0], v[1], v[2]);
    CheckChords(name, grid, cam, 1.1);
  }
}

// ---------------------------------------------------------------------------------------------
// Degenerate tets inside a good mesh, built so that the mesh stays watertight (every interior
// face shared by exactly two tets, the boundary that of the box):
// - "cap": a point p is inserted in an interior axis-aligned face (a,b,c) between tets A and B;
//   B is split into three tets around p and the flat tet (a,b,c,p) fills the zero-volume gap
//   between A's face abc and B's three faces. p exactly in the face: zero volume; p moved into B
//   by eps: a sliver of relative volume ~eps.
// - "quad": the cubes with i >= 2 are Kuhn-split mirrored in y, so their x = 2 faces carry the
//   other diagonal than their neighbours'; a flat tet of the four coplanar square corners closes
//   each square of that plane (the classic Delaunay sliver, here exactly flat).
// The image must equal the image of the plain grid (same union, same linear field) and the
// chord oracle; no NaN.

/// Finds in cube range a tet with three vertices on the plane x = plane and the fourth at
/// x > plane; returns its index or -1.
int64_t FindTetOnPlane(const RawMesh& m, double plane, int skip)
{
  for (int64_t t = 0; t < static_cast<int64_t>(m.Tets.size() / 4); ++t)
  {
    int on = 0, beyond = 0;
    for (int k = 0; k < 4; ++k)
    {
      const double x = m.Points[3 * m.Tets[4 * t + k]];
      on += x == plane ? 1 : 0;
      beyond += x > plane ? 1 : 0;
    }
    if (on == 3 && beyond == 1 && skip-- == 0)
    {
      return t;
    }
  }
  return -1;
}

/// Inserts a cap (flat or sliver) at the face of tet t on the plane; eps moves p into t.
void InsertCap(RawMesh& m, int64_t t, double plane, double eps, double faceWeight, bool swapFlat)
{
  int64_t face[3], apex = -1;
  int n = 0;
  for (int k = 0; k < 4; ++k)
  {
    const int64_t v = m.Tets[4 * t + k];
    if (m.Points[3 * v] == plane)
    {
      face[n++] = v;
    }
    else
    {
      apex = v;
    }
  }
  // p: a point inside face abc (weights faceWeight, (1-faceWeight)/2, (1-faceWeight)/2).
  const double w[3] = { faceWeight, 0.5 * (1 - faceWeight), 0.5 * (1 - faceWeight) };
  double p[3] = { 0, 0, 0 };
  for (int k = 0; k < 3; ++k)
  {
    for (int c = 0; c < 3; ++c)
    {
      p[c] += w[k] * m.Points[3 * face[k] + c];
    }
  }
  p[0] = plane + eps;
  const int64_t pid = static_cast<int64_t>(m.Points.size() / 3);
  m.Points.insert(m.Points.end(), p, p + 3);
  // B -> three tets around p; the flat tet between A and the three.
  const int64_t a = face[0], b = face[1], c = face[2];
  const int64_t repl[3][4] = { { pid, b, c, apex }, { a, pid, c, apex }, { a, b, pid, apex } };
  for (int k = 0; k < 4; ++k)
  {
    m.Tets[4 * t + k] = repl[0][k];
  }
  m.Tets.insert(m.Tets.end(), repl[1], repl[1] + 4);
  m.Tets.insert(m.Tets.end(), repl[2], repl[2] + 4);
  // A flat tet has no orientation of its own: both vertex orders must work.
  const int64_t flat[4] = { swapFlat ? b : a, swapFlat ? a : b, c, pid };
  m.Tets.insert(m.Tets.end(), flat, flat + 4);
}

int64_t BoxBoundaryTriangles(int nx, int ny, int nz)
{
  return 4 * (int64_t(nx) * ny + int64_t(ny) * nz + int64_t(nz) * nx);
}

void CheckAgainstGood(const std::string& sub, const RawMesh& good, const RawMesh& bad,
  const Camera& cam, int nx, int ny, int nz)
{
  Mesher gm = Build(good), bm = Build(bad);
  TETSPAN_CHECK(gm.M && bm.M);
  if (!gm.M || !bm.M)
  {
    return;
  }
  // Watertight: the same boundary as the box, no non-manifold face.
  const bool watertight =
    static_cast<int64_t>(bm.M->BoundaryFaces.size()) == BoxBoundaryTriangles(nx, ny, nz) &&
    bm.M->NonManifoldFaces == 0;
  if (!watertight)
  {
    std::fprintf(stderr, "[%s] construction not watertight: %zu boundary faces, expected %lld\n",
      sub.c_str(), bm.M->BoundaryFaces.size(),
      static_cast<long long>(BoxBoundaryTriangles(nx, ny, nz)));
  }
  TETSPAN_CHECK(watertight);
  // Constant density: chord oracle.
  CheckChords(sub + ", chord oracle", bad, cam, 0.9, SamplingMode::Exact, false);
  CheckChords(sub + ", chord oracle, MidPoint", bad, cam, 0.9, SamplingMode::MidPoint, false);
  // Linear field, Exact: equals the good mesh's image.
  const TransferFunction tf = LinearTF();
  Renderer rg, rb;
  Setup(rg, good, LinearField(good, 1.0, 0.5, -0.25));
  Setup(rb, bad, LinearField(bad, 1.0, 0.5, -0.25));
  Image gimg;
  RenderStatistics gst;
  std::string err;
  TETSPAN_CHECK(rg.Render(cam, tf, OracleOptions(), gimg, gst, &err));
  std::vector<double> expected(gimg.RGBA.begin(), gimg.RGBA.end());
  CheckSpec spec;
  spec.Expected = &expected;
  spec.OracleTol = KoyamadaTolerance;
  RenderAll(sub + ", linear field = image without them", rb, cam, tf, OracleOptions(), spec);
}

/// Caps on the planes x = 1 and x = 2 of a 3^3 grid (five faces each, p at different places).
void CapCase(const std::vector<std::pair<double, bool>>& variants)
{
  const int n = 3;
  const RawMesh good = MakeIntGrid(n, n, n, 0, 0, 0);
  const double b[6] = { 0, 3, 0, 3, 0, 3 };
  const Camera views[] = { Camera::Orbit(b, 25, 35, 10, 41, 41), Camera::Orbit(b, 0, 90, 0, 41, 41),
    Camera::Orbit(b, 0, 0, 0, 41, 41, 30.0), IntegerAxisView(b, 0, 90, 0, 31, 10.0) };
  const char* viewNames[] = { "oblique", "edge-on (0,90,0)", "perspective", "edge-on, px-aligned" };
  const double diag3 = std::pow(std::sqrt(27.0), 3.0);
  for (const auto& cv : variants)
  {
    const double relVolume = cv.first;
    RawMesh bad = good;
    // A cap's volume is area * eps / 3 with face area 1/2.
    const double eps = relVolume * diag3 * 6.0;
    for (double plane : { 1.0, 2.0 })
    {
      for (int s = 0; s < 5; ++s)
      {
        const int64_t t = FindTetOnPlane(bad, plane, 3 * s);
        TETSPAN_CHECK(t >= 0);
        if (t >= 0)
        {
          InsertCap(bad, t, plane, eps, 0.2 + 0.15 * s, cv.second);
        }
      }
    }
    TETSPAN_CHECK(std::fabs(AbsVolume(bad) - 27.0) < 1e-9);
    for (int v = 0; v < 4; ++v)
    {
      char name[128];
      std::snprintf(name, sizeof(name), "10 caps rel. volume %g%s, %s", relVolume,
        cv.second ? " (vertex order: negative)" : " (vertex order: positive)", viewNames[v]);
      CheckAgainstGood(name, good, bad, views[v], n, n, n);
    }
  }
}

/// Slivers given in positive vertex order (volumes from 1e-9 to 1e-15 of the bounding box).
void CaseDegenerateSlivers()
{
  CapCase({ { 1e-9, false }, { 1e-12, false }, { 1e-15, false } });
}

/// The same slivers given in negative vertex order: Mesh::Build must orient them.
void CaseDegenerateSliverOrientation()
{
  CapCase({ { 1e-9, true }, { 1e-12, true }, { 1e-15, true } });
}

/// Exactly flat caps (four coplanar points), in both vertex orders.
void CaseDegenerateFlatCaps()
{
  CapCase({ { 0.0, false }, { 0.0, true } });
}

/// Quads: a 4x3x3 grid, cubes i >= 2 mirrored, 9 flat tets on the plane x = 2; and the quad
/// sliver.
void CaseDegenerateFlatQuads()
{
  {
    const RawMesh good4 = MakeIntGrid(4, 3, 3, 0, 0, 0);
    RawMesh quad = MakeIntGrid(4, 3, 3, 0, 0, 0, nullptr, [](int i, int, int) { return i >= 2; });
    auto id = [](int i, int j, int k) { return int64_t(i) + 5 * (int64_t(j) + 4 * int64_t(k)); };
    for (int k = 0; k < 3; ++k)
    {
      for (int j = 0; j < 3; ++j)
      {
        const int64_t t[4] = { id(2, j, k), id(2, j + 1, k), id(2, j, k + 1), id(2, j + 1, k + 1) };
        quad.Tets.insert(quad.Tets.end(), t, t + 4);
      }
    }
    const double b4[6] = { 0, 4, 0, 3, 0, 3 };
    const Camera qviews[] = { Camera::Orbit(b4, 25, 35, 10, 41, 41),
      Camera::Orbit(b4, 0, 90, 0, 41, 41), Camera::Orbit(b4, 10, 80, 0, 41, 41, 30.0) };
    const char* qnames[] = { "oblique", "edge-on (0,90,0)", "perspective" };
    // Without the flat tets the two triangulations leave a crack; the image still must not change.
    RawMesh crack = MakeIntGrid(4, 3, 3, 0, 0, 0, nullptr, [](int i, int, int) { return i >= 2; });
    CheckChords("mirrored halves without the flat tets (crack)", crack, qviews[0], 0.9,
      SamplingMode::Exact, false);
    for (int v = 0; v < 3; ++v)
    {
      CheckAgainstGood(std::string("9 flat quad tets, ") + qnames[v], good4, quad, qviews[v], 4, 3,
        3);
    }
  }
}

/// Quad sliver: two cubes, the shared square's corner (1,1,1) moved by -eps in x (it stays on
/// the boundary lines y = 1, z = 1, so the union is unchanged).
void CaseDegenerateQuadSliver()
{
  for (double eps : { 1e-6, 1e-9, 1e-12 })
  {
    const RawMesh good2 = MakeIntGrid(2, 1, 1, 0, 0, 0);
    RawMesh sl = MakeIntGrid(2, 1, 1, 0, 0, 0, nullptr, [](int i, int, int) { return i >= 1; });
    auto id = [](int i, int j, int k) { return int64_t(i) + 3 * (int64_t(j) + 2 * int64_t(k)); };
    const int64_t t[4] = { id(1, 0, 0), id(1, 1, 0), id(1, 0, 1), id(1, 1, 1) };
    sl.Tets.insert(sl.Tets.end(), t, t + 4);
    sl.Points[3 * id(1, 1, 1)] -= eps;
    // Valid (no overlap) iff the absolute volumes add up to the box.
    TETSPAN_CHECK(std::fabs(AbsVolume(sl) - 2.0) < 1e-14);
    const double b2[6] = { 0, 2, 0, 1, 0, 1 };
    char name[96];
    std::snprintf(name, sizeof(name), "quad sliver eps %g, oblique", eps);
    CheckAgainstGood(name, good2, sl, Camera::Orbit(b2, 30, 20, 5, 41, 41), 2, 1, 1);
    std::snprintf(name, sizeof(name), "quad sliver eps %g, (0,90,0)", eps);
    CheckAgainstGood(name, good2, sl, Camera::Orbit(b2, 0, 90, 0, 41, 41), 2, 1, 1);
  }
}

// Inverted tets: 12 tets with two vertices swapped (the SPX count), then all of them.
void CaseInvertedTets()
{
  const RawMesh good = MakeIntGrid(3, 3, 3, 0, 0, 0);
  const double b[6] = { 0, 3, 0, 3, 0, 3 };
  const Camera cam = Camera::Orbit(b, 25, 35, 10, 41, 41);
  const Camera axis = IntegerAxisView(b, 0, 0, 0, 31, 10.0);
  for (int every : { 13, 1 })
  {
    RawMesh inv = good;
    int64_t flipped = 0;
    for (int64_t t = 0; t < static_cast<int64_t>(inv.Tets.size() / 4); t += every)
    {
      if (every != 1 && flipped == 12)
      {
        break;
      }
      std::swap(inv.Tets[4 * t], inv.Tets[4 * t + 1]);
      ++flipped;
    }
    Mesher m = Build(inv);
    TETSPAN_CHECK(m.M && m.M->FlippedTets > 0);
    // Kuhn tets come in both orientations: the flipped count is relative to the input.
    Mesher g = Build(good);
    int64_t expectedFlipped = 0;
    for (int64_t t = 0; t < static_cast<int64_t>(inv.Tets.size() / 4); ++t)
    {
      expectedFlipped += SignedVolume(inv, t) < 0 ? 1 : 0;
    }
    TETSPAN_CHECK(m.M && m.M->FlippedTets == expectedFlipped);
    char name[96];
    std::snprintf(name, sizeof(name), "%lld tets swapped (%lld negative), oblique",
      static_cast<long long>(flipped), static_cast<long long>(expectedFlipped));
    CheckChords(name, inv, cam, 0.8);
    std::snprintf(name, sizeof(name), "%lld tets swapped, axis px-aligned",
      static_cast<long long>(flipped));
    CheckChords(name, inv, axis, 0.8);
    (void)g;
  }
}

// Duplicate and unused points.
void CaseDuplicateUnusedPoints()
{
  const RawMesh good = MakeIntGrid(4, 3, 3, 0, 0, 0);
  const double b[6] = { 0, 4, 0, 3, 0, 3 };
  const Camera oblique = Camera::Orbit(b, 25, 35, 10, 41, 41);
  const Camera axis = IntegerAxisView(b, 0, 0, 0, 41, 8.0);
  const Camera persp = Camera::Orbit(b, 20, 10, 0, 41, 41, 30.0);
  // Every point duplicated; the copies unused.
  {
    RawMesh dup = good;
    dup.Points.insert(dup.Points.end(), good.Points.begin(), good.Points.end());
    CheckChords("all points duplicated, copies unused", dup, oblique, 0.8);
  }
  // Cubes with i >= 2 use the copies: a topological crack along x = 2, geometrically closed.
  {
    RawMesh dup = good;
    const int64_t np = static_cast<int64_t>(good.Points.size() / 3);
    dup.Points.insert(dup.Points.end(), good.Points.begin(), good.Points.end());
    for (int64_t t = 0; t < static_cast<int64_t>(dup.Tets.size() / 4); ++t)
    {
      double cx = 0;
      for (int k = 0; k < 4; ++k)
      {
        cx += good.Points[3 * dup.Tets[4 * t + k]];
      }
      if (cx / 4 > 2.0)
      {
        for (int k = 0; k < 4; ++k)
        {
          dup.Tets[4 * t + k] += np;
        }
      }
    }
    // Whether Mesh::Build merges the copies (no crack) or not (a crack of boundary faces at equal
    // depth on both sides), the image must be the same.
    CheckChords("duplicates split the mesh at x=2, oblique", dup, oblique, 0.8, SamplingMode::Exact,
      false);
    CheckChords("duplicates split the mesh at x=2, axis px-aligned", dup, axis, 0.8,
      SamplingMode::Exact, false);
    CheckChords("duplicates split the mesh at x=2, perspective", dup, persp, 0.8,
      SamplingMode::Exact, false);
  }
  // Unused points far away, NaN, and (perspective) behind the eye: they must not matter.
  {
    RawMesh extra = good;
    const double far[3] = { 1e3, -2e3, 5e2 };
    extra.Points.insert(extra.Points.end(), far, far + 3);
    const double nan3[3] = { NaN, 0, Inf };
    extra.Points.insert(extra.Points.end(), nan3, nan3 + 3);
    CheckChords("unused points far away and NaN/Inf, parallel", extra, oblique, 0.8);
    CheckChords("unused points far away and NaN/Inf, perspective", extra, persp, 0.8);
  }
}

void CaseUnusedPointBehindEye()
{
  const RawMesh good = MakeIntGrid(4, 3, 3, 0, 0, 0);
  const double b[6] = { 0, 4, 0, 3, 0, 3 };
  const Camera persp = Camera::Orbit(b, 0, 0, 0, 41, 41, 30.0);
  RawMesh extra = good;
  // The eye is on +z at about 10 units from the centre: put an unused point behind it.
  const double behind[3] = { 2, 1.5, 100 };
  extra.Points.insert(extra.Points.end(), behind, behind + 3);
  CheckChords("unused point behind the perspective eye", extra, persp, 0.8);
}

// ---------------------------------------------------------------------------------------------
// Non-convex meshes: every re-entry followed (chord oracle of the union).
void CaseNonConvex()
{
  const int n = 5;
  struct Shape
  {
    const char* Name;
    std::function<bool(int, int, int)> Keep;
  };
  const Shape shapes[] = {
    { "U", [](int i, int j, int) { return !(i == 2 && j >= 1); } },
    { "ring", [](int i, int, int k) { return !(i >= 1 && i <= 3 && k >= 1 && k <= 3); } },
    { "disjoint components",
      [](int i, int j, int k) { return (i % 2 == 0) && (k != 2) && (j != 1 || i == 2); } },
    { "internal cavity", [](int i, int j, int k) {
        return !(i >= 1 && i <= 3 && j >= 1 && j <= 3 && k >= 1 && k <= 3);
      } },
  };
  const double gb[6] = { 0, 5, 0, 5, 0, 5 };
  for (const Shape& s : shapes)
  {
    const RawMesh raw = MakeIntGrid(n, n, n, 0, 0, 0, s.Keep);
    const Camera cams[] = { Camera::Orbit(gb, 25, 70, 5, 45, 45),
      Camera::Orbit(gb, 80, 10, 40, 45, 45), Camera::Orbit(gb, 15, 30, 0, 45, 45, 35.0),
      IntegerAxisView(gb, 0, 0, 0, 41, 8.0), IntegerAxisView(gb, 0, 90, 0, 41, 8.0) };
    const char* names[] = { "oblique 1", "oblique 2", "perspective", "axis (0,0,0) px-aligned",
      "axis (0,90,0) px-aligned" };
    for (int c = 0; c < 5; ++c)
    {
      Renderer r;
      if (!Setup(r, raw, Zeros(raw)))
      {
        continue;
      }
      const std::vector<double> expected = ChordOracle(raw, cams[c], 0.6);
      CheckSpec spec;
      spec.Expected = &expected;
      spec.RequireCleanWalk = true;
      std::vector<Run> runs;
      spec.Keep = &runs;
      RenderAll(std::string(s.Name) + ", " + names[c], r, cams[c], ConstantTF(0.6),
        OracleOptions(), spec);
      // Re-entries happen in the oblique views of every shape.
      if (c == 0)
      {
        TETSPAN_CHECK(!runs.empty() && runs[0].Stats.RaySegments > runs[0].Stats.Pixels);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Visibility cycles: three interlocking sticks (each a tet, each over the next), and a twisted
// curvilinear grid. Melting Cells must give Koyamada's image; the chord oracle holds too.
RawMesh ThreeSticks()
{
  RawMesh m;
  const double L = 3, d = 1, h = 1, w = 0.5;
  for (int k = 0; k < 3; ++k)
  {
    const double a = 2.0 * 3.14159265358979323846 / 3.0 * k;
    const double c = std::cos(a), s = std::sin(a);
    const double local[4][3] = { { -L, -d + w, -h }, { -L, -d - w, -h }, { L, -d, h + w },
      { L, -d, h - w } };
    for (const auto& p : local)
    {
      m.Points.push_back(c * p[0] - s * p[1]);
      m.Points.push_back(s * p[0] + c * p[1]);
      m.Points.push_back(p[2]);
    }
    for (int v = 0; v < 4; ++v)
    {
      m.Tets.push_back(4 * k + v);
    }
  }
  return m;
}

RawMesh TwistedGrid(int nxy, int nz, double degreesPerLayer)
{
  return MakeGrid(nxy, nxy, nz, [=](int i, int j, int k, double* p) {
    const double x = -1.0 + 2.0 * i / nxy, y = -1.0 + 2.0 * j / nxy;
    const double a = degreesPerLayer * k * 3.14159265358979323846 / 180.0;
    p[0] = std::cos(a) * x - std::sin(a) * y;
    p[1] = std::sin(a) * x + std::cos(a) * y;
    p[2] = 0.5 * k;
  });
}

void CaseVisibilityCycles()
{
  {
    const RawMesh sticks = ThreeSticks();
    double b[6];
    FiniteBounds(sticks, b);
    const Camera cams[] = { Camera::Orbit(b, 0, 0, 0, 61, 61),
      Camera::Orbit(b, 0, 0, 0, 61, 61, 40.0), Camera::Orbit(b, 15, 10, 0, 61, 61),
      Camera::Orbit(b, 180, 0, 30, 61, 61) };
    const char* names[] = { "sticks, from above", "sticks, from above, perspective",
      "sticks, tilted", "sticks, from below" };
    for (int c = 0; c < 4; ++c)
    {
      CheckChords(names[c], sticks, cams[c], 2.0);
    }
  }
  {
    const RawMesh grid = TwistedGrid(3, 6, 15.0);
    const RawMesh plain = TwistedGrid(3, 6, 0.0);
    // The twist must not invert a tet (then the grid is a valid mesh of the twisted box).
    bool sameSigns = true;
    for (int64_t t = 0; t < static_cast<int64_t>(grid.Tets.size() / 4); ++t)
    {
      sameSigns = sameSigns && (SignedVolume(grid, t) > 0) == (SignedVolume(plain, t) > 0) &&
        SignedVolume(grid, t) != 0.0;
    }
    TETSPAN_CHECK(sameSigns);
    double b[6];
    FiniteBounds(grid, b);
    const Camera cams[] = { Camera::Orbit(b, 90, 0, 0, 51, 51), Camera::Orbit(b, 60, 30, 0, 51, 51),
      Camera::Orbit(b, 85, 45, 0, 51, 51, 30.0), Camera::Orbit(b, 0, 0, 0, 51, 51) };
    const char* names[] = { "twisted grid, side", "twisted grid, oblique",
      "twisted grid, perspective", "twisted grid, along the axis" };
    for (int c = 0; c < 4; ++c)
    {
      CheckChords(names[c], grid, cams[c], 1.5);
    }
    // A non-constant field through the twist: all algorithms equal Koyamada (no oracle).
    Renderer r;
    Setup(r, grid, LinearField(grid, 1.0, -0.7, 0.9));
    CheckSpec spec;
    RenderAll("twisted grid, linear field, MidPoint", r, cams[1], LinearTF(),
      OracleOptions(SamplingMode::MidPoint), spec);
    RenderAll("twisted grid, linear field, Exact", r, cams[1], LinearTF(), OracleOptions(), spec);
  }
}

// ---------------------------------------------------------------------------------------------
// Large coordinates: a Blunt-Fin-like curvilinear grid (half annulus around a cylindrical fin
// nose, stretched towards the wall and the nose, as in the NASA Blunt Fin grid), translated by 1e6
// and 1e7 and scaled by 1e-4 and 1e4: the images must equal the original one.
RawMesh BluntFinLike(double scale, double shift)
{
  const int ni = 12, nj = 6, nk = 5;
  return MakeGrid(ni, nj, nk, [=](int i, int j, int k, double* p) {
    const double u = double(i) / ni, v = double(j) / nj, w = double(k) / nk;
    const double theta = 3.14159265358979323846 * u;
    const double r = 0.25 + 1.5 * std::pow(v, 1.5);
    const double z = 1.2 * std::pow(w, 1.3) * (1.0 + 0.2 * v);
    p[0] = scale * (-r * std::cos(theta) + 0.1 * std::sin(3.0 * w)) + shift;
    p[1] = scale * (r * std::sin(theta)) + shift;
    p[2] = scale * z + shift;
  });
}

void CaseLargeCoordinates()
{
  const RawMesh ref = BluntFinLike(1.0, 0.0);
  std::vector<double> s(ref.Points.size() / 3);
  for (size_t i = 0; i < s.size(); ++i)
  {
    // A field from the grid indices, identical for every transformed copy.
    s[i] = std::sin(0.7 * double(i % 13)) + 0.1 * double(i % 7);
  }
  TransferFunction tf;
  tf.AddNode(-1.0, 0.2, 0.3, 0.9, 0.3);
  tf.AddNode(0.2, 1.0, 0.8, 0.1, 2.5);
  tf.AddNode(1.6, 0.9, 0.1, 0.1, 0.6);
  tf.Finalize();
  double rb[6];
  FiniteBounds(ref, rb);
  struct Transform
  {
    double Scale, Shift;
  };
  for (int persp = 0; persp < 2; ++persp)
  {
    const double angle = persp ? 30.0 : 0.0;
    const Camera refCam = Camera::Orbit(rb, 35, 20, 10, 51, 51, angle);
    // The untransformed grid against the chord oracle first.
    CheckChords(
      std::string("Blunt-Fin-like grid, chord oracle, ") + (persp ? "perspective" : "parallel"),
      ref, refCam, 1.2);
    for (SamplingMode mode : { SamplingMode::MidPoint, SamplingMode::Exact })
    {
      Renderer r0;
      Setup(r0, ref, s);
      Image img0;
      RenderStatistics st;
      std::string err;
      RenderOptions opt = OracleOptions(mode);
      TETSPAN_CHECK(r0.Render(refCam, tf, opt, img0, st, &err));
      for (const Transform& t : { Transform{ 1.0, 1e6 }, Transform{ 1.0, 1e7 },
             Transform{ 1e-4, 0.0 }, Transform{ 1e4, 0.0 }, Transform{ 1e-4, 1e6 } })
      {
        // Scaled by 1e-4 and shifted by 1e6 the input points themselves are quantized to
        // ulp(1e6) / 1e-4 = 1.2e-6 of the grid's size (the core cannot undo that): silhouette
        // pixels move by that much, so that sub-case has a documented tolerance of 1e-4.
        const bool quantized = t.Scale < 1.0 && t.Shift > 0.0;
        const RawMesh moved = BluntFinLike(t.Scale, t.Shift);
        double b[6];
        FiniteBounds(moved, b);
        const Camera cam = Camera::Orbit(b, 35, 20, 10, 51, 51, angle);
        // tau is per world unit: scale it so that the optical depths are the same.
        TransferFunction tfs;
        for (const auto& node : tf.GetNodes())
        {
          tfs.AddNode(node.S, node.R, node.G, node.B, node.Tau / t.Scale);
        }
        tfs.Finalize();
        Renderer r;
        Setup(r, moved, s);
        std::vector<double> expected(img0.RGBA.begin(), img0.RGBA.end());
        CheckSpec spec;
        spec.Expected = &expected;
        spec.OracleTol = quantized ? 1e-4 : KoyamadaTolerance;
        char name[160];
        std::snprintf(name, sizeof(name), "scale %g shift %g, %s, %s%s", t.Scale, t.Shift,
          SamplingModeName(mode), persp ? "perspective" : "parallel",
          quantized ? " (input quantized to 1.2e-6: tolerance 1e-4)" : "");
        RenderAll(name, r, cam, tfs, opt, spec);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Extreme transfer functions.
void CaseTransparentTF()
{
  const RawMesh raw = MakeIntGrid(4, 4, 4, 0, 0, 0);
  const double b[6] = { 0, 4, 0, 4, 0, 4 };
  const Camera cam = Camera::Orbit(b, 20, 30, 0, 41, 41);
  Renderer r;
  Setup(r, raw, LinearField(raw, 0.25, 0, 0));
  TransferFunction none;
  none.AddNode(0, 1, 0.5, 0.2, 0);
  none.AddNode(1, 0.3, 1, 1, 0);
  none.Finalize();
  const std::vector<double> zero(static_cast<size_t>(cam.Width) * cam.Height * 4, 0.0);
  std::vector<Run> runs;
  CheckSpec spec;
  spec.Expected = &zero;
  spec.OracleTol = 0.0;
  spec.Keep = &runs;
  RenderAll("tau = 0 everywhere", r, cam, none, OracleOptions(), spec);
  bool idle = true;
  for (const Run& run : runs)
  {
    // No work: no ray segment, no intersection, no sample; nothing but setup is timed.
    const bool ok = run.Stats.RaySegments == 0 && run.Stats.Intersections == 0 &&
      run.Stats.Samples == 0 && run.Stats.Pixels == 0 && run.Stats.TimeWalk == 0.0 &&
      run.Stats.TimeSampling == 0.0 && run.Stats.TimeIntersection == 0.0;
    if (!ok)
    {
      std::fprintf(stderr, "%s: transparent TF did work: R=%lld I=%lld S=%lld walk %.3g s\n",
        AlgorithmName(run.Method), static_cast<long long>(run.Stats.RaySegments),
        static_cast<long long>(run.Stats.Intersections), static_cast<long long>(run.Stats.Samples),
        run.Stats.TimeWalk);
    }
    idle = idle && ok;
  }
  TETSPAN_CHECK(idle);
  Note("statistics: no segment, intersection or sample", idle, "all algorithms");
  TransferFunction empty;
  empty.Finalize();
  RenderAll("empty transfer function", r, cam, empty, OracleOptions(), spec);
  // Transparent over the data range only: work is done (the TF is not all zero), image empty.
  TransferFunction outside;
  outside.AddNode(5, 1, 1, 1, 0);
  outside.AddNode(6, 1, 1, 1, 3);
  outside.SetClamping(false);
  outside.Finalize();
  RenderAll("tau > 0 only outside the data range", r, cam, outside, OracleOptions(), spec);
}

void CaseOpaqueTF()
{
  const RawMesh raw = MakeIntGrid(4, 4, 4, 0, 0, 0);
  const double b[6] = { 0, 4, 0, 4, 0, 4 };
  const Camera cam = Camera::Orbit(b, 23, 31, 7, 41, 41);
  for (double tau : { 1e12, 1e300 })
  {
    Renderer r;
    Setup(r, raw, Zeros(raw));
    const std::vector<double> expected = ChordOracle(raw, cam, tau);
    for (SamplingMode mode : { SamplingMode::MidPoint, SamplingMode::Exact })
    {
      RenderOptions opt = OracleOptions(mode);
      opt.EarlyRayTermination = 0.99;
      std::vector<Run> runs;
      CheckSpec spec;
      spec.Expected = &expected;
      spec.Keep = &runs;
      char name[96];
      std::snprintf(name, sizeof(name), "tau %g, ERT 0.99, %s", tau, SamplingModeName(mode));
      RenderAll(name, r, cam, ConstantTF(tau), opt, spec);
      bool first = true;
      for (const Run& run : runs)
      {
        const RenderStatistics& st = run.Stats;
        const bool ok = st.Pixels > 0 && st.TerminatedRays == st.Pixels &&
          st.RaySegments == st.Pixels && st.Intersections == st.Pixels;
        if (!ok)
        {
          std::fprintf(stderr, "%s: P=%lld terminated=%lld R=%lld I=%lld\n",
            AlgorithmName(run.Method), static_cast<long long>(st.Pixels),
            static_cast<long long>(st.TerminatedRays), static_cast<long long>(st.RaySegments),
            static_cast<long long>(st.Intersections));
        }
        first = first && ok;
      }
      TETSPAN_CHECK(first);
      char note[160];
      std::snprintf(note, sizeof(note), "P=%lld, Intersections = RaySegments = TerminatedRays = P",
        runs.empty() ? 0LL : static_cast<long long>(runs[0].Stats.Pixels));
      Note(std::string(name) + ": every ray stops in its first cell", first, note);
      opt.EarlyRayTermination = 1.0;
      std::snprintf(name, sizeof(name), "tau %g, no ERT, %s", tau, SamplingModeName(mode));
      spec.Keep = nullptr;
      RenderAll(name, r, cam, ConstantTF(tau), opt, spec);
    }
  }
}

/// Emission-absorption integral along [t0, t1] with s(t) = s0 + (s1 - s0) (t - t0)/(t1 - t0):
/// composite Simpson on each piece between transfer-function nodes.
void Quadrature(const TransferFunction& tf, double s0, double s1, double t0, double t1,
  double rgba[4])
{
  std::vector<double> cuts = { 0.0, 1.0 };
  for (const auto& node : tf.GetNodes())
  {
    if (s1 != s0)
    {
      const double u = (node.S - s0) / (s1 - s0);
      if (u > 0 && u < 1)
      {
        cuts.push_back(u);
      }
    }
  }
  std::sort(cuts.begin(), cuts.end());
  double depth = 0.0, c[3] = { 0, 0, 0 };
  const double len = t1 - t0;
  for (size_t p = 0; p + 1 < cuts.size(); ++p)
  {
    const double ua = cuts[p], ub = cuts[p + 1];
    const int n = 2000;
    const double h = (ub - ua) * len / n;
    double prevTau = 0.0;
    double base = depth;
    // Evaluate inside the piece (avoid picking the value across a jump at the ends).
    auto eval = [&](int k, double v[4]) {
      double u = ua + (ub - ua) * double(k) / n;
      u = std::min(std::max(u, ua + 1e-12 * (ub - ua)), ub - 1e-12 * (ub - ua));
      tf.Evaluate(s0 + (s1 - s0) * u, v);
    };
    double piece[3] = { 0, 0, 0 };
    double run = 0.0;
    for (int k = 0; k <= n; ++k)
    {
      double v[4];
      eval(k, v);
      if (k > 0)
      {
        run += 0.5 * h * (prevTau + v[3]);
      }
      prevTau = v[3];
      const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
      const double f = v[3] * std::exp(-(base + run)) * w * h / 3.0;
      for (int i = 0; i < 3; ++i)
      {
        piece[i] += v[i] * f;
      }
    }
    depth = base + run;
    for (int i = 0; i < 3; ++i)
    {
      c[i] += piece[i];
    }
  }
  rgba[0] = c[0];
  rgba[1] = c[1];
  rgba[2] = c[2];
  rgba[3] = -std::expm1(-depth);
}

void CaseSpikeTF()
{
  // s = x on [-1, 1]^3 with 2 cells per axis (cells of width 1 in s); a tau spike of width 0.02.
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  const RawMesh raw = tetspan_test::MakeBox(lo, hi, 2, 2, 2);
  const std::vector<double> s = LinearField(raw, 1, 0, 0);
  TransferFunction tf;
  tf.AddNode(-2.0, 0.2, 0.4, 1.0, 0.0);
  tf.AddNode(0.29, 1.0, 0.0, 0.0, 0.0);
  tf.AddNode(0.30, 1.0, 1.0, 0.0, 80.0);
  tf.AddNode(0.31, 0.0, 1.0, 0.0, 0.0);
  tf.AddNode(2.0, 0.0, 0.0, 1.0, 0.0);
  tf.Finalize();
  const double b[6] = { -1, 1, -1, 1, -1, 1 };
  for (int persp = 0; persp < 2; ++persp)
  {
    const Camera cam = Camera::Orbit(b, 20, 40, 10, 41, 41, persp ? 30.0 : 0.0);
    std::vector<double> expected(static_cast<size_t>(cam.Width) * cam.Height * 4, 0.0);
    double maxAlpha = 0;
    for (int j = 0; j < cam.Height; ++j)
    {
      for (int i = 0; i < cam.Width; ++i)
      {
        double o[3], d[3], tmin, t0, t1;
        OracleRay(cam, i, j, o, d, &tmin);
        if (tetspan_test::BoxInterval(lo, hi, o, d, t0, t1))
        {
          double v[4];
          Quadrature(tf, o[0] + t0 * d[0], o[0] + t1 * d[0], t0, t1, v);
          for (int c = 0; c < 4; ++c)
          {
            expected[4 * (static_cast<size_t>(j) * cam.Width + i) + c] = v[c];
          }
          maxAlpha = std::max(maxAlpha, v[3]);
        }
      }
    }
    Renderer r;
    Setup(r, raw, s);
    const std::string view = persp ? "perspective" : "parallel";
    CheckSpec spec;
    spec.Expected = &expected;
    const Row exact =
      RenderAll("spike, Exact vs quadrature, " + view, r, cam, tf, OracleOptions(), spec);
    // MidPoint (one sample per segment) cannot resolve a spike narrower than a cell, nor
    // Equidistant with a step wider than the spike: no oracle for them, but every variant must
    // still give Koyamada's image, and Equidistant must converge to the quadrature as its step
    // shrinks below the spike's width (0.02; first order: 0.05, 0.005, 0.0005).
    CheckSpec same;
    std::vector<Run> midRuns;
    same.Keep = &midRuns;
    RenderAll("spike, MidPoint = Koyamada's, " + view, r, cam, tf,
      OracleOptions(SamplingMode::MidPoint), same);
    same.Keep = nullptr;
    RenderOptions eq = OracleOptions(SamplingMode::Equidistant);
    eq.SampleDistance = 0.05;
    RenderAll("spike, Equidistant 0.05 = Koyamada's, " + view, r, cam, tf, eq, same);
    double eqErr[3] = { 0, 0, 0 };
    const double steps[3] = { 0.05, 0.005, 0.0005 };
    for (int k = 0; k < 3; ++k)
    {
      eq.SampleDistance = steps[k];
      Image img;
      RenderStatistics st;
      std::string err;
      TETSPAN_CHECK(r.Render(cam, tf, eq, img, st, &err));
      eqErr[k] = MaxOracleError(img, expected, nullptr);
    }
    const bool converges = eqErr[0] > eqErr[1] && eqErr[1] > eqErr[2] && eqErr[2] <= 0.01;
    TETSPAN_CHECK(converges);
    double midAlpha = 0, midErr = -1;
    if (!midRuns.empty())
    {
      midErr = MaxOracleError(midRuns[0].Img, expected, nullptr);
      for (size_t p = 3; p < midRuns[0].Img.RGBA.size(); p += 4)
      {
        midAlpha = std::max(midAlpha, static_cast<double>(midRuns[0].Img.RGBA[p]));
      }
    }
    char note[240];
    std::snprintf(note, sizeof(note),
      "Equidistant error %.3g, %.3g, %.3g at steps 0.05, 0.005, 0.0005 (<= 0.01 at the last); "
      "peak alpha %.3f, Exact error %.2g; MidPoint error %.3f, its largest alpha %.3f",
      eqErr[0], eqErr[1], eqErr[2], maxAlpha, exact.OracleError, midErr, midAlpha);
    Note("spike, Equidistant converges to the quadrature, " + view, converges, note, eqErr[2]);
  }
}

// ---------------------------------------------------------------------------------------------
// Camera placement.
void CaseCameraOnFacePlane()
{
  const RawMesh raw = MakeIntGrid(2, 2, 2, -1, -1, -1);
  const double target[3] = { 1, 0, 0 }, up[3] = { 0, 1, 0 };
  {
    // The eye in the plane of the boundary face x = 1 (outside the mesh): that face is edge-on,
    // projected onto the pixel column whose centre is at Cx.
    const double eye[3] = { 1, 0, 6 };
    const Camera cam = LookAt(eye, target, up, 41, 41, true, 12, 12, 20.5, 20.5);
    CheckChords("eye in the plane x=1 of a boundary face", raw, cam, 1.0);
  }
  {
    // The eye on the line x = 1, y = 1 (two boundary planes).
    const double eye[3] = { 1, 1, 6 }, t2[3] = { 1, 1, 0 };
    const Camera cam = LookAt(eye, t2, up, 41, 41, true, 12, 12, 20.5, 20.5);
    CheckChords("eye on the boundary edge line x=1,y=1", raw, cam, 1.0);
  }
}

void CameraInsideCheck(const std::string& sub, const double eye[3], const double target[3])
{
  const RawMesh raw = MakeIntGrid(2, 2, 2, -1, -1, -1);
  const double up[3] = { 0, 1, 0 };
  double u[3] = { up[0], up[1], up[2] };
  if (std::fabs(target[0] - eye[0]) < 1e-12 && std::fabs(target[2] - eye[2]) < 1e-12)
  {
    u[0] = 0, u[1] = 0, u[2] = 1;
  }
  // 90 degree field of view.
  const Camera cam = LookAt(eye, target, u, 31, 31, true, 15.5, 15.5, 15.5, 15.5);
  CheckChords(sub, raw, cam, 1.0, SamplingMode::Exact, true, true);
}

void CaseCameraOnBoundaryFace()
{
  const double eye[3] = { 1, 0.1, 0.2 }, target[3] = { -1, 0.1, 0.2 };
  CameraInsideCheck("eye on the boundary face x=1, looking in", eye, target);
}

void CaseCameraInside()
{
  const double eye[3] = { 0.1, 0.2, 0.3 }, target[3] = { 0.1, 0.2, -1 };
  CameraInsideCheck("eye inside the mesh", eye, target);
}

void CaseMeshOutsideView()
{
  const RawMesh raw = MakeIntGrid(2, 2, 2, -1, -1, -1);
  const double b[6] = { -1, 1, -1, 1, -1, 1 };
  Renderer r;
  Setup(r, raw, Zeros(raw));
  CheckSpec spec;
  const std::vector<double> zero(41 * 41 * 4, 0.0);
  spec.Expected = &zero;
  spec.OracleTol = 0.0;
  for (int persp = 0; persp < 2; ++persp)
  {
    for (double shift : { 200.0, -200.0 })
    {
      Camera cam = Camera::Orbit(b, 20, 30, 0, 41, 41, persp ? 30.0 : 0.0);
      cam.Cx += shift;
      RenderAll(std::string(persp ? "perspective" : "parallel") + ", mesh left/right of the image",
        r, cam, ConstantTF(1.0), OracleOptions(), spec);
      cam = Camera::Orbit(b, 20, 30, 0, 41, 41, persp ? 30.0 : 0.0);
      cam.Cy += shift;
      RenderAll(std::string(persp ? "perspective" : "parallel") + ", mesh above/below the image",
        r, cam, ConstantTF(1.0), OracleOptions(), spec);
    }
  }
}

void CaseMeshFarOutsideView()
{
  // Off-screen by more than the fixed-point guard band (2^42 px): still just an empty image.
  const RawMesh raw = MakeIntGrid(2, 2, 2, -1, -1, -1);
  const double b[6] = { -1, 1, -1, 1, -1, 1 };
  Renderer r;
  Setup(r, raw, Zeros(raw));
  CheckSpec spec;
  const std::vector<double> zero(41 * 41 * 4, 0.0);
  spec.Expected = &zero;
  spec.OracleTol = 0.0;
  Camera cam = Camera::Orbit(b, 20, 30, 0, 41, 41);
  cam.Cx += 1e14;
  RenderAll("parallel, mesh 1e14 px to the right", r, cam, ConstantTF(1.0), OracleOptions(), spec);
}

void CaseMeshBehindCamera()
{
  const RawMesh raw = MakeIntGrid(2, 2, 2, -1, -1, -1);
  Renderer r;
  Setup(r, raw, Zeros(raw));
  CheckSpec spec;
  const std::vector<double> zero(41 * 41 * 4, 0.0);
  spec.Expected = &zero;
  spec.OracleTol = 0.0;
  const double eye[3] = { 0, 0, 6 }, target[3] = { 0, 0, 12 }, up[3] = { 0, 1, 0 };
  const Camera cam = LookAt(eye, target, up, 41, 41, true, 20, 20, 20.5, 20.5);
  RenderAll("perspective, mesh entirely behind the eye", r, cam, ConstantTF(1.0), OracleOptions(),
    spec);
}

// ---------------------------------------------------------------------------------------------
// Image sizes and viewports.
void CaseImage1x1()
{
  const RawMesh raw = MakeIntGrid(2, 2, 2, -1, -1, -1);
  const double b[6] = { -1, 1, -1, 1, -1, 1 };
  for (int persp = 0; persp < 2; ++persp)
  {
    // The only pixel's ray runs through the centre vertex (and along the z edges).
    Camera cam = Camera::Orbit(b, 0, 0, 0, 1, 1, persp ? 30.0 : 0.0);
    CheckChords(
      std::string("1x1 through the centre vertex, ") + (persp ? "perspective" : "parallel"), raw,
      cam, 1.0);
    cam = Camera::Orbit(b, 33, 21, 5, 1, 1, persp ? 30.0 : 0.0);
    CheckChords(std::string("1x1 oblique, ") + (persp ? "perspective" : "parallel"), raw, cam, 1.0);
  }
  // 65536 x 1 (the largest width) and 1 x 4096.
  CheckChords("65536x1", raw, Camera::Orbit(b, 33, 21, 5, 65536, 1), 1.0);
  CheckChords("1x4096", raw, Camera::Orbit(b, 33, 21, 5, 1, 4096), 1.0);
}

/// The oracle on every 61st row and column of a big image of one cube: the largest error.
double SampledChordError(const RawMesh& raw, const Camera& cam, double tau, const Image& img)
{
  if (img.RGBA.size() != static_cast<size_t>(cam.Width) * cam.Height * 4)
  {
    return Inf;
  }
  double worst = 0;
  for (int j = 0; j < cam.Height; j += 61)
  {
    for (int i = 0; i < cam.Width; i += 61)
    {
      double o[3], d[3], tmin;
      OracleRay(cam, i, j, o, d, &tmin);
      const double e = -std::expm1(-tau * MeshChord(raw, o, d, tmin));
      const float alpha = img.RGBA[4 * (static_cast<size_t>(j) * cam.Width + i) + 3];
      worst = std::max(worst, std::fabs(e - alpha));
    }
  }
  return worst;
}

void CaseImage8192()
{
  // One cube (6 tets). 8192 x 8192 with Koyamada (1 GiB of RGBA); every variant at 2048 x 2048
  // against Koyamada at that size (8192^2 per variant would take minutes on two cores).
#ifdef TETSPAN_HARDCASES_SANITIZED
  const int big = 4096, small = 1024; // the sanitizer build runs smaller sizes
#else
  const int big = 8192, small = 2048;
#endif
  const RawMesh raw = MakeIntGrid(1, 1, 1, 0, 0, 0);
  const double b[6] = { 0, 1, 0, 1, 0, 1 };
  const double tau = 2.0;
  RenderOptions opt = OracleOptions();
  opt.NumberOfThreads = 0;
  Renderer r;
  Setup(r, raw, Zeros(raw));
  char sub[64], note[200];
  {
    const Camera cam = Camera::Orbit(b, 33, 21, 5, big, big);
    Image img;
    RenderStatistics st;
    std::string err;
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = r.Render(cam, ConstantTF(tau), opt, img, st, &err);
    const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!ok)
    {
      std::fprintf(stderr, "%dx%d Koyamada: %s\n", big, big, err.c_str());
    }
    const int64_t bad = BadPixels(img);
    const double worst = SampledChordError(raw, cam, tau, img);
    const bool pass = ok && bad == 0 && worst <= OracleTolerance;
    TETSPAN_CHECK(pass);
    std::snprintf(sub, sizeof(sub), "%dx%d Koyamada", big, big);
    std::snprintf(note, sizeof(note), "%.2f s, %lld pixels, oracle error %.3g", secs,
      static_cast<long long>(st.Pixels), worst);
    Note(sub, pass, note, worst);
  }
  const Camera cam = Camera::Orbit(b, 33, 21, 5, small, small);
  tetspan_test::SameImageSpec same;
  same.Select = VariantSelected;
  same.KeepImages = false;
  same.OnRun = [&](const tetspan_test::VariantRun& run) {
    const int64_t bad = BadPixels(run.Img);
    const double worst = SampledChordError(raw, cam, tau, run.Img);
    const bool pass = run.Ok && bad == 0 && worst <= OracleTolerance &&
      run.Diff <= KoyamadaTolerance;
    TETSPAN_CHECK(pass);
    std::snprintf(sub, sizeof(sub), "%dx%d %s", small, small, run.Name.c_str());
    std::snprintf(note, sizeof(note), "%.2f s, %lld pixels, oracle error %.3g, vs Koyamada %.3g "
      "[%s]", run.Stats.TimeTotal, static_cast<long long>(run.Stats.Pixels), worst, run.Diff,
      run.Stats.AlgorithmUsed.c_str());
    Note(sub, pass, note, worst);
  };
  tetspan_test::CheckSameImage("[image_8192]", r, cam, ConstantTF(tau), opt, same);
}

void CaseViewportZoomed()
{
  const RawMesh raw = MakeIntGrid(4, 4, 4, -2, -2, -2);
  const double b[6] = { -2, 2, -2, 2, -2, 2 };
  for (double zoom : { 10.0, 1000.0 })
  {
    Camera cam = Camera::Orbit(b, 25, 35, 10, 41, 41);
    cam.Fx *= zoom;
    cam.Fy *= zoom;
    char name[64];
    std::snprintf(name, sizeof(name), "parallel zoom x%g", zoom);
    CheckChords(name, raw, cam, 0.8);
  }
  {
    // Narrow perspective: 2 degrees, aimed off-centre.
    Camera cam = Camera::Orbit(b, 25, 35, 10, 41, 41, 2.0);
    cam.Fx *= 5;
    cam.Fy *= 5;
    cam.Cx += 30;
    CheckChords("perspective 2 degrees, zoom x5, off-centre", raw, cam, 0.8);
  }
}

// ---------------------------------------------------------------------------------------------
// NaN / Inf in scalars and points.
void CaseNaNInfScalars()
{
  const RawMesh raw = MakeIntGrid(3, 3, 3, 0, 0, 0);
  const double b[6] = { 0, 3, 0, 3, 0, 3 };
  const Camera cam = Camera::Orbit(b, 25, 35, 10, 41, 41);
  const int64_t nt = static_cast<int64_t>(raw.Tets.size() / 4);
  // Point scalars: NaN at an interior and a boundary point; tets touching them are transparent.
  {
    std::vector<double> s = Zeros(raw);
    const int64_t nanPoints[2] = { 1 + 4 * (1 + 4 * 1), 3 + 4 * (2 + 4 * 0) };
    std::vector<char> skip(nt, 0);
    for (int64_t p : nanPoints)
    {
      s[p] = NaN;
    }
    for (int64_t t = 0; t < nt; ++t)
    {
      for (int k = 0; k < 4; ++k)
      {
        for (int64_t p : nanPoints)
        {
          skip[t] = skip[t] || raw.Tets[4 * t + k] == p;
        }
      }
    }
    const std::vector<double> expected = ChordOracle(raw, cam, 0.9, &skip);
    Renderer r;
    Setup(r, raw, s);
    CheckSpec spec;
    spec.Expected = &expected;
    for (SamplingMode mode :
      { SamplingMode::MidPoint, SamplingMode::Exact, SamplingMode::Equidistant })
    {
      RenderOptions opt = OracleOptions(mode);
      opt.SampleDistance = 0.001;
      // Equidistant slabs are first order at the NaN cells' boundaries.
      spec.OracleTol = mode == SamplingMode::Equidistant ? 2e-3 : OracleTolerance;
      RenderAll(std::string("NaN point scalars = transparent tets, ") + SamplingModeName(mode), r,
        cam, ConstantTF(0.9), opt, spec);
    }
  }
  // Cell scalars with NaN.
  {
    std::vector<double> cs(nt, 0.3);
    std::vector<char> skip(nt, 0);
    for (int64_t t = 0; t < nt; t += 7)
    {
      cs[t] = NaN;
      skip[t] = 1;
    }
    const std::vector<double> expected = ChordOracle(raw, cam, 0.9, &skip);
    Renderer r;
    Setup(r, raw, cs, true);
    CheckSpec spec;
    spec.Expected = &expected;
    RenderAll(
      "NaN cell scalars = transparent tets", r, cam, ConstantTF(0.9), OracleOptions(), spec);
  }
  // +-Inf: undocumented; the invariants (no NaN pixel, alpha in [0, 1], all algorithms equal)
  // must hold, whatever the treatment.
  for (SamplingMode mode :
    { SamplingMode::MidPoint, SamplingMode::Exact, SamplingMode::Equidistant })
  {
    std::vector<double> s = LinearField(raw, 0.2, 0.1, 0.0);
    s[1 + 4 * (1 + 4 * 1)] = Inf;
    s[2 + 4 * (2 + 4 * 2)] = -Inf;
    s[0] = Inf;
    Renderer r;
    Setup(r, raw, s);
    CheckSpec spec;
    RenderOptions opt = OracleOptions(mode);
    opt.SampleDistance = 0.05;
    RenderAll(std::string("+-Inf point scalars (invariants only), ") + SamplingModeName(mode), r,
      cam, LinearTF(), opt, spec);
    std::vector<double> cs(nt, 0.1);
    cs[3] = Inf;
    cs[40] = -Inf;
    Renderer rc;
    Setup(rc, raw, cs, true);
    RenderAll(std::string("+-Inf cell scalars (invariants only), ") + SamplingModeName(mode), rc,
      cam, LinearTF(), opt, spec);
  }
}

void CaseNaNInfPoints()
{
  const RawMesh good = MakeIntGrid(3, 3, 3, 0, 0, 0);
  const double b[6] = { 0, 3, 0, 3, 0, 3 };
  const int64_t nt = static_cast<int64_t>(good.Tets.size() / 4);
  struct Variant
  {
    const char* Name;
    std::vector<int64_t> Points;
    double Value;
  };
  const Variant variants[] = { { "NaN interior point", { 1 + 4 * (1 + 4 * 1) }, NaN },
    { "+Inf boundary point", { 3 + 4 * (3 + 4 * 3) }, Inf },
    { "NaN and -Inf points", { 1 + 4 * (2 + 4 * 1), 0 }, -Inf } };
  for (const Variant& v : variants)
  {
    RawMesh raw = good;
    std::vector<char> skip(nt, 0);
    int64_t touching = 0;
    for (int64_t p : v.Points)
    {
      raw.Points[3 * p + (p % 3)] = std::isnan(v.Value) ? NaN : v.Value;
    }
    for (int64_t t = 0; t < nt; ++t)
    {
      for (int k = 0; k < 4; ++k)
      {
        for (int64_t p : v.Points)
        {
          skip[t] = skip[t] || good.Tets[4 * t + k] == p;
        }
      }
      touching += skip[t];
    }
    Mesher m = Build(raw);
    TETSPAN_CHECK(m.M != nullptr);
    if (m.M)
    {
      if (m.M->NonFiniteTets != touching)
      {
        std::fprintf(stderr, "[%s] NonFiniteTets %lld, expected %lld\n", v.Name,
          static_cast<long long>(m.M->NonFiniteTets), static_cast<long long>(touching));
      }
      TETSPAN_CHECK(m.M->NonFiniteTets == touching);
    }
    // The oracle on the good geometry without the dropped tets.
    for (int persp = 0; persp < 2; ++persp)
    {
      const Camera cam = Camera::Orbit(b, 25, 35, 10, 41, 41, persp ? 30.0 : 0.0);
      const std::vector<double> expected = ChordOracle(good, cam, 0.9, &skip);
      Renderer r;
      Setup(r, raw, Zeros(raw));
      CheckSpec spec;
      spec.Expected = &expected;
      char name[128];
      std::snprintf(name, sizeof(name), "%s: %lld tets dropped, %s", v.Name,
        static_cast<long long>(touching), persp ? "perspective" : "parallel");
      RenderAll(name, r, cam, ConstantTF(0.9), OracleOptions(), spec);
    }
  }
  // Every tet touches a NaN point: nothing to draw, no error.
  {
    RawMesh raw = MakeIntGrid(1, 1, 1, 0, 0, 0);
    raw.Points[0] = NaN;
    raw.Points[3 * 7 + 1] = NaN; // corners 0 and 7 are in all six Kuhn tets
    Renderer r;
    Setup(r, raw, Zeros(raw));
    const double b1[6] = { 0, 1, 0, 1, 0, 1 };
    const Camera cam = Camera::Orbit(b1, 25, 35, 10, 21, 21);
    const std::vector<double> zero(21 * 21 * 4, 0.0);
    CheckSpec spec;
    spec.Expected = &zero;
    spec.OracleTol = 0.0;
    RenderAll("all tets touch NaN points: empty image", r, cam, ConstantTF(1.0), OracleOptions(),
      spec);
  }
  // No finite point at all: Mesh::Build refuses with a message.
  {
    RawMesh raw = MakeIntGrid(1, 1, 1, 0, 0, 0);
    std::fill(raw.Points.begin(), raw.Points.end(), NaN);
    Mesher m = Build(raw);
    const bool ok = !m.M && Contains(m.Error, "finite");
    TETSPAN_CHECK(ok);
    Note("all points NaN: Mesh::Build error", ok, "\"" + m.Error + "\"");
  }
}

// ---------------------------------------------------------------------------------------------
// Bad input: clear messages; single tet; non-manifold faces.
void CaseInputErrors()
{
  auto expectError = [](const std::string& sub, bool returned, const std::string& error,
                        const std::string& part) {
    const bool ok = !returned && Contains(error, part);
    if (!ok)
    {
      std::fprintf(stderr, "[%s] returned %d, error \"%s\", expected a message with \"%s\"\n",
        sub.c_str(), returned, error.c_str(), part.c_str());
    }
    TETSPAN_CHECK(ok);
    Note(sub, ok, "\"" + error + "\"");
  };
  const RawMesh raw = MakeIntGrid(1, 1, 1, 0, 0, 0);
  {
    Mesh m;
    std::string e;
    const bool r = m.Build(raw.Points.data(), 8, raw.Tets.data(), 0, nullptr, nullptr, 1, &e);
    expectError("Mesh::Build with no tets", r, e, "no points or no tetrahedra");
    e.clear();
    const bool r2 = m.Build(nullptr, 0, nullptr, 0, nullptr, nullptr, 1, &e);
    expectError("Mesh::Build with nothing (empty mesh)", r2, e, "no points or no tetrahedra");
    std::vector<int64_t> bad = raw.Tets;
    bad[5] = 8;
    e.clear();
    const bool r3 = m.Build(raw.Points.data(), 8, bad.data(), 6, nullptr, nullptr, 1, &e);
    expectError("Mesh::Build with a point id out of range", r3, e, "refers to point id 8");
    bad[5] = -1;
    e.clear();
    const bool r4 = m.Build(raw.Points.data(), 8, bad.data(), 6, nullptr, nullptr, 1, &e);
    expectError("Mesh::Build with a negative point id", r4, e, "refers to point id -1");
  }
  const double b[6] = { 0, 1, 0, 1, 0, 1 };
  const Camera cam = Camera::Orbit(b, 25, 35, 10, 21, 21);
  const TransferFunction tf = ConstantTF(1.0);
  Image img;
  RenderStatistics st;
  {
    Renderer r;
    std::string e;
    expectError("Render without a mesh", r.Render(cam, tf, OracleOptions(), img, st, &e), e,
      "no mesh");
    const double s[1] = { 0 };
    e.clear();
    expectError("SetScalars without a mesh", r.SetScalars(s, 1, false, &e), e, "no mesh set");
    r.SetMesh(std::make_shared<Mesh>());
    e.clear();
    expectError("Render with an empty Mesh object", r.Render(cam, tf, OracleOptions(), img, st, &e),
      e, "no mesh");
  }
  {
    Renderer r;
    Mesher m = Build(raw);
    r.SetMesh(m.M);
    std::string e;
    expectError("Render without scalars", r.Render(cam, tf, OracleOptions(), img, st, &e), e,
      "scalars");
    std::vector<double> s(7, 0.0);
    e.clear();
    expectError("SetScalars with the wrong count", r.SetScalars(s.data(), 7, false, &e), e,
      "expected 8 point scalars, got 7");
    e.clear();
    expectError("SetScalars cell count", r.SetScalars(s.data(), 7, true, &e), e,
      "expected 6 cell scalars, got 7");
    s.resize(8);
    TETSPAN_CHECK(r.SetScalars(s.data(), 8, false, &e));
    for (const auto& size : { std::array<int, 2>{ 0, 10 }, std::array<int, 2>{ 10, -1 },
           std::array<int, 2>{ 65537, 1 } })
    {
      Camera c = cam;
      c.Width = size[0];
      c.Height = size[1];
      e.clear();
      char sub[64];
      std::snprintf(sub, sizeof(sub), "Render with a %dx%d image", size[0], size[1]);
      expectError(sub, r.Render(c, tf, OracleOptions(), img, st, &e), e, "invalid image size");
    }
    for (int k = 0; k < 3; ++k)
    {
      Camera c = cam;
      (k == 0 ? c.Fx : k == 1 ? c.Fy : c.Cx) = k == 2 ? NaN : 0.0;
      e.clear();
      const char* names[3] = { "Render with Fx = 0", "Render with Fy = 0",
        "Render with Cx = NaN" };
      expectError(names[k], r.Render(c, tf, OracleOptions(), img, st, &e), e, "invalid camera");
    }
    {
      Camera c = cam;
      c.EyeFromWorld[3] = NaN;
      e.clear();
      const bool rr = r.Render(c, tf, OracleOptions(), img, st, &e);
      const bool ok = (!rr && !e.empty()) || (rr && BadPixels(img) == 0);
      TETSPAN_CHECK(ok);
      Note("Render with a NaN camera translation", ok,
        rr ? "renders (no NaN)" : "\"" + e + "\"");
    }
    RenderOptions eq = OracleOptions(SamplingMode::Equidistant);
    eq.SampleDistance = 0.0;
    e.clear();
    expectError("Equidistant with sample distance 0", r.Render(cam, tf, eq, img, st, &e), e,
      "sample distance");
    const bool cleared = BadPixels(img) == 0 && std::all_of(img.RGBA.begin(), img.RGBA.end(),
                                                   [](float v) { return v == 0.0f; });
    TETSPAN_CHECK(cleared);
    Note("image cleared after a failed Render", cleared, "");
    eq.SampleDistance = NaN;
    e.clear();
    expectError("Equidistant with sample distance NaN", r.Render(cam, tf, eq, img, st, &e), e,
      "sample distance");
  }
  // "Cells that are not tets without the split" cannot reach the core (4 ids per cell); the VTK
  // filters split or reject them.
}

void CaseSingleTet()
{
  RawMesh tet;
  tet.Points = { 0.1, 0.0, 0.0, 1.3, 0.2, 0.1, 0.4, 1.1, -0.2, 0.5, 0.3, 0.9 };
  tet.Tets = { 0, 1, 2, 3 };
  double b[6];
  FiniteBounds(tet, b);
  for (int persp = 0; persp < 2; ++persp)
  {
    for (const auto& v : { std::array<double, 3>{ 0, 0, 0 }, std::array<double, 3>{ 40, 70, 20 },
           std::array<double, 3>{ 90, 0, 0 } })
    {
      const Camera cam = Camera::Orbit(b, v[0], v[1], v[2], 41, 41, persp ? 30.0 : 0.0);
      char name[96];
      std::snprintf(name, sizeof(name), "single tet (%g,%g,%g) %s", v[0], v[1], v[2],
        persp ? "perspective" : "parallel");
      CheckChords(name, tet, cam, 2.0);
    }
  }
  // A unit tet with vertices on pixel centres, seen along an edge.
  RawMesh unit;
  unit.Points = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  unit.Tets = { 0, 1, 2, 3 };
  const double ub[6] = { 0, 1, 0, 1, 0, 1 };
  CheckChords(
    "unit tet, vertices on pixel centres", unit, IntegerAxisView(ub, 0, 0, 0, 21, 8.0), 2.0);
}

void CaseNonManifold()
{
  // Two cubes touching along an edge only, and two along a vertex only (valid, non-manifold edge /
  // vertex): the chord oracle holds.
  {
    RawMesh m = MakeIntGrid(2, 2, 1, 0, 0, 0, [](int i, int j, int) { return i == j; });
    const double b[6] = { 0, 2, 0, 2, 0, 1 };
    CheckChords(
      "cubes sharing only an edge, oblique", m, Camera::Orbit(b, 30, 20, 10, 41, 41), 1.0);
    CheckChords(
      "cubes sharing only an edge, along it", m, IntegerAxisView(b, 0, 0, 0, 41, 10.0), 1.0);
    RawMesh v = MakeIntGrid(2, 2, 2, 0, 0, 0, [](int i, int j, int k) { return i == j && j == k; });
    const double bv[6] = { 0, 2, 0, 2, 0, 2 };
    CheckChords("cubes sharing only a vertex", v, Camera::Orbit(bv, 30, 20, 10, 41, 41), 1.0);
  }
}

void CaseNonManifoldFaces()
{
  // A face shared by three tets (the third overlaps): documented treatment: all copies become
  // boundary faces (Mesh::NonManifoldFaces counts them); no crash, no NaN, all algorithms equal
  // (Koyamada skips entries behind the previous exit: SkippedOverlaps).
  {
    RawMesh m;
    m.Points = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.3, 0.3, 1, 0.3, 0.3, -1, 0.2, 0.2, 0.7 };
    m.Tets = { 0, 1, 2, 3, 0, 1, 2, 4, 0, 1, 2, 5 };
    Mesher mb = Build(m);
    TETSPAN_CHECK(mb.M && mb.M->NonManifoldFaces == 1);
    char note[96];
    std::snprintf(note, sizeof(note), "NonManifoldFaces = %lld",
      mb.M ? static_cast<long long>(mb.M->NonManifoldFaces) : -1LL);
    Note("face shared by three tets: counted", mb.M && mb.M->NonManifoldFaces == 1, note);
    Renderer r;
    Setup(r, m, Zeros(m));
    double b[6];
    FiniteBounds(m, b);
    CheckSpec spec;
    RenderAll("face shared by three tets: invariants", r, Camera::Orbit(b, 30, 20, 10, 41, 41),
      ConstantTF(1.0), OracleOptions(), spec);
    RenderAll("face shared by three tets: invariants, edge-on", r,
      Camera::Orbit(b, 90, 0, 0, 41, 41), ConstantTF(1.0), OracleOptions(), spec);
  }
  // The same tet twice (all four faces non-manifold... shared by exactly two, but overlapping).
  {
    RawMesh m;
    m.Points = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    m.Tets = { 0, 1, 2, 3, 0, 2, 1, 3 };
    Renderer r;
    Setup(r, m, Zeros(m));
    const double b[6] = { 0, 1, 0, 1, 0, 1 };
    CheckSpec spec;
    const Camera cam = Camera::Orbit(b, 30, 20, 10, 41, 41);
    std::vector<Run> runs;
    spec.Keep = &runs;
    RenderAll("the same tet twice: invariants", r, cam, ConstantTF(1.0), OracleOptions(), spec);
    // Either treatment is defensible (drop the copy, or render both): an empty image is not.
    RawMesh once = m;
    once.Tets.resize(4);
    const std::vector<double> single = ChordOracle(once, cam, 1.0);
    const std::vector<double> twice = ChordOracle(once, cam, 2.0);
    const double e1 = MaxOracleError(runs[0].Img, single, nullptr);
    const double e2 = MaxOracleError(runs[0].Img, twice, nullptr);
    const bool ok = std::min(e1, e2) <= OracleTolerance;
    TETSPAN_CHECK(ok);
    char note[128];
    std::snprintf(note, sizeof(note),
      "error vs one copy %.3g, vs both copies %.3g (%lld pixels hit)", e1, e2,
      static_cast<long long>(runs[0].Stats.Pixels));
    Note("the same tet twice: drawn once or twice", ok, note, std::min(e1, e2));
  }
}

// ---------------------------------------------------------------------------------------------
struct Case
{
  const char* Name;
  void (*Fn)();
  const char* Title;
};

const Case Cases[] = {
  { "vertex_edge_parallel", CaseVertexEdgeParallel,
    "rays through vertices / along edges, parallel" },
  { "vertex_edge_perspective", CaseVertexEdgePerspective,
    "rays through vertices / along edges, perspective" },
  { "edge_on_faces", CaseEdgeOnFaces, "faces seen edge-on" },
  { "degenerate_slivers", CaseDegenerateSlivers, "sliver caps (1e-9..1e-15), positive order" },
  { "degenerate_sliver_orientation", CaseDegenerateSliverOrientation,
    "sliver caps, negative order" },
  { "degenerate_flat_caps", CaseDegenerateFlatCaps, "zero-volume caps (4 coplanar points)" },
  { "degenerate_flat_quads", CaseDegenerateFlatQuads,
    "zero-volume quads between mirrored Kuhn cubes" },
  { "degenerate_quad_sliver", CaseDegenerateQuadSliver, "quad sliver between mirrored Kuhn cubes" },
  { "inverted_tets", CaseInvertedTets, "inverted tets" },
  { "duplicate_unused_points", CaseDuplicateUnusedPoints, "duplicate and unused points" },
  { "unused_point_behind_eye", CaseUnusedPointBehindEye,
    "unused point behind the perspective eye" },
  { "nonconvex", CaseNonConvex, "non-convex: U, ring, disjoint components, cavity" },
  { "visibility_cycles", CaseVisibilityCycles,
    "visibility cycles: interlocking sticks, twisted grid" },
  { "large_coordinates", CaseLargeCoordinates, "large coordinates (Blunt-Fin-like grid)" },
  { "tf_transparent", CaseTransparentTF, "fully transparent transfer function" },
  { "tf_opaque", CaseOpaqueTF, "fully opaque transfer function" },
  { "tf_spike", CaseSpikeTF, "transfer-function spike narrower than a cell" },
  { "camera_on_face_plane", CaseCameraOnFacePlane, "eye in the plane of a boundary face" },
  { "camera_on_boundary_face", CaseCameraOnBoundaryFace, "eye exactly on a boundary face" },
  { "camera_inside", CaseCameraInside, "eye inside the mesh" },
  { "mesh_outside_view", CaseMeshOutsideView, "mesh outside the view" },
  { "mesh_far_outside_view", CaseMeshFarOutsideView,
    "mesh outside the view beyond the guard band" },
  { "mesh_behind_camera", CaseMeshBehindCamera, "mesh behind the perspective eye" },
  { "image_1x1", CaseImage1x1, "1x1 and 1-pixel-wide images" },
  { "image_8192", CaseImage8192, "8192x8192 image" },
  { "viewport_zoomed", CaseViewportZoomed, "viewport smaller than the mesh" },
  { "nan_inf_scalars", CaseNaNInfScalars, "NaN / Inf scalars" },
  { "nan_inf_points", CaseNaNInfPoints, "NaN / Inf points" },
  { "input_errors", CaseInputErrors, "empty mesh and bad input: messages" },
  { "single_tet", CaseSingleTet, "a single tet" },
  { "non_manifold", CaseNonManifold, "non-manifold edges and vertices (valid meshes)" },
  { "non_manifold_faces", CaseNonManifoldFaces,
    "faces shared by three tets, a tet twice (overlaps)" },
};

void PrintTable()
{
  std::printf("\n| case | sub-case | algorithms | max error vs oracle | max diff vs Koyamada | "
              "result |\n");
  std::printf("| --- | --- | --- | --- | --- | --- |\n");
  for (const Row& r : Rows())
  {
    char err[32], diff[32];
    if (r.OracleError < 0)
    {
      std::snprintf(err, sizeof(err), "-");
    }
    else
    {
      std::snprintf(err, sizeof(err), "%.2g", r.OracleError);
    }
    std::snprintf(diff, sizeof(diff), "%.2g", r.KoyamadaDiff);
    std::printf("| %s | %s%s%s | %s | %s | %s | %s |\n", r.Case.c_str(), r.Sub.c_str(),
      r.Note.empty() ? "" : ": ", r.Note.c_str(), r.Algorithms.c_str(), err,
      r.Algorithms == "-" ? "-" : diff, r.Pass ? "pass" : "FAIL");
  }
}
}

int main(int argc, char** argv)
{
  if (argc > 1 && std::strcmp(argv[1], "--list") == 0)
  {
    for (const Case& c : Cases)
    {
      std::printf("%s\n", c.Name);
    }
    return 0;
  }
  const bool table = argc > 2 && std::strcmp(argv[2], "--table") == 0;
  const std::string which = argc > 1 ? argv[1] : "all";
  bool found = false;
  for (const Case& c : Cases)
  {
    if (which != "all" && which != c.Name)
    {
      continue;
    }
    found = true;
    CurrentCase() = c.Name;
    const int before = tetspan_test::Failures();
    const auto t0 = std::chrono::steady_clock::now();
    std::printf("== %s: %s\n", c.Name, c.Title);
    std::fflush(stdout);
    c.Fn();
    const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("== %s: %s (%.2f s)\n", c.Name,
      tetspan_test::Failures() == before ? "PASS" : "FAIL", secs);
  }
  if (!found)
  {
    std::fprintf(stderr, "unknown case '%s' (see --list)\n", which.c_str());
    return 2;
  }
  if (table || which == "all")
  {
    PrintTable();
  }
  return tetspan_test::TestResult("TestHardCases");
}
