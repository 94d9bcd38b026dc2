// Leaves → a run being resolved: each leaf decoded by the kind of its key,
// with the message and location of the first bad value. Internal to
// experiment/spec/.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "stewart/experiment/spec/error_location.h"
#include "stewart/experiment/spec/key_table.h"
#include "stewart/experiment/spec/layers.h"

namespace stewart::spec_detail {

/// A YAML float (not a quoted string); throws "expected a number" at `loc`.
double DecodeReal(const YAML::Node& node, const std::string& key, const Location& loc);

/// A YAML integer (not a quoted string); throws "expected an integer" at `loc`.
long long DecodeInteger(const YAML::Node& node, const std::string& key, const Location& loc);

/// Writes the value of `leaf`, a value of the key `spec`, into `r`.
void DecodeLeaf(const KeySpec& spec, const Leaf& leaf, Resolved& r);

/// Decodes merged leaves over a default config (no validation).
Resolved Decode(const Layer& leaves);

}  // namespace stewart::spec_detail
