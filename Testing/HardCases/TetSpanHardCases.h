// SPDX-License-Identifier: BSD-3-Clause
// Helpers of the hard-case suite: plain C++ on the VTK-free core, so that the suite also builds
// in the sanitizer configuration (TETSPAN_CORE_ONLY + TETSPAN_ENABLE_SANITIZERS).
//
// - Kuhn grids with a point map (curvilinear, twisted, Blunt-Fin-like), per-cube reflection (for
//   honest flat "quad" tets) and cell masks (non-convex shapes);
// - the universal constant-density oracle: the chord of a pixel ray through a tet mesh is the sum
//   of the chords through its (non-overlapping) tets, each computed by clipping the ray against the
//   tet's four planes;
// - the oracle ray is the pixel centre moved by (eps, eps^2) pixel, the symbolic perturbation of
//   the fill rule (TetSpanRaster.h), so a ray through a vertex, along an edge or inside a face
//   plane has exactly one right answer and no pixel may leak or be counted twice;
// - RenderAll: Koyamada and every variant of the equivalence harness (TetSpanSameImage.h) on the
//   same Renderer, each checked against Koyamada's image (1e-6, with a final Koyamada re-render
//   that must be bit-identical to the first), against the oracle (1e-5) and for the invariants
//   (no NaN, alpha in [0, 1], colour >= 0).
#ifndef TetSpanHardCases_h
#define TetSpanHardCases_h

#include "TetSpanCoreMeshes.h"
#include "TetSpanRenderer.h"
#include "TetSpanSameImage.h"
#include "TetSpanTestChecks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <set>
#include <string>
#include <vector>

namespace hardcases
{
using namespace tetspan;
using tetspan_test::RawMesh;
using tetspan_test::MaxDiff;

constexpr double OracleTolerance = 1e-5;
constexpr double KoyamadaTolerance = tetspan_test::SameImageTolerance;

/// The tie-break of the fill rule moves the pixel centre by (eps, eps^2); the oracle does it
/// with eps = 1e-7 pixel (snapped vertices are 2^-18 = 3.8e-6 pixel apart).
constexpr double PerturbX = 1e-7;
constexpr double PerturbY = 1e-14;

/// World ray of pixel (i, j)'s perturbed centre (see Camera::PixelRay), and the distance along
/// it where the renderer starts (the near plane for perspective, nowhere for parallel).
inline void OracleRay(const Camera& cam, int i, int j, double o[3], double d[3], double* tmin)
{
  const double* m = cam.EyeFromWorld;
  const double xe = ((i + 0.5 - cam.Cx) + PerturbX) / cam.Fx;
  const double ye = ((j + 0.5 - cam.Cy) + PerturbY) / cam.Fy;
  double oe[3], de[3];
  if (cam.Perspective)
  {
    oe[0] = oe[1] = oe[2] = 0.0;
    const double len = std::sqrt(xe * xe + ye * ye + 1.0);
    de[0] = xe / len;
    de[1] = ye / len;
    de[2] = -1.0 / len;
    if (tmin)
    {
      *tmin = cam.NearDepth * len;
    }
  }
  else
  {
    oe[0] = xe;
    oe[1] = ye;
    oe[2] = 0.0;
    de[0] = de[1] = 0.0;
    de[2] = -1.0;
    if (tmin)
    {
      *tmin = -std::numeric_limits<double>::infinity();
    }
  }
  for (int k = 0; k < 3; ++k)
  {
    o[k] = m[k] * (oe[0] - m[3]) + m[4 + k] * (oe[1] - m[7]) + m[8 + k] * (oe[2] - m[11]);
    d[k] = m[k] * de[0] + m[4 + k] * de[1] + m[8 + k] * de[2];
  }
}

/// Parameter interval [t0, t1] of the ray (o, d) inside tet (a, b, c, e); false if empty or the
/// tet is flat.
inline bool TetInterval(const double* a, const double* b, const double* c, const double* e,
  const double o[3], const double d[3], double& t0, double& t1)
{
  const double* p[4] = { a, b, c, e };
  t0 = -std::numeric_limits<double>::infinity();
  t1 = std::numeric_limits<double>::infinity();
  for (int f = 0; f < 4; ++f)
  {
    const double* q0 = p[(f + 1) % 4];
    const double* q1 = p[(f + 2) % 4];
    const double* q2 = p[(f + 3) % 4];
    const double* opp = p[f];
    const double u[3] = { q1[0] - q0[0], q1[1] - q0[1], q1[2] - q0[2] };
    const double v[3] = { q2[0] - q0[0], q2[1] - q0[1], q2[2] - q0[2] };
    double n[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
      u[0] * v[1] - u[1] * v[0] };
    const double side =
      n[0] * (opp[0] - q0[0]) + n[1] * (opp[1] - q0[1]) + n[2] * (opp[2] - q0[2]);
    if (side == 0.0)
    {
      return false; // flat tet: no volume, no chord
    }
    if (side > 0.0)
    {
      n[0] = -n[0];
      n[1] = -n[1];
      n[2] = -n[2];
    }
    // Inside: n . (x - q0) <= 0 with x = o + t d.
    const double num = n[0] * (o[0] - q0[0]) + n[1] * (o[1] - q0[1]) + n[2] * (o[2] - q0[2]);
    const double den = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
    if (den == 0.0)
    {
      if (num > 0.0)
      {
        return false;
      }
      continue;
    }
    const double t = -num / den;
    if (den > 0.0)
    {
      t1 = std::min(t1, t);
    }
    else
    {
      t0 = std::max(t0, t);
    }
  }
  return t1 > t0;
}

/// Sum over tets (skipping those with skip[t] != 0) of the chord of the ray for t >= tmin.
inline double MeshChord(const RawMesh& m, const double o[3], const double d[3], double tmin,
  const std::vector<char>* skip = nullptr)
{
  double sum = 0.0;
  const int64_t n = static_cast<int64_t>(m.Tets.size() / 4);
  for (int64_t t = 0; t < n; ++t)
  {
    if (skip && (*skip)[t])
    {
      continue;
    }
    const int64_t* v = &m.Tets[4 * t];
    double t0, t1;
    if (TetInterval(&m.Points[3 * v[0]], &m.Points[3 * v[1]], &m.Points[3 * v[2]],
          &m.Points[3 * v[3]], o, d, t0, t1))
    {
      t0 = std::max(t0, tmin);
      if (t1 > t0)
      {
        sum += t1 - t0;
      }
    }
  }
  return sum;
}

/// Expected premultiplied RGBA of a white constant-density TF (tau): every channel is
/// 1 - exp(-tau L), L the chord through the mesh.
inline std::vector<double> ChordOracle(const RawMesh& m, const Camera& cam, double tau,
  const std::vector<char>* skip = nullptr, std::vector<double>* chords = nullptr)
{
  std::vector<double> rgba(static_cast<size_t>(cam.Width) * cam.Height * 4);
  if (chords)
  {
    chords->assign(static_cast<size_t>(cam.Width) * cam.Height, 0.0);
  }
  for (int j = 0; j < cam.Height; ++j)
  {
    for (int i = 0; i < cam.Width; ++i)
    {
      double o[3], d[3], tmin;
      OracleRay(cam, i, j, o, d, &tmin);
      const double L = MeshChord(m, o, d, tmin, skip);
      const double a = -std::expm1(-tau * L);
      const size_t p = static_cast<size_t>(j) * cam.Width + i;
      for (int c = 0; c < 4; ++c)
      {
        rgba[4 * p + c] = a;
      }
      if (chords)
      {
        (*chords)[p] = L;
      }
    }
  }
  return rgba;
}

/// Kuhn-split grid of nx*ny*nz hexes whose corner (i, j, k) sits at map(i, j, k, xyz). keep
/// selects cells; reflectY(i, j, k) triangulates that cube with the Kuhn split mirrored in y
/// (main diagonal from local (0,1,0) to (1,0,1)), so that its x and z faces get the other diagonal.
inline RawMesh MakeGrid(int nx, int ny, int nz,
  const std::function<void(int, int, int, double*)>& map,
  const std::function<bool(int, int, int)>& keep = nullptr,
  const std::function<bool(int, int, int)>& reflectY = nullptr)
{
  RawMesh m;
  const int px = nx + 1, py = ny + 1, pz = nz + 1;
  for (int k = 0; k < pz; ++k)
    for (int j = 0; j < py; ++j)
      for (int i = 0; i < px; ++i)
      {
        double p[3];
        map(i, j, k, p);
        m.Points.insert(m.Points.end(), p, p + 3);
      }
  auto id = [&](int i, int j, int k) { return int64_t(i) + px * (int64_t(j) + py * int64_t(k)); };
  const int perms[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 },
    { 2, 1, 0 } };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
      {
        if (keep && !keep(i, j, k))
        {
          continue;
        }
        const bool refl = reflectY && reflectY(i, j, k);
        auto corner = [&](const int c[3]) {
          const int cy = refl ? 1 - c[1] : c[1];
          return id(i + c[0], j + cy, k + c[2]);
        };
        for (const auto& p : perms)
        {
          int c[3] = { 0, 0, 0 };
          int64_t v[4];
          v[0] = corner(c);
          c[p[0]] = 1;
          v[1] = corner(c);
          c[p[1]] = 1;
          v[2] = corner(c);
          c[p[2]] = 1;
          v[3] = corner(c);
          m.Tets.insert(m.Tets.end(), v, v + 4);
        }
      }
  return m;
}

/// Integer grid [x0, x0 + nx] x ... with unit cubes.
inline RawMesh MakeIntGrid(int nx, int ny, int nz, double x0, double y0, double z0,
  const std::function<bool(int, int, int)>& keep = nullptr,
  const std::function<bool(int, int, int)>& reflectY = nullptr)
{
  return MakeGrid(
    nx, ny, nz,
    [=](int i, int j, int k, double* p) {
      p[0] = x0 + i;
      p[1] = y0 + j;
      p[2] = z0 + k;
    },
    keep, reflectY);
}

inline double SignedVolume(const RawMesh& m, int64_t t)
{
  const int64_t* v = &m.Tets[4 * t];
  const double* a = &m.Points[3 * v[0]];
  const double* b = &m.Points[3 * v[1]];
  const double* c = &m.Points[3 * v[2]];
  const double* d = &m.Points[3 * v[3]];
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double w[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double z[3] = { d[0] - a[0], d[1] - a[1], d[2] - a[2] };
  return (u[0] * (w[1] * z[2] - w[2] * z[1]) - u[1] * (w[0] * z[2] - w[2] * z[0]) +
           u[2] * (w[0] * z[1] - w[1] * z[0])) /
    6.0;
}

inline double AbsVolume(const RawMesh& m)
{
  double v = 0.0;
  for (int64_t t = 0; t < static_cast<int64_t>(m.Tets.size() / 4); ++t)
  {
    v += std::fabs(SignedVolume(m, t));
  }
  return v;
}

inline void FiniteBounds(const RawMesh& m, double b[6])
{
  b[0] = b[2] = b[4] = std::numeric_limits<double>::max();
  b[1] = b[3] = b[5] = -std::numeric_limits<double>::max();
  for (size_t i = 0; i + 2 < m.Points.size(); i += 3)
  {
    const double* p = &m.Points[i];
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
    {
      continue;
    }
    for (int k = 0; k < 3; ++k)
    {
      b[2 * k] = std::min(b[2 * k], p[k]);
      b[2 * k + 1] = std::max(b[2 * k + 1], p[k]);
    }
  }
}

/// Camera looking from eye at target (eye looks down -z_eye, up projected to +y_eye).
inline Camera LookAt(const double eye[3], const double target[3], const double up[3], int width,
  int height, bool perspective, double fx, double fy, double cx, double cy)
{
  double z[3] = { eye[0] - target[0], eye[1] - target[1], eye[2] - target[2] };
  double zl = std::sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
  for (double& v : z)
  {
    v /= zl;
  }
  double x[3] = { up[1] * z[2] - up[2] * z[1], up[2] * z[0] - up[0] * z[2],
    up[0] * z[1] - up[1] * z[0] };
  const double xl = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  for (double& v : x)
  {
    v /= xl;
  }
  const double y[3] = { z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2],
    z[0] * x[1] - z[1] * x[0] };
  Camera cam;
  cam.Width = width;
  cam.Height = height;
  cam.Perspective = perspective;
  cam.Fx = fx;
  cam.Fy = fy;
  cam.Cx = cx;
  cam.Cy = cy;
  const double* rows[3] = { x, y, z };
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      // Axis-aligned views are meant exactly.
      const double v = std::fabs(rows[r][c]) < 1e-15 ? 0.0 : rows[r][c];
      cam.EyeFromWorld[4 * r + c] = v;
    }
  }
  for (int r = 0; r < 3; ++r)
  {
    cam.EyeFromWorld[4 * r + 3] = -(cam.EyeFromWorld[4 * r] * eye[0] +
      cam.EyeFromWorld[4 * r + 1] * eye[1] + cam.EyeFromWorld[4 * r + 2] * eye[2]);
  }
  cam.NearDepth = perspective ? 1e-6 : 0.0;
  return cam;
}

struct Mesher
{
  std::shared_ptr<Mesh> M;
  std::string Error;
};

inline Mesher Build(const RawMesh& raw)
{
  Mesher r;
  r.M = std::make_shared<Mesh>();
  if (!r.M->Build(raw.Points.data(), static_cast<int64_t>(raw.Points.size() / 3),
        raw.Tets.data(), static_cast<int64_t>(raw.Tets.size() / 4), nullptr, nullptr, 2,
        &r.Error))
  {
    r.M.reset();
  }
  return r;
}

/// A Renderer holding mesh + point scalars (or cell scalars).
inline bool Setup(Renderer& r, const RawMesh& raw, const std::vector<double>& scalars,
  bool cellScalars = false, std::shared_ptr<Mesh>* meshOut = nullptr)
{
  Mesher mb = Build(raw);
  if (!mb.M)
  {
    std::fprintf(stderr, "Mesh::Build failed: %s\n", mb.Error.c_str());
    TETSPAN_CHECK(mb.M != nullptr);
    return false;
  }
  r.SetMesh(mb.M);
  std::string error;
  const bool ok =
    r.SetScalars(scalars.data(), static_cast<int64_t>(scalars.size()), cellScalars, &error);
  if (!ok)
  {
    std::fprintf(stderr, "SetScalars failed: %s\n", error.c_str());
  }
  TETSPAN_CHECK(ok);
  if (meshOut)
  {
    *meshOut = mb.M;
  }
  return ok;
}

inline RenderOptions OracleOptions(SamplingMode mode = SamplingMode::Exact)
{
  RenderOptions opt;
  opt.Sampling = mode;
  opt.SampleDistance = 0.01;
  opt.EarlyRayTermination = 1.0;
  opt.NumberOfThreads = 2;
  return opt;
}

/// One render of RenderAll: the reference (Koyamada) or a variant.
struct Run
{
  std::string Name; ///< "Koyamada" or the variant's name
  Algorithm Method = Algorithm::Koyamada;
  bool Ok = false;
  std::string Error;
  Image Img;
  RenderStatistics Stats;
};

struct Row
{
  std::string Case, Sub, Algorithms;
  double OracleError = -1, KoyamadaDiff = 0;
  bool Pass = true;
  std::string Note;
};

inline std::vector<Row>& Rows()
{
  static std::vector<Row> rows;
  return rows;
}

inline std::string& CurrentCase()
{
  static std::string name;
  return name;
}

/// Invariants of any image: finite, alpha in [0, 1], colour >= 0. Returns the number of bad
/// values.
inline int64_t BadPixels(const Image& img)
{
  int64_t bad = 0;
  for (size_t p = 0; p + 3 < img.RGBA.size(); p += 4)
  {
    const float* v = &img.RGBA[p];
    bool ok = true;
    for (int c = 0; c < 4; ++c)
    {
      ok = ok && std::isfinite(v[c]) && v[c] >= 0.0f;
    }
    ok = ok && v[3] <= 1.0f;
    bad += ok ? 0 : 1;
  }
  return bad;
}

inline double MaxOracleError(const Image& img, const std::vector<double>& expected, int* worst)
{
  double m = 0;
  if (worst)
  {
    *worst = -1;
  }
  if (img.RGBA.size() != expected.size())
  {
    return std::numeric_limits<double>::infinity();
  }
  for (size_t i = 0; i < expected.size(); ++i)
  {
    const double d = std::fabs(double(img.RGBA[i]) - expected[i]);
    if (!(d <= m))
    {
      m = std::isnan(d) ? std::numeric_limits<double>::infinity() : d;
      if (worst)
      {
        *worst = static_cast<int>(i / 4);
      }
    }
  }
  return m;
}

struct CheckSpec
{
  const std::vector<double>* Expected = nullptr; ///< premultiplied RGBA per pixel, or null
  double OracleTol = OracleTolerance;
  bool ExpectSuccess = true;       ///< Render must return true
  bool RequireCleanWalk = false;   ///< WalkFailures == 0 and SkippedOverlaps == 0
  bool AllowKoyamadaFallback = false; ///< an eye inside the mesh: every variant walks Koyamada's
  std::vector<Run>* Keep = nullptr; ///< the runs (Koyamada first), for extra checks by the caller
};

/// TETSPAN_HARDCASES_ALGORITHMS="Koyamada,SBRC" restricts the variants to those of the named
/// algorithms or with the given variant names (for reproductions); Koyamada always runs first as
/// the reference.
inline bool VariantSelected(const tetspan_test::Variant& v)
{
  const char* env = std::getenv("TETSPAN_HARDCASES_ALGORITHMS");
  if (!env || !*env)
  {
    return true;
  }
  const std::string list = std::string(",") + env + ",";
  return list.find(std::string(",") + AlgorithmName(v.Method) + ",") != std::string::npos ||
    list.find(std::string(",") + v.Name + ",") != std::string::npos;
}

/// Renders Koyamada and every variant on r (TetSpanSameImage.h: the same image as Koyamada's),
/// and checks each for the invariants, the oracle and, when asked, a clean walk.
inline Row RenderAll(const std::string& sub, Renderer& r, const Camera& cam,
  const TransferFunction& tf, const RenderOptions& base, const CheckSpec& spec)
{
  Row row;
  row.Case = CurrentCase();
  row.Sub = sub;
  const std::string where = "[" + row.Case + "/" + sub + "]";
  const int before = tetspan_test::Failures();
  std::string fallbacks;
  std::vector<Run> runs;
  tetspan_test::SameImageSpec same;
  same.Expect =
    spec.ExpectSuccess ? tetspan_test::Outcome::Success : tetspan_test::Outcome::Failure;
  same.Select = VariantSelected;
  same.AllowKoyamadaFallback = spec.AllowKoyamadaFallback;
  same.KeepImages = false;
  same.OnRun = [&](const tetspan_test::VariantRun& run) {
    const char* name = run.Name.c_str();
    if (run.Ok && run.Which && run.Stats.AlgorithmUsed != AlgorithmName(run.Which->Method))
    {
      fallbacks += (fallbacks.empty() ? "" : ",") + run.Name + "->" + run.Stats.AlgorithmUsed;
    }
    const int64_t bad = BadPixels(run.Img);
    if (bad)
    {
      std::fprintf(stderr, "%s %s: %lld pixels with NaN/Inf, negative colour or alpha > 1\n",
        where.c_str(), name, static_cast<long long>(bad));
    }
    TETSPAN_CHECK(bad == 0);
    if (run.Ok && spec.RequireCleanWalk &&
      (run.Stats.WalkFailures != 0 || run.Stats.SkippedOverlaps != 0))
    {
      std::fprintf(stderr, "%s %s: %lld walk failures, %lld skipped overlaps\n", where.c_str(),
        name, static_cast<long long>(run.Stats.WalkFailures),
        static_cast<long long>(run.Stats.SkippedOverlaps));
      TETSPAN_CHECK(run.Stats.WalkFailures == 0 && run.Stats.SkippedOverlaps == 0);
    }
    if (spec.Expected)
    {
      int worst = -1;
      const double e = MaxOracleError(run.Img, *spec.Expected, &worst);
      row.OracleError = std::max(row.OracleError, e);
      if (!(e <= spec.OracleTol))
      {
        const int wi = worst >= 0 ? worst % cam.Width : -1;
        const int wj = worst >= 0 ? worst / cam.Width : -1;
        std::fprintf(stderr,
          "%s %s: max error vs oracle %.3g > %.1g (worst pixel (%d,%d): alpha %.9g, "
          "expected %.9g)\n",
          where.c_str(), name, e, spec.OracleTol, wi, wj,
          worst >= 0 ? run.Img.RGBA[4 * worst + 3] : -1.0f,
          worst >= 0 ? (*spec.Expected)[4 * worst + 3] : -1.0);
      }
      TETSPAN_CHECK(e <= spec.OracleTol);
    }
    if (spec.Keep)
    {
      Run kept;
      kept.Name = run.Name;
      kept.Method = run.Which ? run.Which->Method : Algorithm::Koyamada;
      kept.Ok = run.Ok;
      kept.Error = run.Error;
      kept.Img = run.Img;
      kept.Stats = run.Stats;
      runs.push_back(std::move(kept));
    }
  };
  const tetspan_test::SameImageResult result =
    tetspan_test::CheckSameImage(where, r, cam, tf, base, same);
  if (!result.Reference.Ok)
  {
    row.Note = "render failed: " + result.Reference.Error;
  }
  row.KoyamadaDiff = result.Worst;
  row.Algorithms = "Koyamada + " + std::to_string(result.Runs.size()) + " variants" +
    (fallbacks.empty() ? "" : " (" + fallbacks + ")");
  row.Pass = tetspan_test::Failures() == before;
  const RenderStatistics& ks = result.Reference.Stats;
  std::printf("  %-44s oracle %-10.3g vs Koyamada %-10.3g %s  [%s] (P=%lld R=%lld I=%lld "
              "fail=%lld ovl=%lld)\n",
    sub.c_str(), row.OracleError, row.KoyamadaDiff, row.Pass ? "ok" : "FAIL",
    row.Algorithms.c_str(), static_cast<long long>(ks.Pixels),
    static_cast<long long>(ks.RaySegments), static_cast<long long>(ks.Intersections),
    static_cast<long long>(ks.WalkFailures), static_cast<long long>(ks.SkippedOverlaps));
  std::fflush(stdout);
  Rows().push_back(row);
  if (spec.Keep)
  {
    *spec.Keep = std::move(runs);
  }
  return row;
}

/// A row for checks that are not an algorithm loop (error messages, statistics).
inline void Note(const std::string& sub, bool pass, const std::string& note, double err = -1)
{
  Row row;
  row.Case = CurrentCase();
  row.Sub = sub;
  row.Algorithms = "-";
  row.OracleError = err;
  row.Pass = pass;
  row.Note = note;
  std::printf("  %-44s %s  %s\n", sub.c_str(), pass ? "ok" : "FAIL", note.c_str());
  std::fflush(stdout);
  Rows().push_back(row);
}

inline bool Contains(const std::string& s, const std::string& part)
{
  return s.find(part) != std::string::npos;
}

} // namespace hardcases

#endif
