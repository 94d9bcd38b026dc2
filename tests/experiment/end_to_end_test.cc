// Every paper scenario (experiments/paper-scenarios.txt) run through the
// installed stewart-run: its file holds the metrics the library computes for
// the same spec.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "stewart/experiment/spec.h"
#include "stewart/io/hdf5_writer.h"
#include "stewart/sim/metrics.h"

namespace stewart {
namespace {

// Same spec, same seed, same code: the binary and the library do the same
// floating-point operations in the same order, so the metrics are equal bit
// for bit. NaN (a force that never settles) must match NaN.
void ExpectSameMetric(const std::string& where, double from_file, double from_library) {
  if (std::isnan(from_library)) {
    EXPECT_TRUE(std::isnan(from_file)) << where;
  } else {
    EXPECT_EQ(from_file, from_library) << where;
  }
}

// The names of experiments/paper-scenarios.txt, one a line ('#' starts a
// comment); none when the file cannot be read.
std::vector<std::string> PaperScenarios() {
  std::ifstream in(std::string(STEWART_EXPERIMENTS_DIR) + "/paper-scenarios.txt");
  std::vector<std::string> names;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line.substr(0, line.find('#')));
    std::string name;
    if (words >> name) names.push_back(name);
  }
  return names;
}

TEST(PaperScenarioList, NamesTheScenarios) {
  const std::vector<std::string> names = PaperScenarios();
  ASSERT_FALSE(names.empty()) << STEWART_EXPERIMENTS_DIR "/paper-scenarios.txt";
  for (const std::string& name : names) {
    EXPECT_TRUE(std::ifstream(std::string(STEWART_EXPERIMENTS_DIR) + "/" + name + ".yaml")) << name;
  }
}

class EndToEnd : public ::testing::TestWithParam<std::string> {};

TEST_P(EndToEnd, FileMetricsEqualTheLibrarys) {
  const std::string spec_path = std::string(STEWART_EXPERIMENTS_DIR) + "/" + GetParam() + ".yaml";
  const std::string out = ::testing::TempDir() + "e2e-" + GetParam() + ".h5";
  std::remove(out.c_str());
  const std::string command =
      std::string(STEWART_RUN_BINARY) + " " + spec_path + " -o " + out + " --quiet --force";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;

  const ExperimentSpec spec = LoadExperimentSpec(spec_path);
  const TraceReader reader(out);
  ASSERT_EQ(reader.ListRuns().size(), spec.runs.size());
  for (const RunSpec& run : spec.runs) {
    ClosedLoopResult result;
    const Metrics library = ComputeMetrics(run.config, &result);
    ASSERT_TRUE(result.status.ok()) << result.status.message;
    for (const auto& [name, value] : library.Named()) {
      ExpectSameMetric(run.name + "/" + name, reader.ReadScalar(run.name + "/metrics/" + name),
                       value);
    }
    EXPECT_EQ(reader.ReadInteger(run.name + "/metrics/steps"), result.counters.steps);
    EXPECT_EQ(reader.ReadShape(run.name + "/t")[0], static_cast<std::uint64_t>(result.samples));
  }
  std::remove(out.c_str());
}

INSTANTIATE_TEST_SUITE_P(Experiments, EndToEnd, ::testing::ValuesIn(PaperScenarios()),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n) c = (c == '-') ? '_' : c;
                           return n;
                         });

}  // namespace
}  // namespace stewart
