// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanRenderOptions.h
 * @brief tetspan-render's command line: the options, their parser and the usage text, both
 * generated from one table of flags (TetSpanRenderOptions.cxx).
 */
#ifndef TetSpanRenderOptions_h
#define TetSpanRenderOptions_h

#include "TetSpanTransferFunction.h"
#include "TetSpanTypes.h"

#include <cstdio>
#include <string>

namespace tetspan
{
namespace tools
{

/// VTK's unstructured-grid volume mappers that --algorithm vtk-* selects.
enum class VTKMapper
{
  None,                ///< the TetSpan core renders
  Bunyk,               ///< vtk-bunyk: ray caster, default integrator
  BunykLinear,         ///< vtk-bunyk-linear: ray caster, vtkUnstructuredGridLinearRayIntegrator
  ZSweep,              ///< vtk-zsweep
  ProjectedTetrahedra, ///< vtk-pt
};

struct RenderToolOptions
{
  std::string Input, Xyz, Q, Scalar, TfFile, Out, Stats;
  bool IBlanking = false;
  bool TfAbsolute = false;
  double TfTolerance = tetspan::DefaultTransferFunctionTolerance; ///< --tf-tolerance
  int Tetrahedra = 5;
  int Refine = 1;    ///< --refine R: structured grid refined R times per axis before splitting
  int Synthetic = 0; ///< --synthetic N: generated N^3-point curvilinear grid
  bool Dissect = false;
  bool MeltingCellsSec = false;
  bool MeltingCellsNoCache = false;
  bool MeltingCellsLifo = false;
  bool MeltingCellsScalar = false;
  bool MeltingCellsAvx2 = false;
  int MeltingCellsTileRows = 0;
  std::string Algorithm = "koyamada"; ///< as given: a core key or a vtk-* mapper name
  tetspan::Algorithm Method = tetspan::Algorithm::Koyamada;
  VTKMapper Mapper = VTKMapper::None;
  int Width = 600, Height = 600;
  double View[3] = { 0, 0, 0 };
  bool Crop = false;      ///< --crop given
  double CropBounds[6] = { 0, 0, 0, 0, 0, 0 }; ///< --crop: world box rays are integrated in
  double Perspective = 0.0;
  std::string SamplingText = "midpoint";
  tetspan::SamplingMode Sampling = tetspan::SamplingMode::MidPoint;
  double SampleDistance = 0.0;
  double OpacityScale = 1.0;
  double Ert = 0.99;
  int Threads = 0;
  bool ScanlineScreen = false;
  int Repeat = 1;
  double Orbit = 0.0;     ///< --orbit: degrees the camera turns before each timed frame
  int TfEdits = 0;        ///< --tf-edits
  std::string Interleave; ///< --interleave: a second core algorithm, frame by frame
  tetspan::Algorithm InterleaveMethod = tetspan::Algorithm::Koyamada;
  double CrossingCacheMB = 512.0; ///< --crossing-cache
  bool VTKPixelConvention = false;
  std::string CostFile;      ///< H-SBRC cost model to use (--cost)
  std::string CalibrateFile; ///< fit the cost model here and write it (--calibrate)

  bool IsVTK() const { return this->Mapper != VTKMapper::None; }
};

/// Returns 0 on success, 2 (with a message on stderr) on bad usage, -1 when --help or --version
/// was printed.
int ParseRenderToolArguments(int argc, char* argv[], RenderToolOptions& o);

/// The --help text.
void PrintRenderToolUsage(FILE* f);

} // namespace tools
} // namespace tetspan

#endif
