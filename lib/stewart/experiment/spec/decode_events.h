// Decoding sequences: N numbers, and the events of force.events. Internal to
// experiment/spec/.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "stewart/experiment/spec/error_location.h"
#include "stewart/experiment/spec/layers.h"
#include "stewart/sim/scenario.h"

namespace stewart::spec_detail {

/// `size` numbers of the sequence `node` into `out`; each element's error
/// at the element (key "KEY[i]"), with the key's `unit` (UnitNote).
void DecodeRealsInto(const YAML::Node& node, int size, const std::string& key, const Location& loc,
                     const Source& source, double* out, const std::string& unit = "");

/// force.events: a sequence of maps {vector, on, off, point, ramp}.
std::vector<ForceEvent> DecodeEvents(const std::string& key, const Leaf& leaf);

}  // namespace stewart::spec_detail
