// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanRenderTransferFunction.h
 * @brief tetspan-render's transfer functions: the default one or a ParaView colormap preset,
 * as the VTK functions that the VTK mappers get and as the core's TransferFunction built from
 * them, so that both renderers see the same nodes.
 */
#ifndef TetSpanRenderTransferFunction_h
#define TetSpanRenderTransferFunction_h

#include "TetSpanTransferFunction.h"

#include "vtkColorTransferFunction.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"

#include <string>

namespace tetspan
{
namespace tools
{
struct RenderToolOptions;

/// Attenuation of the default (and preset) transfer function: tau = S * Gain * opacity / D.
constexpr double DefaultOpacityGain = 40.0;

struct RenderTransferFunctions
{
  vtkNew<vtkColorTransferFunction> Color;
  vtkNew<vtkPiecewiseFunction> Opacity; ///< node values are tau per world unit
  tetspan::TransferFunction Core;
  std::string Description; ///< "default", or the preset file and its name
};

/// Fills `out` for the scalar range and the bounding-box diagonal D (--tf, --tf-absolute,
/// --opacity-scale).
bool BuildTransferFunctions(const RenderToolOptions& o, const double range[2], double diagonal,
  RenderTransferFunctions& out, std::string* error);

} // namespace tools
} // namespace tetspan

#endif
