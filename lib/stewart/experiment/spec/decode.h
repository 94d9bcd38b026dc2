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

/// " (unit: UNIT)", appended to a type error of a key with a unit; "" for
/// none or "1".
std::string UnitNote(const std::string& unit);

/// A YAML float (not a quoted string); throws "expected a number" (with
/// UnitNote(unit)) at `loc`.
double DecodeReal(const YAML::Node& node, const std::string& key, const Location& loc,
                  const std::string& unit = "");

/// A YAML integer (not a quoted string); throws "expected an integer" (with
/// UnitNote(unit)) at `loc`.
long long DecodeInteger(const YAML::Node& node, const std::string& key, const Location& loc,
                        const std::string& unit = "");

/// Writes the value of `leaf`, a value of the key `spec`, into `r`.
void DecodeLeaf(const KeySpec& spec, const Leaf& leaf, Resolved& r);

/// Decodes merged leaves over a default config (no validation).
Resolved Decode(const Layer& leaves);

}  // namespace stewart::spec_detail
