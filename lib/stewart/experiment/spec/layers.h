// Layers of leaves, the spec reader's model of a spec. Internal to
// experiment/spec/.
//
// Every layer of a spec (the top-level keys, each run's overrides, each
// `--set`, each sweep value) is flattened into leaves: dotted key → (YAML
// value, where it came from). Merging layers is then replacing leaves, which
// gives "maps merge recursively, scalars and sequences replace" for free, and
// every final value still knows its file, line and column, so a Validate()
// failure far from the parser points at the line that set it. The one
// exception to plain replacing: a layer that changes force.point.path drops
// the point keys of the earlier layers, so that `{path: circle}` over a fixed
// point does not inherit `position`. Defaults are never written into a layer:
// a resolved run starts from a default-constructed ScenarioConfig, and its
// resolved YAML is that config serialised back, so no default number is
// duplicated here.
//
// yaml-cpp nodes are references: assigning one Node to another writes
// through to the node it refers to (and so into the parsed document). Nodes
// are therefore only ever copy-constructed here, never assigned: layers are
// maps updated by erase + emplace (Put), and what must be remembered about a
// node beyond its value is kept as a Location.
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <string>
#include <vector>

#include "stewart/experiment/spec/error_location.h"

namespace stewart::spec_detail {

struct Leaf {
  YAML::Node value;
  YAML::Node locator;  // the node errors point at: the value, or its key when the value is empty
  SourcePtr source;
};
using Layer = std::map<std::string, Leaf>;

/// layer[key] = leaf, without assigning a node.
void Put(Layer& layer, const std::string& key, const Leaf& leaf);

Location LocationOf(const Leaf& leaf);

/// "prefix.key", or "key" for an empty prefix.
std::string Join(const std::string& prefix, const std::string& key);

/// "a.b.c" → {"a", "b", "c"}.
std::vector<std::string> SplitKey(const std::string& key);

/// Throws on a non-scalar or repeated key of a map (yaml-cpp keeps duplicates).
void CheckMapKeys(const YAML::Node& map, const std::string& prefix, const Source& source);

/// Flattens `node`, the value of the known key `key` ("" for a whole
/// document), into leaves of `out`, type-checking each. `key_node` is the
/// node of its key, if any.
void Flatten(const YAML::Node& node, const YAML::Node* key_node, const std::string& key,
             const SourcePtr& source, Layer& out);

/// `target` ← `layer`: leaves replace leaves, except that a layer changing
/// force.point.path drops the earlier point keys of the other path.
void Merge(Layer& target, const Layer& layer);

}  // namespace stewart::spec_detail
