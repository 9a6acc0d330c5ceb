// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanTestUtilities.h
 * @brief Shared helpers of the VTK-level tests: arguments, Plot3D reading, error capture and
 * tet-mesh measurements. The check macros are TetSpanTestChecks.h (Testing/Core).
 *
 * The tests are run as `TetSpanCxxTests <Name> -D <data dir> -T <temp dir> -V <baseline>`.
 */
#ifndef TetSpanTestUtilities_h
#define TetSpanTestUtilities_h

#include "TetSpanTestChecks.h" // the check macros of every C++ test

#include "vtkCommand.h"
#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <string>

class vtkObject;
class vtkStructuredGrid;
class vtkUnstructuredGrid;

namespace tetspan_testing
{

/// Value following `flag` (e.g. "-D") on the command line, or "" when absent.
std::string GetArgument(int argc, char* argv[], const char* flag);
/// `<data dir>/file`, the data dir coming from `-D`.
std::string GetDataPath(int argc, char* argv[], const char* file);
/// The temporary output dir from `-T` ("." when absent).
std::string GetTempDir(int argc, char* argv[]);
/// The baseline image from `-V` ("" when absent).
std::string GetBaselinePath(int argc, char* argv[]);

/**
 * Reads a single-grid Plot3D pair with the settings of Testing/Data/README.md (binary, big-endian,
 * no byte counts, no multigrid, ForceRead) and scalar function 100 (Density). q may be empty.
 * Returns the grid of block 0, or nullptr on failure.
 */
vtkSmartPointer<vtkStructuredGrid> ReadPlot3D(
  const std::string& xyz, const std::string& q, bool iblanking);

/// Counts the ErrorEvent / WarningEvent invocations of the objects it observes.
class ErrorCounter : public vtkCommand
{
public:
  static ErrorCounter* New() { return new ErrorCounter; }
  void Execute(vtkObject*, unsigned long event, void* callData) override;
  /// Observes errors and warnings of obj.
  void Watch(vtkObject* obj);
  void Reset();
  int Errors = 0;
  int Warnings = 0;
  std::string LastMessage;
};

/// Summary of a tet grid: counts and volumes computed with det[p1-p0, p2-p0, p3-p0] / 6.
struct TetStats
{
  vtkIdType NumTets = 0;
  vtkIdType NonTets = 0;     ///< cells that are not VTK_TETRA
  vtkIdType NonPositive = 0; ///< tets with volume <= 0
  vtkIdType Negative = 0;    ///< tets with volume < 0
  double Volume = 0.0;       ///< signed sum
  double AbsVolume = 0.0;
};
TetStats ComputeTetStats(vtkUnstructuredGrid* grid);

/**
 * Checks the TetSpanNeighbors / TetSpanNeighborFaces arrays: every neighbour relation is
 * symmetric and names a face with the same three points. Returns the number of violations
 * (-1 when the arrays are missing).
 */
vtkIdType CountNeighborViolations(vtkUnstructuredGrid* grid);

/**
 * Independent face matching with a std::map on sorted point triples: returns the number of tet
 * faces whose TetSpanNeighbors entry disagrees with it (-1 when the arrays are missing).
 */
vtkIdType CountMismatchesWithMap(vtkUnstructuredGrid* grid);

/// Integer value of a one-tuple field-data array, or -1 when absent.
vtkIdType GetFieldCount(vtkUnstructuredGrid* grid, const char* name);

} // namespace tetspan_testing

#endif
