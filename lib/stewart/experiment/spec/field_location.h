// Validation failures name a field (InvalidParameter::field(), e.g.
// "platform.inertia[1]", "force.events.1.on"): the line that set it.
// Internal to experiment/spec/.
#pragma once

#include <string>

#include "stewart/experiment/spec/error_location.h"
#include "stewart/experiment/spec/layers.h"

namespace stewart::spec_detail {

/// Where the value behind `field` was given in `leaves`: its leaf (or the
/// element of a sequence, or the node inside a leaf's value), else a related
/// or neighbouring key's, else `fallback`.
Location LocateField(const std::string& field, const Layer& leaves, const Location& fallback);

}  // namespace stewart::spec_detail
