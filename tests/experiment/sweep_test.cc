// Sweeps through the runner (experiment/runner.h) and merge
// (experiment/merge.h): --jobs does not change a number, shards merge into
// exactly the unsharded file, merge refuses shards that do not fit, and a
// failed sweep point is marked while the others run.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "stewart/experiment/merge.h"
#include "stewart/experiment/runner.h"
#include "stewart/experiment/spec.h"
#include "stewart/io/hdf5_writer.h"
#include "stewart/sim/metrics.h"
#include "temp_folder_test.h"

namespace stewart {
namespace {

namespace fs = std::filesystem;

// A 2×2 grid: point_std fastest-but-one, seed fastest (points 0..3).
constexpr char kSweep[] =
    "name: sw\n"
    "duration: 0.3\n"
    "force: {on: 0.1, off: 0.2}\n"
    "sweep:\n"
    "  sensors.point_std: [0.001, 0.01]\n"
    "  seed: {count: 2}\n";

// The same grid over plant.max_steps: with 1 step CVODE fails at once
// (points 2 and 3).
constexpr char kFailingSweep[] =
    "name: fl\n"
    "duration: 0.3\n"
    "force: {on: 0.1, off: 0.2}\n"
    "sweep:\n"
    "  plant.max_steps: [100000, 1]\n"
    "  seed: {count: 2}\n";

const char* const kGroupStringAttributes[] = {"spec", "version", "status", "message",
                                              "status_quantity"};
const char* const kGroupNumberAttributes[] = {"seed", "output_every", "status_time"};
const char* const kShardMarks[] = {root_attribute::kShardIndex, root_attribute::kShardCount,
                                   root_attribute::kShardTotalPoints,
                                   root_attribute::kShardAllPoints};

// Bit for bit (NaN == NaN when its bits are equal).
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSameMatrix(const std::string& where, const Eigen::MatrixXd& a,
                      const Eigen::MatrixXd& b) {
  ASSERT_EQ(a.rows(), b.rows()) << where;
  ASSERT_EQ(a.cols(), b.cols()) << where;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(SameBits(a(i), b(i)))
        << where << " element " << i << ": " << a(i) << " vs " << b(i);
  }
}

void ExpectSameSummary(const SummaryTable& a, const SummaryTable& b) {
  EXPECT_EQ(a.string_columns, b.string_columns);
  EXPECT_EQ(a.number_columns, b.number_columns);
  EXPECT_EQ(a.units, b.units);
  EXPECT_EQ(a.strings, b.strings);
  ASSERT_EQ(a.numbers.size(), b.numbers.size());
  for (std::size_t r = 0; r < a.numbers.size(); ++r) {
    ExpectSameMatrix("/summary row " + std::to_string(r),
                     Eigen::Map<const Eigen::VectorXd>(a.numbers[r].data(), a.numbers[r].size()),
                     Eigen::Map<const Eigen::VectorXd>(b.numbers[r].data(), b.numbers[r].size()));
  }
}

// Every run's datasets (with their units) and metrics, every group
// attribute, the root attributes but the shard marks, and /summary: equal.
void ExpectSameFiles(const std::string& path_a, const std::string& path_b) {
  const TraceReader a(path_a), b(path_b);
  for (const char* name : {"version", "spec_name", root_attribute::kSpecHash}) {
    EXPECT_EQ(a.ReadStringAttribute("/", name), b.ReadStringAttribute("/", name)) << name;
  }
  ASSERT_EQ(a.ListRuns(), b.ListRuns());
  ASSERT_FALSE(a.ListRuns().empty());
  for (const std::string& run : a.ListRuns()) {
    for (const char* name : kGroupStringAttributes) {
      EXPECT_EQ(a.ReadStringAttribute(run, name), b.ReadStringAttribute(run, name)) << run << name;
    }
    for (const char* name : kGroupNumberAttributes) {
      EXPECT_TRUE(SameBits(a.ReadNumberAttribute(run, name), b.ReadNumberAttribute(run, name)))
          << run << " " << name;
    }
    ASSERT_EQ(a.ListChildren(run), b.ListChildren(run)) << run;
    for (const std::string& child : a.ListChildren(run)) {
      if (child == "metrics") continue;
      const std::string path = run + "/" + child;
      ExpectSameMatrix(path, a.ReadDataset(path), b.ReadDataset(path));
      EXPECT_EQ(a.ReadUnits(path), b.ReadUnits(path)) << path;
    }
    ASSERT_EQ(a.ListChildren(run + "/metrics"), b.ListChildren(run + "/metrics")) << run;
    for (const std::string& metric : a.ListChildren(run + "/metrics")) {
      const std::string path = run + "/metrics/" + metric;
      ExpectSameMatrix(path, a.ReadDataset(path), b.ReadDataset(path));
    }
  }
  ASSERT_EQ(a.Exists("summary"), b.Exists("summary"));
  if (a.Exists("summary")) ExpectSameSummary(a.ReadSummary(), b.ReadSummary());
}

class SweepTest : public TempFolderTest {
 protected:
  // Runs `spec` into the file `name` of the test folder.
  ExperimentOutcome Run(const ExperimentSpec& spec, const std::string& name, int jobs,
                        std::optional<Shard> shard = std::nullopt) {
    RunnerOptions options;
    options.output_path = Path(name);
    options.version = "sweep-test";
    options.jobs = jobs;
    options.shard = shard;
    return RunExperiment(spec, options);
  }

  // Shards 0/2 and 1/2 of kSweep as "s0.h5" and "s1.h5".
  void WriteShards() {
    const ExperimentSpec spec = ParseExperimentSpec(kSweep, "sweep.yaml");
    ASSERT_TRUE(Run(spec, "s0.h5", 2, Shard{0, 2}).committed);
    ASSERT_TRUE(Run(spec, "s1.h5", 1, Shard{1, 2}).committed);
  }

  // Expects MergeShards of `shards` into "out.h5" to throw a MergeError
  // naming each of `needles`, and to leave no file behind.
  void ExpectMergeRefused(const std::vector<std::string>& shards,
                          const std::vector<std::string>& needles) {
    std::vector<std::string> paths;
    for (const std::string& s : shards) paths.push_back(Path(s));
    try {
      MergeShards(Path("out.h5"), paths, false);
      ADD_FAILURE() << "merge accepted the shards";
    } catch (const MergeError& e) {
      for (const std::string& needle : needles)
        EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(Path("out.h5")));
  }
};

TEST_F(SweepTest, JobsDoNotChangeOneBit) {
  const ExperimentSpec spec = ParseExperimentSpec(kSweep, "sweep.yaml");
  ASSERT_EQ(spec.runs.size(), 4u);
  const ExperimentOutcome one = Run(spec, "j1.h5", 1);
  const ExperimentOutcome two = Run(spec, "j2.h5", 2);
  ASSERT_TRUE(one.committed);
  ASSERT_TRUE(two.committed);
  ASSERT_EQ(two.runs.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(two.runs[i].name, "sw/" + std::to_string(i));  // spec order
    EXPECT_EQ(two.runs[i].samples, 301);
    EXPECT_TRUE(SameBits(two.runs[i].metrics.peak_z, one.runs[i].metrics.peak_z));
  }
  ExpectSameFiles(Path("j1.h5"), Path("j2.h5"));

  // The summary: one row per point, numeric swept values as numbers
  // (integers as int64), its metrics and counters equal to the group's.
  const TraceReader reader(Path("j2.h5"));
  const SummaryTable summary = reader.ReadSummary();
  EXPECT_EQ(summary.string_columns, (std::vector<std::string>{"run", "base_run"}));
  std::vector<std::string> order = {"run",  "base_run",    "sensors.point_std",
                                    "seed", "sweep_index", "status_ok"};
  for (const auto& [name, value] : Metrics{}.Named()) order.push_back(name);
  for (const auto& [name, value] : IntegratorCounters{}.Named()) order.push_back(name);
  EXPECT_EQ(summary.order, order);
  ASSERT_EQ(summary.number_columns.size(),
            1 + Metrics{}.Named().size() - 1);  // saturated_samples: int
  EXPECT_EQ(summary.number_columns[0], "sensors.point_std");
  ASSERT_GE(summary.integer_columns.size(), 4u);
  EXPECT_EQ(summary.integer_columns[0], "seed");
  EXPECT_EQ(summary.integer_columns[1], "sweep_index");
  EXPECT_EQ(summary.integer_columns[2], "status_ok");
  EXPECT_EQ(summary.integer_columns[3], "saturated_samples");
  // A unit per column: the swept key's, each metric's as in its dataset, 1 for counts.
  ASSERT_EQ(summary.units.size(), order.size());
  EXPECT_EQ(summary.units[0], "");   // run
  EXPECT_EQ(summary.units[2], "m");  // sensors.point_std
  EXPECT_EQ(summary.units[3], "1");  // seed
  for (std::size_t c = 4; c < order.size(); ++c) {
    const std::string dataset = "sw/0/metrics/" + order[c];
    if (reader.Exists(dataset)) {
      EXPECT_EQ(summary.units[c], reader.ReadUnits(dataset)) << order[c];
    }
  }
  EXPECT_EQ(summary.units.back(), "1");  // a counter
  ASSERT_EQ(summary.rows(), 4u);
  const double point_std[] = {0.001, 0.001, 0.01, 0.01};
  for (std::size_t r = 0; r < 4; ++r) {
    const std::string run = "sw/" + std::to_string(r);
    EXPECT_EQ(summary.strings[r], (std::vector<std::string>{run, "sw"}));
    EXPECT_EQ(summary.numbers[r][0], point_std[r]);
    EXPECT_EQ(summary.integers[r][0], static_cast<std::int64_t>(r % 2 + 1));  // seed
    EXPECT_EQ(summary.integers[r][1], static_cast<std::int64_t>(r));
    EXPECT_EQ(summary.integers[r][2], 1);
    for (std::size_t c = 1; c < summary.number_columns.size(); ++c) {
      const std::string metric = run + "/metrics/" + summary.number_columns[c];
      EXPECT_TRUE(SameBits(summary.numbers[r][c], reader.ReadScalar(metric))) << metric;
    }
    for (std::size_t c = 3; c < summary.integer_columns.size(); ++c) {
      const std::string metric = run + "/metrics/" + summary.integer_columns[c];
      EXPECT_EQ(static_cast<double>(summary.integers[r][c]), reader.ReadScalar(metric)) << metric;
    }
    EXPECT_EQ(reader.ReadUint64Attribute(run, "seed"), r % 2 + 1);
  }
  // The seeds and the point noise matter: the four points differ.
  EXPECT_NE(summary.numbers[0][1], summary.numbers[1][1]);
  EXPECT_NE(summary.numbers[0][1], summary.numbers[2][1]);
}

TEST_F(SweepTest, ShardsMergeIntoTheUnshardedFile) {
  const ExperimentSpec spec = ParseExperimentSpec(kSweep, "sweep.yaml");
  ASSERT_TRUE(Run(spec, "full.h5", 2).committed);
  WriteShards();
  {
    const TraceReader shard(Path("s1.h5"));
    EXPECT_EQ(shard.ListRuns(), (std::vector<std::string>{"sw/1", "sw/3"}));
    EXPECT_EQ(shard.ReadNumberAttribute("/", root_attribute::kShardIndex), 1.0);
    EXPECT_EQ(shard.ReadNumberAttribute("/", root_attribute::kShardCount), 2.0);
    EXPECT_EQ(shard.ReadNumberAttribute("/", root_attribute::kShardTotalPoints), 4.0);
    EXPECT_EQ(shard.ReadStringAttribute("/", root_attribute::kShardAllPoints),
              "sw/0\nsw/1\nsw/2\nsw/3\n");
    const SummaryTable partial = shard.ReadSummary();
    ASSERT_EQ(partial.rows(), 2u);
    EXPECT_EQ(partial.integers[0][1], 1);  // sweep_index
    EXPECT_EQ(partial.integers[1][1], 3);
  }
  // Shard order on the command line does not matter.
  const MergeOutcome merged = MergeShards(Path("merged.h5"), {Path("s1.h5"), Path("s0.h5")}, false);
  EXPECT_TRUE(merged.committed);
  EXPECT_EQ(merged.points, 4u);
  ExpectSameFiles(Path("merged.h5"), Path("full.h5"));
  const TraceReader reader(Path("merged.h5"));
  for (const char* mark : kShardMarks) EXPECT_FALSE(reader.HasAttribute("/", mark)) << mark;
  EXPECT_EQ(reader.ReadSummary().integers[2][1], 2);  // sweep-index order
  // An existing output is replaced only with overwrite.
  EXPECT_THROW(MergeShards(Path("merged.h5"), {Path("s0.h5"), Path("s1.h5")}, false), OutputError);
  EXPECT_EQ(MergeShards(Path("merged.h5"), {Path("s0.h5"), Path("s1.h5")}, true).points, 4u);
}

TEST_F(SweepTest, RunsWithoutSweepShardByPosition) {
  const ExperimentSpec spec = ParseExperimentSpec(
      "name: st\nduration: 0.2\nruns:\n  - {name: a}\n  - {name: b, seed: 5}\n  - {name: c}\n",
      "runs.yaml");
  ASSERT_TRUE(Run(spec, "full.h5", 3).committed);
  ASSERT_TRUE(Run(spec, "s0.h5", 1, Shard{0, 2}).committed);
  ASSERT_TRUE(Run(spec, "s1.h5", 1, Shard{1, 2}).committed);
  EXPECT_EQ(TraceReader(Path("s0.h5")).ListRuns(), (std::vector<std::string>{"a", "c"}));
  EXPECT_EQ(TraceReader(Path("s1.h5")).ListRuns(), (std::vector<std::string>{"b"}));
  EXPECT_EQ(MergeShards(Path("merged.h5"), {Path("s0.h5"), Path("s1.h5")}, false).points, 3u);
  ExpectSameFiles(Path("merged.h5"), Path("full.h5"));
  EXPECT_FALSE(TraceReader(Path("merged.h5")).Exists("summary"));
}

TEST_F(SweepTest, MergeRefusesShardsThatDoNotFit) {
  WriteShards();
  ExpectMergeRefused({"s0.h5"}, {"2 of 4 points in no shard", "sw/1", "sw/3"});
  ExpectMergeRefused({"s0.h5", "s1.h5", "s0.h5"},
                     {"2 points in more than one shard", "sw/0", "sw/2"});
  // Shard 1/2 of another experiment (one value differs).
  const ExperimentSpec other =
      ParseExperimentSpec(kSweep, "sweep.yaml", {"sensors.leg_length_std=2e-5"});
  EXPECT_NE(ExperimentHash(other), ExperimentHash(ParseExperimentSpec(kSweep, "sweep.yaml")));
  ASSERT_TRUE(Run(other, "other1.h5", 1, Shard{1, 2}).committed);
  ExpectMergeRefused({"s0.h5", "other1.h5"}, {"different experiments", "spec_hash"});
  // A file written without --shard.
  ASSERT_TRUE(Run(ParseExperimentSpec(kSweep, "sweep.yaml"), "full.h5", 2).committed);
  ExpectMergeRefused({"full.h5"}, {"is not a shard", "shard_index"});
  ExpectMergeRefused({}, {"no shard files"});
}

TEST_F(SweepTest, FailedPointIsMarkedAndTheOthersRun) {
  const ExperimentSpec spec = ParseExperimentSpec(kFailingSweep, "fail.yaml");
  const ExperimentOutcome outcome = Run(spec, "fail.h5", 2);
  EXPECT_TRUE(outcome.committed);
  EXPECT_FALSE(outcome.interrupted);
  ASSERT_EQ(outcome.runs.size(), 4u);
  const TraceReader reader(Path("fail.h5"));
  const SummaryTable summary = reader.ReadSummary();
  ASSERT_EQ(summary.rows(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const RunSpec& run = spec.runs[i];
    const bool ok = i < 2;
    EXPECT_EQ(outcome.runs[i].status.ok(), ok) << run.name;
    EXPECT_EQ(reader.ReadStringAttribute(run.name, "status"), ok ? "ok" : "failed");
    EXPECT_EQ(summary.integer_columns[0], "plant.max_steps");
    EXPECT_EQ(summary.integers[i][3], ok ? 1 : 0);       // status_ok (after max_steps, seed, index)
    EXPECT_EQ(summary.integers[i][0], ok ? 100000 : 1);  // the swept value, an integer
    if (ok) {
      // The good points are exactly what the library computes for them alone.
      ClosedLoopResult alone;
      const Metrics metrics = ComputeMetrics(run.config, &alone);
      EXPECT_TRUE(SameBits(reader.ReadScalar(run.name + "/metrics/peak_z"), metrics.peak_z));
      EXPECT_EQ(reader.ReadShape(run.name + "/t")[0], 301u);
    } else {
      EXPECT_EQ(outcome.runs[i].status.reason, StopReason::kPlant);
      EXPECT_LT(outcome.runs[i].status.time, 1e-3);
      EXPECT_EQ(reader.ReadStringAttribute(run.name, "status_quantity"), "plant");
    }
  }
}

TEST_F(SweepTest, WithoutSweepAFailedRunIsKeptAndTheOthersCarryOn) {
  const ExperimentSpec spec = ParseExperimentSpec(
      "name: nf\nduration: 0.3\nruns:\n  - {name: a}\n  - {name: b, plant: {max_steps: 1}}\n"
      "  - {name: c}\n",
      "nf.yaml");
  const ExperimentOutcome outcome = Run(spec, "nf.h5", 2);
  EXPECT_TRUE(outcome.committed);
  EXPECT_FALSE(outcome.interrupted);
  ASSERT_EQ(outcome.runs.size(), 3u);
  std::size_t failed = 0;
  for (const RunOutcome& run : outcome.runs) {
    if (run.status.ok()) continue;
    ++failed;
    EXPECT_EQ(run.name, "b");
    EXPECT_EQ(run.status.reason, StopReason::kPlant);
  }
  EXPECT_EQ(failed, 1u);
  const TraceReader reader(Path("nf.h5"));
  EXPECT_EQ(reader.ReadStringAttribute("a", "status"), "ok");
  EXPECT_EQ(reader.ReadStringAttribute("c", "status"), "ok");
  EXPECT_EQ(reader.ReadStringAttribute("b", "status"), "failed");
  EXPECT_NE(reader.ReadStringAttribute("b", "message").find("CV_TOO_MUCH_WORK"), std::string::npos);
  EXPECT_EQ(reader.ReadShape("a/t")[0], 301u);
  EXPECT_EQ(reader.ReadShape("b/t")[0], 1u);  // the trace up to the failure: sample 0
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()),
            1);  // no temporary
}

TEST(ShardTest, ParsesIOfNAndSelectsByIndex) {
  const Shard s = ParseShard("3/4");
  EXPECT_EQ(s.index, 3);
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(ParseShard("0/1").count, 1);
  for (const char* bad : {"4/4", "1", "-1/2", "a/2", "1/0", "1/2/3", "", "/2", "1/", "1 /2"}) {
    EXPECT_THROW(ParseShard(bad), std::invalid_argument) << bad;
  }
  const ExperimentSpec spec = ParseExperimentSpec(kSweep, "sweep.yaml");
  std::vector<std::size_t> in_1_of_3;
  for (std::size_t i = 0; i < spec.runs.size(); ++i) {
    if (InShard(spec, i, Shard{1, 3})) in_1_of_3.push_back(i);
  }
  EXPECT_EQ(in_1_of_3, (std::vector<std::size_t>{1}));
}

}  // namespace
}  // namespace stewart
