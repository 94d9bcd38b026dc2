// Where a value of a spec came from, and the one way to fail at it: every
// error of the spec reader is a SpecError (spec.h) naming the file, line,
// column and dotted key. Internal to experiment/spec/.
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

namespace stewart::spec_detail {

/// Where a layer came from: a spec file, or one `--set` argument.
struct Source {
  std::string file;          // file name, or "--set"
  bool is_override = false;  // a --set argument: line 0, columns within `argument`
  int column_offset = 0;     // 0-based column of the YAML value within `argument`
  std::string argument;      // the whole KEY=VALUE (overrides only)
};
using SourcePtr = std::shared_ptr<const Source>;

struct Location {
  std::string file;
  int line = 0;        // 1-based, 0 when unknown
  int column = 0;      // 1-based, 0 when unknown
  std::string suffix;  // appended to messages, e.g. " (in --set 'a=b')"
};

/// The location of `node` (of its mark; file only when it has none).
Location LocationOf(const YAML::Node& node, const Source& source);

/// yaml-cpp's message of a parse error (made readable for its nesting limit).
std::string YamlMessage(const YAML::Exception& e);

/// Throws SpecError at `loc` for `key` with `message` (plus the location's suffix).
[[noreturn]] void Fail(const Location& loc, const std::string& key, const std::string& message);

/// A short description of a node for "expected X, got Y" messages.
std::string Describe(const YAML::Node& node);

}  // namespace stewart::spec_detail
