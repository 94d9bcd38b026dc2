// Validation of a resolved run: its keys together, its config (Validate(),
// the platform at home, the LQR design) and the keys outside the config,
// each failure at the line that set the value. Internal to experiment/spec/.
#pragma once

#include <string>

#include "stewart/experiment/spec/error_location.h"
#include "stewart/experiment/spec/key_table.h"
#include "stewart/experiment/spec/layers.h"

namespace stewart::spec_detail {

/// Validates a resolved run; throws SpecError at the line of the bad value,
/// with `context` (" (run 'NAME')" or "") before the location's suffix.
void ValidateRun(const Resolved& r, const Layer& leaves, const Location& fallback,
                 const std::string& context);

}  // namespace stewart::spec_detail
