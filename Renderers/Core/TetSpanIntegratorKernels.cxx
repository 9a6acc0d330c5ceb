// SPDX-License-Identifier: BSD-3-Clause
// The Exact integrator's batches of thin pieces four at a time (ThinPiecesAvx2). This file alone
// is compiled for AVX2 (without FMA and with no contraction: CMakeLists.txt), so each lane
// rounds as ThinPieces' do, bit for bit; SegmentIntegrator calls it only where CpuHasAvx2().
// Only ThinPiecesAvx2 leaves it: a header's inline function that this file emitted rather than
// inlined would be AVX2 code that the linker may keep for every caller.
#include "TetSpanIntegrator.h"

#if TETSPAN_AVX2
#ifndef __AVX2__
#error "TetSpanIntegratorKernels.cxx is to be compiled for AVX2 (-mavx2)"
#endif

namespace tetspan
{
void ThinPiecesAvx2(const double* a, const double* b, double* j, double* transmittance, int n)
{
  int i = 0;
  for (; i + 3 < n; i += 4)
  {
    __m256d jj, tt;
    ThinPiece(_mm256_loadu_pd(a + i), _mm256_loadu_pd(b + i), jj, tt);
    _mm256_storeu_pd(j + i, jj);
    _mm256_storeu_pd(transmittance + i, tt);
  }
  for (; i < n; ++i)
  {
    ThinPiece(a[i], b[i], j[i], transmittance[i]);
  }
}
} // namespace tetspan
#endif
