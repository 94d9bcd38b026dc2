// The key table (key_table.h): its builders, its groups in file order, and
// lookups by key.
#include "stewart/experiment/spec/key_table.h"

#include <limits>
#include <utility>

#include "stewart/experiment/spec/key_groups.h"

namespace stewart::spec_detail {
namespace {

Keys MakeKeyTable() {
  Keys t;
  AddRunKeys(t);
  AddPlatformKeys(t);
  AddDesignKeys(t);
  AddPlantKeys(t);
  AddControllerKeys(t);
  AddEstimatorKeys(t);
  AddSensorKeys(t);
  AddForceKeys(t);
  AddForceProfileKeys(t);
  AddInitialKeys(t);
  AddReferenceKeys(t);
  AddActuatorKeys(t);
  AddMonitorKeys(t);
  AddOutputKeys(t);
  return t;
}

}  // namespace

KeySpec Key(std::string key, Kind kind, std::string unit, std::string meaning) {
  KeySpec k;
  k.key = std::move(key);
  k.kind = kind;
  k.unit = std::move(unit);
  k.meaning = std::move(meaning);
  return k;
}

KeySpec Real(std::string key, std::string unit, std::string meaning, double* (*get)(Resolved&)) {
  KeySpec k = Key(std::move(key), Kind::kReal, std::move(unit), std::move(meaning));
  k.reals = get;
  return k;
}

KeySpec RealOrNull(std::string key, std::string unit, std::string meaning,
                   double* (*get)(Resolved&), double null_value) {
  KeySpec k = Key(std::move(key), Kind::kRealOrNull, std::move(unit), std::move(meaning));
  k.reals = get;
  k.null_value = null_value;
  return k;
}

KeySpec RealOrNone(std::string key, std::string unit, std::string meaning,
                   double* (*get)(Resolved&)) {
  return RealOrNull(std::move(key), std::move(unit), std::move(meaning), get,
                    std::numeric_limits<double>::infinity());
}

KeySpec Reals(std::string key, int size, std::string unit, std::string meaning,
              double* (*get)(Resolved&)) {
  KeySpec k = Key(std::move(key), Kind::kReals, std::move(unit), std::move(meaning));
  k.reals = get;
  k.size = size;
  return k;
}

KeySpec Int(std::string key, std::string unit, std::string meaning, int* (*get)(Resolved&)) {
  KeySpec k = Key(std::move(key), Kind::kInt, std::move(unit), std::move(meaning));
  k.integer = get;
  return k;
}

KeySpec Bool(std::string key, std::string meaning, bool* (*get)(Resolved&)) {
  KeySpec k = Key(std::move(key), Kind::kBool, "", std::move(meaning));
  k.flag = get;
  return k;
}

KeySpec File(std::string key, std::string meaning, std::string* (*get)(Resolved&)) {
  KeySpec k = Key(std::move(key), Kind::kPath, "", std::move(meaning));
  k.text = get;
  return k;
}

KeySpec Choice(std::string key, std::string meaning, std::vector<std::string> choices,
               int (*get)(const Resolved&), void (*set)(Resolved&, int)) {
  KeySpec k = Key(std::move(key), Kind::kChoice, "", std::move(meaning));
  k.choices = std::move(choices);
  k.get_choice = get;
  k.set_choice = set;
  return k;
}

KeySpec OnPointPath(PointPath path, KeySpec k) {
  k.applies = path;
  return k;
}

void AddNumbers(Keys& t, const std::string& prefix, const std::vector<NumberKey>& rows) {
  for (const NumberKey& row : rows) {
    t.push_back(row.null_is_none ? RealOrNone(prefix + row.name, row.unit, row.meaning, row.get)
                                 : Real(prefix + row.name, row.unit, row.meaning, row.get));
  }
}

const std::vector<KeySpec>& KeyTable() {
  static const std::vector<KeySpec> table = MakeKeyTable();
  return table;
}

const KeySpec* FindLeaf(const std::string& key) {
  for (const KeySpec& k : KeyTable()) {
    if (k.key == key) return &k;
  }
  return nullptr;
}

const std::set<std::string>& MapKeys() {
  static const std::set<std::string> maps = [] {
    std::set<std::string> s;
    for (const KeySpec& k : KeyTable()) {
      for (auto dot = k.key.find('.'); dot != std::string::npos; dot = k.key.find('.', dot + 1)) {
        s.insert(k.key.substr(0, dot));
      }
    }
    return s;
  }();
  return maps;
}

bool IsMapKey(const std::string& key) { return key.empty() || MapKeys().count(key) > 0; }

std::string ChoiceName(const KeySpec& spec, const Resolved& r) {
  return spec.choices[static_cast<std::size_t>(spec.get_choice(r))];
}

PointPath PointPathOf(const ScenarioConfig& config) {
  return config.force.point.kind == ForcePointPath::Kind::kFixed ? PointPath::kFixed
                                                                 : PointPath::kCircle;
}

KeySpec AsPlatformKey(const KeySpec& spec) {
  KeySpec k = spec;
  k.design = false;
  return k;
}

Resolved DesignView(const Resolved& r) {
  Resolved view;
  view.config.platform = r.config.DesignPlatform();
  return view;
}

}  // namespace stewart::spec_detail
