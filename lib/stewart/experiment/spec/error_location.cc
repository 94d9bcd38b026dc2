// SpecError's one-line format, and the locations its messages point at.
#include "stewart/experiment/spec/error_location.h"

#include <yaml-cpp/depthguard.h>

#include <algorithm>
#include <utility>

#include "stewart/experiment/spec.h"

namespace stewart {
namespace {

std::string OneLine(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  return text;
}

std::string FormatSpecError(const std::string& file, int line, int column, const std::string& key,
                            const std::string& message) {
  // No "FILE:0:0:" where a file has no line (a folder, a missing file);
  // overrides keep "--set:0:COL".
  std::string s = file + (line == 0 && column == 0 && file != "--set"
                              ? std::string(": ")
                              : ":" + std::to_string(line) + ":" + std::to_string(column) + ": ");
  if (!key.empty()) s += key + ": ";
  return OneLine(s + message);
}

}  // namespace

SpecError::SpecError(std::string file, int line, int column, std::string key,
                     const std::string& message)
    : UserError(FormatSpecError(file, line, column, key, message)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_(std::move(key)) {}

namespace spec_detail {

Location LocationOf(const YAML::Node& node, const Source& source) {
  Location loc;
  loc.file = source.file;
  const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  if (source.is_override) {
    loc.line = 0;
    loc.column = source.column_offset + (mark.is_null() ? 0 : mark.column) + 1;
    loc.suffix = " (in --set '" + source.argument + "')";
  } else if (!mark.is_null()) {
    loc.line = mark.line + 1;
    loc.column = mark.column + 1;
  }
  return loc;
}

// Fuzz fix: yaml-cpp's nesting limit (a DepthGuard of 500 levels, which
// keeps the recursive parser off the end of the stack) says only "bad file".
std::string YamlMessage(const YAML::Exception& e) {
  if (const auto* deep = dynamic_cast<const YAML::DeepRecursion*>(&e)) {
    return "nested too deeply (" + std::to_string(deep->depth()) + " levels)";
  }
  return e.msg;
}

void Fail(const Location& loc, const std::string& key, const std::string& message) {
  throw SpecError(loc.file, loc.line, loc.column, key, message + loc.suffix);
}

std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Scalar:
      return node.Tag() == "!" ? "the string \"" + node.Scalar() + "\"" : "'" + node.Scalar() + "'";
    default:
      return "nothing (null)";
  }
}

}  // namespace spec_detail
}  // namespace stewart
