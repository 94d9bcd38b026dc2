// Regressions of the spec fuzzer (tests/fuzz/spec_fuzz.cc, scripts/fuzz):
// every file of tests/fuzz/regressions/ goes through ParseExperimentSpec,
// which must return or throw SpecError (spec.h) — no crash, no hang, no
// other exception; plus one test per fix in the spec reader
// (lib/stewart/experiment/spec/), for inputs too large to keep as files.
//
// A file is split as the fuzz target splits its input: the YAML document is
// everything before the first "\n--set "; each further "\n--set " starts one
// KEY=VALUE override, running to the next marker.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "stewart/experiment/spec.h"

namespace stewart {
namespace {

namespace fs = std::filesystem;

const fs::path kRegressions =
    fs::path(__FILE__).parent_path().parent_path() / "fuzz" / "regressions";

struct FuzzInput {
  std::string yaml;
  std::vector<std::string> overrides;
};

FuzzInput Split(const std::string& input) {
  const std::string marker = "\n--set ";
  FuzzInput in;
  std::size_t end = input.find(marker);
  in.yaml = input.substr(0, end);
  while (end != std::string::npos) {
    const std::size_t start = end + marker.size();
    end = input.find(marker, start);
    in.overrides.push_back(input.substr(start, end == std::string::npos ? end : end - start));
  }
  return in;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Loads `text` split as above: "" when it loads, else the SpecError's
/// message; any other exception fails the test.
std::string Replay(const std::string& text, const std::string& name) {
  const FuzzInput in = Split(text);
  try {
    const ExperimentSpec spec = ParseExperimentSpec(in.yaml, name, in.overrides);
    EXPECT_FALSE(spec.runs.empty()) << name;
    return "";
  } catch (const SpecError& e) {
    EXPECT_FALSE(std::string(e.what()).empty()) << name;
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << name << ": undocumented exception escaped: " << e.what();
  } catch (...) {
    ADD_FAILURE() << name << ": undocumented non-std exception escaped";
  }
  return "(undocumented exception)";
}

TEST(SpecFuzzRegression, EveryFileLoadsOrThrowsSpecError) {
  ASSERT_TRUE(fs::is_directory(kRegressions)) << kRegressions;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kRegressions)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty()) << "no regression inputs in " << kRegressions;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    const std::string result = Replay(ReadFile(file), file.filename().string());
    std::cout << "  " << file.filename().string() << ": "
              << (result.empty() ? "loads" : result.substr(0, 160)) << "\n";
  }
}

/// The SpecError message of a spec (with overrides), or "" when it loads.
std::string ErrorOf(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    ParseExperimentSpec(yaml, "spec.yaml", overrides);
    return "";
  } catch (const SpecError& e) {
    return e.what();
  }
}

// --set runs.<index> beyond size_t: std::stoul threw std::out_of_range.
TEST(SpecFuzzRegression, HugeRunIndexIsOutOfRange) {
  const std::string message =
      ErrorOf("runs: [{name: a}]\n", {"runs.99999999999999999999999.force.on=1"});
  EXPECT_NE(message.find("run index 99999999999999999999999 out of range"), std::string::npos)
      << message;
}

// A stray ',' made YAML::LoadAll loop forever, allocating as it went.
TEST(SpecFuzzRegression, StrayCommaIsMalformedYaml) {
  EXPECT_EQ(ErrorOf(","), "spec.yaml:1:1: malformed YAML: unexpected character");
  EXPECT_EQ(ErrorOf("# a comment\n,\n"), "spec.yaml:2:1: malformed YAML: unexpected character");
  // A second document is still named as such, at its first node.
  EXPECT_EQ(ErrorOf("seed: 1\n---\nseed: 2\n"), "spec.yaml:3:1: expected one YAML document, got 2");
  EXPECT_EQ(ErrorOf("seed: 1\n--- 5\n---\n"), "spec.yaml:2:5: expected one YAML document, got 3");
  EXPECT_EQ(ErrorOf(""), "");
  EXPECT_EQ(ErrorOf("# only a comment\n"), "");
  EXPECT_EQ(ErrorOf("---\nseed: 3\n...\n"), "");
}

// A number of 50 000 digits overflowed the stack in std::regex (SIGSEGV).
TEST(SpecFuzzRegression, VeryLongNumberIsNotANumber) {
  const std::string digits(200000, '7');
  std::string message = ErrorOf("duration: " + digits + "\n");
  EXPECT_EQ(message.rfind("spec.yaml:1:11: duration: expected a number, got '777", 0), 0)
      << message.substr(0, 200);
  message = ErrorOf("plant: {max_steps: " + digits + "}\n");
  EXPECT_EQ(message.rfind("spec.yaml:1:20: plant.max_steps: expected an integer, got '777", 0), 0)
      << message.substr(0, 200);
  message = ErrorOf("", {"duration=" + digits});
  EXPECT_NE(message.find("duration: expected a number"), std::string::npos)
      << message.substr(0, 200);
  // Long but sane numbers still load.
  EXPECT_EQ(ErrorOf("duration: 8." + std::string(900, '0') + "1\n"), "");
}

// `seed: {count: 1000000000}` (or a few long axes) hung the loader while it
// resolved every point; a spec holds at most 100 000 runs.
TEST(SpecFuzzRegression, HugeSweepsAreRejectedAtOnce) {
  EXPECT_EQ(ErrorOf("sweep: {seed: {count: 1000000000}}\n"),
            "spec.yaml:1:23: sweep.seed.count: at most 100000 runs per spec, got 1000000000");
  EXPECT_EQ(ErrorOf("sweep: {seed: {count: 9223372036854775807}}\n").find("at most 100000 runs"),
            std::string("spec.yaml:1:23: sweep.seed.count: ").size());
  std::string values = "[";
  for (int i = 0; i < 400; ++i) values += (i ? ", 0." : "0.") + std::to_string(i + 1);
  values += "]";
  const std::string grid = "sweep:\n  sensors.point_std: " + values +
                           "\n  sensors.leg_length_std: " + values +
                           "\n  estimator.process_std.force: " + values + "\n";
  EXPECT_EQ(ErrorOf(grid),
            "spec.yaml:3:3: sweep.sensors.leg_length_std: too many runs: at most 100000 per spec "
            "(runs × sweep points)");
  // runs × points counts: 2 runs × 60 000 points.
  EXPECT_NE(ErrorOf("runs: [{name: a}, {name: b}]\n", {"sweep.seed={count: 60000}"})
                .find("too many runs"),
            std::string::npos);
  // Below the limit it loads: 3 runs × 4 points.
  const ExperimentSpec spec = ParseExperimentSpec(
      "runs: [{name: a}, {name: b}, {name: c}]\nsweep: {seed: {count: 4}}\n", "spec.yaml");
  EXPECT_EQ(spec.runs.size(), 12u);
}

// Deep nesting: yaml-cpp parses recursively, but stops at 500 levels with
// YAML::DeepRecursion (a ParserException), reported as malformed YAML; the
// loader's own recursion (Flatten) follows known keys only, at most 3 deep.
TEST(SpecFuzzRegression, DeepNestingIsMalformedYaml) {
  const auto nested = [](char open, char close, int depth) {
    return std::string(depth, open) + std::string(depth, close);
  };
  std::string message = ErrorOf("sweep: {duration: " + nested('[', ']', 100000) + "}\n");
  EXPECT_NE(message.find("malformed YAML: nested too deeply"), std::string::npos)
      << message.substr(0, 200);
  std::string maps;
  for (int i = 0; i < 5000; ++i) maps += "{a: ";
  message = ErrorOf("platform: " + maps + "1" + std::string(5000, '}') + "\n");
  EXPECT_NE(message.find("malformed YAML: nested too deeply"), std::string::npos)
      << message.substr(0, 200);
  std::string block;
  for (int i = 0; i < 3000; ++i) block += std::string(i, ' ') + "k:\n";
  message = ErrorOf(block);
  EXPECT_NE(message.find("malformed YAML: nested too deeply"), std::string::npos)
      << message.substr(0, 200);
  message = ErrorOf("", {"force.vector=" + nested('[', ']', 100000)});
  EXPECT_NE(message.find("malformed YAML value: nested too deeply"), std::string::npos)
      << message.substr(0, 200);
  // Below the limit the loader sees the nodes, and rejects them as values.
  message = ErrorOf("sweep: {duration: " + nested('[', ']', 400) + "}\n");
  EXPECT_NE(message.find("duration: expected a number, got a sequence"), std::string::npos)
      << message;
  EXPECT_EQ(message.find("malformed"), std::string::npos) << message;
}

// `name: "step\r…"`: yaml-cpp wrote the control characters unquoted and the
// resolved YAML read back as another name.
TEST(SpecFuzzRegression, NamesWithControlCharactersAreRejected) {
  EXPECT_EQ(ErrorOf("name: \"step\\r\"\n"),
            "spec.yaml:1:7: name: must not contain control characters");
  EXPECT_EQ(ErrorOf("runs: [{name: \"a\\tb\"}]\n"),
            "spec.yaml:1:15: runs[0].name: must not contain control characters");
  EXPECT_NE(ErrorOf("runs: [{name: a}]\n", {"runs.a.name=\"x\\u0001\""})
                .find("must not contain control characters"),
            std::string::npos);
  // Every resolved YAML reads back to itself (what the fuzzer checks).
  for (const char* name : {"step", "null", "~", "true", "123", "a b", "é", "'q'", "#x"}) {
    SCOPED_TRACE(name);
    const std::string yaml = std::string("name: \"") + name + "\"\n";
    const ExperimentSpec spec = ParseExperimentSpec(yaml, "spec.yaml");
    ASSERT_EQ(spec.name, name);
    const ExperimentSpec again = ParseExperimentSpec(spec.runs[0].resolved_yaml, "resolved.yaml");
    EXPECT_EQ(again.name, name);
    EXPECT_EQ(again.runs[0].resolved_yaml, spec.runs[0].resolved_yaml);
  }
}

}  // namespace
}  // namespace stewart
