// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanRenderer.h
 * @brief Entry point of the VTK-free core: mesh + scalars + camera + transfer function -> RGBA.
 *
 * The renderer owns its thread pool and the caches that survive between frames: the mesh and its
 * adjacency (until the caller replaces it), the scalars (until they change), and per-frame
 * scratch buffers, so a transfer-function change re-renders without any preprocessing and a
 * camera change redoes only the vertex projection and the Screen.
 */
#ifndef TetSpanRenderer_h
#define TetSpanRenderer_h

#include "TetSpanScene.h"
#include "TetSpanTransferFunction.h"
#include "TetSpanTypes.h"

#include <cstdint>
#include <memory>
#include <string>

namespace tetspan
{

/**
 * The renderer: one per view. Everything it keeps between frames (the mesh's adjacency, the
 * projection, Auto's timings, the crossing cache, each algorithm's own caches and scratch) is
 * per instance; two renderers share nothing.
 */
class Renderer
{
public:
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Replaces the mesh (topology cache). Scalars must be set again.
  void SetMesh(std::shared_ptr<const Mesh> mesh);
  const Mesh* GetMesh() const;

  /// Point scalars (NumPoints values) or cell scalars (NumTets values). NaN and +-Inf are
  /// transparent: every segment touching such a value contributes nothing.
  bool SetScalars(const double* values, int64_t count, bool cellScalars, std::string* error);

  /// Renders one frame. Returns false (and sets error) on invalid input; the image is then
  /// cleared to transparent black.
  bool Render(const Camera& camera, const TransferFunction& tf, const RenderOptions& options,
    Image& image, RenderStatistics& stats, std::string* error);

private:
  struct Internals;
  std::unique_ptr<Internals> Internal;
};

/**
 * Measures H-SBRC's cost model on this machine, as the thesis did (least squares over
 * instrumented renders): the scene is rendered on one thread with Koyamada and with SBRC, with
 * the time dissection on, at 0.5, 1, 1.5 and 2 times the camera's image size. Delta is T_I per
 * exit test counted two per intersection (Eq. 10), Kappa T_CA per activated cell, and Lambda, Mu
 * the least-squares fit of T_SC + T_I' = Lambda I + Mu H over the sizes. A report of the fit is
 * appended to `report` when given.
 */
HybridCost CalibrateHybridCost(Renderer& renderer, const Camera& camera,
  const TransferFunction& tf, const RenderOptions& options, std::string* report);

} // namespace tetspan

#endif
