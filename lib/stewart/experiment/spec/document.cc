#include "stewart/experiment/spec/document.h"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <memory>
#include <sstream>

#include "stewart/experiment/spec.h"
#include "stewart/experiment/spec/did_you_mean.h"
#include "stewart/experiment/spec/key_table.h"
#include "stewart/experiment/spec/yaml_diagnosis.h"

namespace stewart::spec_detail {
namespace {

/// `layer` ← the known key `key` (a leaf or a map of leaves) given `value`.
void MergeKey(const YAML::iterator::value_type& entry, const std::string& key,
              const SourcePtr& source, Layer& layer) {
  Layer flat;
  Flatten(entry.second, &entry.first, key, source, flat);
  Merge(layer, flat);
}

/// The node an error about `entry`'s value points at: the value, or its key
/// when the value is empty.
const YAML::Node& ValueOrKey(const YAML::iterator::value_type& entry) {
  return entry.second.IsNull() ? entry.first : entry.second;
}

RunLayer ReadRun(const YAML::Node& node, int index, const SourcePtr& source) {
  const std::string where = "runs[" + std::to_string(index) + "]";
  if (!node.IsMap()) {
    Fail(LocationOf(node, *source), where, "expected a map with a name, got " + Describe(node));
  }
  CheckMapKeys(node, where, *source);
  RunLayer run;
  run.location = LocationOf(node, *source);
  bool has_name = false;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (key == "name") {
      run.name_location = LocationOf(ValueOrKey(*it), *source);
      if (!it->second.IsScalar()) {
        Fail(run.name_location, where + ".name", "expected a string, got " + Describe(it->second));
      }
      run.name = it->second.Scalar();
      has_name = true;
      CheckRunName(run.name, run.name_location, where + ".name");
    } else if (key == "runs" || key == "sweep") {
      Fail(LocationOf(it->first, *source), where + "." + key, "not allowed inside a run");
    } else if (!FindLeaf(key) && !IsMapKey(key)) {
      FailUnknownKey(LocationOf(it->first, *source), key, false);
    } else {
      MergeKey(*it, key, source, run.layer);
    }
  }
  if (!has_name) Fail(run.location, where + ".name", "every run needs a name");
  return run;
}

/// Records where each document of a stream and its root node start.
class DocumentCounter : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;  // of each document
  std::vector<YAML::Mark> roots;   // of each document's root node

  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { Node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { Node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    Node(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    Node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    Node(mark);
  }
  void OnMapEnd() override {}

 private:
  void Node(const YAML::Mark& mark) {
    if (roots.size() < starts.size()) roots.push_back(mark);
  }
};

/// The root node of the one YAML document in `text` (null for an empty text).
///
/// YAML::LoadAll of yaml-cpp 0.7 loops forever, adding a null document per
/// turn until memory runs out, on a token that cannot start a node (a stray
/// ',': upstream bug 1040, fixed after 0.8.0): the parser reports a
/// document without consuming the token. So the documents are counted here,
/// a document starting where the previous one did is reported as malformed,
/// and the first is loaded with YAML::Load (which parses one document).
YAML::Node LoadOneDocument(const std::string& text, const std::string& file) {
  DocumentCounter counter;
  std::vector<YAML::Node> documents;  // the first, when it is the only one
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(counter)) {
      const std::vector<YAML::Mark>& starts = counter.starts;
      if (starts.size() > 1 && starts.back().pos == starts[starts.size() - 2].pos) {
        throw SpecError(file, starts.back().line + 1, starts.back().column + 1, "",
                        "malformed YAML: unexpected character");
      }
    }
    if (counter.starts.size() == 1) documents.push_back(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? 0 : e.mark.line + 1;
    const int column = e.mark.is_null() ? 0 : e.mark.column + 1;
    if (const auto d = DiagnoseYamlError(text, line, column, YamlMessage(e))) {
      throw SpecError(file, d->line, d->column, d->key, d->message);  // a tab, an open flow
    }
    throw SpecError(file, line, column, "", "malformed YAML: " + YamlMessage(e));
  }
  if (counter.starts.size() > 1) {
    const YAML::Mark& second = counter.roots.size() > 1 ? counter.roots[1] : counter.starts[1];
    Fail(Location{file, second.line + 1, second.column + 1, ""}, "",
         "expected one YAML document, got " + std::to_string(counter.starts.size()));
  }
  return documents.empty() ? YAML::Node() : documents[0];
}

void ReadRuns(const YAML::iterator::value_type& entry, Document& doc) {
  doc.runs_location = LocationOf(ValueOrKey(entry), *doc.source);
  if (entry.second.IsNull()) return;
  if (!entry.second.IsSequence()) {
    Fail(doc.runs_location, "runs", "expected a sequence of runs, got " + Describe(entry.second));
  }
  doc.has_runs = true;
  for (std::size_t i = 0; i < entry.second.size(); ++i) {
    doc.runs.push_back(ReadRun(entry.second[i], static_cast<int>(i), doc.source));
  }
}

void ReadRoot(const YAML::Node& root, Document& doc) {
  doc.location = LocationOf(root, *doc.source);
  if (!root.IsMap()) Fail(doc.location, "", "expected a map of keys, got " + Describe(root));
  CheckMapKeys(root, "", *doc.source);
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (key == "runs") {
      ReadRuns(*it, doc);
    } else if (key == "sweep") {
      doc.sweep = ReadSweep(it->second, LocationOf(ValueOrKey(*it), *doc.source), doc.source);
    } else if (!FindLeaf(key) && !IsMapKey(key)) {
      FailUnknownKey(LocationOf(it->first, *doc.source), key, true);
    } else {
      MergeKey(*it, key, doc.source, doc.top);
    }
  }
}

}  // namespace

void CheckRunName(const std::string& name, const Location& loc, const std::string& key) {
  if (name.empty()) Fail(loc, key, "must not be empty");
  // Fuzz fix: yaml-cpp writes control characters unquoted, so the resolved
  // YAML of `name: "step\r\r"` read back as another name (and a name is also
  // an HDF5 group and a file name, and goes into one-line error messages).
  if (std::any_of(name.begin(), name.end(), [](unsigned char c) { return c < 0x20 || c == 0x7f; }))
    Fail(loc, key, "must not contain control characters");
  if (name.find('/') != std::string::npos)
    Fail(loc, key, "must not contain '/', got '" + name + "'");
}

std::vector<SweepAxis> ReadSweep(const YAML::Node& node, const Location& where,
                                 const SourcePtr& source) {
  std::vector<SweepAxis> axes;
  if (node.IsNull()) return axes;
  if (!node.IsMap()) {
    Fail(where, "sweep", "expected a map of dotted keys to lists of values, got " + Describe(node));
  }
  CheckMapKeys(node, "sweep", *source);
  for (auto it = node.begin(); it != node.end(); ++it) {
    axes.push_back({it->first.Scalar(), LocationOf(it->first, *source), it->second, source});
  }
  return axes;
}

Document ReadDocument(const std::string& text, const std::string& file) {
  Document doc;
  doc.source = std::make_shared<Source>(Source{file, false, 0, ""});
  doc.location = Location{file, 0, 0, ""};
  const YAML::Node root = LoadOneDocument(text, file);
  if (!root.IsNull()) ReadRoot(root, doc);  // else an empty spec: all defaults
  return doc;
}

}  // namespace stewart::spec_detail
