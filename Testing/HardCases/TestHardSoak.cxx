// SPDX-License-Identifier: BSD-3-Clause
// Soak test: 1000 renders in one process with a changing camera (every frame), transfer function
// (every frame), sampling mode, algorithm and thread count, and a new mesh every 10 frames (small
// jittered box grids). Memory: the heap in use may grow only by what the renderer's scratch
// buffers explain (the allocator model below), so a leak (growth per frame) fails while scratch
// buffers reaching their working size do not. Every 50th frame is compared with a fresh
// Renderer's image: the caches kept between frames must never change a picture.
#include "TetSpanHardCases.h"

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <random>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

using namespace tetspan;
using namespace hardcases;

namespace
{
int64_t ResidentBytes()
{
  std::ifstream statm("/proc/self/statm");
  int64_t size = 0, resident = 0;
  if (!(statm >> size >> resident))
  {
    return -1;
  }
  return resident * static_cast<int64_t>(sysconf(_SC_PAGESIZE));
}

/// Bytes the allocator has handed out and not got back (glibc), or -1.
int64_t HeapInUse()
{
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33)) && \
  !defined(TETSPAN_HARDCASES_SANITIZED)
  const struct mallinfo2 mi = mallinfo2();
  return static_cast<int64_t>(mi.uordblks + mi.hblkhd);
#else
  return -1;
#endif
}

RawMesh JitteredGrid(std::mt19937& rng, int& nx, int& ny, int& nz, bool largest)
{
  std::uniform_int_distribution<int> cells(1, 4);
  nx = largest ? 4 : cells(rng);
  ny = largest ? 4 : cells(rng);
  nz = largest ? 4 : cells(rng);
  std::uniform_real_distribution<double> jitter(-0.25, 0.25);
  std::vector<double> offsets(3 * (nx + 1) * (ny + 1) * (nz + 1));
  for (double& v : offsets)
  {
    v = jitter(rng);
  }
  const int px = nx + 1, py = ny + 1, pz = nz + 1;
  return MakeGrid(nx, ny, nz, [&](int i, int j, int k, double* p) {
    const size_t id = static_cast<size_t>(i + px * (j + py * k));
    // Boundary points stay on the box faces so the grid stays valid; interior points jitter.
    const bool in[3] = { i > 0 && i < nx, j > 0 && j < ny, k > 0 && k < nz };
    p[0] = i + (in[0] ? offsets[3 * id] : 0.0);
    p[1] = j + (in[1] ? offsets[3 * id + 1] : 0.0);
    p[2] = k + (in[2] ? offsets[3 * id + 2] : 0.0);
    (void)pz;
  });
}

/// The renderer's scratch (buffers it keeps between frames, reused and grown, never shrunk while
/// the mesh stays) as RenderStatistics reports their capacities: each figure's high-water mark
/// over the frames so far, the crossing cache's current bytes.
struct Scratch
{
  int64_t Screen = 0, Frame = 0, MeltingCells = 0, CrossingCache = 0;
  void Add(const RenderStatistics& st)
  {
    this->Screen = std::max(this->Screen, st.ScreenBytes);
    this->Frame = std::max(this->Frame, st.FrameBytes);
    this->MeltingCells = std::max(this->MeltingCells, st.MeltingCellsBytes);
    this->CrossingCache = st.CrossingCacheBytes;
  }
  int64_t Total() const
  {
    return this->Screen + this->Frame + this->MeltingCells + this->CrossingCache;
  }
};

/// The heap and the scratch model at one point of the run.
struct Sample
{
  int Frame = -1;
  int64_t Heap = -1, Rss = -1;
  Scratch Model;
};

/// glibc's per-thread caches (tcache) keep up to 7 freed chunks of each small size per thread,
/// which mallinfo2 counts as in use: about 230 KiB a thread at most, varying with the sizes freed
/// last. And a thread that finds the arenas busy creates another, whose header (about 2.2 KiB)
/// mallinfo2 counts as in use too: how many there are depends on the threads' timing (the soak's
/// unexplained growth came in steps of 2256 bytes). The model needs the allocator's real use, so
/// the test runs with one arena and without the caches: it starts itself again with
/// glibc.malloc.tcache_count=0 and glibc.malloc.arena_max=1 added to GLIBC_TUNABLES (read at
/// start-up). Returns only when the tunables are set (or cannot be).
void RunWithoutThreadCaches(char** argv)
{
#if defined(__GLIBC__) && !defined(TETSPAN_HARDCASES_SANITIZED)
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const std::string current = tunables ? tunables : "";
  const std::string wanted = "glibc.malloc.tcache_count=0:glibc.malloc.arena_max=1";
  if (current.find(wanted) != std::string::npos)
  {
    return;
  }
  const std::string value = (current.empty() ? "" : current + ":") + wanted;
  setenv("GLIBC_TUNABLES", value.c_str(), 1);
  execv("/proc/self/exe", argv);
  std::fprintf(stderr, "could not restart with GLIBC_TUNABLES=%s\n", value.c_str());
  TETSPAN_CHECK(false);
#else
  (void)argv;
#endif
}
} // namespace

int main(int, char** argv)
{
  RunWithoutThreadCaches(argv);
  std::mt19937 rng(20240817);
  std::uniform_real_distribution<double> angle(0.0, 360.0), unit(0.0, 1.0);
  Renderer renderer;
  RawMesh raw;
  std::vector<double> scalars;
  int nx = 1, ny = 1, nz = 1;
  const int frames = 1000;
  // The warm-up (frames 0-17) renders every algorithm with 1, 2 and 3 threads on the largest
  // mesh (4^3 cubes) at the largest image size, so that every per-thread state exists and most
  // buffers reach their working size. The points of the memory model come after it, half way
  // and at the end, each at the end of a block of 18 one-thread frames (every algorithm three
  // times, the largest mesh and image): at the three points the input (mesh, scalars, the test's
  // own arrays) has the same size and the renderer the same per-thread states, so that heap
  // differences are scratch growth or leaks. (Which thread renders which band is not
  // deterministic; one-thread blocks make the heap at the points reproducible to a few KiB.)
  const int block = 18;
  const int points[3] = { 2 * block - 1, frames / 2 - 1, frames - 1 };
  Sample samples[3];
  Scratch scratch;
  int64_t mismatches = 0, failures = 0, bad = 0, rssMax = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int frame = 0; frame < frames; ++frame)
  {
    int j = frame < block ? frame : -1; // the frame's place in the warm-up or a block, or -1
    for (int point : points)
    {
      j = frame > point - block && frame <= point ? frame - (point - block + 1) : j;
    }
    const bool largest = frame < 40 || frame % (frames / 2) >= frames / 2 - 20;
    if (frame % 10 == 0)
    {
      raw = JitteredGrid(rng, nx, ny, nz, largest);
      scalars.resize(raw.Points.size() / 3);
      for (double& s : scalars)
      {
        s = unit(rng);
      }
      Setup(renderer, raw, scalars);
    }
    const double b[6] = { 0.0, double(nx), 0.0, double(ny), 0.0, double(nz) };
    const int w = j >= 0 ? 48 : 16 + static_cast<int>(unit(rng) * 32);
    const int h = j >= 0 ? 48 : 16 + static_cast<int>(unit(rng) * 32);
    const Camera cam = Camera::Orbit(b, angle(rng), angle(rng), angle(rng), w, h,
      frame % 3 == 0 ? 20.0 + 40.0 * unit(rng) : 0.0);
    TransferFunction tf;
    const int nodes = 2 + frame % 4;
    for (int k = 0; k < nodes; ++k)
    {
      tf.AddNode(unit(rng), unit(rng), unit(rng), unit(rng), 4.0 * unit(rng));
    }
    tf.Finalize();
    RenderOptions opt;
    const Algorithm algorithms[] = { Algorithm::Koyamada, Algorithm::SBRC, Algorithm::HSBRC_EA,
      Algorithm::HSBRC_BBA, Algorithm::MeltingCells, Algorithm::Auto };
    const int k = j >= 0 ? j : frame;
    opt.Method = algorithms[k % 6];
    opt.NumberOfThreads = j >= 0 && frame >= block ? 1 : 1 + (k / 6) % 3;
    opt.Sampling = static_cast<SamplingMode>((k / 6 + (j >= 0 ? k : frame / 18)) % 3);
    opt.SampleDistance = 0.05;
    opt.EarlyRayTermination = frame % 2 ? 0.99 : 1.0;
    opt.CountTouchedCells = frame % 5 == 0;
    opt.Dissect = frame % 7 == 0;
    {
      Image img;
      RenderStatistics st;
      std::string err;
      if (!renderer.Render(cam, tf, opt, img, st, &err))
      {
        ++failures;
        std::fprintf(stderr, "frame %d: %s\n", frame, err.c_str());
      }
      bad += BadPixels(img);
      scratch.Add(st);
      if (frame % 50 == 49)
      {
        Renderer fresh;
        Setup(fresh, raw, scalars);
        Image ref;
        RenderStatistics st2;
        fresh.Render(cam, tf, opt, ref, st2, &err);
        if (MaxDiff(img, ref) != 0.0)
        {
          ++mismatches;
          std::fprintf(stderr, "frame %d: differs from a fresh renderer by %.3g\n", frame,
            MaxDiff(img, ref));
        }
      }
    } // the frame's image (and the fresh renderer) are freed before the heap is measured
    const int64_t rss = ResidentBytes();
    rssMax = frame >= points[0] ? std::max(rssMax, rss) : rssMax;
    for (int k = 0; k < 3; ++k)
    {
      if (frame == points[k])
      {
        samples[k].Frame = frame;
        samples[k].Heap = HeapInUse();
        samples[k].Rss = rss;
        samples[k].Model = scratch;
      }
    }
    if (std::getenv("TETSPAN_SOAK_TRACE") && (frame % 50 == 49 || frame < block))
    {
      std::printf("frame %4d: RSS %lld KiB, heap %lld B, scratch %lld B\n", frame,
        static_cast<long long>(rss / 1024), static_cast<long long>(HeapInUse()),
        static_cast<long long>(scratch.Total()));
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // The allocator model. Every buffer the renderer keeps between frames is input (the mesh and
  // scalars, the same size at the three points) or scratch, which grows to the largest frame it
  // has seen and stays (capacities are kept). So from one point to a later one the heap in use
  // (glibc's mallinfo2, allocated chunks plus mmapped blocks, thread caches off) may grow by what
  // the scratch capacities that RenderStatistics reports grew by (Scratch: the high-water marks
  // of ScreenBytes, FrameBytes and MeltingCellsBytes, and the crossing cache's bytes), plus a
  // slack for what those figures do not count: glibc's chunk headers and 16-byte rounding on the
  // reported buffers, and the scratch no figure reports (SBRC's per-thread edge hash, span buffer,
  // active cells and row buckets; the touched-cell bytes). Measured (Release, GCC 12, glibc 2.36,
  // 2 cores, 12 runs two at a time, one arena): from the warm-up to the end the heap grew by
  // 22.1 KiB less to 12.6 KiB more than the figures explain (the warm-up's heap varies with the
  // threads' timing), 4.2-6.6 KiB more in the second half (under valgrind's massif, with its own
  // allocator, the requested bytes did not grow: glibc's bookkeeping or unreported high-water
  // growth). With an arena per busy thread, 12 runs reached 18.7 KiB.
  // The slack is 32 KiB: a leak that grows the heap by 68 bytes a frame fails the second half's
  // check (480 frames), one of 34 bytes a frame the whole run's.
  // Under ASan the quarantine holds freed memory by design and mallinfo is not ASan's allocator:
  // LeakSanitizer (at exit) checks there instead.
  const int64_t slack = 32 * 1024;
  bool memoryOk = true;
  for (int k = 1; k < 3; ++k)
  {
    for (int r = 0; r < k; ++r)
    {
      const Sample& a = samples[r];
      const Sample& e = samples[k];
      if (a.Heap < 0 || e.Heap < 0)
      {
        continue; // no mallinfo2 (sanitizer build or another C library)
      }
      const int64_t growth = e.Heap - a.Heap;
      const int64_t explained = e.Model.Total() - a.Model.Total();
      const bool ok = growth <= explained + slack;
      std::printf("soak: heap in use frame %d -> %d: %+lld B; scratch figures %+lld B (Screen "
                  "%+lld, Frame %+lld, MeltingCells %+lld, CrossingCache %+lld); unexplained "
                  "%+lld B of %lld allowed: %s\n",
        a.Frame + 1, e.Frame + 1, static_cast<long long>(growth),
        static_cast<long long>(explained),
        static_cast<long long>(e.Model.Screen - a.Model.Screen),
        static_cast<long long>(e.Model.Frame - a.Model.Frame),
        static_cast<long long>(e.Model.MeltingCells - a.Model.MeltingCells),
        static_cast<long long>(e.Model.CrossingCache - a.Model.CrossingCache),
        static_cast<long long>(growth - explained), static_cast<long long>(slack),
        ok ? "ok" : "FAIL");
      memoryOk = memoryOk && ok;
    }
  }
  std::printf("soak: %d renders in %.2f s; RSS after %d: %lld KiB, after %d: %lld KiB, end %lld "
              "KiB, max %lld KiB (not asserted: the allocator keeps freed pages)%s\n",
    frames, secs, samples[0].Frame + 1, static_cast<long long>(samples[0].Rss / 1024),
    samples[1].Frame + 1, static_cast<long long>(samples[1].Rss / 1024),
    static_cast<long long>(samples[2].Rss / 1024), static_cast<long long>(rssMax / 1024),
#ifdef TETSPAN_HARDCASES_SANITIZED
    " [sanitizer build: the heap model is not checked, LeakSanitizer is]"
#else
    ""
#endif
  );
  std::printf("soak: %lld failed renders, %lld bad pixels, %lld mismatches with a fresh renderer\n",
    static_cast<long long>(failures), static_cast<long long>(bad),
    static_cast<long long>(mismatches));
  TETSPAN_CHECK(failures == 0);
  TETSPAN_CHECK(bad == 0);
  TETSPAN_CHECK(mismatches == 0);
  TETSPAN_CHECK(memoryOk);
#if defined(__GLIBC__) && !defined(TETSPAN_HARDCASES_SANITIZED)
  TETSPAN_CHECK(samples[0].Heap >= 0); // the model must have been checked
#endif
  return tetspan_test::TestResult("TestHardSoak");
}
