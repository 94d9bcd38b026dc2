#include "stewart/experiment/spec/field_location.h"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <optional>
#include <utility>

namespace stewart::spec_detail {
namespace {

/// When a field's own key was not given, the key whose value most likely
/// caused the failure.
const std::map<std::string, std::string>& RelatedKeys() {
  static const std::map<std::string, std::string> related{
      {"force.off", "force.on"},
      {"sample_period", "duration"},
  };
  return related;
}

/// A field inside a leaf's value ("force.events.1.on"): the node it names,
/// as far as it exists.
std::optional<Location> InsideLeaf(const std::string& key, const Layer& leaves) {
  for (auto dot = key.rfind('.'); dot != std::string::npos && dot > 0;
       dot = key.rfind('.', dot - 1)) {
    const auto it = leaves.find(key.substr(0, dot));
    if (it == leaves.end()) continue;
    YAML::Node node = it->second.value;  // a handle, only ever read below
    for (const std::string& part : SplitKey(key.substr(dot + 1))) {
      if (node.IsSequence() && part.find_first_not_of("0123456789") == std::string::npos &&
          std::stoul(part) < node.size()) {
        node.reset(node[std::stoul(part)]);
      } else if (node.IsMap() && std::as_const(node)[part]) {
        node.reset(std::as_const(node)[part]);
      } else {
        break;
      }
    }
    return LocationOf(node, *it->second.source);
  }
  return std::nullopt;
}

/// A key inside the field ("platform" for a non-finite pose), else a key
/// beside it (a degenerate platform.home from the joint angles).
std::optional<Location> NearbyLeaf(const std::string& key, const Layer& leaves) {
  for (const std::string& map : {key, key.substr(0, std::min(key.size(), key.rfind('.')))}) {
    for (const auto& [k, leaf] : leaves) {
      if (k.rfind(map + ".", 0) == 0) return LocationOf(leaf);
    }
  }
  return std::nullopt;
}

}  // namespace

Location LocateField(const std::string& field, const Layer& leaves, const Location& fallback) {
  std::string key = field;
  int index = -1;
  if (const auto open = key.find('['); open != std::string::npos && key.back() == ']') {
    index = std::atoi(key.substr(open + 1).c_str());
    key = key.substr(0, open);
  }
  if (const auto it = leaves.find(key); it != leaves.end()) {
    const Leaf& leaf = it->second;
    if (index >= 0 && leaf.value.IsSequence() && index < static_cast<int>(leaf.value.size())) {
      return LocationOf(leaf.value[index], *leaf.source);
    }
    return LocationOf(leaf);
  }
  if (const auto inside = InsideLeaf(key, leaves)) return *inside;
  if (const auto rel = RelatedKeys().find(key); rel != RelatedKeys().end()) {
    if (const auto it = leaves.find(rel->second); it != leaves.end()) return LocationOf(it->second);
  }
  if (const auto nearby = NearbyLeaf(key, leaves)) return *nearby;
  return fallback;
}

}  // namespace stewart::spec_detail
