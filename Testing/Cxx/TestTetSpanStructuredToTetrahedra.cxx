// SPDX-License-Identifier: BSD-3-Clause
// vtkTetSpanStructuredToTetrahedra: exact counts on the Plot3D datasets, conformity, volume,
// orientation, blanking, multiblock / image / rectilinear input, pieces of a grid (as parallel
// readers deliver them: the same tets as the whole grid), progress, abort and bad input.
#include "TetSpanTestUtilities.h"
#include "vtkTetSpanStructuredToTetrahedra.h"
#include "vtkTetSpanTetrahedralConnectivity.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDataSetAttributes.h"
#include "vtkDoubleArray.h"
#include "vtkExtractGrid.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMatrix3x3.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkRectilinearGrid.h"
#include "vtkStructuredGrid.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <cstdint>
#include <algorithm>
#include <array>
#include <fstream>
#include <limits>
#include <set>
#include <vector>

using namespace tetspan_testing;

namespace
{

using Mode = vtkTetSpanStructuredToTetrahedra;

// Volume of each hex by the divergence theorem, V = 1/3 sum over faces of the flux of x, with each
// quad face split along the diagonal the tet split uses there: for the five-tet split the
// diagonal joins the face's two corners of the central tet's parity class, for the Kuhn split
// the face's lowest and highest corner. Returns the sum of |V| over all hexes.
double HexVolumeSum(vtkDataSet* ds, const int dims[3], int mode)
{
  // Faces with outward normals for a right-handed hex (corner c at offset bits (c&1, c>>1&1,
  // c>>2&1)).
  static const int faces[6][4] = { { 0, 4, 6, 2 }, { 1, 3, 7, 5 }, { 0, 1, 5, 4 }, { 2, 6, 7, 3 },
    { 0, 2, 3, 1 }, { 4, 5, 7, 6 } };
  auto popcount = [](int c) { return (c & 1) + ((c >> 1) & 1) + ((c >> 2) & 1); };
  const vtkIdType nx = dims[0], ny = dims[1];
  double total = 0.0;
  for (int k = 0; k + 1 < dims[2]; ++k)
    for (int j = 0; j + 1 < dims[1]; ++j)
      for (int i = 0; i + 1 < dims[0]; ++i)
      {
        double x[8][3];
        for (int c = 0; c < 8; ++c)
        {
          ds->GetPoint((i + (c & 1)) + nx * ((j + ((c >> 1) & 1)) + ny * (k + ((c >> 2) & 1))),
            x[c]);
        }
        // Shifting to corner 0 keeps the surface integral well conditioned.
        for (int c = 7; c >= 0; --c)
          for (int d = 0; d < 3; ++d)
            x[c][d] -= x[0][d];
        double v = 0.0;
        for (const auto& f : faces)
        {
          bool diagonalAC;
          if (mode == Mode::SIX_TETRAHEDRA)
          {
            const int lo = std::min(std::min(f[0], f[1]), std::min(f[2], f[3]));
            diagonalAC = f[0] == lo || f[2] == lo;
          }
          else
          {
            // Central tet corners: odd popcount for even hexes, even popcount for odd hexes.
            const int centralParity = ((i + j + k) & 1) ? 0 : 1;
            diagonalAC = (popcount(f[0]) & 1) == centralParity;
          }
          const int tri[2][3] = { { f[0], f[1], diagonalAC ? f[2] : f[3] },
            { diagonalAC ? f[0] : f[1], f[2], f[3] } };
          for (const auto& t : tri)
          {
            const double* a = x[t[0]];
            const double* b = x[t[1]];
            const double* c = x[t[2]];
            v += a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) +
              a[2] * (b[0] * c[1] - b[1] * c[0]);
          }
        }
        total += std::fabs(v / 6.0);
      }
  return total;
}

vtkSmartPointer<vtkUnstructuredGrid> Split(
  vtkDataObject* input, int mode, ErrorCounter* errors = nullptr, bool keepBlanked = false)
{
  vtkNew<vtkTetSpanStructuredToTetrahedra> f;
  f->SetInputData(input);
  f->SetMode(mode);
  f->SetKeepBlankedCells(keepBlanked);
  if (errors)
  {
    errors->Watch(f);
  }
  f->Update();
  return f->GetOutput();
}

vtkSmartPointer<vtkUnstructuredGrid> Connect(vtkUnstructuredGrid* tets)
{
  vtkNew<vtkTetSpanTetrahedralConnectivity> c;
  c->SetInputData(tets);
  c->Update();
  return c->GetOutput();
}

vtkIdType BoundaryTriangles(const int d[3])
{
  const vtkIdType a = d[0] - 1, b = d[1] - 1, c = d[2] - 1;
  return 2 * 2 * (a * b + b * c + a * c);
}

// Counts, positivity, volume and conformity of one structured grid in one mode.
void CheckGrid(const char* name, vtkStructuredGrid* sg, int mode, vtkIdType expectedTets,
  bool checkWithMap)
{
  std::printf("%s, %s tets\n", name, mode == Mode::SIX_TETRAHEDRA ? "six" : "five");
  int dims[3];
  sg->GetDimensions(dims);
  vtkSmartPointer<vtkUnstructuredGrid> tets = Split(sg, mode);
  TETSPAN_CHECK_EQUAL(tets->GetNumberOfCells(), expectedTets);
  TETSPAN_CHECK_EQUAL(tets->GetNumberOfPoints(), sg->GetNumberOfPoints());
  // Points and point arrays are shared with the input, not copied.
  TETSPAN_CHECK(tets->GetPoints() == sg->GetPoints());
  TETSPAN_CHECK(tets->GetPointData()->GetArray("Density") != nullptr);
  TETSPAN_CHECK(
    tets->GetPointData()->GetArray("Density") == sg->GetPointData()->GetArray("Density"));

  const TetStats s = ComputeTetStats(tets);
  TETSPAN_CHECK_EQUAL(s.NonTets, 0);
  TETSPAN_CHECK_EQUAL(s.Negative, 0);
  std::printf("  zero-volume tets: %lld, volume %.12g\n", static_cast<long long>(s.NonPositive),
    s.Volume);
  TETSPAN_CHECK_REL(s.Volume, HexVolumeSum(sg, dims, mode), 1e-9);

  vtkSmartPointer<vtkUnstructuredGrid> connected = Connect(tets);
  TETSPAN_CHECK_EQUAL(GetFieldCount(connected, "TetSpanNonManifoldFaces"), 0);
  TETSPAN_CHECK_EQUAL(GetFieldCount(connected, "TetSpanFlippedTets"), 0);
  // Conforming: the only faces without a neighbour are the two triangles of each boundary quad.
  TETSPAN_CHECK_EQUAL(GetFieldCount(connected, "TetSpanBoundaryFaces"), BoundaryTriangles(dims));
  TETSPAN_CHECK_EQUAL(CountNeighborViolations(connected), 0);
  if (checkWithMap)
  {
    TETSPAN_CHECK_EQUAL(CountMismatchesWithMap(connected), 0);
  }
}

// IBlank values straight from postxyz.bin (header of 3 big-endian int32, X, Y, Z as float32, then
// one int32 per point), independent of the VTK reader.
std::vector<int32_t> ReadRawIBlank(const std::string& path, int dims[3])
{
  std::ifstream in(path, std::ios::binary);
  auto be32 = [&in]() {
    unsigned char b[4] = { 0, 0, 0, 0 };
    in.read(reinterpret_cast<char*>(b), 4);
    return static_cast<int32_t>(
      (uint32_t(b[0]) << 24) | (uint32_t(b[1]) << 16) | (uint32_t(b[2]) << 8) | uint32_t(b[3]));
  };
  for (int d = 0; d < 3; ++d)
  {
    dims[d] = be32();
  }
  const size_t n = static_cast<size_t>(dims[0]) * dims[1] * dims[2];
  in.seekg(12 + 12 * static_cast<std::streamoff>(n));
  std::vector<int32_t> ib(n);
  for (size_t p = 0; p < n; ++p)
  {
    ib[p] = be32();
  }
  return in ? ib : std::vector<int32_t>();
}

size_t CornerId(const int d[3], int i, int j, int k, int c)
{
  return (i + (c & 1)) + size_t(d[0]) * ((j + (c >> 1 & 1)) + size_t(d[1]) * (k + (c >> 2 & 1)));
}

// Hexes (and the points they use) whose 8 corners all satisfy keep(iblank).
template <typename Keep>
void CountKeptHexes(const std::vector<int32_t>& ib, const int d[3], Keep keep, vtkIdType& hexes,
  vtkIdType& points)
{
  std::vector<char> used(ib.size(), 0);
  hexes = 0;
  for (int k = 0; k + 1 < d[2]; ++k)
    for (int j = 0; j + 1 < d[1]; ++j)
      for (int i = 0; i + 1 < d[0]; ++i)
      {
        bool all = true;
        for (int c = 0; c < 8; ++c)
        {
          all = all && keep(ib[CornerId(d, i, j, k, c)]);
        }
        if (all)
        {
          ++hexes;
          for (int c = 0; c < 8; ++c)
          {
            used[CornerId(d, i, j, k, c)] = 1;
          }
        }
      }
  points = 0;
  for (char u : used)
  {
    points += u;
  }
}

void TestLoxPostBlanking(int argc, char* argv[])
{
  std::printf("LOX Post blanking\n");
  const std::string xyz = GetDataPath(argc, argv, "postxyz.bin");
  const std::string q = GetDataPath(argc, argv, "postq.bin");
  int d[3];
  const std::vector<int32_t> ib = ReadRawIBlank(xyz, d);
  TETSPAN_CHECK_EQUAL(ib.size(), 109744);
  if (ib.size() != 109744)
  {
    return;
  }

  // VTK's Plot3D reader hides only points whose IBlank is 0 (Plot3D's "hole"); the post has +1
  // and -1 only, so the reader's blanking keeps every hex.
  vtkSmartPointer<vtkStructuredGrid> sg = ReadPlot3D(xyz, q, true);
  TETSPAN_CHECK(sg != nullptr);
  if (!sg)
  {
    return;
  }
  vtkIdType hexes, points;
  CountKeptHexes(ib, d, [](int32_t v) { return v != 0; }, hexes, points);
  vtkSmartPointer<vtkUnstructuredGrid> tets = Split(sg, Mode::FIVE_TETRAHEDRA);
  TETSPAN_CHECK_EQUAL(tets->GetNumberOfCells(), 5 * hexes);
  TETSPAN_CHECK_EQUAL(tets->GetNumberOfCells(), 513375);
  TETSPAN_CHECK(tets->GetPointData()->GetArray("IBlank") != nullptr);

  // The region the data README calls blanked: IBlank -1. Hide those points through the standard
  // ghost array, as a reader that honours negative IBlank would.
  vtkUnsignedCharArray* ghost = sg->GetPointGhostArray();
  if (!ghost)
  {
    sg->AllocatePointGhostArray();
    ghost = sg->GetPointGhostArray();
  }
  for (vtkIdType p = 0; p < static_cast<vtkIdType>(ib.size()); ++p)
  {
    if (ib[p] < 0)
    {
      ghost->SetValue(p, ghost->GetValue(p) | vtkDataSetAttributes::HIDDENPOINT);
    }
  }
  CountKeptHexes(ib, d, [](int32_t v) { return v > 0; }, hexes, points);
  std::printf("  hexes with 8 points IBlank > 0: %lld (%lld points)\n",
    static_cast<long long>(hexes), static_cast<long long>(points));
  TETSPAN_CHECK(5 * hexes < 513375);
  for (int mode : { Mode::FIVE_TETRAHEDRA, Mode::SIX_TETRAHEDRA })
  {
    const vtkIdType perHex = mode == Mode::SIX_TETRAHEDRA ? 6 : 5;
    vtkSmartPointer<vtkUnstructuredGrid> blanked = Split(sg, mode);
    TETSPAN_CHECK_EQUAL(blanked->GetNumberOfCells(), perHex * hexes);
    TETSPAN_CHECK_EQUAL(blanked->GetNumberOfPoints(), points);
    const TetStats s = ComputeTetStats(blanked);
    TETSPAN_CHECK_EQUAL(s.Negative, 0);
    // Every remaining point is visible and the arrays were compacted with the points.
    vtkDataArray* outIB = blanked->GetPointData()->GetArray("IBlank");
    TETSPAN_CHECK(outIB && outIB->GetNumberOfTuples() == points);
    if (outIB)
    {
      TETSPAN_CHECK(outIB->GetRange(0)[0] > 0);
    }
    vtkUnsignedCharArray* outGhost = blanked->GetPointGhostArray();
    if (outGhost)
    {
      TETSPAN_CHECK(outGhost->GetValueRange(0)[1] == 0);
    }
    vtkSmartPointer<vtkUnstructuredGrid> c = Connect(blanked);
    TETSPAN_CHECK_EQUAL(GetFieldCount(c, "TetSpanNonManifoldFaces"), 0);
    TETSPAN_CHECK_EQUAL(CountNeighborViolations(c), 0);
  }
  // KeepBlankedCells ignores the blanking.
  TETSPAN_CHECK_EQUAL(Split(sg, Mode::FIVE_TETRAHEDRA, nullptr, true)->GetNumberOfCells(), 513375);
  // The reader's grid must not have been modified by the filter.
  TETSPAN_CHECK_EQUAL(sg->GetNumberOfPoints(), 109744);
}

// Blanked points and cells on a small image, counts worked out by hand.
void TestSyntheticBlanking()
{
  std::printf("synthetic blanking\n");
  vtkNew<vtkImageData> image;
  image->SetDimensions(4, 4, 4); // 27 voxels
  vtkNew<vtkFloatArray> values;
  values->SetName("Value");
  values->SetNumberOfValues(64);
  for (vtkIdType p = 0; p < 64; ++p)
  {
    values->SetValue(p, static_cast<float>(p));
  }
  image->GetPointData()->SetScalars(values);
  image->AllocatePointGhostArray();
  image->AllocateCellGhostArray();
  // Corner point (0,0,0) touches one voxel; the centre voxel (1,1,1) is hidden itself.
  image->GetPointGhostArray()->SetValue(0, vtkDataSetAttributes::HIDDENPOINT);
  image->GetCellGhostArray()->SetValue(1 + 3 * (1 + 3 * 1), vtkDataSetAttributes::HIDDENCELL);
  vtkSmartPointer<vtkUnstructuredGrid> tets = Split(image, Mode::FIVE_TETRAHEDRA);
  TETSPAN_CHECK_EQUAL(tets->GetNumberOfCells(), 5 * 25);
  TETSPAN_CHECK_EQUAL(tets->GetNumberOfPoints(), 63); // point 0 is used by no kept voxel
  vtkDataArray* out = tets->GetPointData()->GetArray("Value");
  TETSPAN_CHECK(out && out->GetNumberOfTuples() == 63 && out->GetRange(0)[0] == 1.0);
  vtkUnsignedCharArray* cellGhost = tets->GetCellGhostArray();
  TETSPAN_CHECK(cellGhost == nullptr || cellGhost->GetValueRange(0)[1] == 0);
  TETSPAN_CHECK_EQUAL(ComputeTetStats(tets).Negative, 0);
  TETSPAN_CHECK_REL(ComputeTetStats(tets).Volume, 25.0, 1e-12);
  vtkSmartPointer<vtkUnstructuredGrid> kept = Split(image, Mode::SIX_TETRAHEDRA, nullptr, true);
  TETSPAN_CHECK_EQUAL(kept->GetNumberOfCells(), 6 * 27);
  TETSPAN_CHECK_EQUAL(kept->GetNumberOfPoints(), 64);
  // With KeepBlankedCells the visibility bits are cleared, so nothing stays hidden downstream.
  TETSPAN_CHECK(kept->GetPointGhostArray() == nullptr ||
    kept->GetPointGhostArray()->GetValueRange(0)[1] == 0);
  TETSPAN_CHECK(image->GetPointGhostArray()->GetValue(0) == vtkDataSetAttributes::HIDDENPOINT);
}

void TestImageAndRectilinear()
{
  std::printf("image and rectilinear input\n");
  // A left-handed image (direction matrix with determinant -1) must still give positive tets.
  vtkNew<vtkImageData> image;
  image->SetDimensions(5, 4, 3);
  image->SetSpacing(0.5, 2.0, 1.5);
  image->SetOrigin(-1, 2, 3);
  const double flip[9] = { 1, 0, 0, 0, -1, 0, 0, 0, 1 };
  image->SetDirectionMatrix(flip);
  const double boxVolume = (4 * 0.5) * (3 * 2.0) * (2 * 1.5);
  for (int mode : { Mode::FIVE_TETRAHEDRA, Mode::SIX_TETRAHEDRA })
  {
    vtkSmartPointer<vtkUnstructuredGrid> tets = Split(image, mode);
    TETSPAN_CHECK_EQUAL(tets->GetNumberOfCells(), (mode == Mode::SIX_TETRAHEDRA ? 6 : 5) * 24);
    TETSPAN_CHECK_EQUAL(tets->GetNumberOfPoints(), 60);
    const TetStats s = ComputeTetStats(tets);
    TETSPAN_CHECK_EQUAL(s.NonPositive, 0);
    TETSPAN_CHECK_REL(s.Volume, boxVolume, 1e-12);
    double b[6];
    tets->GetBounds(b);
    TETSPAN_CHECK(b[2] == -4.0 && b[3] == 2.0);
    vtkSmartPointer<vtkUnstructuredGrid> c = Connect(tets);
    TETSPAN_CHECK_EQUAL(
      GetFieldCount(c, "TetSpanBoundaryFaces"), BoundaryTriangles(image->GetDimensions()));
    TETSPAN_CHECK_EQUAL(CountNeighborViolations(c), 0);
  }

  // Rectilinear, non-uniform, with a decreasing x axis (left-handed again).
  vtkNew<vtkRectilinearGrid> rg;
  rg->SetDimensions(4, 3, 3);
  vtkNew<vtkDoubleArray> x, y, z;
  for (double v : { 3.0, 2.5, 1.0, 0.0 })
    x->InsertNextValue(v);
  for (double v : { 0.0, 0.1, 1.1 })
    y->InsertNextValue(v);
  for (double v : { -2.0, 0.0, 0.5 })
    z->InsertNextValue(v);
  rg->SetXCoordinates(x);
  rg->SetYCoordinates(y);
  rg->SetZCoordinates(z);
  vtkNew<vtkDoubleArray> scalar;
  scalar->SetName("s");
  scalar->SetNumberOfValues(36);
  for (vtkIdType p = 0; p < 36; ++p)
  {
    scalar->SetValue(p, 0.5 * p);
  }
  rg->GetPointData()->AddArray(scalar);
  vtkSmartPointer<vtkUnstructuredGrid> tets = Split(rg, Mode::FIVE_TETRAHEDRA);
  TETSPAN_CHECK_EQUAL(tets->GetNumberOfCells(), 5 * 12);
  const TetStats s = ComputeTetStats(tets);
  TETSPAN_CHECK_EQUAL(s.NonPositive, 0);
  TETSPAN_CHECK_REL(s.Volume, 3.0 * 1.1 * 2.5, 1e-12);
  vtkDataArray* out = tets->GetPointData()->GetArray("s");
  TETSPAN_CHECK(out == scalar.GetPointer());
  // Point 5 is (i=1, j=1, k=0) = (2.5, 0.1, -2).
  double p[3];
  tets->GetPoint(5, p);
  TETSPAN_CHECK(p[0] == 2.5 && p[1] == 0.1 && p[2] == -2.0);
}

void TestMultiBlock(vtkStructuredGrid* fin, vtkStructuredGrid* comb)
{
  std::printf("multiblock input\n");
  vtkNew<vtkMultiBlockDataSet> mb;
  mb->SetNumberOfBlocks(3);
  mb->SetBlock(0, fin);
  mb->SetBlock(1, nullptr); // empty slots are skipped
  mb->SetBlock(2, comb);
  vtkSmartPointer<vtkUnstructuredGrid> tets = Split(mb, Mode::FIVE_TETRAHEDRA);
  TETSPAN_CHECK_EQUAL(tets->GetNumberOfCells(), 187395 + 215040);
  TETSPAN_CHECK_EQUAL(tets->GetNumberOfPoints(), 40960 + 47025);
  vtkDataArray* density = tets->GetPointData()->GetArray("Density");
  TETSPAN_CHECK(density && density->GetNumberOfTuples() == 40960 + 47025);
  if (density)
  {
    // Second block's first point keeps its value.
    TETSPAN_CHECK(
      density->GetTuple1(40960) == comb->GetPointData()->GetArray("Density")->GetTuple1(0));
    TETSPAN_CHECK(density->GetTuple1(7) == fin->GetPointData()->GetArray("Density")->GetTuple1(7));
  }
  const TetStats s = ComputeTetStats(tets);
  TETSPAN_CHECK_EQUAL(s.Negative, 0);
  int df[3], dc[3];
  fin->GetDimensions(df);
  comb->GetDimensions(dc);
  TETSPAN_CHECK_REL(s.Volume,
    HexVolumeSum(fin, df, Mode::FIVE_TETRAHEDRA) + HexVolumeSum(comb, dc, Mode::FIVE_TETRAHEDRA),
    1e-9);
  vtkSmartPointer<vtkUnstructuredGrid> c = Connect(tets);
  // Two separate grids: each one's boundary, no shared faces.
  TETSPAN_CHECK_EQUAL(
    GetFieldCount(c, "TetSpanBoundaryFaces"), BoundaryTriangles(df) + BoundaryTriangles(dc));
  TETSPAN_CHECK_EQUAL(CountNeighborViolations(c), 0);
}

/// The tets of a grid as sets of their vertices' coordinates (order-free), for comparing splits.
std::set<std::array<double, 12>> TetsByCoordinates(vtkUnstructuredGrid* tets)
{
  std::set<std::array<double, 12>> out;
  for (vtkIdType c = 0; c < tets->GetNumberOfCells(); ++c)
  {
    std::array<std::array<double, 3>, 4> v;
    for (int k = 0; k < 4; ++k)
    {
      tets->GetPoint(tets->GetCell(c)->GetPointId(k), v[k].data());
    }
    std::sort(v.begin(), v.end());
    std::array<double, 12> key;
    for (int k = 0; k < 12; ++k)
    {
      key[k] = v[k / 3][k % 3];
    }
    out.insert(key);
  }
  return out;
}

/// Pieces of the Blunt Fin with odd and even extent origins (vtkExtractGrid keeps the whole
/// grid's indices, as a parallel reader's pieces do): in five-tet mode their tets together are
/// the whole grid's, so the faces between pieces match (the split's parity is global).
void TestPieces(vtkStructuredGrid* fin)
{
  const auto whole = TetsByCoordinates(Split(fin, Mode::FIVE_TETRAHEDRA));
  int ext[6];
  fin->GetExtent(ext);
  const int cuts[3] = { ext[0], 13, ext[1] }; // 13: the second piece starts at an odd index
  std::set<std::array<double, 12>> pieces;
  size_t total = 0;
  for (int p = 0; p < 2; ++p)
  {
    vtkNew<vtkExtractGrid> extract;
    extract->SetInputData(fin);
    extract->SetVOI(cuts[p], cuts[p + 1], ext[2], ext[3], ext[4], ext[5]);
    extract->Update();
    const auto tets = TetsByCoordinates(Split(extract->GetOutput(), Mode::FIVE_TETRAHEDRA));
    total += tets.size();
    pieces.insert(tets.begin(), tets.end());
  }
  std::printf("pieces: %zu tets, %zu distinct, whole grid %zu\n", total, pieces.size(),
    whole.size());
  TETSPAN_CHECK(total == whole.size());
  TETSPAN_CHECK(pieces == whole);
}

void TestProgressAndAbort(vtkStructuredGrid* fin)
{
  std::printf("progress and abort\n");
  vtkNew<vtkTetSpanStructuredToTetrahedra> f;
  f->SetInputData(fin);
  int calls = 0;
  double last = -1.0;
  bool monotonic = true;
  vtkNew<vtkCallbackCommand> progress;
  struct State
  {
    int* Calls;
    double* Last;
    bool* Monotonic;
    bool Abort;
  } state{ &calls, &last, &monotonic, false };
  progress->SetClientData(&state);
  progress->SetCallback([](vtkObject* caller, unsigned long, void* client, void* callData) {
    State* st = static_cast<State*>(client);
    const double v = *static_cast<double*>(callData);
    ++*st->Calls;
    *st->Monotonic = *st->Monotonic && v >= *st->Last;
    *st->Last = v;
    if (st->Abort && v > 0.2)
    {
      vtkAlgorithm::SafeDownCast(caller)->SetAbortExecute(1);
    }
  });
  f->AddObserver(vtkCommand::ProgressEvent, progress);
  f->Update();
  TETSPAN_CHECK(calls >= 5);
  TETSPAN_CHECK(monotonic);
  TETSPAN_CHECK(last == 1.0);
  TETSPAN_CHECK_EQUAL(f->GetOutput()->GetNumberOfCells(), 187395);

  state.Abort = true;
  f->SetNumberOfThreads(1); // a new MTime forces a new execution
  f->Update();
  TETSPAN_CHECK_EQUAL(f->GetOutput()->GetNumberOfCells(), 0);
  state.Abort = false;
  f->SetAbortExecute(0);
  f->SetNumberOfThreads(2);
  f->Update();
  TETSPAN_CHECK_EQUAL(f->GetOutput()->GetNumberOfCells(), 187395);
}

void TestBadInput()
{
  std::printf("bad input\n");
  vtkNew<ErrorCounter> errors;

  vtkNew<vtkStructuredGrid> empty;
  vtkSmartPointer<vtkUnstructuredGrid> out = Split(empty, Mode::FIVE_TETRAHEDRA, errors);
  TETSPAN_CHECK(errors->Errors == 1);
  TETSPAN_CHECK(errors->LastMessage.find("no points") != std::string::npos);
  TETSPAN_CHECK_EQUAL(out->GetNumberOfCells(), 0);
  TETSPAN_CHECK_EQUAL(out->GetNumberOfPoints(), 0);

  // A 2-D grid (one layer of points).
  errors->Reset();
  vtkNew<vtkStructuredGrid> flat;
  flat->SetDimensions(4, 3, 1);
  vtkNew<vtkPoints> flatPts;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i)
      flatPts->InsertNextPoint(i, j, 0);
  flat->SetPoints(flatPts);
  out = Split(flat, Mode::FIVE_TETRAHEDRA, errors);
  TETSPAN_CHECK(errors->Errors == 1);
  TETSPAN_CHECK(errors->LastMessage.find("4 x 3 x 1") != std::string::npos);
  TETSPAN_CHECK_EQUAL(out->GetNumberOfCells(), 0);

  // NaN coordinates.
  errors->Reset();
  vtkNew<vtkStructuredGrid> nanGrid;
  nanGrid->SetDimensions(2, 2, 2);
  vtkNew<vtkPoints> nanPts;
  for (int p = 0; p < 8; ++p)
    nanPts->InsertNextPoint(
      p & 1, (p >> 1) & 1, p == 5 ? std::numeric_limits<double>::quiet_NaN() : (p >> 2) & 1);
  nanGrid->SetPoints(nanPts);
  out = Split(nanGrid, Mode::SIX_TETRAHEDRA, errors);
  TETSPAN_CHECK(errors->Errors == 1);
  TETSPAN_CHECK(errors->LastMessage.find("non-finite") != std::string::npos);
  TETSPAN_CHECK_EQUAL(out->GetNumberOfCells(), 0);

  // A multiblock with a leaf of the wrong type.
  errors->Reset();
  vtkNew<vtkMultiBlockDataSet> mb;
  vtkNew<vtkPolyData> poly;
  vtkNew<vtkPoints> polyPts;
  polyPts->InsertNextPoint(0, 0, 0);
  poly->SetPoints(polyPts);
  mb->SetBlock(0, poly);
  out = Split(mb, Mode::FIVE_TETRAHEDRA, errors);
  TETSPAN_CHECK(errors->Errors == 1);
  TETSPAN_CHECK(errors->LastMessage.find("vtkPolyData") != std::string::npos);
  TETSPAN_CHECK_EQUAL(out->GetNumberOfCells(), 0);

  // An empty multiblock.
  errors->Reset();
  vtkNew<vtkMultiBlockDataSet> none;
  out = Split(none, Mode::FIVE_TETRAHEDRA, errors);
  TETSPAN_CHECK(errors->Errors == 1);
  TETSPAN_CHECK_EQUAL(out->GetNumberOfCells(), 0);
}

} // namespace

int TestTetSpanStructuredToTetrahedra(int argc, char* argv[])
{
  vtkSmartPointer<vtkStructuredGrid> fin = ReadPlot3D(GetDataPath(argc, argv, "bluntfinxyz.bin"),
    GetDataPath(argc, argv, "bluntfinq.bin"), false);
  vtkSmartPointer<vtkStructuredGrid> comb = ReadPlot3D(
    GetDataPath(argc, argv, "combxyz.bin"), GetDataPath(argc, argv, "combq.bin"), false);
  vtkSmartPointer<vtkStructuredGrid> post = ReadPlot3D(
    GetDataPath(argc, argv, "postxyz.bin"), GetDataPath(argc, argv, "postq.bin"), false);
  TETSPAN_CHECK(fin && comb && post);
  if (!fin || !comb || !post)
  {
    return tetspan_test::TestResult("TestTetSpanStructuredToTetrahedra");
  }
  TETSPAN_CHECK_EQUAL(fin->GetNumberOfPoints(), 40960);

  CheckGrid("Blunt Fin", fin, Mode::FIVE_TETRAHEDRA, 187395, true);
  CheckGrid("Blunt Fin", fin, Mode::SIX_TETRAHEDRA, 224874, false);
  CheckGrid("Combustor", comb, Mode::FIVE_TETRAHEDRA, 215040, false);
  CheckGrid("Combustor", comb, Mode::SIX_TETRAHEDRA, 258048, false);
  CheckGrid("LOX Post", post, Mode::FIVE_TETRAHEDRA, 513375, false);
  CheckGrid("LOX Post", post, Mode::SIX_TETRAHEDRA, 616050, false);

  TestLoxPostBlanking(argc, argv);
  TestSyntheticBlanking();
  TestImageAndRectilinear();
  TestMultiBlock(fin, comb);
  TestPieces(fin);
  TestProgressAndAbort(fin);
  TestBadInput();
  return tetspan_test::TestResult("TestTetSpanStructuredToTetrahedra");
}
