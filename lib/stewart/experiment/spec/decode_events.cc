#include "stewart/experiment/spec/decode_events.h"

#include <cmath>
#include <limits>

#include "stewart/experiment/spec/decode.h"

namespace stewart::spec_detail {
namespace {

const char kEventFields[] = "{vector, on, off, point, ramp}";

/// The event `e`, force.events[i] (`event_key` "force.events.I").
ForceEvent DecodeEvent(const YAML::Node& e, const std::string& event_key, const Source& source) {
  const Location event_location = LocationOf(e, source);
  if (!e.IsMap()) {
    Fail(event_location, event_key,
         std::string("expected a map ") + kEventFields + ", got " + Describe(e));
  }
  CheckMapKeys(e, event_key, source);
  ForceEvent event;
  bool has_vector = false, has_on = false;
  for (auto it = e.begin(); it != e.end(); ++it) {
    const std::string name = it->first.Scalar();
    const std::string field = event_key + "." + name;
    const YAML::Node value = it->second;
    const Location at = LocationOf(value.IsNull() ? it->first : value, source);
    if (name == "vector") {
      DecodeRealsInto(value, 3, field, at, source, event.vector.data());
      has_vector = true;
    } else if (name == "point") {
      DecodeRealsInto(value, 3, field, at, source, event.point.data());
      event.has_point = true;
    } else if (name == "on") {
      event.on = DecodeReal(value, field, at);
      has_on = true;
    } else if (name == "off") {
      event.off =
          value.IsNull() ? std::numeric_limits<double>::infinity() : DecodeReal(value, field, at);
    } else if (name == "ramp") {
      event.ramp = DecodeReal(value, field, at);
      if (std::isnan(event.ramp)) Fail(at, field, "must be a number >= 0, got .nan");
    } else {
      Fail(LocationOf(it->first, source), field,
           "unknown key; an event has vector, on, off, point and ramp");
    }
  }
  if (!has_vector) Fail(event_location, event_key + ".vector", "every event needs a vector");
  if (!has_on) Fail(event_location, event_key + ".on", "every event needs an on time");
  return event;
}

}  // namespace

void DecodeRealsInto(const YAML::Node& node, int size, const std::string& key, const Location& loc,
                     const Source& source, double* out, const std::string& unit) {
  const std::string expected = "a sequence of " + std::to_string(size) + " numbers";
  if (!node.IsSequence()) {
    Fail(loc, key, "expected " + expected + ", got " + Describe(node) + UnitNote(unit));
  }
  if (static_cast<int>(node.size()) != size) {
    Fail(loc, key,
         "expected " + expected + ", got " + std::to_string(node.size()) + " element" +
             (node.size() == 1 ? "" : "s") + UnitNote(unit));
  }
  for (int i = 0; i < size; ++i) {
    const YAML::Node element = node[i];
    out[i] =
        DecodeReal(element, key + "[" + std::to_string(i) + "]", LocationOf(element, source), unit);
  }
}

std::vector<ForceEvent> DecodeEvents(const std::string& key, const Leaf& leaf) {
  const YAML::Node& node = leaf.value;
  std::vector<ForceEvent> events;
  if (node.IsNull()) return events;
  if (!node.IsSequence()) {
    Fail(LocationOf(leaf), key,
         std::string("expected a sequence of events ") + kEventFields + ", got " + Describe(node));
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    events.push_back(DecodeEvent(node[i], key + "." + std::to_string(i), *leaf.source));
  }
  return events;
}

}  // namespace stewart::spec_detail
