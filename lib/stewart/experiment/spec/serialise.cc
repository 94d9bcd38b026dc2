#include "stewart/experiment/spec/serialise.h"

#include <algorithm>
#include <cmath>

#include "stewart/experiment/spec.h"
#include "stewart/experiment/spec/layers.h"
#include "stewart/experiment/spec/yaml_number.h"

namespace stewart {
namespace spec_detail {
namespace {

YAML::Node FlowReals(const double* v, int size) {
  YAML::Node seq(YAML::NodeType::Sequence);
  for (int i = 0; i < size; ++i) seq.push_back(FormatReal(v[i]));
  seq.SetStyle(YAML::EmitterStyle::Flow);
  return seq;
}

YAML::Node SerializeEvents(const std::vector<ForceEvent>& events) {
  YAML::Node seq(YAML::NodeType::Sequence);
  for (const ForceEvent& e : events) {
    YAML::Node map(YAML::NodeType::Map);
    map["vector"] = FlowReals(e.vector.data(), 3);
    map["on"] = FormatReal(e.on);
    map["off"] = FormatReal(e.off);
    if (e.has_point) map["point"] = FlowReals(e.point.data(), 3);
    if (!std::isnan(e.ramp)) map["ramp"] = FormatReal(e.ramp);
    map.SetStyle(YAML::EmitterStyle::Flow);
    seq.push_back(map);
  }
  seq.SetStyle(YAML::EmitterStyle::Flow);
  return seq;
}

YAML::Node SerializeAxes(const std::array<bool, 3>& axes) {
  YAML::Node seq(YAML::NodeType::Sequence);
  for (int a = 0; a < 3; ++a) {
    if (axes[static_cast<std::size_t>(a)])
      seq.push_back(std::string(1, static_cast<char>('x' + a)));
  }
  seq.SetStyle(YAML::EmitterStyle::Flow);
  return seq;
}

YAML::Node Null() { return YAML::Node(YAML::NodeType::Null); }

YAML::Node SerializeValue(const KeySpec& spec, Resolved& r) {
  if (spec.design) {
    Resolved view = DesignView(r);
    return SerializeValue(AsPlatformKey(spec), view);
  }
  switch (spec.kind) {
    case Kind::kText:
      return YAML::Node(*spec.text(r));
    case Kind::kBool:
      return YAML::Node(*spec.flag(r) ? "true" : "false");
    case Kind::kReal:
      return YAML::Node(FormatReal(*spec.reals(r)));
    case Kind::kRealOrNull:
      // The sentinels of null (< 0 for the initial point std, NaN for the
      // keys whose null takes a value from elsewhere) are written null;
      // force.off = ∞ is written .inf.
      return std::isnan(*spec.reals(r)) || (spec.reject_negative && *spec.reals(r) < 0)
                 ? Null()
                 : YAML::Node(FormatReal(*spec.reals(r)));
    case Kind::kPath:
      return spec.text(r)->empty() ? Null() : YAML::Node(*spec.text(r));
    case Kind::kEvents:
      return SerializeEvents(r.config.force.events);
    case Kind::kReals: {
      const double* v = spec.reals(r);
      const bool all_nan = std::all_of(v, v + spec.size, [](double x) { return std::isnan(x); });
      return spec.nullable && all_nan ? Null() : FlowReals(v, spec.size);
    }
    case Kind::kUnsigned:
      return YAML::Node(std::to_string(*spec.unsigned_value(r)));
    case Kind::kInt:
      return YAML::Node(std::to_string(*spec.integer(r)));
    case Kind::kChoice:
      return YAML::Node(ChoiceName(spec, r));
    case Kind::kAxes:
      return SerializeAxes(*spec.axes(r));
  }
  return Null();
}

}  // namespace

bool UsedByConfig(const std::string& key, const ScenarioConfig& c) {
  const bool step_key = key == "force.vector" || key == "force.on" || key == "force.off";
  if (!c.force.profile_file.empty() && (step_key || key == "force.events" || key == "force.ramp" ||
                                        key.rfind("force.oscillation.", 0) == 0)) {
    return false;
  }
  if (!c.force.events.empty() && step_key) return false;
  if (key == "reference.amplitude" || key == "reference.phase" || key == "reference.frequency") {
    return c.reference.path == ReferenceOptions::Path::kSinusoid;
  }
  if (key == "reference.profile") return c.reference.path == ReferenceOptions::Path::kProfile;
  return true;
}

std::vector<std::pair<const KeySpec*, YAML::Node>> Serialize(Resolved r, bool all_keys) {
  const PointPath path = PointPathOf(r.config);
  std::vector<std::pair<const KeySpec*, YAML::Node>> out;
  for (const KeySpec& spec : KeyTable()) {
    if (!all_keys && spec.applies != PointPath::kAny && spec.applies != path) continue;
    if (!all_keys && !UsedByConfig(spec.key, r.config)) continue;
    out.emplace_back(&spec, SerializeValue(spec, r));
  }
  return out;
}

namespace {

// Whether yaml-cpp's emitter surely writes `s` plain (as it is) in a block
// and in a flow context: a non-empty word of letters, digits and "_.+-",
// neither "-" nor one of YAML's nulls. A subset of its rule (which also
// allows spaces, ':' not before a blank, …), enough for the keys, numbers,
// booleans and choices of a resolved spec; anything else goes to yaml-cpp.
bool SurelyPlain(const std::string& s) {
  if (s.empty() || s == "-" || s == "~" || s == "null" || s == "Null" || s == "NULL") return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '.' || c == '+' || c == '-';
  });
}

// Appends `node` as yaml-cpp's emitter (YAML::LowerNull) writes a value in a
// block map or inside a flow collection: null, a surely plain scalar, a
// flow sequence or a flow map of such values. False (out partly written)
// for anything else.
bool AppendFlowValue(const YAML::Node& node, std::string* out) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      *out += "null";
      return true;
    case YAML::NodeType::Scalar:
      if (!SurelyPlain(node.Scalar())) return false;
      *out += node.Scalar();
      return true;
    case YAML::NodeType::Sequence: {
      if (node.Style() != YAML::EmitterStyle::Flow) return false;
      *out += '[';
      bool first = true;
      for (const YAML::Node& item : node) {
        if (!first) *out += ", ";
        first = false;
        if (!AppendFlowValue(item, out)) return false;
      }
      *out += ']';
      return true;
    }
    case YAML::NodeType::Map: {
      if (node.Style() != YAML::EmitterStyle::Flow) return false;
      *out += '{';
      bool first = true;
      for (const auto& entry : node) {
        if (!first) *out += ", ";
        first = false;
        if (entry.first.Type() != YAML::NodeType::Scalar || !SurelyPlain(entry.first.Scalar())) {
          return false;
        }
        *out += entry.first.Scalar();
        *out += ": ";
        if (!AppendFlowValue(entry.second, out)) return false;
      }
      *out += '}';
      return true;
    }
    case YAML::NodeType::Undefined:
      return false;
  }
  return false;
}

// The same text as EmitResolvedByYamlCpp, written here when every key and
// value is within AppendFlowValue's subset (yaml-cpp's emitter checks each
// scalar against its plain-scalar expressions, the most of a point's spec
// resolution); false otherwise.
bool EmitResolvedDirectly(const std::vector<std::pair<const KeySpec*, YAML::Node>>& leaves,
                          std::string* out) {
  std::vector<std::string> open;  // the maps open around the next leaf
  for (const auto& [spec, node] : leaves) {
    std::vector<std::string> parts = SplitKey(spec->key);
    if (!std::all_of(parts.begin(), parts.end(), SurelyPlain)) return false;
    const std::string leaf = parts.back();
    parts.pop_back();
    std::size_t common = 0;
    while (common < open.size() && common < parts.size() && open[common] == parts[common]) ++common;
    open.resize(common);
    for (std::size_t i = common; i < parts.size(); ++i) {
      out->append(2 * open.size(), ' ');
      *out += parts[i];
      *out += ":\n";
      open.push_back(parts[i]);
    }
    out->append(2 * open.size(), ' ');
    *out += leaf;
    *out += ": ";
    if (!AppendFlowValue(node, out)) return false;
    *out += '\n';
  }
  return true;
}

// The text of EmitResolvedByYamlCpp, of the leaves Serialize(r, false) gave.
std::string EmitLeavesByYamlCpp(const std::vector<std::pair<const KeySpec*, YAML::Node>>& leaves) {
  YAML::Emitter em;
  em << YAML::LowerNull << YAML::BeginMap;
  std::vector<std::string> open;  // the maps open around the next leaf
  for (const auto& [spec, node] : leaves) {
    std::vector<std::string> parts = SplitKey(spec->key);
    const std::string leaf = parts.back();
    parts.pop_back();
    std::size_t common = 0;
    while (common < open.size() && common < parts.size() && open[common] == parts[common]) ++common;
    for (; open.size() > common; open.pop_back()) em << YAML::EndMap;
    for (std::size_t i = common; i < parts.size(); ++i) {
      em << YAML::Key << parts[i] << YAML::Value << YAML::BeginMap;
      open.push_back(parts[i]);
    }
    em << YAML::Key << leaf << YAML::Value << node;
  }
  for (; !open.empty(); open.pop_back()) em << YAML::EndMap;
  em << YAML::EndMap;
  return std::string(em.c_str()) + "\n";
}

}  // namespace

std::string EmitResolved(const Resolved& r) {
  const std::vector<std::pair<const KeySpec*, YAML::Node>> leaves = Serialize(r, false);
  std::string text;
  if (!leaves.empty() && EmitResolvedDirectly(leaves, &text)) return text;
  return EmitLeavesByYamlCpp(leaves);
}

std::string EmitResolvedByYamlCpp(const Resolved& r) {
  return EmitLeavesByYamlCpp(Serialize(r, false));
}

std::string EmitFlow(const YAML::Node& node) {
  YAML::Emitter em;
  em << YAML::LowerNull << YAML::Flow << node;
  return em.c_str();
}

}  // namespace spec_detail

std::optional<std::string> SpecKeyUnit(const std::string& key) {
  for (const spec_detail::KeySpec& spec : spec_detail::KeyTable()) {
    if (spec.key == key) return spec.unit;
  }
  if (key == "runs" || key == "sweep") return std::string();
  return std::nullopt;
}

std::vector<SpecKeyDoc> DocumentSpecKeys() {
  std::vector<SpecKeyDoc> docs;
  for (const auto& [spec, node] : spec_detail::Serialize(spec_detail::Resolved{}, true)) {
    docs.push_back({spec->key, spec_detail::EmitFlow(node), spec->unit, spec->meaning});
  }
  docs.push_back({"runs", "[]", "",
                  "optional list of runs: each a unique `name` (no '/') plus overrides of any "
                  "key above, deep-merged over the top-level keys"});
  docs.push_back({"sweep", "{}", "",
                  "optional grid: dotted key → list of values (seed also {count: N}: the run's "
                  "seed + 0..N−1); every point of every run becomes run <run>/<index>, last key "
                  "fastest"});
  return docs;
}

}  // namespace stewart
