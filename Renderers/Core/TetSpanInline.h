// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanInline.h
 * @brief TETSPAN_STEP_INLINE, for the helpers of the per-pixel and per-step loops (the
 * integrators, the walk, the scan conversion): GCC otherwise keeps some of them out of line in
 * the larger loops, at about 40 instructions a call. TETSPAN_LAMBDA_INLINE is the same for a
 * lambda (a per-pixel or per-row body handed to the scan conversion).
 */
#ifndef TetSpanInline_h
#define TetSpanInline_h

#if defined(__GNUC__)
#define TETSPAN_STEP_INLINE inline __attribute__((always_inline))
#define TETSPAN_LAMBDA_INLINE __attribute__((always_inline))
#else
#define TETSPAN_STEP_INLINE inline
#define TETSPAN_LAMBDA_INLINE
#endif

#endif
