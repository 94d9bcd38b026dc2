#include "stewart/experiment/spec/yaml_diagnosis.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <sstream>
#include <vector>

namespace stewart {
namespace {

std::string At(int line, int column) { return std::to_string(line) + ":" + std::to_string(column); }

/// The first line (up to `last_line`; all when 0) whose leading whitespace
/// holds a tab, unless the line is blank or a comment.
std::optional<YamlDiagnosis> FindTabInIndentation(const std::string& text, int last_line) {
  std::size_t start = 0;
  for (int line = 1; last_line <= 0 || line <= last_line; ++line) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::size_t i = start;
    int tab_column = 0;
    for (; i < end && (text[i] == ' ' || text[i] == '\t'); ++i) {
      if (text[i] == '\t' && tab_column == 0) tab_column = static_cast<int>(i - start) + 1;
    }
    if (tab_column > 0 && i < end && text[i] != '#' && text[i] != '\r') {
      return YamlDiagnosis{line, tab_column, "",
                           "tab character in indentation; YAML indents with spaces"};
    }
    if (end == text.size()) break;
    start = end + 1;
  }
  return std::nullopt;
}

/// Follows the parser's events and keeps the collections open so far, each
/// with the dotted path of its key ("force", "platform.home", "runs[0]").
class OpenCollections : public YAML::EventHandler {
 public:
  struct Collection {
    bool flow = false;
    bool is_map = false;
    YAML::Mark mark;  // of its '{' or '[' (flow), or of its first token
    std::string path;
    bool expect_key = true;  // maps: the next node is a key
    std::string last_key;    // maps: the key of the next value
    int index = 0;           // sequences: the index of the next entry
  };
  std::vector<Collection> open;
  bool repeated_document = false;  // yaml-cpp bug 1040: a document that consumes nothing

  void OnDocumentStart(const YAML::Mark& mark) override {
    repeated_document = started_ && mark.pos == last_start_;
    started_ = true;
    last_start_ = mark.pos;
    open.clear();
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override { NextPath(nullptr); }
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override { NextPath(nullptr); }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string& value) override {
    NextPath(&value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value style) override {
    Push(false, style, mark);
  }
  void OnSequenceEnd() override { Pop(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value style) override {
    Push(true, style, mark);
  }
  void OnMapEnd() override { Pop(); }

 private:
  /// The path of the node starting now ("?" for a key of a map; a scalar
  /// key is remembered for the value that follows).
  std::string NextPath(const std::string* scalar) {
    if (open.empty()) return "";
    Collection& top = open.back();
    if (!top.is_map) return top.path + "[" + std::to_string(top.index++) + "]";
    if (top.expect_key) {
      top.expect_key = false;
      top.last_key = scalar != nullptr ? *scalar : "?";
      return "?";
    }
    top.expect_key = true;
    return top.path.empty() ? top.last_key : top.path + "." + top.last_key;
  }
  void Push(bool is_map, YAML::EmitterStyle::value style, const YAML::Mark& mark) {
    Collection c;
    c.path = NextPath(nullptr);
    c.flow = style == YAML::EmitterStyle::Flow;
    c.is_map = is_map;
    c.mark = mark;
    open.push_back(std::move(c));
  }
  void Pop() {
    if (!open.empty()) open.pop_back();
  }

  bool started_ = false;
  int last_start_ = 0;
};

std::optional<YamlDiagnosis> FindOpenFlow(const std::string& text, int error_line, int error_column,
                                          const std::string& error) {
  OpenCollections events;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(events) && !events.repeated_document) {
    }
    return std::nullopt;  // no error this time: nothing to say
  } catch (const YAML::Exception&) {
  }
  // The outermost open flow that is some key's value (a flow at the root
  // has no key: then its first open child that has one), and the innermost.
  const OpenCollections::Collection* outer = nullptr;
  const OpenCollections::Collection* inner = nullptr;
  for (const auto& c : events.open) {
    if (!c.flow) continue;
    if (outer == nullptr || (outer->path.empty() && !c.path.empty())) outer = &c;
    inner = &c;
  }
  if (outer == nullptr) return std::nullopt;
  const auto bracket = [](const OpenCollections::Collection& c) {
    return std::string(c.is_map ? "'{'" : "'['");
  };
  const auto closer = [](const OpenCollections::Collection& c) {
    return std::string(c.is_map ? "'}'" : "']'");
  };
  YamlDiagnosis d;
  d.line = outer->mark.line + 1;
  d.column = outer->mark.column + 1;
  // An unclosed flow that opens a block-sequence entry ("- {name: a, ...")
  // is read by yaml-cpp as the key of a block map opened at the same mark:
  // the entry is that map's path ("runs[0]").
  std::string path = outer->path;
  for (std::size_t i = 1; i < events.open.size(); ++i) {
    const OpenCollections::Collection& parent = events.open[i - 1];
    if (&events.open[i] == outer && path == "?" && parent.is_map && !parent.flow &&
        parent.mark.pos == outer->mark.pos) {
      path = parent.path;
    }
  }
  // A flow inside a complex key ("? [a, b" — and yaml-cpp also reads a bare
  // '{' at the root so) has no dotted key to name.
  d.key = path.find('?') == std::string::npos ? path : "";
  d.message =
      "the " + bracket(*outer) + " opened at line " + std::to_string(d.line) + " is never closed: ";
  if (inner == outer) {
    d.message += "no matching " + closer(*outer);
  } else {
    d.message += "the " + bracket(*inner) + " at " +
                 At(inner->mark.line + 1, inner->mark.column + 1) + " has no matching " +
                 closer(*inner);
  }
  d.message += " (malformed YAML" + (error_line > 0 ? " at " + At(error_line, error_column) : "") +
               ": " + error + ")";
  return d;
}

}  // namespace

std::optional<YamlDiagnosis> DiagnoseYamlError(const std::string& text, int error_line,
                                               int error_column, const std::string& error) {
  // An open flow first: inside a flow a tab may lead a line (it is no
  // indentation there).
  if (error == YAML::ErrorMsg::FLOW_END || error == YAML::ErrorMsg::END_OF_MAP_FLOW ||
      error == YAML::ErrorMsg::END_OF_SEQ_FLOW) {
    if (auto flow = FindOpenFlow(text, error_line, error_column, error)) return flow;
  }
  // A '- ' entry after a flow left open ("- {name: a, x: {b: 1}" then
  // "- {name: c}"): yaml-cpp's scanner stops at the next entry before the
  // flow reaches the parser. The text up to that line then ends inside the
  // open flow, which its parse names.
  if (error == YAML::ErrorMsg::BLOCK_ENTRY && error_line > 1) {
    std::size_t end = 0;
    for (int line = 1; line < error_line && end != std::string::npos; ++line) {
      end = text.find('\n', end);
      if (end != std::string::npos) ++end;
    }
    if (end != std::string::npos) {
      if (auto flow = FindOpenFlow(text.substr(0, end), error_line, error_column, error)) {
        return flow;
      }
    }
  }
  return FindTabInIndentation(text, error_line);
}

}  // namespace stewart
