// SPDX-License-Identifier: BSD-3-Clause
// Plain VTK C++ example: NASA Blunt Fin (Plot3D) -> vtkTetSpanStructuredToTetrahedra ->
// vtkTetSpanVolumeMapper, rendered offscreen into a PNG; prints the mapper's statistics.
//
//   TetSpanPlot3DRender <xyz.bin> <q.bin> <out.png> [algorithm 0..5] [size]
#include "vtkColorTransferFunction.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiBlockPLOT3DReader.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkCamera.h"
#include "vtkTetSpanStructuredToTetrahedra.h"
#include "vtkTetSpanVolumeMapper.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"

#include <cstdio>
#include <cstdlib>

int main(int argc, char* argv[])
{
  if (argc < 4)
  {
    std::fprintf(stderr, "usage: %s xyz.bin q.bin out.png [algorithm 0..5] [size]\n", argv[0]);
    return EXIT_FAILURE;
  }
  const int algorithm = argc > 4 ? std::atoi(argv[4]) : vtkTetSpanVolumeMapper::AUTO;
  const int size = argc > 5 ? std::atoi(argv[5]) : 600;

  // Reader settings of Testing/Data/README.md (binary, big-endian, single grid, density).
  vtkNew<vtkMultiBlockPLOT3DReader> reader;
  reader->SetXYZFileName(argv[1]);
  reader->SetQFileName(argv[2]);
  reader->SetBinaryFile(1);
  reader->SetMultiGrid(0);
  reader->SetHasByteCount(0);
  reader->SetByteOrderToBigEndian();
  reader->SetIBlanking(0);
  reader->SetTwoDimensionalGeometry(0);
  reader->SetForceRead(1);
  reader->SetScalarFunctionNumber(100);

  vtkNew<vtkTetSpanStructuredToTetrahedra> tets;
  tets->SetInputConnection(reader->GetOutputPort());
  tets->Update();
  vtkUnstructuredGrid* grid = vtkUnstructuredGrid::SafeDownCast(tets->GetOutputDataObject(0));
  if (!grid || !grid->GetPointData()->GetArray("Density"))
  {
    std::fprintf(stderr, "cannot read %s / %s\n", argv[1], argv[2]);
    return EXIT_FAILURE;
  }
  grid->GetPointData()->SetActiveScalars("Density");
  double range[2];
  grid->GetPointData()->GetScalars()->GetRange(range);

  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(range[0], 0.23, 0.30, 0.75);
  color->AddRGBPoint(0.5 * (range[0] + range[1]), 0.87, 0.87, 0.87);
  color->AddRGBPoint(range[1], 0.71, 0.02, 0.15);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(range[0], 0.0);
  opacity->AddPoint(range[0] + 0.18 * (range[1] - range[0]), 0.02);
  opacity->AddPoint(range[1], 1.0);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(0.3);

  vtkNew<vtkTetSpanVolumeMapper> mapper;
  mapper->SetInputData(grid);
  mapper->SetAlgorithm(algorithm);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);

  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  renderer->SetBackground(0.1, 0.1, 0.15);
  renderer->ResetCamera();
  renderer->GetActiveCamera()->Azimuth(-35.0);
  renderer->GetActiveCamera()->Elevation(25.0);
  renderer->ResetCamera();
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(size, size);
  window->AddRenderer(renderer);
  window->Render();

  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->ReadFrontBufferOff();
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(argv[3]);
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  std::printf("%s\n", mapper->GetLastStatisticsAsJSON());
  return mapper->GetLastNumberOfIntersections() > 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
