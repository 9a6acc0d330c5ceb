// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanTestChecks.h
 * @brief The check macros of every C++ test (core, hard cases, fuzz replay and the VTK tests):
 * a failed check prints where and why, counts, and the test returns non-zero at the end. No VTK
 * here, so that the core tests can use it.
 *
 *   TETSPAN_CHECK(cond)
 *   TETSPAN_CHECK_EQUAL(a, b)       integers
 *   TETSPAN_CHECK_NEAR(a, b, tol)   |a - b| <= tol
 *   TETSPAN_CHECK_REL(a, b, rel)    |a - b| <= rel * max(|a|, |b|)
 *   return tetspan_test::TestResult("TestName");
 */
#ifndef TetSpanTestChecks_h
#define TetSpanTestChecks_h

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace tetspan_test
{
/// Failed checks so far in this process.
inline int& Failures()
{
  static int failures = 0;
  return failures;
}

/// EXIT_SUCCESS when no check failed, else EXIT_FAILURE; prints a line naming the test.
inline int TestResult(const char* testName)
{
  if (Failures() == 0)
  {
    std::printf("%s: all checks passed\n", testName);
    return EXIT_SUCCESS;
  }
  std::fprintf(stderr, "%s: %d check(s) failed\n", testName, Failures());
  return EXIT_FAILURE;
}
} // namespace tetspan_test

#define TETSPAN_CHECK(cond)                                                                        \
  do                                                                                               \
  {                                                                                                \
    if (!(cond))                                                                                   \
    {                                                                                              \
      std::fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);                \
      ++tetspan_test::Failures();                                                                  \
    }                                                                                              \
  } while (0)

#define TETSPAN_CHECK_EQUAL(a, b)                                                                  \
  do                                                                                               \
  {                                                                                                \
    const long long ts_a_ = static_cast<long long>(a), ts_b_ = static_cast<long long>(b);          \
    if (ts_a_ != ts_b_)                                                                            \
    {                                                                                              \
      std::fprintf(stderr, "%s:%d: CHECK_EQUAL failed: %s = %lld, %s = %lld\n", __FILE__,          \
        __LINE__, #a, ts_a_, #b, ts_b_);                                                           \
      ++tetspan_test::Failures();                                                                  \
    }                                                                                              \
  } while (0)

#define TETSPAN_CHECK_NEAR(a, b, tol)                                                              \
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

#define TETSPAN_CHECK_REL(a, b, rel)                                                               \
  do                                                                                               \
  {                                                                                                \
    const double ts_a_ = (a), ts_b_ = (b);                                                         \
    const double ts_s_ = std::max(std::fabs(ts_a_), std::fabs(ts_b_));                            \
    if (!(std::fabs(ts_a_ - ts_b_) <= (rel)*ts_s_))                                                \
    {                                                                                              \
      std::fprintf(stderr, "%s:%d: CHECK_REL failed: %s = %.15g, %s = %.15g (rel %g)\n",          \
        __FILE__, __LINE__, #a, ts_a_, #b, ts_b_, static_cast<double>(rel));                       \
      ++tetspan_test::Failures();                                                                  \
    }                                                                                              \
  } while (0)

#endif
