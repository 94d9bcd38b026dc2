// Text for one-line messages about files and disks: names quoted, byte
// counts as people read them, lists cut short.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace stewart {

/// `s` in single quotes, as messages name files, groups and keys.
std::string Quote(const std::string& s);

/// `bytes` in decimal units to 3 significant digits: "512 B", "6.12 MB",
/// "41.2 GB".
std::string FormatBytes(std::uint64_t bytes);

/// The first `shown` of `items` joined by ", ", and " and <n> more" for the
/// rest: "a, b, c and 5 more".
std::string ListSome(const std::vector<std::string>& items, std::size_t shown);

}  // namespace stewart
