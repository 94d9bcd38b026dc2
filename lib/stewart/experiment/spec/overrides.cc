#include "stewart/experiment/spec/overrides.h"

#include <algorithm>
#include <charconv>
#include <limits>
#include <memory>
#include <vector>

#include "stewart/experiment/spec.h"
#include "stewart/experiment/spec/did_you_mean.h"
#include "stewart/experiment/spec/key_table.h"

namespace stewart::spec_detail {
namespace {

/// One `--set` argument, split and its value parsed.
struct Override {
  std::string argument;  // KEY=VALUE
  std::string key;
  SourcePtr source;  // of the value
  int value_column;  // 1-based column of VALUE in the argument
  YAML::Node value;
  Location value_location;

  [[noreturn]] void Fail(int column, const std::string& message) const {
    throw SpecError("--set", 0, column, key, message + " (in --set '" + argument + "')");
  }
};

/// The run a `runs.…` override addresses, and the key within it.
struct RunTarget {
  RunLayer* run = nullptr;
  std::string selector;  // the run's name or index as given
  std::string path;      // the key after it
};

Override ParseOverride(const std::string& argument) {
  auto fail_at = [&argument](int column, const std::string& message) {
    throw SpecError("--set", 0, column, "", message + " (in --set '" + argument + "')");
  };
  const std::size_t eq = argument.find('=');
  if (eq == std::string::npos) fail_at(0, "malformed override: expected KEY=VALUE");
  const std::string key = argument.substr(0, eq);
  if (key.empty()) fail_at(1, "malformed override: empty KEY before '='");
  const auto source =
      std::make_shared<Source>(Source{"--set", true, static_cast<int>(eq + 1), argument});
  const int value_column = static_cast<int>(eq + 2);
  std::vector<YAML::Node> parsed;  // a node is never assigned (layers.h)
  try {
    parsed.push_back(YAML::Load(argument.substr(eq + 1)));
  } catch (const YAML::Exception& e) {
    throw SpecError("--set", 0, value_column + (e.mark.is_null() ? 0 : e.mark.column), key,
                    "malformed YAML value: " + YamlMessage(e) + " (in --set '" + argument + "')");
  }
  return Override{argument, key, source, value_column, parsed[0], LocationOf(parsed[0], *source)};
}

/// `sweep=…` replaces the axes; `sweep.KEY=…` replaces or appends one.
void ApplySweepOverride(const Override& o, Document& doc) {
  if (o.key == "sweep") {
    doc.sweep = ReadSweep(o.value, o.value_location, o.source);
    return;
  }
  // The vector is rebuilt, since assigning an axis would write through its
  // YAML node.
  const SweepAxis axis{o.key.substr(6), o.value_location, o.value, o.source};
  std::vector<SweepAxis> axes;
  bool replaced = false;
  for (const SweepAxis& a : doc.sweep) {
    const bool same = a.key == axis.key;
    axes.push_back(same ? axis : a);
    replaced = replaced || same;
  }
  if (!replaced) axes.push_back(axis);
  doc.sweep.swap(axes);
}

std::string RunCount(const Document& doc) {
  return doc.runs.empty() ? std::string("the spec has no runs:")
                          : "the spec has " + std::to_string(doc.runs.size()) + " run" +
                                (doc.runs.size() == 1 ? "" : "s");
}

/// A run by name (the longest name followed by '.'), else by index.
RunTarget FindRun(const Override& o, Document& doc) {
  const std::string rest = o.key.size() > 5 ? o.key.substr(5) : "";
  RunTarget target;
  for (RunLayer& r : doc.runs) {
    if (rest.rfind(r.name + ".", 0) == 0 &&
        (!target.run || r.name.size() > target.run->name.size())) {
      target.run = &r;
      target.path = rest.substr(r.name.size() + 1);
    }
  }
  target.selector = target.run ? target.run->name : rest.substr(0, rest.find('.'));
  const std::string& selector = target.selector;
  if (!target.run && !selector.empty() &&
      selector.find_first_not_of("0123456789") == std::string::npos) {
    // Fuzz fix: std::stoul threw std::out_of_range for an index beyond
    // size_t; from_chars leaves `index` at its maximum then (out of range).
    std::size_t index = std::numeric_limits<std::size_t>::max();
    std::from_chars(selector.data(), selector.data() + selector.size(), index);
    if (index >= doc.runs.size()) {
      o.Fail(1, "run index " + selector + " out of range: " + RunCount(doc));
    }
    target.run = &doc.runs[index];
    target.path = rest.size() > selector.size() ? rest.substr(selector.size() + 1) : "";
  }
  if (!target.run) {
    if (selector.empty()) o.Fail(1, "expected runs.<index or name>.<key>");
    std::string names;
    for (const RunLayer& r : doc.runs) names += (names.empty() ? "'" : ", '") + r.name + "'";
    o.Fail(1, "no run named '" + selector + "'" +
                  (doc.runs.empty() ? "; " + RunCount(doc) : "; the runs are " + names));
  }
  if (target.path.empty()) o.Fail(1, "expected runs.<index or name>.<key>");
  return target;
}

void ApplyRunOverride(const Override& o, Document& doc) {
  const RunTarget target = FindRun(o, doc);
  RunLayer& run = *target.run;
  if (target.path == "name") {
    if (!o.value.IsScalar()) o.Fail(o.value_column, "expected a string, got " + Describe(o.value));
    CheckRunName(o.value.Scalar(), o.value_location, o.key);
    run.name = o.value.Scalar();
    run.name_location = o.value_location;
    return;
  }
  if (!FindLeaf(target.path) && !IsMapKey(target.path)) {
    o.Fail(1, "unknown key; did you mean 'runs." + target.selector + "." +
                  Suggest(target.path, false) + "'?");
  }
  Layer flat;
  Flatten(o.value, nullptr, target.path, o.source, flat);
  Merge(run.layer, flat);
}

// Whether `key` (dotted) and a layer's key `k` set overlapping values.
bool Overlaps(const std::string& key, const std::string& k) {
  return k == key || k.rfind(key + ".", 0) == 0 || key.rfind(k + ".", 0) == 0;
}

}  // namespace

void ApplyOverride(const std::string& argument, Document& doc) {
  const Override o = ParseOverride(argument);
  if (o.key == "sweep" || o.key.rfind("sweep.", 0) == 0) {
    ApplySweepOverride(o, doc);
  } else if (o.key == "runs" || o.key.rfind("runs.", 0) == 0) {
    ApplyRunOverride(o, doc);
  } else {
    if (!FindLeaf(o.key) && !IsMapKey(o.key)) {
      o.Fail(1, "unknown key; did you mean '" + Suggest(o.key, true) + "'?");
    }
    Layer flat;
    Flatten(o.value, nullptr, o.key, o.source, flat);
    Merge(doc.top, flat);
  }
}

std::string OverriddenEverywhere(const Document& doc, const std::string& argument) {
  const std::string key = argument.substr(0, argument.find('='));
  if (key == "name" || key == "runs" || key.rfind("runs.", 0) == 0 || key == "sweep" ||
      key.rfind("sweep.", 0) == 0) {
    return "";
  }
  const std::string head = "--set " + argument + " changes nothing: ";
  for (const SweepAxis& axis : doc.sweep) {
    if (Overlaps(key, axis.key)) {
      return head + "every sweep point sets " + axis.key + " (sweep." + axis.key +
             "); use --set sweep." + axis.key + "=[…] instead";
    }
  }
  if (doc.runs.empty()) return "";
  for (const RunLayer& run : doc.runs) {
    if (std::none_of(run.layer.begin(), run.layer.end(),
                     [&](const auto& leaf) { return Overlaps(key, leaf.first); })) {
      return "";
    }
  }
  return head + "every run sets " + key + " itself; use --set runs.<name>." + key +
         "=… for one run";
}

}  // namespace stewart::spec_detail
