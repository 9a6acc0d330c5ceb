// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanToolsJson.h
 * @brief The JSON value formatting shared by tetspan-render (--stats) and tetspan-compare
 * (--json).
 */
#ifndef TetSpanToolsJson_h
#define TetSpanToolsJson_h

#include <string>

namespace tetspan
{
namespace tools
{

/// Shortest of %.15g / %.17g that reads back as the same double; JSON has no infinity: null.
std::string JsonNumber(double v);

/// A quoted JSON string with quotes, backslashes and control characters escaped.
std::string JsonString(const std::string& s);

} // namespace tools
} // namespace tetspan

#endif
