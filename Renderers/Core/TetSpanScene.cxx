// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanFrame.h"
#include "TetSpanScene.h"

#include "TetSpanThreadPool.h"
#include "TetSpanTopology.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace tetspan
{

int64_t Mesh::CoreBytes() const
{
  return static_cast<int64_t>(this->Points.size() * sizeof(double) +
    this->Cells.size() * sizeof(CellRecord) + this->BoundaryFaces.size() * sizeof(int32_t));
}

namespace
{
bool NeighborsConsistent(
  const std::vector<int32_t>& nb, const std::vector<uint8_t>& nbf, int64_t numTets)
{
  for (int64_t t = 0; t < numTets; ++t)
  {
    for (int f = 0; f < 4; ++f)
    {
      const int32_t n = nb[4 * t + f];
      if (n < 0)
      {
        continue;
      }
      const int g = nbf[4 * t + f];
      if (n >= numTets || g > 3 || nb[4 * n + g] != t || nbf[4 * n + g] != f)
      {
        return false;
      }
    }
  }
  return true;
}
}

namespace
{
/// Mesh::Build's steps, in order; the temporaries of the topology pass are its members.
struct MeshBuilder
{
  MeshBuilder(Mesh& m, const double* worldPoints, int64_t numPoints, int64_t numTets)
    : M(m)
    , WorldPoints(worldPoints)
    , NumPoints(numPoints)
    , NumTets(numTets)
  {
  }

  Mesh& M;
  const double* WorldPoints;
  int64_t NumPoints, NumTets;
  std::vector<int32_t> TetIds;    ///< 4 per tet, as given (oriented positive)
  std::vector<int32_t> Canonical; ///< per point: its first coincident copy
  std::vector<uint8_t> Bad;       ///< per tet: left out of the topology and of rendering
  std::vector<int32_t> TopoIds;   ///< 4 per kept tet, canonical point ids
  std::vector<int32_t> Compact;   ///< kept tet index -> tet
  std::vector<int32_t> NbIds;     ///< 4 per tet: neighbour across each face, or -1
  std::vector<uint8_t> NbFaces;   ///< 4 per tet: the face in the neighbour
  int64_t NonFinite = 0;

  /// Re-centres on the bounding box of the finite points; false if there are none.
  bool Recenter()
  {
    double lo[3] = { std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
      std::numeric_limits<double>::max() };
    double hi[3] = { -lo[0], -lo[1], -lo[2] };
    for (int64_t i = 0; i < this->NumPoints; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        const double v = this->WorldPoints[3 * i + k];
        if (std::isfinite(v))
        {
          lo[k] = std::min(lo[k], v);
          hi[k] = std::max(hi[k], v);
        }
      }
    }
    if (!(lo[0] <= hi[0]))
    {
      return false;
    }
    for (int k = 0; k < 3; ++k)
    {
      this->M.Origin[k] = 0.5 * (lo[k] + hi[k]);
      this->M.Bounds[2 * k] = lo[k] - this->M.Origin[k];
      this->M.Bounds[2 * k + 1] = hi[k] - this->M.Origin[k];
    }
    this->M.Points.resize(3 * this->NumPoints);
    for (int64_t i = 0; i < this->NumPoints; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        this->M.Points[3 * i + k] = this->WorldPoints[3 * i + k] - this->M.Origin[k];
      }
    }
    return true;
  }

  /// Copies the tets, rejecting invalid ids (the message, or empty); a tet touching a
  /// non-finite point is counted here and kept out of rendering later.
  std::string CopyTets(const int64_t* tets)
  {
    this->TetIds.resize(4 * this->NumTets);
    for (int64_t t = 0; t < this->NumTets; ++t)
    {
      bool finite = true;
      for (int k = 0; k < 4; ++k)
      {
        const int64_t id = tets[4 * t + k];
        if (id < 0 || id >= this->NumPoints)
        {
          return "tetrahedron " + std::to_string(t) + " refers to point id " +
            std::to_string(id) + " outside [0, " + std::to_string(this->NumPoints) + ")";
        }
        this->TetIds[4 * t + k] = static_cast<int32_t>(id);
        const double* p = &this->WorldPoints[3 * id];
        finite = finite && std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
      }
      if (!finite)
      {
        ++this->NonFinite;
      }
    }
    return std::string();
  }

  /// Coincident points (collapsed edges of curvilinear grids, duplicated seams) are one vertex
  /// for the topology: the tets between copies have no volume and would separate real
  /// neighbours with inconsistently oriented faces, so they are left out (CollapsedTets) and
  /// their neighbours meet directly.
  void MergeCoincidentPoints()
  {
    this->Canonical.resize(this->NumPoints);
    // Only finite points take part (NaN breaks the ordering); the others stay unique.
    const double* pts = this->M.Points.data();
    std::vector<int32_t> order;
    order.reserve(this->NumPoints);
    for (int64_t i = 0; i < this->NumPoints; ++i)
    {
      this->Canonical[i] = static_cast<int32_t>(i);
      const double* p = pts + 3 * i;
      if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))
      {
        order.push_back(static_cast<int32_t>(i));
      }
    }
    std::sort(order.begin(), order.end(), [pts](int32_t a, int32_t b) {
      const double *pa = pts + 3 * a, *pb = pts + 3 * b;
      return pa[0] < pb[0] ||
        (pa[0] == pb[0] &&
          (pa[1] < pb[1] || (pa[1] == pb[1] && (pa[2] < pb[2] || (pa[2] == pb[2] && a < b)))));
    });
    this->M.DuplicatePoints = 0;
    for (size_t k = 0; k < order.size(); ++k)
    {
      const int32_t i = order[k];
      const double* p = pts + 3 * i;
      if (k > 0)
      {
        const double* q = pts + 3 * order[k - 1];
        if (p[0] == q[0] && p[1] == q[1] && p[2] == q[2])
        {
          this->Canonical[i] = this->Canonical[order[k - 1]];
          ++this->M.DuplicatePoints;
          continue;
        }
      }
      this->Canonical[i] = i;
    }
  }

  /// The tets the topology keeps: not hidden by the caller, not collapsed by merged points, and
  /// one copy of a tet listed twice (it would be glued to its copy through all four faces and
  /// never entered).
  void KeepTopologicalTets(const uint8_t* hidden)
  {
    this->Bad.assign(this->NumTets, 0);
    this->TopoIds.resize(4 * this->NumTets);
    this->Compact.reserve(this->NumTets);
    int64_t collapsed = 0;
    this->M.HiddenTets = 0;
    for (int64_t t = 0; t < this->NumTets; ++t)
    {
      if (hidden && hidden[t])
      {
        this->Bad[t] = 1;
        ++this->M.HiddenTets;
        continue;
      }
      int32_t v[4];
      for (int k = 0; k < 4; ++k)
      {
        v[k] = this->Canonical[this->TetIds[4 * t + k]];
      }
      const bool repeated = v[0] == v[1] || v[0] == v[2] || v[0] == v[3] || v[1] == v[2] ||
        v[1] == v[3] || v[2] == v[3];
      if (repeated)
      {
        this->Bad[t] = 1;
        ++collapsed;
        continue;
      }
      std::copy(v, v + 4, &this->TopoIds[4 * this->Compact.size()]);
      this->Compact.push_back(static_cast<int32_t>(t));
    }
    std::vector<std::array<int32_t, 5>> keys(this->Compact.size());
    for (size_t g = 0; g < this->Compact.size(); ++g)
    {
      std::array<int32_t, 5>& k = keys[g];
      std::copy(&this->TopoIds[4 * g], &this->TopoIds[4 * g] + 4, k.begin());
      std::sort(k.begin(), k.begin() + 4);
      k[4] = static_cast<int32_t>(g);
    }
    std::sort(keys.begin(), keys.end());
    std::vector<uint8_t> drop(this->Compact.size(), 0);
    this->M.DuplicateTets = 0;
    for (size_t k = 1; k < keys.size(); ++k)
    {
      if (std::equal(keys[k].begin(), keys[k].begin() + 4, keys[k - 1].begin()))
      {
        drop[keys[k][4]] = 1;
        ++this->M.DuplicateTets;
      }
    }
    if (this->M.DuplicateTets)
    {
      size_t kept = 0;
      for (size_t g = 0; g < this->Compact.size(); ++g)
      {
        if (drop[g])
        {
          this->Bad[this->Compact[g]] = 1;
          continue;
        }
        std::copy(&this->TopoIds[4 * g], &this->TopoIds[4 * g] + 4, &this->TopoIds[4 * kept]);
        this->Compact[kept++] = this->Compact[g];
      }
      this->Compact.resize(kept);
    }
    this->M.CollapsedTets = collapsed;
  }

  /// Face neighbours: the caller's when given and consistent with the kept tets, else built.
  void Connect(const int64_t* neighbors, const uint8_t* neighborFaces, bool flipped, int threads)
  {
    const int64_t numTets = this->NumTets;
    this->NbIds.assign(4 * numTets, -1);
    this->NbFaces.assign(4 * numTets, 255);
    bool haveAdjacency = false;
    if (neighbors && neighborFaces && !flipped && this->M.DuplicatePoints == 0)
    {
      for (int64_t i = 0; i < 4 * numTets; ++i)
      {
        this->NbIds[i] = static_cast<int32_t>(neighbors[i] < 0 ? -1 : neighbors[i]);
        this->NbFaces[i] = neighborFaces[i];
      }
      haveAdjacency = NeighborsConsistent(this->NbIds, this->NbFaces, numTets);
    }
    if (haveAdjacency)
    {
      return;
    }
    const int64_t numGood = static_cast<int64_t>(this->Compact.size());
    std::vector<int32_t> nbCompact(4 * numGood);
    std::vector<uint8_t> nbfCompact(4 * numGood);
    const AdjacencyReport adj = BuildTetAdjacency(this->TopoIds.data(), numGood,
      this->NumPoints, nbCompact.data(), nbfCompact.data(), threads);
    this->M.NonManifoldFaces = adj.NonManifoldFaces;
    std::fill(this->NbIds.begin(), this->NbIds.end(), -1);
    for (int64_t g = 0; g < numGood; ++g)
    {
      const int32_t t = this->Compact[g];
      for (int f = 0; f < 4; ++f)
      {
        const int32_t n = nbCompact[4 * g + f];
        this->NbIds[4 * t + f] = n < 0 ? -1 : this->Compact[n];
        this->NbFaces[4 * t + f] = nbfCompact[4 * g + f];
      }
    }
  }

  /// An exactly flat tet has no orientation of its own: give it the one that makes its faces
  /// opposite to those of its non-flat neighbours, so that a ray entering it sees a front face.
  void OrientFlatTets()
  {
    std::vector<int32_t>& tetIds = this->TetIds;
    std::vector<int32_t>& nbIds = this->NbIds;
    std::vector<uint8_t>& nbFaces = this->NbFaces;
    auto flat = [&](int64_t t) {
      const int32_t* v = &tetIds[4 * t];
      const double* pts = this->M.Points.data();
      return TetSignedVolume(pts + 3 * v[0], pts + 3 * v[1], pts + 3 * v[2], pts + 3 * v[3]) ==
        0.0;
    };
    auto faceIds = [&](int64_t t, int f, int32_t out[3]) {
      for (int k = 0; k < 3; ++k)
      {
        out[k] = tetIds[4 * t + TetFaceVertices[f][k]];
      }
    };
    for (int64_t t = 0; t < this->NumTets; ++t)
    {
      if (this->Bad[t] || !flat(t))
      {
        continue;
      }
      for (int f = 0; f < 4; ++f)
      {
        const int32_t n = nbIds[4 * t + f];
        if (n < 0 || flat(n))
        {
          continue;
        }
        int32_t mine[3], theirs[3];
        faceIds(t, f, mine);
        faceIds(n, nbFaces[4 * t + f], theirs);
        // Opposite orientation: theirs is a rotation of (mine[2], mine[1], mine[0]).
        bool opposite = false;
        for (int r = 0; r < 3; ++r)
        {
          opposite = opposite ||
            (theirs[r] == mine[2] && theirs[(r + 1) % 3] == mine[1] &&
              theirs[(r + 2) % 3] == mine[0]);
        }
        if (!opposite)
        {
          // Swap vertices 2 and 3: faces 2 and 3 trade places, all faces reverse.
          std::swap(tetIds[4 * t + 2], tetIds[4 * t + 3]);
          std::swap(nbIds[4 * t + 2], nbIds[4 * t + 3]);
          std::swap(nbFaces[4 * t + 2], nbFaces[4 * t + 3]);
          for (int g = 2; g < 4; ++g)
          {
            const int32_t m = nbIds[4 * t + g];
            if (m >= 0)
            {
              nbFaces[4 * m + nbFaces[4 * t + g]] = static_cast<uint8_t>(g);
            }
          }
          ++this->M.FlippedTets;
        }
        break;
      }
    }
  }

  /// Tets with a non-finite point must never be walked into: their faces become boundary on
  /// both sides and they are skipped as boundary faces.
  void IsolateNonFiniteTets()
  {
    for (int64_t t = 0; t < this->NumTets; ++t)
    {
      for (int k = 0; k < 4; ++k)
      {
        const double* p = &this->M.Points[3 * this->TetIds[4 * t + k]];
        if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
        {
          this->Bad[t] = 1;
        }
      }
      if (this->Bad[t])
      {
        for (int f = 0; f < 4; ++f)
        {
          const int32_t n = this->NbIds[4 * t + f];
          if (n >= 0)
          {
            this->NbIds[4 * n + this->NbFaces[4 * t + f]] = -1;
            this->NbIds[4 * t + f] = -1;
          }
        }
      }
    }
  }

  /// The cell records, the used points and the boundary faces of the rendered tets.
  void StoreCells()
  {
    Mesh& m = this->M;
    m.PointUsed.assign(this->NumPoints, 0);
    for (int64_t t = 0; t < this->NumTets; ++t)
    {
      if (!this->Bad[t])
      {
        for (int k = 0; k < 4; ++k)
        {
          m.PointUsed[this->TetIds[4 * t + k]] = 1;
        }
      }
    }
    m.UsedPoints = 0;
    for (const uint8_t u : m.PointUsed)
    {
      m.UsedPoints += u;
    }
    m.Cells.resize(this->NumTets);
    m.BoundaryFaces.clear();
    for (int64_t t = 0; t < this->NumTets; ++t)
    {
      CellRecord& cell = m.Cells[t];
      for (int f = 0; f < 4; ++f)
      {
        cell.Vertex[f] = this->TetIds[4 * t + f];
        const int32_t n = this->NbIds[4 * t + f];
        cell.Next[f] = n < 0 ? -1 : 4 * n + this->NbFaces[4 * t + f];
        if (n < 0 && !this->Bad[t])
        {
          m.BoundaryFaces.push_back(static_cast<int32_t>(4 * t + f));
        }
      }
    }
  }
};
}

bool Mesh::Build(const double* worldPoints, int64_t numPoints, const int64_t* tets,
  int64_t numTets, const int64_t* neighbors, const uint8_t* neighborFaces, int numThreads,
  std::string* error, const uint8_t* hiddenTets)
{
  auto fail = [&](const std::string& why) {
    if (error)
    {
      *error = why;
    }
    *this = Mesh();
    return false;
  };
  if (numPoints <= 0 || numTets <= 0)
  {
    return fail("the mesh has no points or no tetrahedra");
  }
  // Next[] packs 4 * cell + face into an int32.
  if (numPoints >= std::numeric_limits<int32_t>::max() ||
    numTets >= std::numeric_limits<int32_t>::max() / 4)
  {
    return fail("the mesh is too large for 32-bit cell ids");
  }
  this->NumPoints = numPoints;
  this->NumTets = numTets;
  MeshBuilder b(*this, worldPoints, numPoints, numTets);
  if (!b.Recenter())
  {
    return fail("no point has finite coordinates");
  }
  const std::string invalid = b.CopyTets(tets);
  if (!invalid.empty())
  {
    return fail(invalid);
  }
  const OrientationReport orient =
    OrientTetsPositive(this->Points.data(), numPoints, b.TetIds.data(), numTets);
  this->FlippedTets = orient.Flipped;
  this->DegenerateTets = orient.Degenerate;
  this->NonFiniteTets = b.NonFinite;
  b.MergeCoincidentPoints();
  b.KeepTopologicalTets(hiddenTets);
  // The given adjacency links hidden tets to their neighbours: build it anew without them.
  const bool anyHidden = this->HiddenTets > 0;
  b.Connect(anyHidden ? nullptr : neighbors, anyHidden ? nullptr : neighborFaces,
    orient.Flipped != 0, numThreads);
  b.OrientFlatTets();
  if (b.NonFinite)
  {
    b.IsolateNonFiniteTets();
  }
  b.StoreCells();
  return true;
}

void Camera::PixelRay(double px, double py, double origin[3], double direction[3]) const
{
  const double* m = this->EyeFromWorld;
  const double xe = (px - this->Cx) / this->Fx;
  const double ye = (py - this->Cy) / this->Fy;
  double oe[3], de[3];
  if (this->Perspective)
  {
    oe[0] = oe[1] = oe[2] = 0.0;
    const double len = std::sqrt(xe * xe + ye * ye + 1.0);
    de[0] = xe / len;
    de[1] = ye / len;
    de[2] = -1.0 / len;
  }
  else
  {
    oe[0] = xe;
    oe[1] = ye;
    oe[2] = 0.0;
    de[0] = de[1] = 0.0;
    de[2] = -1.0;
  }
  // world = R^T (eye - t), R orthonormal.
  for (int k = 0; k < 3; ++k)
  {
    origin[k] = m[k] * (oe[0] - m[3]) + m[4 + k] * (oe[1] - m[7]) + m[8 + k] * (oe[2] - m[11]);
    direction[k] = m[k] * de[0] + m[4 + k] * de[1] + m[8 + k] * de[2];
  }
}

Camera Camera::Orbit(const double b[6], double theta, double phi, double omega, int width,
  int height, double perspectiveAngle, double margin)
{
  const double deg = 3.14159265358979323846 / 180.0;
  const double cx = std::cos(theta * deg), sx = std::sin(theta * deg);
  const double cy = std::cos(phi * deg), sy = std::sin(phi * deg);
  const double cz = std::cos(omega * deg), sz = std::sin(omega * deg);
  const double rx[9] = { 1, 0, 0, 0, cx, -sx, 0, sx, cx };
  const double ry[9] = { cy, 0, sy, 0, 1, 0, -sy, 0, cy };
  const double rz[9] = { cz, -sz, 0, sz, cz, 0, 0, 0, 1 };
  auto mul = [](const double* a, const double* bm, double* out) {
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        out[3 * r + c] = a[3 * r] * bm[c] + a[3 * r + 1] * bm[3 + c] + a[3 * r + 2] * bm[6 + c];
      }
    }
  };
  double ryx[9], r[9];
  mul(ry, rx, ryx);
  mul(rz, ryx, r); // x first, then y, then z
  for (double& v : r)
  {
    // Axis views (0, 90, 0) are meant exactly: cos(90 deg) is 6e-17 in double.
    v = std::fabs(v) < 1e-15 ? 0.0 : v;
  }
  const double center[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const double ext[3] = { b[1] - b[0], b[3] - b[2], b[5] - b[4] };
  const double radius =
    std::max(1e-300, 0.5 * std::sqrt(ext[0] * ext[0] + ext[1] * ext[1] + ext[2] * ext[2]));
  Camera cam;
  cam.Width = width;
  cam.Height = height;
  cam.Cx = 0.5 * width;
  cam.Cy = 0.5 * height;
  const double half = 0.5 * std::min(width, height) * (1.0 - margin);
  double eyeDistance;
  if (perspectiveAngle > 0.0)
  {
    const double halfAngle = 0.5 * perspectiveAngle * deg;
    cam.Perspective = true;
    eyeDistance = radius / std::sin(halfAngle) / (1.0 - margin);
    cam.Fy = cam.Fx = 0.5 * height / std::tan(halfAngle);
    cam.NearDepth = 1e-6 * eyeDistance;
  }
  else
  {
    eyeDistance = 2.0 * radius;
    cam.Fx = cam.Fy = half / radius;
  }
  // eye = R (p - center) - (0, 0, eyeDistance)
  for (int row = 0; row < 3; ++row)
  {
    cam.EyeFromWorld[4 * row] = r[3 * row];
    cam.EyeFromWorld[4 * row + 1] = r[3 * row + 1];
    cam.EyeFromWorld[4 * row + 2] = r[3 * row + 2];
    cam.EyeFromWorld[4 * row + 3] = -(r[3 * row] * center[0] + r[3 * row + 1] * center[1] +
                                      r[3 * row + 2] * center[2]) -
      (row == 2 ? eyeDistance : 0.0);
  }
  return cam;
}

Camera Camera::TurnedAboutViewUp(const double center[3], double degrees) const
{
  const double a = degrees * (3.14159265358979323846 / 180.0);
  const double c = std::cos(a), s = std::sin(a);
  // eye = R p + t becomes Ry (R p + t - e) + e, e = R center + t the centre in eye space: the
  // rotation Ry R and the translation e - Ry R center.
  const double ry[9] = { c, 0, s, 0, 1, 0, -s, 0, c };
  const double* m = this->EyeFromWorld;
  Camera turned = *this;
  double* out = turned.EyeFromWorld;
  for (int r = 0; r < 3; ++r)
  {
    for (int k = 0; k < 3; ++k)
    {
      out[4 * r + k] = ry[3 * r] * m[k] + ry[3 * r + 1] * m[4 + k] + ry[3 * r + 2] * m[8 + k];
    }
  }
  for (int r = 0; r < 3; ++r)
  {
    const double e = m[4 * r] * center[0] + m[4 * r + 1] * center[1] + m[4 * r + 2] * center[2] +
      m[4 * r + 3];
    out[4 * r + 3] =
      e - (out[4 * r] * center[0] + out[4 * r + 1] * center[1] + out[4 * r + 2] * center[2]);
  }
  return turned;
}

bool SameCamera(const Camera& a, const Camera& b)
{
  return a.Width == b.Width && a.Height == b.Height && a.Perspective == b.Perspective &&
    std::memcmp(a.EyeFromWorld, b.EyeFromWorld, sizeof(a.EyeFromWorld)) == 0 && a.Fx == b.Fx &&
    a.Fy == b.Fy && a.Cx == b.Cx && a.Cy == b.Cy && a.NearDepth == b.NearDepth;
}

namespace
{
/// Eye coordinates of the mesh's points, with the mesh origin folded into the translation:
/// eye = R (p + o) + t = R p + (R o + t).
struct EyeTransform
{
  const double* M;
  double T[3];

  EyeTransform(const Mesh& mesh, const Camera& camera)
    : M(camera.EyeFromWorld)
  {
    const double* m = this->M;
    for (int r = 0; r < 3; ++r)
    {
      this->T[r] = m[4 * r + 3] + m[4 * r] * mesh.Origin[0] + m[4 * r + 1] * mesh.Origin[1] +
        m[4 * r + 2] * mesh.Origin[2];
    }
  }
  void Apply(const double* p, double& xe, double& ye, double& ze) const
  {
    const double* m = this->M;
    xe = m[0] * p[0] + m[1] * p[1] + m[2] * p[2] + this->T[0];
    ye = m[4] * p[0] + m[5] * p[1] + m[6] * p[2] + this->T[1];
    ze = m[8] * p[0] + m[9] * p[1] + m[10] * p[2] + this->T[2];
  }
};
}

void Frame::ProjectEye(const Mesh& mesh, const Camera& camera, ThreadPool& pool)
{
  const int64_t n = mesh.NumPoints;
  this->Eye.resize(3 * n);
  const EyeTransform eye(mesh, camera);
  const int64_t chunk = 65536;
  pool.ParallelFor((n + chunk - 1) / chunk, [&](int64_t c, int) {
    const int64_t end = std::min(n, (c + 1) * chunk);
    for (int64_t i = c * chunk; i < end; ++i)
    {
      eye.Apply(&mesh.Points[3 * i], this->Eye[3 * i], this->Eye[3 * i + 1], this->Eye[3 * i + 2]);
    }
  });
}

bool Frame::Project(
  const Mesh& mesh, const Camera& camera, const double* pointScalars, ThreadPool& pool)
{
  const int64_t n = mesh.NumPoints;
  this->Vertices.resize(n);
  this->Projectable.resize(n);
  std::vector<double>().swap(this->Eye); // another view's, and most frames need none
  this->Perspective = camera.Perspective;
  if (camera.Perspective)
  {
    this->InvDepth.resize(n);
  }
  else
  {
    std::vector<double>().swap(this->InvDepth);
  }
  this->AttachScalars(pointScalars);
  const EyeTransform eye(mesh, camera);
  const int64_t chunk = 8192;
  const int64_t numChunks = (n + chunk - 1) / chunk;
  std::vector<int64_t> outside(numChunks, 0);
  std::vector<double> dmin(numChunks, std::numeric_limits<double>::max());
  std::vector<double> dmax(numChunks, -std::numeric_limits<double>::max());
  std::vector<int64_t> extent(numChunks, 0);
  const double guard = GuardBandPixels;
  pool.ParallelFor(numChunks, [&](int64_t c, int) {
    const int64_t end = std::min(n, (c + 1) * chunk);
    // Per chunk in registers, stored once: neighbouring chunks' entries share cache lines.
    int64_t chunkOutside = 0, chunkExtent = 0;
    double chunkMin = std::numeric_limits<double>::max();
    double chunkMax = -std::numeric_limits<double>::max();
    for (int64_t i = c * chunk; i < end; ++i)
    {
      double xe, ye, ze;
      eye.Apply(&mesh.Points[3 * i], xe, ye, ze);
      const double depth = -ze;
      ProjectedVertex& pv = this->Vertices[i];
      double x, y;
      // Non-finite points only belong to tets the mesh already excluded from rendering.
      const bool finitePoint = std::isfinite(xe) && std::isfinite(ye) && std::isfinite(ze);
      bool ok = finitePoint;
      if (camera.Perspective)
      {
        ok = ok && depth > camera.NearDepth;
        const double inv = ok ? 1.0 / depth : 0.0;
        this->InvDepth[i] = inv;
        x = camera.Cx + camera.Fx * xe * inv;
        y = camera.Cy + camera.Fy * ye * inv;
      }
      else
      {
        x = camera.Cx + camera.Fx * xe;
        y = camera.Cy + camera.Fy * ye;
      }
      ok = ok && std::fabs(x) < guard && std::fabs(y) < guard;
      this->Projectable[i] = ok ? 1 : 0;
      if (!ok)
      {
        // Points no rendered tet uses (or non-finite ones, which only such tets use) do not
        // matter wherever they project.
        chunkOutside += (finitePoint && mesh.PointUsed[i]) ? 1 : 0;
        x = y = 0.0;
      }
      pv.XSub = x * SubPixel;
      pv.YSub = y * SubPixel;
      pv.Depth = depth;
      if (ok)
      {
        chunkMin = std::min(chunkMin, depth);
        chunkMax = std::max(chunkMax, depth);
        chunkExtent = std::max({ chunkExtent, std::abs(pv.FX()), std::abs(pv.FY()) });
      }
    }
    outside[c] = chunkOutside;
    dmin[c] = chunkMin;
    dmax[c] = chunkMax;
    extent[c] = chunkExtent;
  });
  this->VerticesOutsideGuardBand = 0;
  int64_t maxExtent = static_cast<int64_t>(std::max(camera.Width, camera.Height)) * SubPixel;
  this->DepthRange[0] = std::numeric_limits<double>::max();
  this->DepthRange[1] = -std::numeric_limits<double>::max();
  for (int64_t c = 0; c < numChunks; ++c)
  {
    this->VerticesOutsideGuardBand += outside[c];
    this->DepthRange[0] = std::min(this->DepthRange[0], dmin[c]);
    this->DepthRange[1] = std::max(this->DepthRange[1], dmax[c]);
    maxExtent = std::max(maxExtent, extent[c]);
  }
  this->Narrow = maxExtent < NarrowLimit;
  return this->VerticesOutsideGuardBand == 0;
}

void Frame::AttachScalars(const double* pointScalars)
{
  if (pointScalars)
  {
    std::vector<double>().swap(this->Zeros);
    this->Scalars = pointScalars;
    return;
  }
  if (this->Zeros.size() != this->Vertices.size())
  {
    this->Zeros.assign(this->Vertices.size(), 0.0); // once per mesh, not per frame
  }
  this->Scalars = this->Zeros.data();
}

const Frame& ProjectionCache::Update(const Mesh& mesh, const Camera& camera,
  const double* pointScalars, uint64_t meshGeneration, ThreadPool& pool, bool& projected)
{
  const bool sameView =
    this->Valid && this->MeshGeneration == meshGeneration && SameCamera(this->View, camera);
  if (!sameView)
  {
    this->Projected = this->Current.Project(mesh, camera, pointScalars, pool);
    this->Valid = true;
    this->View = camera;
  }
  // The scene's scalars, new ones on the same geometry (a time step) included: only a pointer.
  this->Current.AttachScalars(pointScalars);
  this->MeshGeneration = meshGeneration;
  projected = this->Projected;
  return this->Current;
}

void ProjectionCache::ProjectEye(const Mesh& mesh, ThreadPool& pool)
{
  if (this->Current.Eye.empty())
  {
    this->Current.ProjectEye(mesh, this->View, pool);
  }
}

} // namespace tetspan
