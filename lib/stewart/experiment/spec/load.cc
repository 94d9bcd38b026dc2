// The spec reader's entry points (spec.h): text or file → document, `--set`
// overrides, resolved runs and the warnings about overrides that change
// nothing.
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "stewart/experiment/spec.h"
#include "stewart/experiment/spec/document.h"
#include "stewart/experiment/spec/overrides.h"
#include "stewart/experiment/spec/resolve.h"

namespace stewart {
namespace {

// ParseExperimentSpec; a spec without `name` is named `default_name` when
// that is not empty (LoadExperimentSpec: the file's name without extension).
ExperimentSpec Parse(const std::string& yaml_text, const std::string& source,
                     const std::vector<std::string>& overrides, const std::string& default_name) {
  spec_detail::Document doc = spec_detail::ReadDocument(yaml_text, source);
  if (!default_name.empty() && doc.top.find("name") == doc.top.end()) {
    spec_detail::Put(doc.top, "name",
                     spec_detail::Leaf{YAML::Node(default_name), YAML::Node(), doc.source});
  }
  for (const std::string& argument : overrides) spec_detail::ApplyOverride(argument, doc);
  ExperimentSpec spec = spec_detail::Resolve(doc);
  for (const std::string& argument : overrides) {
    const std::string warning = spec_detail::OverriddenEverywhere(doc, argument);
    if (!warning.empty()) spec.warnings.push_back(warning);
  }
  return spec;
}

}  // namespace

ExperimentSpec ParseExperimentSpec(const std::string& yaml_text, const std::string& source,
                                   const std::vector<std::string>& overrides) {
  return Parse(yaml_text, source, overrides, "");
}

ExperimentSpec LoadExperimentSpec(const std::string& path,
                                  const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw SpecError(path, 0, 0, "", "cannot read the spec: it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw SpecError(path, 0, 0, "", std::string("cannot read the spec: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw SpecError(path, 0, 0, "", "cannot read the spec: read error");
  return Parse(text.str(), path, overrides, std::filesystem::path(path).stem().string());
}

}  // namespace stewart
