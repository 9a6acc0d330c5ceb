// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanSBRC.h
 * @brief Span-Buffer Ray Casting and Hybrid SBRC (thesis 3.3-3.4): the frame entry point.
 */
#ifndef TetSpanSBRC_h
#define TetSpanSBRC_h

#include "TetSpanAlgorithms.h"

namespace tetspan
{

enum class SBRCVariant
{
  SBRC,                  ///< every touched cell is activated
  HybridExactArea,       ///< H-SBRC, area = half the sum of the projected face areas
  HybridBoundingBoxArea  ///< H-SBRC, area = half the projected bounding box
};

void RenderFrameSBRC(FrameContext& frame, SBRCVariant variant, const HybridCost& cost);

} // namespace tetspan

#endif
