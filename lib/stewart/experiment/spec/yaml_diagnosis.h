// Clearer messages for YAML mistakes that yaml-cpp reports in its own terms
// ("illegal map value", "illegal flow end"): a tab in the indentation, and a
// flow collection ({…} or […]) left open. Used by document.cc when
// yaml-cpp rejects a spec; yaml-cpp stays inside experiment/spec/.
#pragma once

#include <optional>
#include <string>

namespace stewart {

/// A parse error restated: where the user's mistake is (1-based line and
/// column), the dotted key it concerns ("" when none) and what to fix.
struct YamlDiagnosis {
  int line = 0;
  int column = 0;
  std::string key;
  std::string message;
};

/// yaml-cpp failed to parse `text` at (`error_line`, `error_column`), 1-based
/// (0: unknown), with its message `error`. Returns the mistake behind it
/// when it is one of:
/// - a flow collection still open where the parser stopped ("illegal flow
///   end", "end of … flow not found"): the key whose value it is, and where
///   its '{' or '[' opened; also when the scanner stops at the next block
///   entry ("illegal block entry") after a flow left open on an earlier line;
/// - otherwise, a tab in the leading whitespace of a line up to the error's
///   (YAML indents with spaces only): that line and the tab's column.
/// Returns nullopt for any other error. Never throws for any input.
std::optional<YamlDiagnosis> DiagnoseYamlError(const std::string& text, int error_line,
                                               int error_column, const std::string& error);

}  // namespace stewart
