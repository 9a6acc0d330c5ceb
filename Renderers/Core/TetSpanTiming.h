// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanTiming.h
 * @brief The core's clocks: the steady clock for phase times and the time-stamp counter for the
 * optional time dissection (T_I, T_S, ...), with its calibration.
 */
#ifndef TetSpanTiming_h
#define TetSpanTiming_h

#include <chrono>
#include <cstdint>

#if defined(__x86_64__) || defined(_M_X64)
#include <x86intrin.h>
/// Time-stamp counter for the optional time dissection.
#define TETSPAN_TICKS() __rdtsc()
#else
#define TETSPAN_TICKS() 0ull
#endif

namespace tetspan
{

using Clock = std::chrono::steady_clock;

inline double Seconds(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

/// Cycles per second of TETSPAN_TICKS, measured once (20 ms) against the steady clock.
double TicksPerSecond();

/// Cycles of one empty TETSPAN_TICKS() pair, subtracted from every timed region.
double TickPairOverhead();

} // namespace tetspan

#endif
