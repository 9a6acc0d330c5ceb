// SPDX-License-Identifier: BSD-3-Clause
// tetspan-bench-adjacency [-D <data dir>]: LOX Post tetrahedralization and face adjacency timings
// (median of 5 runs): TetSpan's filters and BuildTetAdjacency against vtkDataSetTriangleFilter and
// vtkUnstructuredGrid::GetCellNeighbors.
#include "TetSpanTopology.h"
#include "vtkTetSpanStructuredToTetrahedra.h"
#include "vtkTetSpanTetrahedralConnectivity.h"

#include "vtkCellArray.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiBlockPLOT3DReader.h"
#include "vtkNew.h"
#include "vtkSmartPointer.h"
#include "vtkStructuredGrid.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace
{
double MedianSeconds(int runs, const std::function<void()>& work)
{
  std::vector<double> t;
  for (int r = 0; r < runs; ++r)
  {
    const auto start = std::chrono::steady_clock::now();
    work();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}
}

int main(int argc, char* argv[])
{
  std::string dir = TETSPAN_DATA_DIR;
  for (int i = 1; i + 1 < argc; ++i)
  {
    if (std::strcmp(argv[i], "-D") == 0)
    {
      dir = argv[i + 1];
    }
  }
  vtkNew<vtkMultiBlockPLOT3DReader> reader;
  reader->SetXYZFileName((dir + "/postxyz.bin").c_str());
  reader->SetQFileName((dir + "/postq.bin").c_str());
  reader->SetBinaryFile(1);
  reader->SetMultiGrid(0);
  reader->SetHasByteCount(0);
  reader->SetByteOrderToBigEndian();
  reader->SetIBlanking(0);
  reader->SetForceRead(1);
  reader->SetScalarFunctionNumber(100);
  reader->Update();
  vtkStructuredGrid* grid = vtkStructuredGrid::SafeDownCast(reader->GetOutput()->GetBlock(0));
  if (!grid)
  {
    std::fprintf(stderr, "cannot read the LOX Post from %s\n", dir.c_str());
    return 1;
  }
  const int hw = static_cast<int>(std::thread::hardware_concurrency());
  const int runs = 5;
  std::printf("LOX Post: %lld points, %lld hexes; %d hardware threads; median of %d runs\n",
    static_cast<long long>(grid->GetNumberOfPoints()),
    static_cast<long long>(grid->GetNumberOfCells()), hw, runs);

  vtkSmartPointer<vtkUnstructuredGrid> tets;
  for (int threads : { 1, 0 })
  {
    const double t = MedianSeconds(runs, [&]() {
      vtkNew<vtkTetSpanStructuredToTetrahedra> f;
      f->SetNumberOfThreads(threads);
      f->SetInputData(grid);
      f->Update();
      tets = f->GetOutput();
    });
    std::printf("vtkTetSpanStructuredToTetrahedra (5 tets, %s): %8.4f s  -> %lld tets\n",
      threads == 1 ? "1 thread  " : "all threads", t,
      static_cast<long long>(tets->GetNumberOfCells()));
  }
  {
    vtkSmartPointer<vtkUnstructuredGrid> vtkTets;
    const double t = MedianSeconds(runs, [&]() {
      vtkNew<vtkDataSetTriangleFilter> f;
      f->SetInputData(grid);
      f->Update();
      vtkTets = f->GetOutput();
    });
    std::printf("vtkDataSetTriangleFilter (VTK, serial):          %8.4f s  -> %lld tets\n", t,
      static_cast<long long>(vtkTets->GetNumberOfCells()));
  }

  const int64_t numTets = tets->GetNumberOfCells();
  const int64_t numPoints = tets->GetNumberOfPoints();
  std::vector<int64_t> conn(4 * numTets);
  {
    vtkNew<vtkIdTypeArray> c;
    c->DeepCopy(tets->GetCells()->GetConnectivityArray());
    for (int64_t i = 0; i < 4 * numTets; ++i)
    {
      conn[i] = c->GetValue(i);
    }
  }
  std::vector<int64_t> nb(4 * numTets);
  std::vector<uint8_t> nf(4 * numTets);
  tetspan::AdjacencyReport report;
  for (int threads : { 1, 0 })
  {
    const double t = MedianSeconds(runs, [&]() {
      report = tetspan::BuildTetAdjacency<int64_t>(
        conn.data(), numTets, numPoints, nb.data(), nf.data(), threads);
    });
    std::printf("tetspan::BuildTetAdjacency (%s):            %8.4f s  (%lld interior, %lld "
                "boundary, %lld non-manifold faces)\n",
      threads == 1 ? "1 thread  " : "all threads", t, static_cast<long long>(report.InteriorFaces),
      static_cast<long long>(report.BoundaryFaces),
      static_cast<long long>(report.NonManifoldFaces));
  }
  {
    const double t = MedianSeconds(runs, [&]() {
      vtkNew<vtkTetSpanTetrahedralConnectivity> f;
      f->SetInputData(tets);
      f->Update();
    });
    std::printf("vtkTetSpanTetrahedralConnectivity (whole filter): %8.4f s\n", t);
  }

  // VTK's route: BuildLinks, then GetCellNeighbors for every face. Too slow for 5 full runs, so
  // it is timed on the first tets and extrapolated linearly.
  {
    // Links are built once per grid, so every run gets its own copy made beforehand.
    std::vector<vtkSmartPointer<vtkUnstructuredGrid>> copies;
    for (int r = 0; r < runs; ++r)
    {
      copies.push_back(vtkSmartPointer<vtkUnstructuredGrid>::New());
      copies.back()->DeepCopy(tets);
    }
    int next = 0;
    const double links = MedianSeconds(runs, [&]() { copies[next++]->BuildLinks(); });
    tets->BuildLinks();
    const vtkIdType subset = std::min<vtkIdType>(50000, numTets);
    static const int faces[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
    vtkNew<vtkIdList> facePts, cellIds;
    facePts->SetNumberOfIds(3);
    vtkIdType found = 0;
    const double t = MedianSeconds(runs, [&]() {
      found = 0;
      for (vtkIdType c = 0; c < subset; ++c)
      {
        for (const auto& f : faces)
        {
          for (int v = 0; v < 3; ++v)
          {
            facePts->SetId(v, conn[4 * c + f[v]]);
          }
          tets->GetCellNeighbors(c, facePts, cellIds);
          found += cellIds->GetNumberOfIds();
        }
      }
    });
    std::printf("vtkUnstructuredGrid::BuildLinks:                 %8.4f s\n", links);
    std::printf("vtkUnstructuredGrid::GetCellNeighbors, %lld of %lld tets: %8.4f s, "
                "extrapolated to all: %8.4f s (+ BuildLinks)\n",
      static_cast<long long>(subset), static_cast<long long>(numTets), t,
      t * static_cast<double>(numTets) / subset);
  }
  return 0;
}
