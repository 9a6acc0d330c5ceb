// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanRenderOptionTable.h
 * @brief The rows of tetspan-render's flags: name, usage text and how each sets its option.
 * The parser and the --help text both read them (TetSpanRenderOptions.cxx).
 */
#ifndef TetSpanRenderOptionTable_h
#define TetSpanRenderOptionTable_h

#include "TetSpanRenderOptions.h"

#include <functional>
#include <string>
#include <vector>

namespace tetspan
{
namespace tools
{

/// Sets an option from its value; returns the error message, empty when the value is valid.
using OptionSetter = std::function<std::string(const std::string& value, RenderToolOptions& o)>;

struct OptionSpec
{
  const char* Flag;
  /// Left column of the usage; null for a flag described in another flag's row.
  const char* Shown;
  /// Help lines ('\n'-separated); the first follows Shown, the others are indented under it.
  std::string Help;
  bool RenderToolOptions::*Switch = nullptr; ///< a flag without a value sets this member
  OptionSetter Set;                          ///< a flag with a value
  /// Message when the value is missing; null: the setter judges the empty value.
  const char* Missing = nullptr;
};

struct OptionGroup
{
  const char* Title;
  std::vector<OptionSpec> Rows;
  std::string Epilogue; ///< text after the rows
};

/// The flags in the order of the usage text. A row with neither Switch nor Set is listed only
/// (--version, which the parser answers itself).
const std::vector<OptionGroup>& RenderToolOptionTable();

} // namespace tools
} // namespace tetspan

#endif
