// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanCpu.h
 * @brief The vector kernels' switches: TETSPAN_AVX2 is 1 where CMakeLists.txt compiles the kernel
 * files for AVX2 (TetSpanMeltingCellsKernels.cxx, TetSpanIntegratorKernels.cxx: GCC or Clang on
 * x86-64, without FMA and without contraction, so that every operation rounds as the portable
 * code's does), TETSPAN_AVX512 where it compiles TetSpanMeltingCellsKernels512.cxx for AVX-512
 * (likewise without contraction); CpuHasAvx2 and CpuHasAvx512 tell at run time whether this
 * processor may call them.
 */
#ifndef TetSpanCpu_h
#define TetSpanCpu_h

#ifndef TETSPAN_AVX2
#define TETSPAN_AVX2 0
#endif
#ifndef TETSPAN_AVX512
#define TETSPAN_AVX512 0
#endif

namespace tetspan
{
#if TETSPAN_AVX2
/// Whether the processor runs the AVX2 kernels (defined outside their files: it runs anywhere).
bool CpuHasAvx2();
#endif
#if TETSPAN_AVX512
/// Whether it runs the AVX-512 kernels (F, DQ, VL and BW, with the OS saving their registers).
bool CpuHasAvx512();
#endif
} // namespace tetspan

#endif
