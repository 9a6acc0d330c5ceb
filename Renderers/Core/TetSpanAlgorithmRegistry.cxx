// SPDX-License-Identifier: BSD-3-Clause
// The registry of frame algorithms: one factory per line of TETSPAN_FRAME_ALGORITHMS, each
// defined in its algorithm's file.
#include "TetSpanFrameAlgorithm.h"

namespace tetspan
{

#define TETSPAN_DECLARE_FACTORY(id, value, key, label, help)                                     \
  std::unique_ptr<FrameAlgorithm> Create##id##Algorithm();
TETSPAN_FRAME_ALGORITHMS(TETSPAN_DECLARE_FACTORY)
#undef TETSPAN_DECLARE_FACTORY

std::unique_ptr<FrameAlgorithm> CreateFrameAlgorithm(Algorithm a)
{
  switch (a)
  {
#define TETSPAN_CREATE(id, value, key, label, help)                                              \
  case Algorithm::id:                                                                            \
    return Create##id##Algorithm();
    TETSPAN_FRAME_ALGORITHMS(TETSPAN_CREATE)
#undef TETSPAN_CREATE
    default:
      return nullptr;
  }
}

} // namespace tetspan
