#include "stewart/experiment/spec/layers.h"

#include <iterator>

#include "stewart/experiment/spec/decode.h"
#include "stewart/experiment/spec/did_you_mean.h"
#include "stewart/experiment/spec/key_table.h"

namespace stewart::spec_detail {
namespace {

std::string PathOf(const Layer& layer) {
  const auto it = layer.find(kPointPathKey);
  return it == layer.end() ? "" : it->second.value.Scalar();
}

}  // namespace

void Put(Layer& layer, const std::string& key, const Leaf& leaf) {
  layer.erase(key);
  layer.emplace(key, leaf);
}

Location LocationOf(const Leaf& leaf) { return LocationOf(leaf.locator, *leaf.source); }

std::string Join(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

std::vector<std::string> SplitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t dot; (dot = key.find('.', start)) != std::string::npos; start = dot + 1) {
    parts.push_back(key.substr(start, dot - start));
  }
  parts.push_back(key.substr(start));
  return parts;
}

void CheckMapKeys(const YAML::Node& map, const std::string& prefix, const Source& source) {
  std::map<std::string, YAML::Node> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar()) {
      Fail(LocationOf(it->first, source), prefix.empty() ? "(key)" : prefix,
           "keys must be plain names, got " + Describe(it->first));
    }
    const std::string& name = it->first.Scalar();
    const auto found = seen.find(name);
    if (found != seen.end()) {
      const Location first = LocationOf(found->second, source);
      Fail(LocationOf(it->first, source), Join(prefix, name),
           "duplicate key (first given at line " + std::to_string(first.line) + ")");
    }
    seen.emplace(name, it->first);
  }
}

void Flatten(const YAML::Node& node, const YAML::Node* key_node, const std::string& key,
             const SourcePtr& source, Layer& out) {
  if (const KeySpec* spec = FindLeaf(key)) {
    // An empty value (`off:`) has no mark of its own: point at its key.
    const Leaf leaf{node, node.IsNull() && key_node ? *key_node : node, source};
    Resolved scratch;  // type-check now, even if a later layer replaces the value
    DecodeLeaf(*spec, leaf, scratch);
    Put(out, key, leaf);
    return;
  }
  if (node.IsNull()) return;  // `platform:` with every child commented out
  if (!node.IsMap()) {
    Fail(LocationOf(node, *source), key, "expected a map of keys, got " + Describe(node));
  }
  CheckMapKeys(node, key, *source);
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string child = Join(key, it->first.Scalar());
    if (!FindLeaf(child) && !IsMapKey(child)) {
      FailUnknownKey(LocationOf(it->first, *source), child, key.empty());
    }
    Flatten(it->second, &it->first, child, source, out);
  }
}

void Merge(Layer& target, const Layer& layer) {
  const std::string new_path = PathOf(layer);
  if (!new_path.empty()) {
    std::string old_path = PathOf(target);
    if (old_path.empty()) old_path = ChoiceName(*FindLeaf(kPointPathKey), Resolved{});  // default
    if (new_path != old_path) {
      for (auto it = target.begin(); it != target.end();) {
        it = it->first.rfind(kPointPrefix, 0) == 0 ? target.erase(it) : std::next(it);
      }
    }
  }
  for (const auto& [key, leaf] : layer) Put(target, key, leaf);
}

}  // namespace stewart::spec_detail
