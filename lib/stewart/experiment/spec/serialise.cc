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

namespace {

// Whether the resolved YAML of `c`, whose force point follows `path`,
// holds `spec`.
bool Written(const KeySpec& spec, PointPath path, const ScenarioConfig& c) {
  return (spec.applies == PointPath::kAny || spec.applies == path) && UsedByConfig(spec.key, c);
}

}  // namespace

std::vector<std::pair<const KeySpec*, YAML::Node>> Serialize(Resolved r, bool all_keys) {
  const PointPath path = PointPathOf(r.config);
  std::vector<std::pair<const KeySpec*, YAML::Node>> out;
  for (const KeySpec& spec : KeyTable()) {
    if (!all_keys && !Written(spec, path, r.config)) continue;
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

// Appends `text` if yaml-cpp surely writes it plain; false otherwise.
bool AppendPlain(const std::string& text, std::string* out) {
  if (!SurelyPlain(text)) return false;
  *out += text;
  return true;
}

// A flow sequence of FormatReal's numbers, as yaml-cpp writes FlowReals'
// node.
bool AppendReals(const double* v, int size, std::string* out) {
  *out += '[';
  for (int i = 0; i < size; ++i) {
    if (i > 0) *out += ", ";
    if (!AppendPlain(FormatReal(v[i]), out)) return false;
  }
  *out += ']';
  return true;
}

// Appends the value of `spec` in `r` as yaml-cpp's emitter (YAML::LowerNull)
// writes SerializeValue(spec, r) in a block map: null, a surely plain
// scalar, or a flow collection of those; false (out partly written) for
// anything else. Without the node: making and freeing yaml-cpp's nodes was
// most of a point's spec resolution. `design` is DesignView(r), for the
// design.* keys.
bool AppendValue(const KeySpec& spec, Resolved& r, Resolved& design, std::string* out) {
  if (spec.design) return AppendValue(AsPlatformKey(spec), design, design, out);
  switch (spec.kind) {
    case Kind::kText:
      return AppendPlain(*spec.text(r), out);
    case Kind::kBool:
      *out += *spec.flag(r) ? "true" : "false";
      return true;
    case Kind::kReal:
      return AppendPlain(FormatReal(*spec.reals(r)), out);
    case Kind::kRealOrNull: {
      const double v = *spec.reals(r);
      if (std::isnan(v) || (spec.reject_negative && v < 0)) {
        *out += "null";
        return true;
      }
      return AppendPlain(FormatReal(v), out);
    }
    case Kind::kPath:
      if (spec.text(r)->empty()) {
        *out += "null";
        return true;
      }
      return AppendPlain(*spec.text(r), out);
    case Kind::kEvents: {
      *out += '[';
      bool first = true;
      for (const ForceEvent& e : r.config.force.events) {
        *out += first ? "{vector: " : ", {vector: ";
        first = false;
        if (!AppendReals(e.vector.data(), 3, out)) return false;
        *out += ", on: ";
        if (!AppendPlain(FormatReal(e.on), out)) return false;
        *out += ", off: ";
        if (!AppendPlain(FormatReal(e.off), out)) return false;
        if (e.has_point) {
          *out += ", point: ";
          if (!AppendReals(e.point.data(), 3, out)) return false;
        }
        if (!std::isnan(e.ramp)) {
          *out += ", ramp: ";
          if (!AppendPlain(FormatReal(e.ramp), out)) return false;
        }
        *out += '}';
      }
      *out += ']';
      return true;
    }
    case Kind::kReals: {
      const double* v = spec.reals(r);
      if (spec.nullable && std::all_of(v, v + spec.size, [](double x) { return std::isnan(x); })) {
        *out += "null";
        return true;
      }
      return AppendReals(v, spec.size, out);
    }
    case Kind::kUnsigned:
      *out += std::to_string(*spec.unsigned_value(r));
      return true;
    case Kind::kInt:
      *out += std::to_string(*spec.integer(r));
      return true;
    case Kind::kChoice:
      return AppendPlain(ChoiceName(spec, r), out);
    case Kind::kAxes: {
      *out += '[';
      bool first = true;
      for (int a = 0; a < 3; ++a) {
        if (!(*spec.axes(r))[static_cast<std::size_t>(a)]) continue;
        if (!first) *out += ", ";
        first = false;
        *out += static_cast<char>('x' + a);
      }
      *out += ']';
      return true;
    }
  }
  return false;
}

// Each key of KeyTable() split at its dots (SplitKey), by position in the
// table, and whether every part is surely plain.
struct KeyPath {
  std::vector<std::string> parts;
  bool plain = true;
};

const std::vector<KeyPath>& KeyPaths() {
  static const std::vector<KeyPath> paths = [] {
    std::vector<KeyPath> out;
    for (const KeySpec& spec : KeyTable()) {
      KeyPath path{SplitKey(spec.key)};
      path.plain = std::all_of(path.parts.begin(), path.parts.end(), SurelyPlain);
      out.push_back(std::move(path));
    }
    return out;
  }();
  return paths;
}

// The same text as EmitResolvedByYamlCpp, written here when every key and
// value is within AppendValue's subset (yaml-cpp's emitter checks each
// scalar against its plain-scalar expressions); false otherwise. The keys
// are Serialize(r, false)'s, in its order.
bool EmitResolvedDirectly(const Resolved& resolved, std::string* out) {
  Resolved r = resolved;
  Resolved design = DesignView(r);
  const PointPath path = PointPathOf(r.config);
  const std::vector<KeySpec>& table = KeyTable();
  const std::vector<KeyPath>& paths = KeyPaths();
  std::size_t open = 0;  // the maps open around the next leaf: the first `open` parts of `last`
  const std::vector<std::string>* last = nullptr;
  for (std::size_t k = 0; k < table.size(); ++k) {
    const KeySpec& spec = table[k];
    if (!Written(spec, path, r.config)) continue;
    if (!paths[k].plain) return false;
    const std::vector<std::string>& parts = paths[k].parts;
    const std::size_t maps = parts.size() - 1;
    std::size_t common = 0;
    while (common < open && common < maps && (*last)[common] == parts[common]) ++common;
    for (std::size_t i = common; i < maps; ++i) {
      out->append(2 * i, ' ');
      *out += parts[i];
      *out += ":\n";
    }
    open = maps;
    last = &parts;
    out->append(2 * maps, ' ');
    *out += parts.back();
    *out += ": ";
    if (!AppendValue(spec, r, design, out)) return false;
    *out += '\n';
  }
  return !out->empty();
}

}  // namespace

std::string EmitResolved(const Resolved& r) {
  std::string text;
  if (EmitResolvedDirectly(r, &text)) return text;
  return EmitResolvedByYamlCpp(r);
}

std::string EmitResolvedByYamlCpp(const Resolved& r) {
  YAML::Emitter em;
  em << YAML::LowerNull << YAML::BeginMap;
  std::vector<std::string> open;  // the maps open around the next leaf
  for (const auto& [spec, node] : Serialize(r, false)) {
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
