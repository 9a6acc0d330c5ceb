// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanToolsJson.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace tetspan
{
namespace tools
{

std::string JsonNumber(double v)
{
  if (!std::isfinite(v))
  {
    return "null";
  }
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.15g", v);
  if (std::strtod(buf, nullptr) != v)
  {
    std::snprintf(buf, sizeof(buf), "%.17g", v);
  }
  return buf;
}

std::string JsonString(const std::string& s)
{
  std::string out = "\"";
  for (const char c : s)
  {
    if (c == '"' || c == '\\')
    {
      out += '\\';
      out += c;
    }
    else if (static_cast<unsigned char>(c) < 0x20)
    {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", c);
      out += buf;
    }
    else
    {
      out += c;
    }
  }
  return out + "\"";
}

} // namespace tools
} // namespace tetspan
