// SPDX-License-Identifier: BSD-3-Clause
// Minimal check macros for the VTK-free core tests: every failure prints where and why and makes
// the test return non-zero.
#ifndef TetSpanCoreTest_h
#define TetSpanCoreTest_h

#include <cmath>
#include <cstdio>

namespace tetspan_test
{
inline int& Failures()
{
  static int failures = 0;
  return failures;
}
}

#define TS_CHECK(cond)                                                                             \
  do                                                                                               \
  {                                                                                                \
    if (!(cond))                                                                                   \
    {                                                                                              \
      std::fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);                \
      ++tetspan_test::Failures();                                                                  \
    }                                                                                              \
  } while (0)

#define TS_CHECK_NEAR(a, b, tol)                                                                   \
  do                                                                                               \
  {                                                                                                \
    const double ts_a_ = (a), ts_b_ = (b);                                                         \
    if (!(std::fabs(ts_a_ - ts_b_) <= (tol)))                                                      \
    {                                                                                              \
      std::fprintf(stderr, "%s:%d: CHECK_NEAR failed: %s = %.9g vs %s = %.9g (tol %g)\n",         \
        __FILE__, __LINE__, #a, ts_a_, #b, ts_b_, static_cast<double>(tol));                       \
      ++tetspan_test::Failures();                                                                  \
    }                                                                                              \
  } while (0)

#define TS_TEST_RESULT() (tetspan_test::Failures() == 0 ? 0 : 1)

#endif
