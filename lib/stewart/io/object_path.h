// Internal to lib/stewart/io/: the names of objects inside a trace file
// ("/circle/3/q"), as text (no HDF5).
#pragma once

#include <string>
#include <vector>

namespace stewart::io_detail {

/// The non-empty components of `path` ("/a//b/" → {"a", "b"}).
std::vector<std::string> SplitPath(const std::string& path);

/// "a/b" or "/a/b" → "/a/b"; throws std::invalid_argument, naming `what`, on
/// an empty path, an empty component ("a//b", "a/") or a "." / ".."
/// component.
std::string NormalizeObjectPath(const std::string& path, const char* what);

/// Absolute form of a reader path: "" → "/", "a/b" → "/a/b" (no validation:
/// HDF5 reports bad names).
std::string Absolute(const std::string& path);

}  // namespace stewart::io_detail
