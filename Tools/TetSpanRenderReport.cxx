// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanRenderReport.h"

#include "TetSpanRenderBackends.h"
#include "TetSpanRenderOptions.h"
#include "TetSpanRenderScene.h"
#include "TetSpanRenderTransferFunction.h"
#include "TetSpanTypes.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <sstream>
#include <vector>

namespace tetspan
{
namespace tools
{
namespace
{
const char* Bool(bool b)
{
  return b ? "true" : "false";
}

std::string JsonNumbers(const std::vector<double>& v)
{
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i)
  {
    s += (i ? ", " : "") + JSONNumber(v[i]);
  }
  return s + "]";
}

struct Summary
{
  double Median = 0, Min = 0, Max = 0;
};

Summary Summarize(std::vector<double> t)
{
  Summary s;
  if (t.empty())
  {
    return s;
  }
  std::sort(t.begin(), t.end());
  const size_t n = t.size();
  s.Median = n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
  s.Min = t.front();
  s.Max = t.back();
  return s;
}

void PrintInterleave(const RenderToolOptions& o, const RunResult& r)
{
  const Summary b = Summarize(r.InterleaveTimes);
  std::vector<double> ratios;
  for (size_t k = 0; k < r.Times.size(); ++k)
  {
    ratios.push_back(r.Times[k] / r.InterleaveTimes[k]);
  }
  const Summary q = Summarize(ratios);
  std::printf("  interleaved %s (%s): median %.4f s (min %.4f); time ratio %s / %s per "
              "repeat: median %.3f (min %.3f, max %.3f)\n",
    o.Interleave.c_str(), r.InterleaveUsed.c_str(), b.Median, b.Min, o.Algorithm.c_str(),
    o.Interleave.c_str(), q.Median, q.Min, q.Max);
}

void PrintTfEdits(const RunResult& r, double fullFrameMedian)
{
  std::vector<double> later(r.TfEditTimes.begin() + 1, r.TfEditTimes.end());
  const double rest = later.empty() ? 0.0 : Summarize(later).Median;
  std::printf("  tf edits: %zu frames after transfer-function changes: first %.4f s (%s)",
    r.TfEditTimes.size(), r.TfEditTimes[0], r.TfEditModes[0].c_str());
  if (!later.empty())
  {
    std::printf(", then median %.4f s (%s): %.2fx faster than a full frame", rest,
      r.TfEditModes.back().c_str(), fullFrameMedian / rest);
  }
  std::printf("; crossing cache %.1f MB\n", r.CrossingCacheBytes / 1048576.0);
}

void WriteOptions(std::ostream& j, const RenderToolOptions& o, const RunResult& r)
{
  j << "  \"tool\": \"tetspan-render\",\n";
  j << "  \"renderer\": " << JSONString(o.IsVTK() ? "vtk" : "tetspan") << ",\n";
  j << "  \"algorithm\": " << JSONString(o.Algorithm) << ",\n";
  j << "  \"algorithm_used\": " << JSONString(r.AlgorithmUsed) << ",\n";
  j << "  \"sampling\": " << JSONString(o.IsVTK() ? "n/a" : o.SamplingText) << ",\n";
  j << "  \"sample_distance\": " << JSONNumber(o.SampleDistance) << ",\n";
  j << "  \"ert\": " << JSONNumber(o.Ert) << ",\n";
  j << "  \"opacity_scale\": " << JSONNumber(o.OpacityScale) << ",\n";
  j << "  \"threads_requested\": " << o.Threads << ",\n";
  j << "  \"scanline_screen\": " << Bool(o.ScanlineScreen) << ",\n";
  j << "  \"vtk_pixel_convention\": " << Bool(o.VTKPixelConvention) << ",\n";
  j << "  \"crop\": ";
  if (o.Crop)
  {
    j << "[" << o.CropBounds[0];
    for (int k = 1; k < 6; ++k)
    {
      j << ", " << o.CropBounds[k];
    }
    j << "],\n";
  }
  else
  {
    j << "null,\n";
  }
  j << "  \"mc_sec\": " << Bool(o.MeltingCellsSec) << ",\n";
  j << "  \"mc_no_cache\": " << Bool(o.MeltingCellsNoCache) << ",\n";
  j << "  \"mc_lifo\": " << Bool(o.MeltingCellsLifo) << ",\n";
  j << "  \"mc_scalar\": " << Bool(o.MeltingCellsScalar) << ",\n";
  j << "  \"mc_avx2\": " << Bool(o.MeltingCellsAvx2) << ",\n";
  j << "  \"mc_tile_rows\": " << o.MeltingCellsTileRows << ",\n";
}

void WriteInput(std::ostream& j, const RenderToolOptions& o, const RenderScene& scene,
  const RenderTransferFunctions& tf)
{
  j << "  \"input\": {";
  if (!o.Input.empty())
  {
    j << "\"file\": " << JSONString(o.Input);
  }
  else if (o.Synthetic > 0)
  {
    j << "\"synthetic\": " << o.Synthetic << ", \"refine\": " << o.Refine
      << ", \"tetrahedra\": " << o.Tetrahedra;
  }
  else
  {
    j << "\"xyz\": " << JSONString(o.Xyz) << ", \"q\": " << JSONString(o.Q)
      << ", \"iblanking\": " << Bool(o.IBlanking) << ", \"refine\": " << o.Refine
      << ", \"tetrahedra\": " << o.Tetrahedra;
  }
  j << "},\n";
  const ScalarField& scalars = scene.Scalars;
  j << "  \"scalar\": {\"name\": " << JSONString(scalars.Name)
    << ", \"association\": " << JSONString(scalars.CellData ? "cell" : "point")
    << ", \"range\": [" << JSONNumber(scalars.Range[0]) << ", " << JSONNumber(scalars.Range[1])
    << "]},\n";
  j << "  \"transfer_function\": {\"source\": " << JSONString(tf.Description)
    << ", \"nodes\": " << tf.Core.GetNodes().size()
    << ", \"max_tau\": " << JSONNumber(tf.Core.GetMaxTau()) << "},\n";
}

void WriteMesh(std::ostream& j, const RenderScene& scene)
{
  const tetspan::Mesh& mesh = *scene.Mesh;
  j << "  \"mesh\": {\"N\": " << mesh.NumPoints << ", \"C\": " << mesh.NumTets
    << ", \"boundary_faces\": " << mesh.BoundaryFaces.size()
    << ", \"flipped_tets\": " << mesh.FlippedTets
    << ", \"degenerate_tets\": " << mesh.DegenerateTets
    << ", \"duplicate_points\": " << mesh.DuplicatePoints
    << ", \"collapsed_tets\": " << mesh.CollapsedTets
    << ", \"non_finite_tets\": " << mesh.NonFiniteTets
    << ", \"non_manifold_faces\": " << mesh.NonManifoldFaces
    << ", \"core_bytes\": " << mesh.CoreBytes() << ", \"bounds\": [";
  for (int k = 0; k < 6; ++k)
  {
    j << (k ? ", " : "") << JSONNumber(scene.WorldBounds[k]);
  }
  j << "]},\n";
}

void WriteFrame(std::ostream& j, const RenderToolOptions& o, const RenderScene& scene,
  const RunResult& r)
{
  const Summary s = Summarize(r.Times);
  j << "  \"image\": {\"width\": " << o.Width << ", \"height\": " << o.Height
    << ", \"covered_pixels\": " << r.CoveredPixels << "},\n";
  j << "  \"view\": [" << JSONNumber(o.View[0]) << ", " << JSONNumber(o.View[1]) << ", "
    << JSONNumber(o.View[2]) << "],\n";
  j << "  \"perspective\": " << JSONNumber(o.Perspective) << ",\n";
  j << "  \"orbit\": " << JSONNumber(o.Orbit) << ",\n";
  j << "  \"load_seconds\": " << JSONNumber(scene.LoadSeconds) << ",\n";
  j << "  \"mesh_build_seconds\": " << JSONNumber(scene.MeshSeconds) << ",\n";
  j << "  \"repeat\": " << o.Repeat << ",\n";
  j << "  \"times\": " << JsonNumbers(r.Times) << ",\n";
  j << "  \"median\": " << JSONNumber(s.Median) << ",\n";
  j << "  \"min\": " << JSONNumber(s.Min) << ",\n";
  j << "  \"max\": " << JSONNumber(s.Max) << ",\n";
}

/// The core's statistics and the frames beyond the timed ones.
void WriteStatistics(std::ostream& j, const RenderToolOptions& o, const RunResult& r)
{
  if (r.HaveStats)
  {
    j << "  \"statistics\": {\n";
    tetspan::WriteStatisticsJSON(j, r.Stats, "    ");
    j << "  },\n";
  }
  else
  {
    j << "  \"statistics\": null,\n";
  }
  if (!r.TfEditTimes.empty())
  {
    // Seconds and how each frame was made (recorded / replayed / full).
    j << "  \"tf_edits\": {\"times\": " << JsonNumbers(r.TfEditTimes) << ", \"crossing_cache\": [";
    for (size_t k = 0; k < r.TfEditModes.size(); ++k)
    {
      j << (k ? ", " : "") << "\"" << r.TfEditModes[k] << "\"";
    }
    j << "], \"crossing_cache_bytes\": " << r.CrossingCacheBytes << "},\n";
  }
  if (!r.InterleaveTimes.empty())
  {
    j << "  \"interleave\": {\"algorithm\": \"" << o.Interleave << "\", \"algorithm_used\": \""
      << r.InterleaveUsed << "\", \"times\": " << JsonNumbers(r.InterleaveTimes) << "},\n";
  }
  if (r.HaveDissect)
  {
    j << "  \"dissection\": {\n";
    tetspan::WriteStatisticsJSON(j, r.DissectStats, "    ");
    j << "  },\n";
  }
}

/// Bytes; -1 where /proc/self/status is not available. render_peak_rss is the high-water mark
/// of the timed renders (reset before the first: render_peak_reset), load_peak_rss the one of
/// reading, tetrahedralizing and building the mesh.
void WriteMemory(std::ostream& j, const MemorySample& loaded, const RunResult& r)
{
  j << "  \"memory\": {\"rss_after_load\": " << loaded.Rss << ", \"load_peak_rss\": " << loaded.Peak
    << ", \"rss_before_render\": " << r.BeforeRender.Rss
    << ", \"rss_after_render\": " << r.AfterRender.Rss
    << ", \"render_peak_rss\": " << (r.PeakReset ? r.AfterRender.Peak : -1)
    << ", \"render_peak_reset\": " << Bool(r.PeakReset)
    << ", \"peak_rss\": " << std::max(loaded.Peak, r.AfterRender.Peak) << "}\n";
}
} // namespace

void PrintSummary(const RenderToolOptions& o, const RenderScene& scene, const RunResult& r)
{
  const Summary s = Summarize(r.Times);
  const auto points = static_cast<long long>(scene.Mesh->NumPoints);
  const auto tets = static_cast<long long>(scene.Mesh->NumTets);
  if (o.IsVTK())
  {
    std::printf("%s %dx%d: median %.4f s (min %.4f, max %.4f, %d repeats); covered pixels %lld; "
                "N=%lld C=%lld\n",
      o.Algorithm.c_str(), o.Width, o.Height, s.Median, s.Min, s.Max, o.Repeat,
      static_cast<long long>(r.CoveredPixels), points, tets);
    return;
  }
  const tetspan::RenderStatistics& st = r.Stats;
  std::printf("%s (%s) %s %dx%d: median %.4f s (min %.4f, max %.4f, %d repeats, %d threads); "
              "P=%lld R=%lld I=%lld; N=%lld C=%lld\n",
    o.Algorithm.c_str(), st.AlgorithmUsed.c_str(), o.SamplingText.c_str(), o.Width, o.Height,
    s.Median, s.Min, s.Max, o.Repeat, st.Threads, static_cast<long long>(st.Pixels),
    static_cast<long long>(st.RaySegments), static_cast<long long>(st.Intersections), points,
    tets);
  if (!r.InterleaveTimes.empty())
  {
    PrintInterleave(o, r);
  }
  if (!r.TfEditTimes.empty())
  {
    PrintTfEdits(r, s.Median);
  }
  if (st.AlgorithmUsed == tetspan::AlgorithmName(tetspan::Algorithm::MeltingCells))
  {
    std::printf("  MC memory: Screen %.2f MB, MC arrays %.2f MB; 3.6.2: %lld passes, %lld "
                "next-entry passes, %lld fallbacks\n",
      st.ScreenBytes / 1048576.0, st.MeltingCellsBytes / 1048576.0,
      static_cast<long long>(st.SecPasses), static_cast<long long>(st.SecRecomputes),
      static_cast<long long>(st.SecFallbacks));
  }
}

bool WriteStats(const std::string& path, const RenderToolOptions& o, const RenderScene& scene,
  const RenderTransferFunctions& tf, const MemorySample& loaded, const RunResult& r,
  std::string* error)
{
  std::ostringstream j;
  j << "{\n";
  WriteOptions(j, o, r);
  WriteInput(j, o, scene, tf);
  WriteMesh(j, scene);
  WriteFrame(j, o, scene, r);
  WriteStatistics(j, o, r);
  WriteMemory(j, loaded, r);
  j << "}\n";
  std::ofstream out(path);
  out << j.str();
  out.close();
  if (!out)
  {
    *error = "cannot write " + path;
    return false;
  }
  return true;
}

} // namespace tools
} // namespace tetspan
