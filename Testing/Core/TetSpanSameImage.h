// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanSameImage.h
 * @brief The one equivalence harness of the C++ tests: every algorithm and memory variant must
 * give Koyamada's image, max |variant - Koyamada| <= 1e-6 per float channel of the premultiplied
 * RGBA. VTK-free and on the core's public API only, so that the core tests, the hard cases, the
 * fuzz harness and the VTK tests all call it.
 *
 * Variants() is the list of what runs: adding an algorithm or a memory variant is one line there.
 * CheckSameImage renders one frame (camera, transfer function, options) with Koyamada and with
 * every variant and checks each against Koyamada; CheckSameImageSweep does that over views,
 * sampling modes and thread counts. The tests loop over their datasets or meshes and check what
 * they uniquely care about on the runs that come back (counters, statistics, oracles).
 *
 * Every run has the crossing cache off: a replayed frame is Koyamada's whatever the algorithm
 * (TetSpanCrossingCache.h), so it would compare Koyamada with itself. Each variant must also
 * have rendered with its own algorithm (RenderStatistics::AlgorithmUsed), Auto with one of the
 * frame algorithms.
 */
#ifndef TetSpanSameImage_h
#define TetSpanSameImage_h

#include "TetSpanRenderer.h"
#include "TetSpanTestChecks.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace tetspan_test
{

/// What "the same image" means: per float channel of the premultiplied RGBA.
constexpr double SameImageTolerance = 1e-6;

/// Largest per-channel difference of two images (infinite for different sizes or a NaN);
/// `differing` counts the values that differ at all.
inline double MaxDiff(
  const tetspan::Image& a, const tetspan::Image& b, int64_t* differing = nullptr)
{
  if (a.RGBA.size() != b.RGBA.size() || a.Width != b.Width || a.Height != b.Height)
  {
    if (differing)
    {
      *differing = static_cast<int64_t>(std::max(a.RGBA.size(), b.RGBA.size()));
    }
    return std::numeric_limits<double>::infinity();
  }
  double m = 0;
  int64_t n = 0;
  for (size_t i = 0; i < a.RGBA.size(); ++i)
  {
    const double d = std::fabs(double(a.RGBA[i]) - double(b.RGBA[i]));
    n += d != 0.0;
    if (!(d <= m))
    {
      m = std::isnan(d) ? std::numeric_limits<double>::infinity() : d;
    }
  }
  if (differing)
  {
    *differing = n;
  }
  return m;
}

/// Checks `image` against Koyamada's `reference` (SameImageTolerance); prints what differs.
/// Returns the largest difference.
inline double CheckAgainstKoyamada(
  const std::string& what, const tetspan::Image& reference, const tetspan::Image& image)
{
  int64_t differing = 0;
  const double d = MaxDiff(reference, image, &differing);
  if (!(d <= SameImageTolerance))
  {
    std::fprintf(stderr, "%s: max |image - Koyamada| = %.3g > %g (%lld values differ)\n",
      what.c_str(), d, SameImageTolerance, static_cast<long long>(differing));
  }
  TETSPAN_CHECK(d <= SameImageTolerance);
  return d;
}

/// One way of rendering that must give Koyamada's image: an algorithm, and the options that
/// select its memory variant (null: the defaults).
struct Variant
{
  const char* Name;
  tetspan::Algorithm Method;
  void (*Configure)(tetspan::RenderOptions&);
  /// Another path through the reference's own walk: its image to the bit and every one of its
  /// counters (FrameCounters), not only its image within SameImageTolerance.
  bool Identical = false;
};

/// The options that select the memory variants.
namespace set
{
inline void ScanlineScreen(tetspan::RenderOptions& o)
{
  o.ScanlineScreen = true;
}
inline void SortedExternalCells(tetspan::RenderOptions& o)
{
  o.MeltingCells.SortedExternalCells = true;
}
inline void Lifo(tetspan::RenderOptions& o)
{
  o.MeltingCells.Lifo = true;
}
inline void NoVectorSteps(tetspan::RenderOptions& o)
{
  o.MeltingCells.Vectorized = false;
}
inline void FourLanes(tetspan::RenderOptions& o)
{
  o.MeltingCells.Avx512 = false;
}
inline void NoPreprocessingCache(tetspan::RenderOptions& o)
{
  o.MeltingCells.CachePreprocessing = false;
}
inline void Dissect(tetspan::RenderOptions& o)
{
  o.Dissect = true;
}
} // namespace set

/// Every variant the harness runs against Koyamada, one line each.
inline const std::vector<Variant>& Variants()
{
  using tetspan::Algorithm;
  static const std::vector<Variant> variants = {
    { "Koyamada/ScanlineScreen", Algorithm::Koyamada, set::ScanlineScreen },
    // With the time dissection's per-step timers Koyamada integrates each segment in its step;
    // the reference's Exact walk defers them to batches (DeferredSegments, TetSpanWalk.h).
    { "Koyamada/Dissect", Algorithm::Koyamada, set::Dissect, true },
    { "SBRC", Algorithm::SBRC, nullptr },
    { "SBRC/ScanlineScreen", Algorithm::SBRC, set::ScanlineScreen },
    { "HSBRC_EA", Algorithm::HSBRC_EA, nullptr },
    { "HSBRC_EA/ScanlineScreen", Algorithm::HSBRC_EA, set::ScanlineScreen },
    { "HSBRC_BBA", Algorithm::HSBRC_BBA, nullptr },
    { "HSBRC_BBA/ScanlineScreen", Algorithm::HSBRC_BBA, set::ScanlineScreen },
    { "MeltingCells", Algorithm::MeltingCells, nullptr },
    { "MeltingCells/SortedExternalCells", Algorithm::MeltingCells, set::SortedExternalCells },
    { "MeltingCells/Lifo", Algorithm::MeltingCells, set::Lifo },
    { "MeltingCells/Vectorized off", Algorithm::MeltingCells, set::NoVectorSteps },
    { "MeltingCells/Avx512 off", Algorithm::MeltingCells, set::FourLanes },
    { "MeltingCells/CachePreprocessing off", Algorithm::MeltingCells, set::NoPreprocessingCache },
    { "Auto", Algorithm::Auto, nullptr },
  };
  return variants;
}

/// One render of a comparison.
struct VariantRun
{
  const Variant* Which = nullptr; ///< null for the reference
  std::string Name;               ///< the variant's name, "Koyamada" for the reference
  bool Ok = false;                ///< Render returned true
  std::string Error;
  tetspan::Image Img;
  tetspan::RenderStatistics Stats;
  double Diff = 0;       ///< max |image - Koyamada's|
  int64_t Differing = 0; ///< values that differ at all
};

struct SameImageResult
{
  VariantRun Reference;         ///< Koyamada
  std::vector<VariantRun> Runs; ///< the variants that ran, in Variants() order
  double Worst = 0;             ///< the largest Diff
  bool Pass = true;             ///< no check failed in this comparison

  /// The run of the named variant ("Koyamada": the reference), or null when it did not run.
  const VariantRun* Find(const std::string& name) const
  {
    if (name == this->Reference.Name)
    {
      return &this->Reference;
    }
    for (const VariantRun& run : this->Runs)
    {
      if (run.Name == name)
      {
        return &run;
      }
    }
    return nullptr;
  }
  /// The run of the named variant; a missing one is a failed check (and an empty run).
  const VariantRun& Get(const std::string& name) const
  {
    static const VariantRun none;
    const VariantRun* run = this->Find(name);
    if (!run)
    {
      std::fprintf(stderr, "no run of the variant '%s'\n", name.c_str());
    }
    TETSPAN_CHECK(run != nullptr);
    return run ? *run : none;
  }
};

/// What Render must return in a comparison.
enum class Outcome
{
  Success,
  Failure, ///< every variant fails (with a message) and clears the image
  Either   ///< whatever Koyamada returns, every variant returns too
};

struct SameImageSpec
{
  Outcome Expect = Outcome::Success;
  /// The variants that run (all when unset).
  std::function<bool(const Variant&)> Select;
  /// Every variant may render with Koyamada's walk instead of its own algorithm (a perspective
  /// eye inside the mesh, where only that walk can start the rays).
  bool AllowKoyamadaFallback = false;
  /// Called after each run, the reference's included, with its image (for the caller's own
  /// checks: oracles, invariants).
  std::function<void(const VariantRun&)> OnRun;
  /// Keep every variant's image in the result (false: only the reference's, for big images).
  bool KeepImages = true;
};

/// The mesh and scalars of a comparison on fresh renderers (CheckSameImageFresh).
struct SameImageScene
{
  std::shared_ptr<const tetspan::Mesh> Mesh;
  std::vector<double> Scalars;
  bool CellScalars = false;
};

namespace detail
{
inline bool IsFrameAlgorithm(const std::string& name)
{
  tetspan::Algorithm a;
  return tetspan::ParseAlgorithm(name, a) && a != tetspan::Algorithm::Auto &&
    name == tetspan::AlgorithmName(a);
}

/// Every algorithm of the vocabulary but the reference has a variant (checked once a process).
inline void CheckVariantsCoverVocabulary()
{
  static bool checked = false;
  if (checked)
  {
    return;
  }
  checked = true;
  const tetspan::Vocabulary& vocabulary = tetspan::AlgorithmVocabulary();
  for (int i = 0; i < vocabulary.Size; ++i)
  {
    const auto a = static_cast<tetspan::Algorithm>(vocabulary.Entries[i].Value);
    bool covered = a == tetspan::Algorithm::Koyamada;
    for (const Variant& v : Variants())
    {
      covered = covered || v.Method == a;
    }
    if (!covered)
    {
      std::fprintf(stderr, "the algorithm %s has no line in Variants() (TetSpanSameImage.h)\n",
        vocabulary.Entries[i].Name);
    }
    TETSPAN_CHECK(covered);
  }
}

/// Renders the reference and every selected variant, each on rendererFor(k) (k = -1 for the
/// reference), and checks them.
inline SameImageResult Compare(const std::string& what,
  const std::function<tetspan::Renderer&(int)>& rendererFor, const tetspan::Camera& cam,
  const tetspan::TransferFunction& tf, const tetspan::RenderOptions& base,
  const SameImageSpec& spec)
{
  CheckVariantsCoverVocabulary();
  const int before = Failures();
  auto render = [&](int k, VariantRun& run, tetspan::RenderOptions opt) {
    opt.CrossingCacheBytes = 0;
    run.Ok = rendererFor(k).Render(cam, tf, opt, run.Img, run.Stats, &run.Error);
    if (!run.Ok && run.Error.empty())
    {
      std::fprintf(stderr, "%s: %s failed without a message\n", what.c_str(), run.Name.c_str());
      TETSPAN_CHECK(!run.Error.empty());
    }
  };
  SameImageResult result;
  VariantRun& ref = result.Reference;
  ref.Name = "Koyamada";
  tetspan::RenderOptions refOptions = base;
  refOptions.Method = tetspan::Algorithm::Koyamada;
  render(-1, ref, refOptions);
  if (spec.OnRun)
  {
    spec.OnRun(ref);
  }
  const bool expected = spec.Expect == Outcome::Either ||
    ref.Ok == (spec.Expect == Outcome::Success);
  if (!expected)
  {
    std::fprintf(stderr, "%s: Koyamada's Render returned %s (%s)\n", what.c_str(),
      ref.Ok ? "true" : "false", ref.Error.c_str());
  }
  TETSPAN_CHECK(expected);
  const std::vector<Variant>& variants = Variants();
  for (int k = 0; k < static_cast<int>(variants.size()); ++k)
  {
    const Variant& v = variants[k];
    if (spec.Select && !spec.Select(v))
    {
      continue;
    }
    VariantRun run;
    run.Which = &v;
    run.Name = v.Name;
    tetspan::RenderOptions opt = base;
    opt.Method = v.Method;
    if (v.Configure)
    {
      v.Configure(opt);
    }
    render(k, run, opt);
    const std::string label = what + ": " + v.Name;
    if (run.Ok != ref.Ok)
    {
      std::fprintf(stderr, "%s: Render returned %s, Koyamada's %s (%s)\n", label.c_str(),
        run.Ok ? "true" : "false", ref.Ok ? "true" : "false", run.Error.c_str());
      TETSPAN_CHECK(run.Ok == ref.Ok);
    }
    if (run.Ok)
    {
      const std::string& used = run.Stats.AlgorithmUsed;
      const bool own = v.Method == tetspan::Algorithm::Auto
        ? IsFrameAlgorithm(used)
        : used == tetspan::AlgorithmName(v.Method);
      const bool fallback = spec.AllowKoyamadaFallback && used == "Koyamada";
      if (!own && !fallback)
      {
        std::fprintf(stderr, "%s: rendered by '%s'\n", label.c_str(), used.c_str());
        TETSPAN_CHECK(own || fallback);
      }
      TETSPAN_CHECK(run.Stats.CrossingCache.empty());
    }
    run.Diff = MaxDiff(ref.Img, run.Img, &run.Differing);
    if (!(run.Diff <= SameImageTolerance))
    {
      std::fprintf(stderr, "%s: max |image - Koyamada| = %.3g > %g (%lld values differ)\n",
        label.c_str(), run.Diff, SameImageTolerance, static_cast<long long>(run.Differing));
    }
    TETSPAN_CHECK(run.Diff <= SameImageTolerance);
    if (v.Identical && run.Ok && ref.Ok)
    {
      std::string differ;
#define TETSPAN_SAME_COUNTER(name, merge, help)                                                   \
  if (run.Stats.name != ref.Stats.name)                                                            \
  {                                                                                                \
    differ += std::string(" ") + #name;                                                            \
  }
      TETSPAN_FRAME_COUNTERS(TETSPAN_SAME_COUNTER)
#undef TETSPAN_SAME_COUNTER
      if (run.Diff != 0.0 || !differ.empty())
      {
        std::fprintf(stderr, "%s: not Koyamada's image to the bit (max diff %.3g) or counters "
                             "(%s)\n",
          label.c_str(), run.Diff, differ.empty() ? "the same" : differ.c_str() + 1);
      }
      TETSPAN_CHECK(run.Diff == 0.0 && differ.empty());
    }
    result.Worst = std::max(result.Worst, run.Diff);
    if (spec.OnRun)
    {
      spec.OnRun(run);
    }
    if (!spec.KeepImages)
    {
      run.Img = tetspan::Image();
    }
    result.Runs.push_back(std::move(run));
  }
  // After every variant, Koyamada on the same renderer again: the very same image (nothing a
  // variant leaves in the renderer's caches may change a later frame).
  {
    VariantRun again;
    again.Name = "Koyamada again";
    render(-1, again, refOptions);
    const double d = MaxDiff(ref.Img, again.Img);
    if (again.Ok != ref.Ok || d != 0.0)
    {
      std::fprintf(stderr, "%s: Koyamada after the variants returned %s, differs by %.3g\n",
        what.c_str(), again.Ok ? "true" : "false", d);
    }
    TETSPAN_CHECK(again.Ok == ref.Ok && d == 0.0);
  }
  result.Pass = Failures() == before;
  return result;
}
} // namespace detail

/// Koyamada and every variant on the same renderer (which already holds the mesh and scalars);
/// then Koyamada again, which must be bit-identical to the first.
inline SameImageResult CheckSameImage(const std::string& what, tetspan::Renderer& renderer,
  const tetspan::Camera& cam, const tetspan::TransferFunction& tf,
  const tetspan::RenderOptions& base, const SameImageSpec& spec = SameImageSpec())
{
  return detail::Compare(
    what, [&](int) -> tetspan::Renderer& { return renderer; }, cam, tf, base, spec);
}

/// The same comparison with a fresh renderer per variant, so that each run's statistics are
/// its own (peak buffers, cache rebuilds); the final Koyamada frame shares the reference's.
inline SameImageResult CheckSameImageFresh(const std::string& what, const SameImageScene& scene,
  const tetspan::Camera& cam, const tetspan::TransferFunction& tf,
  const tetspan::RenderOptions& base, const SameImageSpec& spec = SameImageSpec())
{
  std::vector<std::unique_ptr<tetspan::Renderer>> renderers(Variants().size() + 1);
  auto rendererFor = [&](int k) -> tetspan::Renderer& {
    std::unique_ptr<tetspan::Renderer>& r = renderers[k + 1];
    if (!r)
    {
      r.reset(new tetspan::Renderer);
      r->SetMesh(scene.Mesh);
      std::string error;
      const bool ok = r->SetScalars(scene.Scalars.data(),
        static_cast<int64_t>(scene.Scalars.size()), scene.CellScalars, &error);
      if (!ok)
      {
        std::fprintf(stderr, "%s: SetScalars failed: %s\n", what.c_str(), error.c_str());
      }
      TETSPAN_CHECK(ok);
    }
    return *r;
  };
  return detail::Compare(what, rendererFor, cam, tf, base, spec);
}

/// The sampling modes, in value order.
inline std::vector<tetspan::SamplingMode> AllSamplingModes()
{
  return { tetspan::SamplingMode::MidPoint, tetspan::SamplingMode::Equidistant,
    tetspan::SamplingMode::Exact };
}

/// The frames of a sweep: every view with every sampling mode and thread count.
struct SameImageSweep
{
  std::vector<tetspan::Camera> Views;
  std::vector<tetspan::SamplingMode> Modes = AllSamplingModes();
  std::vector<int> Threads = { 1 };
};

/// CheckSameImage (or, with a scene, CheckSameImageFresh) for every frame of the sweep, base's
/// other options kept; onFrame(result, view index, mode, threads) after each frame. Returns the
/// largest difference to Koyamada.
template <class OnFrame>
double CheckSameImageSweep(const std::string& what, tetspan::Renderer* renderer,
  const SameImageScene* scene, const SameImageSweep& sweep, const tetspan::TransferFunction& tf,
  tetspan::RenderOptions base, OnFrame&& onFrame, const SameImageSpec& spec = SameImageSpec())
{
  double worst = 0.0;
  for (size_t v = 0; v < sweep.Views.size(); ++v)
  {
    for (tetspan::SamplingMode mode : sweep.Modes)
    {
      for (int threads : sweep.Threads)
      {
        base.Sampling = mode;
        base.NumberOfThreads = threads;
        const std::string frame = what + " [view " + std::to_string(v) + ", " +
          tetspan::SamplingModeName(mode) + ", " + std::to_string(threads) + " threads]";
        const SameImageResult r = renderer
          ? CheckSameImage(frame, *renderer, sweep.Views[v], tf, base, spec)
          : CheckSameImageFresh(frame, *scene, sweep.Views[v], tf, base, spec);
        worst = std::max(worst, r.Worst);
        onFrame(r, static_cast<int>(v), mode, threads);
      }
    }
  }
  return worst;
}

/// The sweep on one renderer.
template <class OnFrame>
double CheckSameImageSweep(const std::string& what, tetspan::Renderer& renderer,
  const SameImageSweep& sweep, const tetspan::TransferFunction& tf,
  const tetspan::RenderOptions& base, OnFrame&& onFrame)
{
  return CheckSameImageSweep(what, &renderer, nullptr, sweep, tf, base, onFrame);
}
inline double CheckSameImageSweep(const std::string& what, tetspan::Renderer& renderer,
  const SameImageSweep& sweep, const tetspan::TransferFunction& tf,
  const tetspan::RenderOptions& base)
{
  return CheckSameImageSweep(what, &renderer, nullptr, sweep, tf, base,
    [](const SameImageResult&, int, tetspan::SamplingMode, int) {});
}

/// The sweep on fresh renderers per variant.
template <class OnFrame>
double CheckSameImageSweep(const std::string& what, const SameImageScene& scene,
  const SameImageSweep& sweep, const tetspan::TransferFunction& tf,
  const tetspan::RenderOptions& base, OnFrame&& onFrame)
{
  return CheckSameImageSweep(what, nullptr, &scene, sweep, tf, base, onFrame);
}

} // namespace tetspan_test

#endif
