// A run being resolved → YAML: the resolved spec of a run (block maps, flow
// sequences, one line per leaf, in file order), which the trace stores and
// the experiment hash covers, and the defaults of the key documentation.
// Internal to experiment/spec/.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <utility>
#include <vector>

#include "stewart/experiment/spec/key_table.h"

namespace stewart::spec_detail {

/// False for the keys a config does not use, which its resolved YAML leaves
/// out (and CheckKeyCombinations rejects): the step's keys beside
/// force.events or force.profile, the reference keys of another path.
bool UsedByConfig(const std::string& key, const ScenarioConfig& c);

/// The value of every key (all keys, or only those the config uses), as YAML
/// nodes, in file order.
std::vector<std::pair<const KeySpec*, YAML::Node>> Serialize(Resolved r, bool all_keys);

/// The resolved spec of `r` as YAML text: EmitResolvedByYamlCpp's text,
/// written directly when every key and value is a plain word, a number, a
/// null or a flow collection of those (a spec's usual keys), else by it.
std::string EmitResolved(const Resolved& r);

/// The resolved spec of `r` as yaml-cpp's emitter writes it (block maps,
/// flow sequences, YAML::LowerNull), with a trailing newline.
std::string EmitResolvedByYamlCpp(const Resolved& r);

/// `node` as YAML on one line ("[-3, -4]", "{feedforward: false}").
std::string EmitFlow(const YAML::Node& node);

}  // namespace stewart::spec_detail
