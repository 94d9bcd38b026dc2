// "Did you mean": the known key nearest to a misspelt one by edit distance
// (EditDistance, spec.h). Internal to experiment/spec/.
#pragma once

#include <string>

#include "stewart/experiment/spec/error_location.h"

namespace stewart::spec_detail {

/// The known key (leaf or map; with `with_structure` also runs and sweep)
/// nearest to `key`.
std::string Suggest(const std::string& key, bool with_structure);

/// Throws "unknown key; did you mean '…'?" at `loc`.
[[noreturn]] void FailUnknownKey(const Location& loc, const std::string& key, bool with_structure);

}  // namespace stewart::spec_detail
