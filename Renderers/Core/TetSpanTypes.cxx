// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanTypes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace tetspan
{

namespace
{
#define TETSPAN_VOCABULARY_ENTRY(id, value, key, label, help) { value, #id, key, label, help },
const VocabularyEntry AlgorithmEntries[] = { TETSPAN_FRAME_ALGORITHMS(TETSPAN_VOCABULARY_ENTRY)
    TETSPAN_AUTO_ALGORITHM(TETSPAN_VOCABULARY_ENTRY) };
const VocabularyEntry SamplingEntries[] = { TETSPAN_SAMPLING_MODES(TETSPAN_VOCABULARY_ENTRY) };
#undef TETSPAN_VOCABULARY_ENTRY

bool SameText(const std::string& a, const char* b)
{
  size_t i = 0;
  for (; i < a.size() && b[i]; ++i)
  {
    const auto lower = [](char c) { return (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c; };
    if (lower(a[i]) != lower(b[i]))
    {
      return false;
    }
  }
  return i == a.size() && !b[i];
}

const char* Field(const Vocabulary& v, int value, const char* VocabularyEntry::*field)
{
  const VocabularyEntry* e = v.Find(value);
  return e ? e->*field : "Unknown";
}

template <class Enum>
bool ParseInto(const Vocabulary& v, const std::string& text, Enum& out)
{
  const VocabularyEntry* e = v.Parse(text);
  if (e)
  {
    out = static_cast<Enum>(e->Value);
  }
  return e != nullptr;
}

/// Writes one member; the visitor of WriteStatisticsJSON.
struct JSONMemberWriter
{
  std::ostream& Out;
  const std::string& Indent;
  bool First = true;

  void Begin(const char* name)
  {
    this->Out << (this->First ? "" : ",\n") << this->Indent << "\"" << name << "\": ";
    this->First = false;
  }
  void operator()(const char* name, const std::string& v, const char*)
  {
    this->Begin(name);
    this->Out << JSONString(v);
  }
  void operator()(const char* name, double v, const char*)
  {
    this->Begin(name);
    this->Out << JSONNumber(v);
  }
  void operator()(const char* name, int64_t v, const char*)
  {
    this->Begin(name);
    this->Out << v;
  }
  void operator()(const char* name, int v, const char*)
  {
    this->Begin(name);
    this->Out << v;
  }
  void operator()(const char* name, bool v, const char*)
  {
    this->Begin(name);
    this->Out << (v ? "true" : "false");
  }
};
}

const VocabularyEntry* Vocabulary::Find(int value) const
{
  for (int i = 0; i < this->Size; ++i)
  {
    if (this->Entries[i].Value == value)
    {
      return &this->Entries[i];
    }
  }
  return nullptr;
}

const VocabularyEntry* Vocabulary::Parse(const std::string& text) const
{
  for (int i = 0; i < this->Size; ++i)
  {
    const VocabularyEntry& e = this->Entries[i];
    if (SameText(text, e.Name) || SameText(text, e.Key) || SameText(text, e.Label))
    {
      return &e;
    }
  }
  return nullptr;
}

std::string Vocabulary::Keys() const
{
  std::string keys;
  for (int i = 0; i < this->Size; ++i)
  {
    keys += (i ? "|" : "") + std::string(this->Entries[i].Key);
  }
  return keys;
}

const Vocabulary& AlgorithmVocabulary()
{
  static const Vocabulary v{ AlgorithmEntries,
    static_cast<int>(sizeof(AlgorithmEntries) / sizeof(AlgorithmEntries[0])) };
  return v;
}

const Vocabulary& SamplingModeVocabulary()
{
  static const Vocabulary v{ SamplingEntries,
    static_cast<int>(sizeof(SamplingEntries) / sizeof(SamplingEntries[0])) };
  return v;
}

const char* AlgorithmName(Algorithm a)
{
  return Field(AlgorithmVocabulary(), static_cast<int>(a), &VocabularyEntry::Name);
}

const char* AlgorithmKey(Algorithm a)
{
  return Field(AlgorithmVocabulary(), static_cast<int>(a), &VocabularyEntry::Key);
}

const char* AlgorithmLabel(Algorithm a)
{
  return Field(AlgorithmVocabulary(), static_cast<int>(a), &VocabularyEntry::Label);
}

bool ParseAlgorithm(const std::string& text, Algorithm& out)
{
  return ParseInto(AlgorithmVocabulary(), text, out);
}

const char* SamplingModeName(SamplingMode m)
{
  return Field(SamplingModeVocabulary(), static_cast<int>(m), &VocabularyEntry::Name);
}

const char* SamplingModeKey(SamplingMode m)
{
  return Field(SamplingModeVocabulary(), static_cast<int>(m), &VocabularyEntry::Key);
}

bool ParseSamplingMode(const std::string& text, SamplingMode& out)
{
  return ParseInto(SamplingModeVocabulary(), text, out);
}

std::string JSONNumber(double v)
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

std::string JSONString(const std::string& s)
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

void WriteStatisticsJSON(std::ostream& out, const RenderStatistics& s, const std::string& indent)
{
  JSONMemberWriter writer{ out, indent };
  VisitStatistics(s, writer);
  out << "\n";
}

bool HybridCost::Load(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
  {
    return false;
  }
  std::string line, text;
  while (std::getline(in, line))
  {
    text += line.substr(0, line.find('#')) + " ";
  }
  std::istringstream values(text);
  HybridCost c;
  if (!(values >> c.Delta >> c.Kappa >> c.Lambda >> c.Mu) || !(c.Delta > 0) || c.Kappa < 0 ||
    c.Lambda < 0 || c.Mu < 0)
  {
    return false;
  }
  *this = c;
  return true;
}

bool HybridCost::Save(const std::string& path) const
{
  std::ofstream out(path);
  out << "# TetSpan H-SBRC cost model (ns): delta kappa lambda mu\n"
      << this->Delta << " " << this->Kappa << " " << this->Lambda << " " << this->Mu << "\n";
  return static_cast<bool>(out);
}

} // namespace tetspan
