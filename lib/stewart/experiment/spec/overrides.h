// `--set KEY=VALUE`: edits the document before runs are merged, so a
// top-level KEY reaches every run that does not override it. Internal to
// experiment/spec/.
#pragma once

#include <string>

#include "stewart/experiment/spec/document.h"

namespace stewart::spec_detail {

/// Applies one `--set` argument to `doc` (KEY a dotted key, `runs.<index or
/// name>.KEY`, `sweep` or `sweep.KEY`; VALUE parsed as YAML).
void ApplyOverride(const std::string& argument, Document& doc);

/// A warning when the top-level --set `argument` changes nothing because
/// every sweep point or every run sets the key itself; else empty.
std::string OverriddenEverywhere(const Document& doc, const std::string& argument);

}  // namespace stewart::spec_detail
