// SPDX-License-Identifier: BSD-3-Clause
// tetspan-bench-integrator [--rounds N] [--instructions] [--results FILE]: the Exact integrator's
// cost per ray segment and per piece, for segments inside one transfer-function interval and for
// segments that cross 1, 3 or 10 nodes (thin, split and thick pieces), on a ParaView-like dense
// transfer function. The current SegmentIntegrator is timed against the previous method (kept
// below for this comparison only), interleaved in one process, the fastest of N rounds (default
// 15). --instructions also counts each method's instructions per segment under valgrind's
// cachegrind (one run and two runs of the case; the difference is one run), which a shared
// machine's load does not move. Writes FILE (default Testing/Benchmarks/RESULTS-integrator.md),
// keeping what follows its KeepMarker line.
//   tetspan-bench-integrator --case K --method previous|current --repeat R
// runs case K R times and nothing else (what --instructions counts).
#include "TetSpanIntegrator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

using namespace tetspan;

#if defined(__GNUC__)
#define TETSPAN_BENCH_NOINLINE __attribute__((noinline))
#else
#define TETSPAN_BENCH_NOINLINE
#endif

namespace
{
/**
 * The previous method, for the comparison only: a segment inside one interval inline as now,
 * one that crosses nodes (or is thick) split at the nodes, each piece located by FindInterval at
 * its midpoint, evaluated at both ends (EvaluateInInterval) and integrated by
 * IntegrateLinearPiece (ExpNeg for the transmittance and GaussianIntegral for J). Its
 * out-of-line parts stay out of line (they were in the library, another translation unit).
 */
namespace previous
{
void Composite(RayAccumulator& acc, const double c[3], double transmittance)
{
  acc.R += acc.T * c[0];
  acc.G += acc.T * c[1];
  acc.B += acc.T * c[2];
  acc.T *= transmittance;
}

TETSPAN_BENCH_NOINLINE void IntegrateThinSplit(const TransferFunction::Node& n,
  const TransferFunction::Slope& d, double ds0, double ds, double tau0, double tau1, double length,
  RayAccumulator& acc)
{
  const double slope = std::max(tau0, tau1) * length;
  const int pieces = std::max(1, static_cast<int>(std::ceil(slope / ThinPieceSlope)));
  const double l = length / pieces;
  double tauA = tau0, dsA = ds0;
  for (int k = 1; k <= pieces; ++k)
  {
    const double u = static_cast<double>(k) / pieces;
    const double tauB = k == pieces ? tau1 : tau0 + (tau1 - tau0) * u;
    const double dsB = k == pieces ? ds0 + ds : ds0 + ds * u;
    CompositeThinPiece(n, d, dsA, dsB - dsA, tauA * l, 0.5 * (tauB - tauA) * l, acc);
    tauA = tauB;
    dsA = dsB;
  }
}

TETSPAN_BENCH_NOINLINE int IntegrateExact(
  const TransferFunction& tf, double s0, double s1, double length, RayAccumulator& acc)
{
  const auto& nodes = tf.GetNodes();
  const double sLo = std::min(s0, s1);
  const double sHi = std::max(s0, s1);
  const int n = static_cast<int>(nodes.size());
  const int below = tf.FindInterval(sLo);
  const int first = below + 1;
  int last = first;
  while (last < n && nodes[last].S < sHi)
  {
    ++last;
  }
  const double ds = s1 - s0;
  int pieces = 0;
  auto integratePiece = [&](int interval, double sa, double sb, double pieceLength) {
    double v0[4], v1[4];
    tf.EvaluateInInterval(interval, sa, v0);
    tf.EvaluateInInterval(interval, sb, v1);
    double c[3], trans;
    SegmentIntegrator::IntegrateLinearPiece(v0, v1, v0[3], v1[3], pieceLength, c, trans);
    Composite(acc, c, trans);
    ++pieces;
  };
  if (ds == 0.0 || last == first)
  {
    integratePiece(below, s0, s1, length);
    return pieces;
  }
  auto piece = [&](double u0, double u1) {
    if (u1 <= u0)
    {
      return;
    }
    const double sa = s0 + ds * u0, sb = s0 + ds * u1;
    integratePiece(tf.FindInterval(0.5 * (sa + sb)), sa, sb, length * (u1 - u0));
  };
  double uPrev = 0.0;
  if (ds > 0.0)
  {
    for (int k = first; k < last; ++k)
    {
      const double u = (nodes[k].S - s0) / ds;
      piece(uPrev, u);
      uPrev = u;
    }
  }
  else
  {
    for (int k = last - 1; k >= first; --k)
    {
      const double u = (nodes[k].S - s0) / ds;
      piece(uPrev, u);
      uPrev = u;
    }
  }
  piece(uPrev, 1.0);
  return pieces;
}

TETSPAN_STEP_INLINE int Integrate(
  const TransferFunction& tf, double s0, double s1, double t0, double t1, RayAccumulator& acc)
{
  const double length = t1 - t0;
  if (!(length > 0.0))
  {
    return 0;
  }
  const int i = tf.FindLowInterval(std::min(s0, s1));
  if (i >= 0 && tf.IsOnePiece(i, std::max(s0, s1)))
  {
    const TransferFunction::Node& n = tf.PieceStart(i);
    const TransferFunction::Slope& d = tf.PieceSlope(i);
    const double ds0 = s0 - n.S, ds = s1 - s0;
    const double tau = n.Tau + ds0 * d.Tau;
    const double tau0 = std::max(tau, 0.0), tau1 = std::max(tau + ds * d.Tau, 0.0);
    const double a = tau0 * length, b = 0.5 * (tau1 - tau0) * length;
    const double slope = std::max(a, a + 2.0 * b);
    if (slope <= ThinPieceSlope)
    {
      CompositeThinPiece(n, d, ds0, ds, a, b, acc);
      return 1;
    }
    if (slope <= ThinPieceSlope * MaxThinSplits)
    {
      IntegrateThinSplit(n, d, ds0, ds, tau0, tau1, length, acc);
      return 1;
    }
  }
  return IntegrateExact(tf, s0, s1, length, acc);
}
} // namespace previous

/// Nodes of the dense function: ParaView's Cool to Warm (a diverging map, not linear in RGB)
/// given at this many points, with a linear opacity ramp.
constexpr int NumNodes = 1024;
/// Attenuation per unit at the top of the ramp (the lengths below are scaled to it).
constexpr double TauMax = 20.0;

/// Cool to Warm's end and middle colours, blended smoothly (the map's shape, not its exact Msh
/// interpolation: only the node count and the opacity matter for the cost).
void CoolToWarm(double x, double rgb[3])
{
  const double cool[3] = { 0.230, 0.299, 0.754 }, mid[3] = { 0.865, 0.865, 0.865 };
  const double warm[3] = { 0.706, 0.016, 0.150 };
  const double* a = x < 0.5 ? cool : mid;
  const double* b = x < 0.5 ? mid : warm;
  const double u = x < 0.5 ? 2.0 * x : 2.0 * x - 1.0;
  const double w = u * u * (3.0 - 2.0 * u);
  for (int c = 0; c < 3; ++c)
  {
    rgb[c] = a[c] + (b[c] - a[c]) * w;
  }
}

/// The dense function; flatOpacity: constant tau (a flat stretch of an opacity map).
TransferFunction DenseFunction(bool flatOpacity)
{
  TransferFunction tf;
  for (int i = 0; i < NumNodes; ++i)
  {
    const double x = static_cast<double>(i) / (NumNodes - 1);
    double rgb[3];
    CoolToWarm(x, rgb);
    tf.AddNode(x, rgb[0], rgb[1], rgb[2], flatOpacity ? 0.5 * TauMax : TauMax * (0.02 + 0.98 * x));
  }
  tf.Finalize();
  return tf;
}

struct Segment
{
  double S0, S1, Length;
};

/// One benchmark case: rays of SegmentsPerRay segments that each cross Crossed nodes, with the
/// optical depth of a piece growing by about MinSlope..MaxSlope.
struct Case
{
  const char* Name;
  int Crossed;
  double MinSlope, MaxSlope;
  bool FlatOpacity;
  int SegmentsPerRay;
};

/// A deterministic stream in [0, 1).
struct Lcg
{
  uint64_t State = 0x2545F4914F6CDD1Dull;
  double Next()
  {
    this->State = this->State * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(this->State >> 11) * (1.0 / 9007199254740992.0);
  }
};

/// The case's segments: each ray walks the intervals, Crossed intervals per segment in a random
/// direction (both directions occur), starting and ending at a random point inside an interval.
std::vector<Segment> MakeSegments(const Case& c, const TransferFunction& tf, int count)
{
  std::vector<Segment> segments;
  Lcg rng;
  const double h = 1.0 / (NumNodes - 1);
  int interval = 0;
  double s = 0.0;
  for (int k = 0; k < count; ++k)
  {
    if (k % c.SegmentsPerRay == 0)
    {
      interval = static_cast<int>(rng.Next() * (NumNodes - 1));
      s = (interval + 0.05 + 0.9 * rng.Next()) * h;
    }
    int next = interval + (rng.Next() < 0.5 ? c.Crossed : -c.Crossed);
    if (next < 0 || next > NumNodes - 2)
    {
      next = 2 * interval - next; // the other way
    }
    const double s1 = (next + 0.05 + 0.9 * rng.Next()) * h;
    // Length for the wanted growth per piece: the segment's pieces share its depth.
    const double tau = std::max(tf.EvaluateTau(s), tf.EvaluateTau(s1));
    const double slope = c.MinSlope + (c.MaxSlope - c.MinSlope) * rng.Next();
    segments.push_back({ s, s1, slope * (c.Crossed + 1) / tau });
    interval = next;
    s = s1;
  }
  return segments;
}

/// Integrates the segments ray by ray (a fresh accumulator per ray, as a pixel's walk); returns
/// the sum of the rays' colours and transmittances, and the pieces in `pieces`.
template <typename Integrate>
TETSPAN_STEP_INLINE double RunRays(const std::vector<Segment>& segments, int segmentsPerRay,
  const Integrate& integrate, int64_t& pieces, std::vector<double>* perRay = nullptr)
{
  double checksum = 0.0;
  pieces = 0;
  for (size_t r = 0; r < segments.size(); r += segmentsPerRay)
  {
    RayAccumulator acc;
    double t = 0.0;
    const size_t end = std::min(segments.size(), r + segmentsPerRay);
    for (size_t k = r; k < end; ++k)
    {
      const Segment& sg = segments[k];
      pieces += integrate(sg.S0, sg.S1, t, t + sg.Length, acc);
      t += sg.Length;
    }
    const double v = acc.R + acc.G + acc.B + acc.T;
    checksum += v;
    if (perRay)
    {
      perRay->push_back(acc.R);
      perRay->push_back(acc.G);
      perRay->push_back(acc.B);
      perRay->push_back(acc.T);
    }
  }
  return checksum;
}

template <typename F>
double Seconds(const F& work)
{
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string Shell(const std::string& command)
{
  std::string out;
  if (FILE* p = popen(command.c_str(), "r"))
  {
    char buffer[256];
    while (std::fgets(buffer, sizeof(buffer), p))
    {
      out += buffer;
    }
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r'))
  {
    out.pop_back();
  }
  return out;
}

std::string CpuModel()
{
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
  {
    if (line.rfind("model name", 0) == 0)
    {
      const size_t colon = line.find(':');
      return colon == std::string::npos ? line
                                        : line.substr(line.find_first_not_of(" ", colon + 1));
    }
  }
  return "unknown CPU";
}

/// Instructions one run of case `index` with `method` executes: cachegrind on this program with
/// --repeat 1 and 2, the difference. -1 when valgrind is not there.
double CountInstructions(const std::string& self, int index, const char* method)
{
  double refs[2] = { -1.0, -1.0 };
  for (int repeat = 1; repeat <= 2; ++repeat)
  {
    const std::string out = Shell("valgrind --tool=cachegrind --cache-sim=no "
                                  "--cachegrind-out-file=/dev/null '" +
      self + "' --case " + std::to_string(index) + " --method " + method + " --repeat " +
      std::to_string(repeat) + " 2>&1");
    const size_t at = out.find("I   refs:");
    if (at == std::string::npos)
    {
      return -1.0;
    }
    std::string digits;
    for (size_t k = at + 9; k < out.size() && out[k] != '\n'; ++k)
    {
      if (out[k] >= '0' && out[k] <= '9')
      {
        digits += out[k];
      }
    }
    refs[repeat - 1] = std::stod(digits);
  }
  return refs[1] - refs[0];
}

/// The 1-minute load average (/proc/loadavg), or -1.
double LoadAverage()
{
  std::ifstream in("/proc/loadavg");
  double load = -1.0;
  in >> load;
  return in ? load : -1.0;
}

/// Text wrapped at 100 columns, as the other results files.
std::string Wrap(const std::string& text)
{
  std::istringstream words(text);
  std::string word, out, line;
  while (words >> word)
  {
    if (!line.empty() && line.size() + 1 + word.size() > 100)
    {
      out += line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  return out + line + "\n";
}

const char* const KeepMarker = "<!-- Sections below are kept when the benchmark is re-run. -->";

/// The cases: segments inside one interval, crossing 1, 3 and 10 nodes, and pieces of each kind.
const Case Cases[] = {
  { "thin, inside one interval", 0, 0.005, 0.08, false, 64 },
  { "thin, crossing 1 node", 1, 0.005, 0.08, false, 64 },
  { "thin, crossing 3 nodes", 3, 0.005, 0.08, false, 64 },
  { "thin, crossing 10 nodes", 10, 0.005, 0.08, false, 64 },
  { "split (0.1-0.4), crossing 3 nodes", 3, 0.12, 0.38, false, 16 },
  { "thick (0.5-2), crossing 3 nodes", 3, 0.5, 2.0, false, 8 },
  { "thick, constant tau, crossing 3", 3, 0.5, 2.0, true, 8 },
};
constexpr int NumCases = static_cast<int>(sizeof(Cases) / sizeof(Cases[0]));

/// A case's segments: about 400,000 pieces (10 ms or so per run), fewer where they are thick.
std::vector<Segment> CaseSegments(int index, const TransferFunction& tf)
{
  const Case& c = Cases[index];
  return MakeSegments(c, tf, 400000 / (c.Crossed + 1) / (c.MinSlope > 0.4 ? 8 : 1));
}

/// One run of a case with the previous method or the current one; returns RunRays' checksum.
/// Each method's loop is its own function, compiled alike (neither inlined into its caller).
template <bool Current>
TETSPAN_BENCH_NOINLINE double RunMethod(const Case& c, const TransferFunction& tf,
  const std::vector<Segment>& segments, int64_t& pieces, std::vector<double>* perRay)
{
  if (Current)
  {
    const SegmentIntegrator integrator(tf, SamplingMode::Exact, 0.0);
    return RunRays(segments, c.SegmentsPerRay,
      [&](double s0, double s1, double t0, double t1, RayAccumulator& acc) {
        return integrator.IntegrateAs(SamplingMode::Exact, s0, s1, t0, t1, acc);
      },
      pieces, perRay);
  }
  return RunRays(segments, c.SegmentsPerRay,
    [&](double s0, double s1, double t0, double t1, RayAccumulator& acc) {
      return previous::Integrate(tf, s0, s1, t0, t1, acc);
    },
    pieces, perRay);
}

double RunCase(const Case& c, const TransferFunction& tf, const std::vector<Segment>& segments,
  bool current, int64_t& pieces, std::vector<double>* perRay = nullptr)
{
  return current ? RunMethod<true>(c, tf, segments, pieces, perRay)
                 : RunMethod<false>(c, tf, segments, pieces, perRay);
}
} // namespace

int main(int argc, char* argv[])
{
  int rounds = 15, only = -1, repeat = 1;
  bool instructions = false, onlyCurrent = true;
  std::string results =
    std::string(TETSPAN_SOURCE_DIR) + "/Testing/Benchmarks/RESULTS-integrator.md";
  for (int i = 1; i < argc; ++i)
  {
    const bool value = i + 1 < argc;
    if (std::strcmp(argv[i], "--instructions") == 0)
    {
      instructions = true;
    }
    else if (value && std::strcmp(argv[i], "--rounds") == 0)
    {
      rounds = std::max(1, std::atoi(argv[++i]));
    }
    else if (value && std::strcmp(argv[i], "--results") == 0)
    {
      results = argv[++i];
    }
    else if (value && std::strcmp(argv[i], "--case") == 0)
    {
      only = std::atoi(argv[++i]);
    }
    else if (value && std::strcmp(argv[i], "--method") == 0)
    {
      onlyCurrent = std::strcmp(argv[++i], "previous") != 0;
    }
    else if (value && std::strcmp(argv[i], "--repeat") == 0)
    {
      repeat = std::max(1, std::atoi(argv[++i]));
    }
    else
    {
      std::fprintf(stderr,
        "usage: %s [--rounds N] [--instructions] [--results FILE]\n"
        "       %s --case K --method previous|current --repeat R\n",
        argv[0], argv[0]);
      return 2;
    }
  }
  const TransferFunction ramp = DenseFunction(false), flat = DenseFunction(true);
  if (only >= 0)
  {
    if (only >= NumCases)
    {
      std::fprintf(stderr, "--case takes 0..%d\n", NumCases - 1);
      return 2;
    }
    const TransferFunction& tf = Cases[only].FlatOpacity ? flat : ramp;
    const std::vector<Segment> segments = CaseSegments(only, tf);
    double checksum = 0.0;
    int64_t pieces = 0;
    for (int r = 0; r < repeat; ++r)
    {
      checksum += RunCase(Cases[only], tf, segments, onlyCurrent, pieces);
    }
    std::printf("%s: %lld pieces, checksum %.6g\n", Cases[only].Name,
      static_cast<long long>(pieces), checksum);
    return 0;
  }

  struct Row
  {
    std::vector<Segment> Segments;
    const TransferFunction* TF;
    int64_t Pieces = 0;
    double Previous = HUGE_VAL, Current = HUGE_VAL, MaxDifference = 0.0;
    double PreviousInstructions = -1.0, CurrentInstructions = -1.0;
  };
  std::vector<Row> rows(NumCases);
  double checksum = 0.0;
  for (int c = 0; c < NumCases; ++c)
  {
    Row& row = rows[c];
    row.TF = Cases[c].FlatOpacity ? &flat : &ramp;
    row.Segments = CaseSegments(c, *row.TF);
    // The two methods agree (rounding, and the quadrature's 1e-12), piece for piece.
    std::vector<double> a, b;
    int64_t piecesPrevious = 0;
    RunCase(Cases[c], *row.TF, row.Segments, false, piecesPrevious, &a);
    RunCase(Cases[c], *row.TF, row.Segments, true, row.Pieces, &b);
    for (size_t k = 0; k < a.size(); ++k)
    {
      row.MaxDifference = std::max(row.MaxDifference, std::fabs(a[k] - b[k]));
    }
    if (piecesPrevious != row.Pieces)
    {
      std::fprintf(stderr, "%s: %lld pieces before, %lld now\n", Cases[c].Name,
        static_cast<long long>(piecesPrevious), static_cast<long long>(row.Pieces));
    }
  }
  const double loadBefore = LoadAverage();
  // Interleaved: every round times every case with both methods, alternating which goes first.
  for (int r = 0; r < rounds; ++r)
  {
    for (int c = 0; c < NumCases; ++c)
    {
      Row& row = rows[c];
      int64_t pieces = 0;
      for (int m = 0; m < 2; ++m)
      {
        const bool current = (m + r) % 2 == 1;
        const double t = Seconds([&]() {
          checksum += RunCase(Cases[c], *row.TF, row.Segments, current, pieces);
        });
        double& best = current ? row.Current : row.Previous;
        best = std::min(best, t);
      }
    }
  }
  const double loadAfter = LoadAverage();
  if (instructions)
  {
    const std::string self = Shell("readlink -f /proc/" + std::to_string(getpid()) + "/exe");
    for (int c = 0; c < NumCases; ++c)
    {
      rows[c].PreviousInstructions = CountInstructions(self, c, "previous");
      rows[c].CurrentInstructions = CountInstructions(self, c, "current");
      if (rows[c].PreviousInstructions < 0.0)
      {
        std::fprintf(stderr, "valgrind's cachegrind did not run: no instruction counts\n");
        instructions = false;
        break;
      }
    }
  }

  std::ostringstream table;
  char line[512];
  std::snprintf(line, sizeof(line), "%-34s %8s %6s | %8s %8s | %8s %8s | %5s |%s %8s\n", "case",
    "segments", "pieces", "previous", "current", "previous", "current", "ratio",
    instructions ? " previous  current |" : "", "max diff");
  table << line;
  std::snprintf(line, sizeof(line), "%-34s %8s %6s | %17s | %17s | %5s |%s\n", "", "",
    "/segm.", "ns per segment", "ns per piece", "", instructions ? " instr. per segm.  |" : "");
  table << line;
  for (int c = 0; c < NumCases; ++c)
  {
    const Row& row = rows[c];
    const double n = static_cast<double>(row.Segments.size());
    const double p = static_cast<double>(row.Pieces);
    char counts[64] = "";
    if (instructions)
    {
      std::snprintf(counts, sizeof(counts), " %8.1f %8.1f |", row.PreviousInstructions / n,
        row.CurrentInstructions / n);
    }
    std::snprintf(line, sizeof(line),
      "%-34s %8zu %6.2f | %8.2f %8.2f | %8.2f %8.2f | %5.3f |%s %8.1e\n", Cases[c].Name,
      row.Segments.size(), p / n, 1e9 * row.Previous / n, 1e9 * row.Current / n,
      1e9 * row.Previous / p, 1e9 * row.Current / p, row.Current / row.Previous, counts,
      row.MaxDifference);
    table << line;
  }
  std::printf("%s(checksum %.6g)\n", table.str().c_str(), checksum);

  // The report: the machine and the commit on top, as the other benchmark results.
  const std::string src = TETSPAN_SOURCE_DIR;
  std::string commit = Shell("git -C '" + src + "' rev-parse --short HEAD 2>/dev/null");
  if (commit.empty())
  {
    commit = "unknown";
  }
  else if (!Shell("git -C '" + src +
             "' status --porcelain --untracked-files=no -- Renderers/Core 2>/dev/null")
              .empty())
  {
    commit += " with uncommitted changes under Renderers/Core";
  }
  std::string kept;
  {
    std::ifstream in(results);
    std::stringstream all;
    all << in.rdbuf();
    const std::string text = all.str();
    const size_t at = text.find(KeepMarker);
    if (at != std::string::npos)
    {
      kept = text.substr(at);
    }
  }
  std::ofstream out(results);
  if (!out)
  {
    std::fprintf(stderr, "cannot write %s\n", results.c_str());
    return 1;
  }
  std::ostringstream machine, setup;
  machine << "Machine: \"" << CpuModel() << "\", " << std::thread::hardware_concurrency()
          << " hardware threads (the benchmark runs on one; load average " << loadBefore
          << " before the timed rounds, " << loadAfter << " after); compiler " << __VERSION__
          << ", Release build (`-O3`). Not a timed test: run `build/bin/tetspan-bench-integrator "
          << "[--rounds N] [--instructions]` by hand; it rewrites this file above the kept "
          << "sections. Measured at commit " << commit << ".";
  setup << "Transfer function: " << NumNodes << " nodes on [0, 1] (a dense ParaView-like colour "
        << "map: Cool to Warm's colours at " << NumNodes << " points), tau rising linearly from "
        << 0.02 * TauMax << " to " << TauMax << " per unit (the constant-tau case: "
        << 0.5 * TauMax << " everywhere). "
        << "Each case integrates rays of 8 to 64 consecutive Exact segments (a fresh accumulator "
        << "per ray), the segments starting and ending inside intervals and crossing the stated "
        << "number of nodes in either direction; the optical depth of a piece grows by the "
        << "stated range (ThinPieceSlope = " << ThinPieceSlope << ", MaxThinSplits = "
        << MaxThinSplits << "). Both methods run the same segments in one process, interleaved ("
        << rounds << " rounds, alternating which goes first); each time is the fastest round. "
        << "\"previous\" is the method before crossing segments were walked interval by "
        << "interval (a copy in the benchmark: FindInterval, two EvaluateInInterval and "
        << "IntegrateLinearPiece per piece); \"current\" is SegmentIntegrator::IntegrateAs(Exact) "
        << "as the walks call it: segments that cross two nodes or more with every piece thin "
        << "are integrated by parts (tau is linear here), the others piece by piece. "
        << "ratio = current / previous (time); "
        << (instructions ? "instr. per segm.: instructions per segment counted by valgrind's "
                           "cachegrind (one run of the case subtracted from two), which the "
                           "machine's load does not move; "
                         : "")
        << "max diff: the largest difference of a ray's RGBT between the two.";
  out << "# Exact integrator benchmark (tetspan-bench-integrator)\n\n"
      << Wrap(machine.str()) << "\n"
      << Wrap(setup.str()) << "\n"
      << "```\n"
      << table.str() << "```\n";
  if (!kept.empty())
  {
    out << "\n" << kept;
  }
  std::printf("wrote %s\n", results.c_str());
  return 0;
}
