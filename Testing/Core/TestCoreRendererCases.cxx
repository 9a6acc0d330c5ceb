// SPDX-License-Identifier: BSD-3-Clause
// Core renderer cases with oracles:
// - linear field: s = x in a box, linear transfer functions; Exact mode against a fine numerical
//   quadrature of the emission-absorption integral along each ray;
// - convergence: MidPoint error falls as cells shrink, Equidistant error falls as the step does;
// - non-convex union of cells (a U and a ring with a hole): every re-entry is followed, the chord
//   is the sum of the chords through the kept cells;
// - 1, 2 and 3 threads give bit-identical images;
// - a mesh translated by 1e7 gives the image of the untranslated one;
// - fully transparent transfer function: no work at all;
// - Auto tries Koyamada, H-SBRC BBA and Melting Cells twice each, in turn, on a scene's first
//   frames, then renders with the fastest of them, and starts again for a new image size; a
//   scene it comes back to keeps its choice, until four others came after it; same image every
//   frame;
// - one renderer over a sequence of views, image sizes and scalar fields (its projection reused
//   only for the same scene and camera) renders each frame as a fresh renderer does, for
//   Koyamada and every variant of the equivalence harness (TetSpanSameImage.h).
#include "TetSpanCoreMeshes.h"
#include "TetSpanRenderer.h"
#include "TetSpanSameImage.h"
#include "TetSpanTestChecks.h"

#include <algorithm>
#include <array>
#include <cstdio>

using namespace tetspan;
using namespace tetspan_test;

namespace
{
Image RenderWith(const RawMesh& raw, const std::vector<double>& scalars, const Camera& cam,
  const TransferFunction& tf, RenderOptions opt, RenderStatistics* statsOut = nullptr)
{
  auto mesh = BuildMesh(raw);
  Renderer r;
  r.SetMesh(mesh);
  std::string error;
  r.SetScalars(scalars.data(), static_cast<int64_t>(scalars.size()), false, &error);
  Image img;
  RenderStatistics stats;
  if (!r.Render(cam, tf, opt, img, stats, &error))
  {
    std::fprintf(stderr, "render failed: %s\n", error.c_str());
  }
  if (statsOut)
  {
    *statsOut = stats;
  }
  return img;
}

/// Emission-absorption integral along t in [t0, t1] with s(t) linear, by composite Simpson.
void Quadrature(const TransferFunction& tf, double s0, double s1, double t0, double t1,
  double rgba[4])
{
  const int n = 20000;
  const double h = (t1 - t0) / n;
  double depth = 0.0, c[3] = { 0, 0, 0 };
  double prevTau = 0.0;
  for (int k = 0; k <= n; ++k)
  {
    const double u = double(k) / n;
    double v[4];
    tf.Evaluate(s0 + (s1 - s0) * u, v);
    if (k > 0)
    {
      depth += 0.5 * h * (prevTau + v[3]); // trapezoid on tau is exact for linear tau
    }
    prevTau = v[3];
    const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    const double f = v[3] * std::exp(-depth) * w * h / 3.0;
    for (int i = 0; i < 3; ++i)
    {
      c[i] += v[i] * f;
    }
  }
  rgba[0] = c[0];
  rgba[1] = c[1];
  rgba[2] = c[2];
  rgba[3] = 1.0 - std::exp(-depth);
}
}

int main()
{
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  const double bounds[6] = { -1, 1, -1, 1, -1, 1 };

  // Linear field s = x with linear transfer functions (two nodes over the range).
  {
    RawMesh raw = MakeBox(lo, hi, 3, 3, 3);
    std::vector<double> s(raw.Points.size() / 3);
    for (size_t i = 0; i < s.size(); ++i)
    {
      s[i] = raw.Points[3 * i];
    }
    TransferFunction tf;
    tf.AddNode(-1.0, 0.1, 0.9, 0.2, 0.2);
    tf.AddNode(1.0, 0.9, 0.2, 0.7, 2.5);
    tf.Finalize();
    RenderOptions opt;
    opt.Sampling = SamplingMode::Exact;
    opt.EarlyRayTermination = 1.0;
    const std::array<std::array<double, 3>, 2> views = { { { 0, 90, 0 }, { 30, 50, 10 } } };
    for (const auto& view : views)
    {
      const Camera cam = Camera::Orbit(bounds, view[0], view[1], view[2], 21, 21);
      const Image img = RenderWith(raw, s, cam, tf, opt);
      double worst = 0;
      for (int j = 0; j < cam.Height; ++j)
      {
        for (int i = 0; i < cam.Width; ++i)
        {
          double o[3], d[3];
          cam.PixelRay(i + 0.5, j + 0.5, o, d);
          // Entry/exit along the ray through the box.
          double t0, t1;
          double ref[4] = { 0, 0, 0, 0 };
          if (BoxInterval(lo, hi, o, d, t0, t1))
          {
            Quadrature(tf, o[0] + t0 * d[0], o[0] + t1 * d[0], t0, t1, ref);
          }
          const float* p = &img.RGBA[4 * (j * cam.Width + i)];
          for (int c = 0; c < 4; ++c)
          {
            worst = std::max(worst, std::fabs(p[c] - ref[c]));
          }
        }
      }
      std::printf("linear field, view (%g,%g,%g): max |Exact - quadrature| = %.3g\n", view[0],
        view[1], view[2], worst);
      TETSPAN_CHECK(worst < 2e-6);
    }
  }

  // Convergence: a non-linear field s = sin(2x) y through a three-node transfer function.
  {
    TransferFunction tf;
    tf.AddNode(-1.0, 0.0, 0.0, 1.0, 0.1);
    tf.AddNode(0.2, 1.0, 1.0, 0.0, 3.0);
    tf.AddNode(1.0, 1.0, 0.0, 0.0, 0.5);
    tf.Finalize();
    const Camera cam = Camera::Orbit(bounds, 20, 35, 0, 31, 31);
    auto field = [](const RawMesh& raw) {
      std::vector<double> s(raw.Points.size() / 3);
      for (size_t i = 0; i < s.size(); ++i)
      {
        s[i] = std::sin(2.0 * raw.Points[3 * i]) * raw.Points[3 * i + 1];
      }
      return s;
    };
    RenderOptions exact;
    exact.Sampling = SamplingMode::Exact;
    exact.EarlyRayTermination = 1.0;
    RenderOptions mid = exact;
    mid.Sampling = SamplingMode::MidPoint;
    double prevMid = 1e9;
    for (int n : { 2, 4, 8 })
    {
      RawMesh raw = MakeBox(lo, hi, n, n, n);
      const std::vector<double> s = field(raw);
      const double e =
        MaxDiff(RenderWith(raw, s, cam, tf, mid), RenderWith(raw, s, cam, tf, exact));
      std::printf("MidPoint vs Exact, %d^3 cells: %.4g\n", n, e);
      TETSPAN_CHECK(e < prevMid);
      prevMid = e;
    }
    RawMesh raw = MakeBox(lo, hi, 4, 4, 4);
    const std::vector<double> s = field(raw);
    const Image ref = RenderWith(raw, s, cam, tf, exact);
    double prevEq = 1e9;
    for (double dt : { 0.2, 0.05, 0.0125 })
    {
      RenderOptions eq = exact;
      eq.Sampling = SamplingMode::Equidistant;
      eq.SampleDistance = dt;
      const double e = MaxDiff(RenderWith(raw, s, cam, tf, eq), ref);
      std::printf("Equidistant dt=%g vs Exact: %.4g\n", dt, e);
      TETSPAN_CHECK(e < prevEq);
      prevEq = e;
    }
    TETSPAN_CHECK(prevEq < 0.02); // first order: partial slabs at the mesh boundary

    // Threads: identical images.
    RenderOptions t1 = mid, t2 = mid, t3 = mid;
    t1.NumberOfThreads = 1;
    t2.NumberOfThreads = 2;
    t3.NumberOfThreads = 3;
    const Image a = RenderWith(raw, s, cam, tf, t1);
    TETSPAN_CHECK(MaxDiff(a, RenderWith(raw, s, cam, tf, t2)) == 0.0);
    TETSPAN_CHECK(MaxDiff(a, RenderWith(raw, s, cam, tf, t3)) == 0.0);

    // Far from the origin: the same image after translating by 1e7.
    RawMesh far = raw;
    for (size_t i = 0; i < far.Points.size(); ++i)
    {
      far.Points[i] += 1e7;
    }
    const double fb[6] = { 1e7 - 1, 1e7 + 1, 1e7 - 1, 1e7 + 1, 1e7 - 1, 1e7 + 1 };
    const Camera farCam = Camera::Orbit(fb, 20, 35, 0, 31, 31);
    const double dFar = MaxDiff(a, RenderWith(far, s, farCam, tf, mid));
    std::printf("translated by 1e7: max difference %.3g\n", dFar);
    TETSPAN_CHECK(dFar < 1e-6);

    // Fully transparent: nothing done, nothing drawn.
    TransferFunction none;
    none.AddNode(-1, 1, 1, 1, 0);
    none.AddNode(1, 1, 1, 1, 0);
    none.Finalize();
    RenderStatistics st;
    const Image empty = RenderWith(raw, s, cam, none, mid, &st);
    TETSPAN_CHECK(st.Intersections == 0 && st.Samples == 0 && st.RaySegments == 0);
    TETSPAN_CHECK(*std::max_element(empty.RGBA.begin(), empty.RGBA.end()) == 0.0f);
  }

  // Non-convex: a U (hole through the middle column) and a ring; chord = sum over kept cells.
  {
    const int n = 5;
    const double glo[3] = { 0, 0, 0 }, ghi[3] = { 5, 5, 5 };
    auto keepU = [](int i, int j, int) { return !(i == 2 && j >= 1); };
    auto keepRing = [](int i, int, int k) { return !(i >= 1 && i <= 3 && k >= 1 && k <= 3); };
    for (int shape = 0; shape < 2; ++shape)
    {
      RawMesh raw = shape == 0 ? MakeBoxGrid(glo, ghi, n, n, n, keepU)
                               : MakeBoxGrid(glo, ghi, n, n, n, keepRing);
      std::vector<double> s(raw.Points.size() / 3, 0.0);
      const double tau = 0.6;
      TransferFunction tf = ConstantTF(tau);
      RenderOptions opt;
      opt.Sampling = SamplingMode::Exact;
      opt.EarlyRayTermination = 1.0;
      const double gb[6] = { 0, 5, 0, 5, 0, 5 };
      double worst = 0;
      int64_t multiSegment = 0;
      for (const auto& v : { std::array<double, 3>{ 0, 0, 0 }, std::array<double, 3>{ 0, 90, 0 },
             std::array<double, 3>{ 25, 70, 5 }, std::array<double, 3>{ 80, 10, 40 } })
      {
        const Camera cam = Camera::Orbit(gb, v[0], v[1], v[2], 40, 40, 0.0, 0.03);
        RenderStatistics st;
        const Image img = RenderWith(raw, s, cam, tf, opt, &st);
        multiSegment += st.RaySegments - st.Pixels;
        for (int j = 0; j < cam.Height; ++j)
        {
          for (int i = 0; i < cam.Width; ++i)
          {
            double o[3], d[3];
            cam.PixelRay(i + 0.5, j + 0.5, o, d);
            double chord = 0;
            for (int ck = 0; ck < n; ++ck)
              for (int cj = 0; cj < n; ++cj)
                for (int ci = 0; ci < n; ++ci)
                {
                  const bool keep = shape == 0 ? keepU(ci, cj, ck) : keepRing(ci, cj, ck);
                  if (keep)
                  {
                    const double clo[3] = { double(ci), double(cj), double(ck) };
                    const double chi[3] = { ci + 1.0, cj + 1.0, ck + 1.0 };
                    chord += BoxChord(clo, chi, o, d);
                  }
                }
            const double expected = 1.0 - std::exp(-tau * chord);
            const float alpha = img.RGBA[4 * (j * cam.Width + i) + 3];
            // Rays grazing a face exactly (axis views) may count it or not.
            bool grazing = false;
            for (int k = 0; k < 3; ++k)
            {
              grazing = grazing || (d[k] == 0.0 && std::fabs(o[k] - std::round(o[k])) < 1e-12);
            }
            if (!grazing)
            {
              worst = std::max(worst, std::fabs(alpha - expected));
            }
          }
        }
      }
      std::printf("%s: worst alpha error %.3g, %lld extra ray segments (re-entries)\n",
        shape == 0 ? "U shape" : "ring", worst, static_cast<long long>(multiSegment));
      TETSPAN_CHECK(worst < 1e-5);
      TETSPAN_CHECK(multiSegment > 0);
    }
  }
  // Auto: exploration, then the measured fastest; a new image size is a new scene.
  {
    RawMesh raw = MakeBox(lo, hi, 6, 6, 6);
    std::vector<double> s(raw.Points.size() / 3);
    for (size_t i = 0; i < s.size(); ++i)
    {
      s[i] = raw.Points[3 * i + 1];
    }
    TransferFunction tf;
    tf.AddNode(-1.0, 0.2, 0.4, 0.9, 0.5);
    tf.AddNode(1.0, 0.9, 0.3, 0.1, 2.0);
    tf.Finalize();
    Renderer renderer;
    renderer.SetMesh(BuildMesh(raw));
    std::string error;
    TETSPAN_CHECK(renderer.SetScalars(s.data(), static_cast<int64_t>(s.size()), false, &error));
    RenderOptions opt;
    opt.Method = Algorithm::Auto;
    const char* expected[3] = { "Koyamada", "HSBRC_BBA", "MeltingCells" };
    auto renderAt = [&](int size) {
      Image img;
      RenderStatistics st;
      TETSPAN_CHECK(
        renderer.Render(Camera::Orbit(bounds, 20, 30, 0, size, size), tf, opt, img, st, &error));
      return st.AlgorithmUsed;
    };
    int fastestAt40 = -1;
    for (int size : { 40, 50 })
    {
      const Camera cam = Camera::Orbit(bounds, 20, 30, 0, size, size);
      double times[3];
      Image first;
      for (int frame = 0; frame < 8; ++frame)
      {
        Image img;
        RenderStatistics st;
        TETSPAN_CHECK(renderer.Render(cam, tf, opt, img, st, &error));
        if (frame < 6)
        {
          TETSPAN_CHECK(st.AlgorithmUsed == expected[frame % 3]);
          times[frame % 3] = frame >= 3 ? std::min(times[frame % 3], st.TimeTotal) : st.TimeTotal;
        }
        else
        {
          const int fastest = static_cast<int>(std::min_element(times, times + 3) - times);
          TETSPAN_CHECK(st.AlgorithmUsed == expected[fastest]);
          fastestAt40 = size == 40 ? fastest : fastestAt40;
        }
        if (frame == 0)
        {
          first = img; // Koyamada's
        }
        CheckAgainstKoyamada("Auto, frame " + std::to_string(frame), first, img);
      }
    }
    // Back to a remembered scene (as still frames after interactive ones): its choice, no
    // trials. Its later frames only lowered the chosen candidate's time.
    TETSPAN_CHECK(renderAt(40) == expected[fastestAt40]);
    TETSPAN_CHECK(renderAt(40) == expected[fastestAt40]);
    // Three more scenes push out the one used longest ago (50): it tries the candidates again
    // (a remembered scene would render with one candidate twice).
    for (int size : { 60, 70, 80 })
    {
      TETSPAN_CHECK(renderAt(size) == std::string("Koyamada"));
    }
    TETSPAN_CHECK(renderAt(50) == std::string("Koyamada"));
    TETSPAN_CHECK(renderAt(50) == std::string("HSBRC_BBA"));
  }
  // A frame reuses the previous frame's projection only for the same scene and camera: each
  // frame of a sequence equals a fresh renderer's, for every algorithm and variant.
  {
    RawMesh raw = MakeBox(lo, hi, 4, 3, 3);
    std::vector<double> sx(raw.Points.size() / 3), sy(sx.size());
    for (size_t i = 0; i < sx.size(); ++i)
    {
      sx[i] = raw.Points[3 * i];
      sy[i] = raw.Points[3 * i + 1];
    }
    TransferFunction tf;
    tf.AddNode(-1.0, 0.2, 0.4, 0.9, 0.5);
    tf.AddNode(1.0, 0.9, 0.3, 0.1, 2.0);
    tf.Finalize();
    const Camera a = Camera::Orbit(bounds, 20, 30, 0, 32, 32);
    const Camera b = Camera::Orbit(bounds, 70, 10, 5, 32, 32);
    const Camera wide = Camera::Orbit(bounds, 20, 30, 0, 40, 32);
    struct Step
    {
      const Camera* Cam;
      const std::vector<double>* Scalars; // set before the frame when not null
      const std::vector<double>* Field;
    };
    const Step steps[] = { { &a, &sx, &sx }, { &a, nullptr, &sx }, { &b, nullptr, &sx },
      { &a, nullptr, &sx }, { &a, &sy, &sy }, { &wide, nullptr, &sy }, { &a, nullptr, &sy } };
    std::vector<Variant> variants = { { "Koyamada", Algorithm::Koyamada, nullptr } };
    variants.insert(variants.end(), Variants().begin(), Variants().end());
    for (const Variant& variant : variants)
    {
      Renderer renderer;
      renderer.SetMesh(BuildMesh(raw));
      RenderOptions opt;
      opt.Method = variant.Method;
      if (variant.Configure)
      {
        variant.Configure(opt);
      }
      std::string error;
      double worst = 0.0;
      for (const Step& step : steps)
      {
        if (step.Scalars)
        {
          TETSPAN_CHECK(renderer.SetScalars(step.Scalars->data(),
            static_cast<int64_t>(step.Scalars->size()), false, &error));
        }
        Image img;
        RenderStatistics st;
        TETSPAN_CHECK(renderer.Render(*step.Cam, tf, opt, img, st, &error));
        const Image fresh = RenderWith(raw, *step.Field, *step.Cam, tf, opt);
        TETSPAN_CHECK(!img.RGBA.empty());
        worst = std::max(worst, MaxDiff(img, fresh));
      }
      std::printf("frame sequence, %s: max |renderer - fresh renderer| = %.3g\n", variant.Name,
        worst);
      // Auto's fresh renderer starts its exploration with Koyamada while the sequence's has
      // moved on: there the frames are only the same image as Koyamada's.
      TETSPAN_CHECK(variant.Method == Algorithm::Auto ? worst <= SameImageTolerance : worst == 0.0);
    }
  }
  return tetspan_test::TestResult("TestCoreRendererCases");
}
