// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanTopology.h"

#include "TetSpanThreadPool.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace tetspan
{

const int TetFaceVertices[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };

namespace
{

constexpr uint8_t BoundaryFace = 255;

// A face keyed by its smallest vertex (the bucket it lives in) and the two others, sorted.
template <typename IndexT>
struct FaceEntry
{
  IndexT B;
  IndexT C;
  int64_t Face; // 4 * tet + local face
};

template <typename IndexT>
inline bool EntryLess(const FaceEntry<IndexT>& x, const FaceEntry<IndexT>& y)
{
  if (x.B != y.B)
  {
    return x.B < y.B;
  }
  if (x.C != y.C)
  {
    return x.C < y.C;
  }
  return x.Face < y.Face;
}

template <typename IndexT>
inline void SortedFace(const IndexT* tet, int face, IndexT& a, IndexT& b, IndexT& c)
{
  IndexT x = tet[TetFaceVertices[face][0]];
  IndexT y = tet[TetFaceVertices[face][1]];
  IndexT z = tet[TetFaceVertices[face][2]];
  if (x > y)
  {
    std::swap(x, y);
  }
  if (y > z)
  {
    std::swap(y, z);
  }
  if (x > y)
  {
    std::swap(x, y);
  }
  a = x;
  b = y;
  c = z;
}

template <typename IndexT>
inline bool TetIdsValid(const IndexT* tet, int64_t numPoints)
{
  for (int v = 0; v < 4; ++v)
  {
    if (tet[v] < 0 || static_cast<int64_t>(tet[v]) >= numPoints)
    {
      return false;
    }
  }
  return true;
}

int ResolveThreads(int numThreads)
{
  return numThreads > 0 ? numThreads : ThreadPool::HardwareThreads();
}

// Runs body(thread, begin, end) on numThreads contiguous ranges of [0, n); the calling thread
// takes the last range, so numThreads == 1 spawns nothing.
template <typename Body>
void RunRanges(int numThreads, const std::vector<int64_t>& bounds, Body&& body)
{
  std::vector<std::thread> workers;
  workers.reserve(numThreads > 0 ? numThreads - 1 : 0);
  for (int t = 0; t + 1 < numThreads; ++t)
  {
    workers.emplace_back([&, t]() { body(t, bounds[t], bounds[t + 1]); });
  }
  body(numThreads - 1, bounds[numThreads - 1], bounds[numThreads]);
  for (auto& w : workers)
  {
    w.join();
  }
}

std::vector<int64_t> EvenBounds(int64_t n, int parts)
{
  std::vector<int64_t> bounds(parts + 1);
  for (int p = 0; p <= parts; ++p)
  {
    bounds[p] = n * p / parts;
  }
  return bounds;
}

} // namespace

template <typename IndexT>
AdjacencyReport BuildTetAdjacency(const IndexT* tets, int64_t numTets, int64_t numPoints,
  IndexT* neighbors, uint8_t* neighborFaces, int numThreads)
{
  static_assert(std::is_signed<IndexT>::value, "IndexT must be a signed integer type");
  AdjacencyReport report;
  if (numTets <= 0 || !tets || !neighbors || !neighborFaces)
  {
    return report;
  }
  const int64_t numFaces = 4 * numTets;
  if (numPoints <= 0)
  {
    std::fill(neighbors, neighbors + numFaces, IndexT(-1));
    std::fill(neighborFaces, neighborFaces + numFaces, BoundaryFace);
    report.BoundaryFaces = numFaces;
    return report;
  }

  // Parallel counting sort of the faces by their smallest vertex: every thread owns a histogram,
  // which keeps the scatter free of atomics and deterministic. More threads than faces per point
  // would only cost histogram memory, and tiny meshes are not worth a thread start.
  int nt = ResolveThreads(numThreads);
  nt = static_cast<int>(std::min<int64_t>(nt, std::max<int64_t>(1, numFaces / 65536)));
  while (nt > 1 && static_cast<int64_t>(nt) * numPoints > 2 * numFaces)
  {
    --nt;
  }

  const std::vector<int64_t> tetBounds = EvenBounds(numTets, nt);
  std::vector<std::vector<int64_t>> counts(nt);
  std::vector<int64_t> invalidFaces(nt, 0);

  RunRanges(nt, tetBounds, [&](int t, int64_t begin, int64_t end) {
    std::vector<int64_t>& count = counts[t];
    count.assign(static_cast<size_t>(numPoints), 0);
    for (int64_t tet = begin; tet < end; ++tet)
    {
      const IndexT* ids = tets + 4 * tet;
      if (!TetIdsValid(ids, numPoints))
      {
        // Out-of-range ids cannot be matched safely: such a tet is an island.
        for (int f = 0; f < 4; ++f)
        {
          neighbors[4 * tet + f] = IndexT(-1);
          neighborFaces[4 * tet + f] = BoundaryFace;
        }
        invalidFaces[t] += 4;
        continue;
      }
      for (int f = 0; f < 4; ++f)
      {
        IndexT a, b, c;
        SortedFace(ids, f, a, b, c);
        ++count[static_cast<size_t>(a)];
      }
    }
  });

  // Bucket starts, then per-thread write cursors inside each bucket (threads in tet order, so a
  // bucket ends up sorted by face id, which keeps the later sort cheap and the result stable).
  std::vector<int64_t> bucketStart(static_cast<size_t>(numPoints) + 1);
  int64_t running = 0;
  for (int64_t v = 0; v < numPoints; ++v)
  {
    bucketStart[v] = running;
    for (int t = 0; t < nt; ++t)
    {
      const int64_t c = counts[t][v];
      counts[t][v] = running; // becomes thread t's cursor
      running += c;
    }
  }
  bucketStart[numPoints] = running;
  const int64_t numEntries = running;

  std::vector<FaceEntry<IndexT>> entries(static_cast<size_t>(numEntries));
  RunRanges(nt, tetBounds, [&](int t, int64_t begin, int64_t end) {
    std::vector<int64_t>& cursor = counts[t];
    for (int64_t tet = begin; tet < end; ++tet)
    {
      const IndexT* ids = tets + 4 * tet;
      if (!TetIdsValid(ids, numPoints))
      {
        continue;
      }
      for (int f = 0; f < 4; ++f)
      {
        IndexT a, b, c;
        SortedFace(ids, f, a, b, c);
        FaceEntry<IndexT>& e = entries[cursor[static_cast<size_t>(a)]++];
        e.B = b;
        e.C = c;
        e.Face = 4 * tet + f;
      }
    }
  });
  counts.clear();
  counts.shrink_to_fit();

  // Match faces bucket by bucket; split the buckets so that every thread gets about the same
  // number of entries.
  std::vector<int64_t> vertexBounds(nt + 1);
  vertexBounds[0] = 0;
  for (int t = 1; t < nt; ++t)
  {
    const int64_t target = numEntries * t / nt;
    vertexBounds[t] = std::lower_bound(bucketStart.begin(), bucketStart.end(), target) -
      bucketStart.begin();
    vertexBounds[t] = std::max(vertexBounds[t], vertexBounds[t - 1]);
  }
  vertexBounds[nt] = numPoints;

  std::vector<AdjacencyReport> partial(nt);
  RunRanges(nt, vertexBounds, [&](int t, int64_t vBegin, int64_t vEnd) {
    AdjacencyReport& r = partial[t];
    for (int64_t v = vBegin; v < vEnd; ++v)
    {
      FaceEntry<IndexT>* first = entries.data() + bucketStart[v];
      FaceEntry<IndexT>* last = entries.data() + bucketStart[v + 1];
      const int64_t n = last - first;
      if (n <= 32)
      {
        for (FaceEntry<IndexT>* i = first + 1; i < last; ++i)
        {
          FaceEntry<IndexT> key = *i;
          FaceEntry<IndexT>* j = i;
          while (j > first && EntryLess(key, *(j - 1)))
          {
            *j = *(j - 1);
            --j;
          }
          *j = key;
        }
      }
      else
      {
        std::sort(first, last, EntryLess<IndexT>);
      }
      for (FaceEntry<IndexT>* run = first; run < last;)
      {
        FaceEntry<IndexT>* runEnd = run + 1;
        while (runEnd < last && runEnd->B == run->B && runEnd->C == run->C)
        {
          ++runEnd;
        }
        const int64_t len = runEnd - run;
        // A pair inside one tet only happens with repeated vertex ids; linking a tet to itself
        // would trap a ray walker, so it stays boundary.
        if (len == 2 && (run[0].Face >> 2) != (run[1].Face >> 2))
        {
          const int64_t f0 = run[0].Face, f1 = run[1].Face;
          neighbors[f0] = static_cast<IndexT>(f1 >> 2);
          neighborFaces[f0] = static_cast<uint8_t>(f1 & 3);
          neighbors[f1] = static_cast<IndexT>(f0 >> 2);
          neighborFaces[f1] = static_cast<uint8_t>(f0 & 3);
          ++r.InteriorFaces;
        }
        else
        {
          for (FaceEntry<IndexT>* e = run; e < runEnd; ++e)
          {
            neighbors[e->Face] = IndexT(-1);
            neighborFaces[e->Face] = BoundaryFace;
          }
          r.BoundaryFaces += len;
          if (len > 2)
          {
            ++r.NonManifoldFaces;
          }
        }
        run = runEnd;
      }
    }
  });

  // BoundaryFaces counts tet faces without a neighbour, including every copy of a non-manifold
  // face, so BoundaryFaces + 2 * InteriorFaces == 4 * numTets always.
  for (int t = 0; t < nt; ++t)
  {
    report.BoundaryFaces += partial[t].BoundaryFaces + invalidFaces[t];
    report.InteriorFaces += partial[t].InteriorFaces;
    report.NonManifoldFaces += partial[t].NonManifoldFaces;
  }
  return report;
}

double TetSignedVolume(const double* p0, const double* p1, const double* p2, const double* p3)
{
  const double a[3] = { p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2] };
  const double b[3] = { p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2] };
  const double c[3] = { p3[0] - p0[0], p3[1] - p0[1], p3[2] - p0[2] };
  const double det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
    a[2] * (b[0] * c[1] - b[1] * c[0]);
  return det / 6.0;
}

template <typename IndexT>
OrientationReport OrientTetsPositive(const double* points, int64_t numPoints, IndexT* tets,
  int64_t numTets, double relTolerance)
{
  OrientationReport report;
  if (!points || !tets || numTets <= 0)
  {
    return report;
  }

  // The degeneracy threshold is relative to the size of the mesh, so it does not depend on units.
  double lo[3] = { std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
    std::numeric_limits<double>::max() };
  double hi[3] = { -lo[0], -lo[1], -lo[2] };
  std::vector<char> finite(static_cast<size_t>(std::max<int64_t>(numPoints, 0)));
  for (int64_t p = 0; p < numPoints; ++p)
  {
    const double* x = points + 3 * p;
    finite[p] = std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]);
    if (finite[p])
    {
      for (int d = 0; d < 3; ++d)
      {
        lo[d] = std::min(lo[d], x[d]);
        hi[d] = std::max(hi[d], x[d]);
      }
    }
  }
  double diag2 = 0.0;
  for (int d = 0; d < 3; ++d)
  {
    if (hi[d] >= lo[d])
    {
      diag2 += (hi[d] - lo[d]) * (hi[d] - lo[d]);
    }
  }
  const double diag = std::sqrt(diag2);
  const double threshold = relTolerance * diag * diag * diag;

  for (int64_t t = 0; t < numTets; ++t)
  {
    IndexT* ids = tets + 4 * t;
    // Ids out of range cannot be evaluated either; they are reported with the non-finite tets.
    if (!TetIdsValid(ids, numPoints) || !finite[ids[0]] || !finite[ids[1]] || !finite[ids[2]] ||
      !finite[ids[3]])
    {
      ++report.NonFinite;
      continue;
    }
    const double vol = TetSignedVolume(
      points + 3 * ids[0], points + 3 * ids[1], points + 3 * ids[2], points + 3 * ids[3]);
    if (std::fabs(vol) <= threshold)
    {
      ++report.Degenerate;
    }
    // Even a sliver's sign says how its faces are oriented; only an exactly flat tet has none
    // (the renderer orients those from their neighbours).
    if (vol < 0.0)
    {
      std::swap(ids[2], ids[3]);
      ++report.Flipped;
    }
  }
  return report;
}

template AdjacencyReport BuildTetAdjacency<int32_t>(
  const int32_t*, int64_t, int64_t, int32_t*, uint8_t*, int);
template AdjacencyReport BuildTetAdjacency<int64_t>(
  const int64_t*, int64_t, int64_t, int64_t*, uint8_t*, int);
template OrientationReport OrientTetsPositive<int32_t>(
  const double*, int64_t, int32_t*, int64_t, double);
template OrientationReport OrientTetsPositive<int64_t>(
  const double*, int64_t, int64_t*, int64_t, double);

} // namespace tetspan
