#include "stewart/experiment/spec/decode.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <set>

#include "stewart/experiment/spec/decode_events.h"
#include "stewart/experiment/spec/yaml_number.h"

namespace stewart::spec_detail {
namespace {

bool IsPlainScalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() != "!"; }

void DecodeText(const KeySpec& spec, const YAML::Node& node, const Location& loc, Resolved& r) {
  if (!node.IsScalar()) Fail(loc, spec.key, "expected a string, got " + Describe(node));
  *spec.text(r) = node.Scalar();
}

void DecodeBool(const KeySpec& spec, const YAML::Node& node, const Location& loc, Resolved& r) {
  static const std::set<std::string> kTrue{"true", "True", "TRUE"};
  static const std::set<std::string> kFalse{"false", "False", "FALSE"};
  if (!IsPlainScalar(node) || (!kTrue.count(node.Scalar()) && !kFalse.count(node.Scalar()))) {
    Fail(loc, spec.key, "expected true or false, got " + Describe(node));
  }
  *spec.flag(r) = kTrue.count(node.Scalar()) > 0;
}

void DecodeRealOrNull(const KeySpec& spec, const YAML::Node& node, const Location& loc,
                      Resolved& r) {
  if (node.IsNull()) {
    *spec.reals(r) = spec.null_value;
    return;
  }
  *spec.reals(r) = DecodeReal(node, spec.key, loc, spec.unit);
  if (spec.reject_negative && *spec.reals(r) < 0) {
    Fail(loc, spec.key, "must be > 0 (or null for the default), got " + node.Scalar());
  }
}

void DecodeReals(const KeySpec& spec, const Leaf& leaf, const Location& loc, Resolved& r) {
  if (spec.nullable && leaf.value.IsNull()) {
    std::fill(spec.reals(r), spec.reals(r) + spec.size, std::numeric_limits<double>::quiet_NaN());
    return;
  }
  DecodeRealsInto(leaf.value, spec.size, spec.key, loc, *leaf.source, spec.reals(r), spec.unit);
}

void DecodePath(const KeySpec& spec, const YAML::Node& node, const Location& loc, Resolved& r) {
  if (node.IsNull()) {
    spec.text(r)->clear();
    return;
  }
  if (!node.IsScalar()) Fail(loc, spec.key, "expected a file name, got " + Describe(node));
  *spec.text(r) = node.Scalar();
}

void DecodeUnsigned(const KeySpec& spec, const YAML::Node& node, const Location& loc, Resolved& r) {
  const std::string text = node.IsScalar() ? node.Scalar() : "";
  const auto digits = text.find_first_not_of('+');
  std::uint64_t v = 0;
  if (!text.empty() && text[0] == '-') {
    DecodeInteger(node, spec.key, loc, spec.unit);  // "expected an integer" for "-1.5"
    Fail(loc, spec.key, "must be a non-negative integer, got " + text);
  }
  if (!IsPlainScalar(node) || digits > 1 || text.empty() ||
      text.find_first_not_of("0123456789", digits) != std::string::npos ||
      std::from_chars(text.data() + digits, text.data() + text.size(), v).ec != std::errc()) {
    Fail(loc, spec.key, "expected a non-negative integer, got " + Describe(node));
  }
  *spec.unsigned_value(r) = v;
}

void DecodeInt(const KeySpec& spec, const YAML::Node& node, const Location& loc, Resolved& r) {
  const long long v = DecodeInteger(node, spec.key, loc, spec.unit);
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    Fail(loc, spec.key, "integer out of range: " + node.Scalar());
  }
  *spec.integer(r) = static_cast<int>(v);
}

void DecodeAxes(const KeySpec& spec, const Leaf& leaf, const Location& loc, Resolved& r) {
  const YAML::Node& node = leaf.value;
  if (!node.IsSequence()) {
    Fail(loc, spec.key,
         "expected a sequence of axes (a subset of [x, y, z]), got " + Describe(node));
  }
  std::array<bool, 3> axes{false, false, false};
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node element = node[i];
    const std::string key = spec.key + "[" + std::to_string(i) + "]";
    const Location at = LocationOf(element, *leaf.source);
    const std::string name = IsPlainScalar(element) ? element.Scalar() : "";
    const int a = name == "x" ? 0 : name == "y" ? 1 : name == "z" ? 2 : -1;
    if (a < 0) Fail(at, key, "unknown axis " + Describe(element) + "; expected x, y or z");
    if (axes[static_cast<std::size_t>(a)]) Fail(at, key, "axis " + name + " given twice");
    axes[static_cast<std::size_t>(a)] = true;
  }
  *spec.axes(r) = axes;
}

void DecodeChoice(const KeySpec& spec, const YAML::Node& node, const Location& loc, Resolved& r) {
  for (std::size_t i = 0; i < spec.choices.size(); ++i) {
    if (IsPlainScalar(node) && node.Scalar() == spec.choices[i]) {
      spec.set_choice(r, static_cast<int>(i));
      return;
    }
  }
  std::string allowed;
  for (const std::string& c : spec.choices) allowed += (allowed.empty() ? "" : ", ") + c;
  Fail(loc, spec.key, "unknown value " + Describe(node) + "; expected one of: " + allowed);
}

}  // namespace

std::string UnitNote(const std::string& unit) {
  return unit.empty() || unit == "1" ? "" : " (unit: " + unit + ")";
}

double DecodeReal(const YAML::Node& node, const std::string& key, const Location& loc,
                  const std::string& unit) {
  double v = 0;
  if (!IsPlainScalar(node) || !ParseRealText(node.Scalar(), &v)) {
    Fail(loc, key, "expected a number, got " + Describe(node) + UnitNote(unit));
  }
  return v;
}

long long DecodeInteger(const YAML::Node& node, const std::string& key, const Location& loc,
                        const std::string& unit) {
  long long v = 0;
  if (!IsPlainScalar(node) || !ParseIntegerText(node.Scalar(), &v)) {
    Fail(loc, key, "expected an integer, got " + Describe(node) + UnitNote(unit));
  }
  return v;
}

void DecodeLeaf(const KeySpec& spec, const Leaf& leaf, Resolved& r) {
  if (spec.design) {
    Resolved view = DesignView(r);
    DecodeLeaf(AsPlatformKey(spec), leaf, view);
    r.config.design = view.config.platform;
    return;
  }
  const YAML::Node& node = leaf.value;
  const Location loc = LocationOf(leaf);
  switch (spec.kind) {
    case Kind::kText:
      return DecodeText(spec, node, loc, r);
    case Kind::kBool:
      return DecodeBool(spec, node, loc, r);
    case Kind::kReal:
      *spec.reals(r) = DecodeReal(node, spec.key, loc, spec.unit);
      return;
    case Kind::kRealOrNull:
      return DecodeRealOrNull(spec, node, loc, r);
    case Kind::kReals:
      return DecodeReals(spec, leaf, loc, r);
    case Kind::kPath:
      return DecodePath(spec, node, loc, r);
    case Kind::kEvents:
      r.config.force.events = DecodeEvents(spec.key, leaf);
      return;
    case Kind::kUnsigned:
      return DecodeUnsigned(spec, node, loc, r);
    case Kind::kInt:
      return DecodeInt(spec, node, loc, r);
    case Kind::kAxes:
      return DecodeAxes(spec, leaf, loc, r);
    case Kind::kChoice:
      return DecodeChoice(spec, node, loc, r);
  }
}

Resolved Decode(const Layer& leaves) {
  Resolved r;
  const KeySpec& path_spec = *FindLeaf(kPointPathKey);
  if (const auto it = leaves.find(kPointPathKey); it != leaves.end()) {
    DecodeLeaf(path_spec, it->second, r);
  }
  const PointPath path = PointPathOf(r.config);
  for (const KeySpec& spec : KeyTable()) {
    const auto it = leaves.find(spec.key);
    if (it == leaves.end()) continue;
    if (spec.applies != PointPath::kAny && spec.applies != path) {
      const std::string needed = spec.applies == PointPath::kFixed ? "fixed" : "circle";
      Fail(LocationOf(it->second), spec.key,
           "applies only to force.point.path: " + needed + ", but the path is " +
               ChoiceName(path_spec, r));
    }
    DecodeLeaf(spec, it->second, r);
  }
  return r;
}

}  // namespace stewart::spec_detail
