// SPDX-License-Identifier: BSD-3-Clause
// tetspan-render: renders a tetrahedral grid (or a tetrahedralized Plot3D grid) with the TetSpan
// core directly (no window, no X), or with VTK's own unstructured-grid volume mappers offscreen
// for comparison, with the same mesh, scalars, transfer function and camera. See --help for the
// options (TetSpanRenderOptionTable.cxx) and the default transfer function.
#include "TetSpanRenderBackends.h"
#include "TetSpanRenderOptions.h"
#include "TetSpanRenderReport.h"
#include "TetSpanRenderScene.h"
#include "TetSpanRenderTransferFunction.h"
#include "TetSpanToolsImage.h"

#include <cstdio>
#include <string>

using namespace tetspan::tools;

namespace
{
int Fail(const std::string& why)
{
  std::fprintf(stderr, "tetspan-render: %s\n", why.c_str());
  return 1;
}
}

int main(int argc, char* argv[])
{
  RenderToolOptions o;
  const int parsed = ParseRenderToolArguments(argc, argv, o);
  if (parsed != 0)
  {
    return parsed < 0 ? 0 : parsed;
  }
  std::string error;
  RenderScene scene;
  if (!LoadScene(o, scene, &error))
  {
    return Fail(error);
  }
  const MemorySample loaded = ReadMemory();
  RenderTransferFunctions tf;
  if (!BuildTransferFunctions(o, scene.Scalars.Range, scene.Diagonal, tf, &error))
  {
    return Fail(error);
  }
  const tetspan::Camera camera = tetspan::Camera::Orbit(scene.WorldBounds, o.View[0], o.View[1],
    o.View[2], o.Width, o.Height, o.Perspective);
  RunResult result;
  const bool rendered = o.IsVTK() ? RenderWithVTK(o, scene, tf, camera, result, &error)
                                  : RenderWithCore(o, scene, tf.Core, camera, result, &error);
  if (!rendered)
  {
    return Fail(error);
  }
  PrintSummary(o, scene, result);
  if (!o.Out.empty() && !WriteImage(o.Out, o.Width, o.Height, result.RGBA.data(), &error))
  {
    return Fail(error);
  }
  if (!o.Stats.empty() && !WriteStats(o.Stats, o, scene, tf, loaded, result, &error))
  {
    return Fail(error);
  }
  return 0;
}
