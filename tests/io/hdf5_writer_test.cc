#include "stewart/io/hdf5_writer.h"

#include <sched.h>
#include <stdlib.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "temp_folder_test.h"

namespace stewart {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Values go through HDF5 as IEEE float64 both ways with no conversion, so
// every comparison of written and read numbers below is exact (==).

constexpr long kSamples = 2500;  // > 2 chunks of 1024 rows, with a partial last chunk
constexpr char kVersion[] = "0.1.0-test";

// A synthetic sample whose every entry differs and depends on k.
Sample MakeSample(long k) {
  Sample s;
  s.index = k;
  s.t = 1e-3 * static_cast<double>(k);
  const double a = 1e-3 * static_cast<double>(k);
  for (int i = 0; i < 12; ++i) s.chi(i) = std::sin(a + i);
  for (int i = 0; i < 9; ++i) s.y(i) = 0.5 + std::cos(a * (i + 1));
  for (int i = 0; i < 18; ++i) s.x_hat(i) = std::sin(2 * a + 0.1 * i) + i;
  for (int i = 0; i < 18; ++i) {
    for (int j = 0; j < 18; ++j) s.P(i, j) = (i == j) ? 1e-6 * (i + 1) + a : 1e3 + i - j;  // off-diagonal must not leak
  }
  s.nis = 0.25 * static_cast<double>(k);
  for (int i = 0; i < 6; ++i) s.u(i) = 100 * std::sin(a + 3 * i);
  for (int i = 0; i < 6; ++i) s.u_ff(i) = -10 * std::cos(a + 3 * i);
  for (int i = 0; i < 3; ++i) s.f(i) = (k >= 1000) ? 5.0 * (i + 1) : 0.0;
  for (int i = 0; i < 3; ++i) s.r(i) = 0.01 * (i + 1) + a;
  return s;
}

Metrics MakeMetrics() {
  Metrics m;
  m.peak_z = 0.0123;
  m.peak_theta_y = -0.0456;
  m.peak_angle = 0.078;
  m.rms_position_error = 1.5e-3;
  m.rms_angle_error = 2.5e-3;
  m.force_settle_time = std::numeric_limits<double>::quiet_NaN();  // never settled
  m.rms_force_error = 0.75;
  m.rms_angular_velocity_error = 0.031;
  m.mean_nees = 17.9;
  m.steady_angle_error = 4e-4;
  return m;
}

IntegratorCounters MakeCounters() {
  IntegratorCounters c;
  c.steps = 5'000'000'000L;  // beyond 32 bits
  c.rhs_evals = 12345;
  c.linear_solver_setups = 678;
  c.error_test_fails = 9;
  c.nonlinear_iterations = 101112;
  c.nonlinear_conv_fails = 13;
  c.jacobian_evals = 1415;
  c.reinits = 2501;
  return c;
}

bool Exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// Writes `samples` samples to run `group` of `file`, keeping every `every`-th.
void WriteRun(TraceFile* file, const std::string& group, long samples, int every,
              const RunStatus& status = RunStatus{}) {
  auto run = file->BeginRun(group, "name: " + group + "\n", 42u, every);
  for (long k = 0; k < samples; ++k) run->OnSample(MakeSample(k));
  run->Finish(MakeMetrics(), MakeCounters(), status);
}

// The rows expected in dataset `name` for samples 0, every, 2·every, … < samples.
Eigen::MatrixXd Expected(const std::string& name, long samples, int every) {
  const long rows = (samples + every - 1) / every;
  const int width = name == "t" || name == "nis" ? 1
                    : name == "x_hat" || name == "P_diag" ? 18
                    : name == "y"                          ? 9
                    : name == "f" || name == "r"           ? 3
                                                           : 6;
  Eigen::MatrixXd m(rows, width);
  for (long j = 0; j < rows; ++j) {
    const Sample s = MakeSample(j * every);
    Eigen::VectorXd v;
    if (name == "t") v = Eigen::VectorXd::Constant(1, s.t);
    if (name == "nis") v = Eigen::VectorXd::Constant(1, s.nis);
    if (name == "q") v = s.chi.head<6>();
    if (name == "qdot") v = s.chi.tail<6>();
    if (name == "x_hat") v = s.x_hat;
    if (name == "P_diag") v = s.P.diagonal();
    if (name == "y") v = s.y;
    if (name == "u") v = s.u;
    if (name == "u_ff") v = s.u_ff;
    if (name == "f") v = s.f;
    if (name == "r") v = s.r;
    m.row(j) = v.transpose();
  }
  return m;
}

const char* const kDatasets[] = {"t", "q", "qdot", "x_hat", "P_diag", "y",
                                 "u", "u_ff", "f", "r", "nis"};

class Hdf5Test : public TempFolderTest {
 protected:
  // Files in the test folder whose name starts with '.' (temporaries).
  std::vector<std::string> Temporaries() const {
    std::vector<std::string> out;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      const std::string name = entry.path().filename().string();
      if (!name.empty() && name[0] == '.') out.push_back(name);
    }
    return out;
  }
};

void CheckRun(const TraceReader& reader, const std::string& group, long samples, int every) {
  SCOPED_TRACE("run " + group);
  const long rows = (samples + every - 1) / every;
  for (const char* name : kDatasets) {
    const std::string path = group + "/" + name;
    const bool rank1 = std::string(name) == "t" || std::string(name) == "nis";
    const Eigen::MatrixXd expected = Expected(name, samples, every);
    const std::vector<std::uint64_t> shape = reader.ReadShape(path);
    if (rank1) {
      EXPECT_EQ(shape, (std::vector<std::uint64_t>{static_cast<std::uint64_t>(rows)})) << path;
    } else {
      EXPECT_EQ(shape, (std::vector<std::uint64_t>{static_cast<std::uint64_t>(rows),
                                                   static_cast<std::uint64_t>(expected.cols())}))
          << path;
    }
    const Eigen::MatrixXd actual = reader.ReadDataset(path);
    ASSERT_EQ(actual.rows(), expected.rows()) << path;
    ASSERT_EQ(actual.cols(), expected.cols()) << path;
    EXPECT_TRUE(actual == expected) << path;  // exact: float64 in, float64 out
  }
}

TEST_F(Hdf5Test, EveryDatasetRoundTripsWithUnits) {
  const std::string path = Path("trace.h5");
  {
    TraceFile file(path, false, "unit-test", kVersion);
    WriteRun(&file, "hover", kSamples, 1);
    file.Commit();
  }
  TraceReader reader(path);
  EXPECT_EQ(reader.ListRuns(), (std::vector<std::string>{"hover"}));
  CheckRun(reader, "hover", kSamples, 1);

  EXPECT_EQ(reader.ReadUnits("hover/t"), "s");
  EXPECT_EQ(reader.ReadUnits("hover/q"), "m, m, m, rad, rad, rad");
  EXPECT_EQ(reader.ReadUnits("hover/qdot"), "m/s, m/s, m/s, rad/s, rad/s, rad/s");
  EXPECT_EQ(reader.ReadUnits("/hover/x_hat"),
            "m, m, m, rad, rad, rad, m/s, m/s, m/s, rad/s, rad/s, rad/s, N, N, N, m, m, m");
  EXPECT_EQ(reader.ReadUnits("hover/P_diag"),
            "m^2, m^2, m^2, rad^2, rad^2, rad^2, (m/s)^2, (m/s)^2, (m/s)^2, "
            "(rad/s)^2, (rad/s)^2, (rad/s)^2, N^2, N^2, N^2, m^2, m^2, m^2");
  EXPECT_EQ(reader.ReadUnits("hover/y"), "m");
  EXPECT_EQ(reader.ReadUnits("hover/u"), "N");
  EXPECT_EQ(reader.ReadUnits("hover/u_ff"), "N");
  EXPECT_EQ(reader.ReadUnits("hover/f"), "N");
  EXPECT_EQ(reader.ReadUnits("hover/r"), "m");
  EXPECT_EQ(reader.ReadUnits("hover/nis"), "1");

  // Attributes of the root and of the run.
  EXPECT_EQ(reader.ReadStringAttribute("/", "version"), kVersion);
  EXPECT_EQ(reader.ReadStringAttribute("/", "spec_name"), "unit-test");
  EXPECT_EQ(reader.ReadStringAttribute("hover", "spec"), "name: hover\n");
  EXPECT_EQ(reader.ReadUint64Attribute("hover", "seed"), 42u);
  EXPECT_EQ(reader.ReadStringAttribute("hover", "version"), kVersion);
  EXPECT_EQ(reader.ReadStringAttribute("hover", "status"), "ok");
  EXPECT_EQ(reader.ReadStringAttribute("hover", "message"), "");
  EXPECT_EQ(reader.ReadUint64Attribute("hover", "output_every"), 1u);
}

TEST_F(Hdf5Test, MetricsAndCountersRoundTrip) {
  const std::string path = Path("trace.h5");
  {
    TraceFile file(path, false, "unit-test", kVersion);
    WriteRun(&file, "hover", 10, 1);
    file.Commit();
  }
  TraceReader reader(path);
  for (const auto& [name, value] : MakeMetrics().Named()) {
    const std::string p = "hover/metrics/" + name;
    if (std::isnan(value)) {
      EXPECT_TRUE(std::isnan(reader.ReadScalar(p))) << p;
    } else {
      EXPECT_EQ(reader.ReadScalar(p), value) << p;
    }
    EXPECT_TRUE(reader.ReadShape(p).empty()) << p << " is a scalar";
    const std::string units = reader.ReadUnits(p);
    EXPECT_NE(units, "unknown") << p << ": add its unit to MetricUnits() in hdf5_writer.cc";
  }
  EXPECT_EQ(reader.ReadUnits("hover/metrics/peak_z"), "m");
  EXPECT_EQ(reader.ReadUnits("hover/metrics/force_settle_time"), "s");
  EXPECT_EQ(reader.ReadUnits("hover/metrics/rms_force_error"), "N");
  EXPECT_EQ(reader.ReadUnits("hover/metrics/rms_angular_velocity_error"), "rad/s");
  EXPECT_EQ(reader.ReadUnits("hover/metrics/mean_nees"), "1");

  const IntegratorCounters c = MakeCounters();
  for (const auto& [name, value] : c.Named()) {
    const std::string p = std::string("hover/metrics/") + name;
    EXPECT_EQ(reader.ReadInteger(p), value) << p;
    EXPECT_EQ(reader.ReadUnits(p), "1") << p;
  }
  // 10 metrics + 8 counters, nothing else.
  EXPECT_EQ(reader.ListChildren("hover/metrics").size(), MakeMetrics().Named().size() + 8);
}

TEST_F(Hdf5Test, KeepsEveryTenthSampleInNestedGroups) {
  const std::string path = Path("trace.h5");
  {
    TraceFile file(path, false, "sweep", kVersion);
    auto run = file.BeginRun("circle/3", "x: 1\n", 7u, 10);
    for (long k = 0; k < kSamples; ++k) run->OnSample(MakeSample(k));
    EXPECT_EQ(run->rows(), kSamples / 10);
    EXPECT_EQ(run->group(), "circle/3");
    run->Finish(MakeMetrics(), MakeCounters(), RunStatus{});
    WriteRun(&file, "circle/4", 25, 10);  // 3 rows: k = 0, 10, 20
    file.Commit();
  }
  TraceReader reader(path);
  EXPECT_EQ(reader.ListRuns(), (std::vector<std::string>{"circle/3", "circle/4"}));
  CheckRun(reader, "circle/3", kSamples, 10);
  CheckRun(reader, "circle/4", 25, 10);
  EXPECT_EQ(reader.ReadDataset("circle/3/t")(1, 0), MakeSample(10).t);
  EXPECT_EQ(reader.ReadUint64Attribute("circle/3", "seed"), 7u);
  EXPECT_EQ(reader.ReadUint64Attribute("circle/3", "output_every"), 10u);
}

TEST_F(Hdf5Test, EmptyRunHasZeroRows) {
  const std::string path = Path("trace.h5");
  {
    TraceFile file(path, false, "empty", kVersion);
    WriteRun(&file, "nothing", 0, 1);
    file.Commit();
  }
  TraceReader reader(path);
  EXPECT_EQ(reader.ReadShape("nothing/t"), (std::vector<std::uint64_t>{0}));
  EXPECT_EQ(reader.ReadShape("nothing/x_hat"), (std::vector<std::uint64_t>{0, 18}));
  EXPECT_EQ(reader.ReadDataset("nothing/q").rows(), 0);
  EXPECT_EQ(reader.ReadUnits("nothing/q"), "m, m, m, rad, rad, rad");
}

TEST_F(Hdf5Test, FailedStatusIsRecorded) {
  const std::string path = Path("trace.h5");
  {
    TraceFile file(path, false, "failures", kVersion);
    RunStatus with_message;
    with_message.ok = false;
    with_message.time = 1.5;
    with_message.quantity = "plant";
    with_message.message = "CV_TOO_MUCH_WORK at t = 1.5 s";
    WriteRun(&file, "a", 20, 1, with_message);
    RunStatus without_message = with_message;
    without_message.quantity = "filter";
    without_message.message.clear();
    WriteRun(&file, "b", 20, 1, without_message);
    file.Commit();
  }
  TraceReader reader(path);
  EXPECT_EQ(reader.ReadStringAttribute("a", "status"), "failed");
  EXPECT_EQ(reader.ReadStringAttribute("a", "message"), "CV_TOO_MUCH_WORK at t = 1.5 s");
  EXPECT_EQ(reader.ReadStringAttribute("a", "status_quantity"), "plant");
  EXPECT_EQ(reader.ReadNumberAttribute("a", "status_time"), 1.5);
  EXPECT_EQ(reader.ReadStringAttribute("b", "status"), "failed");
  EXPECT_EQ(reader.ReadStringAttribute("b", "message"), "filter failed at t = 1.5 s");
  CheckRun(reader, "a", 20, 1);  // the samples before the failure are kept
}

TEST_F(Hdf5Test, UnfinishedRunsAreFlushedAndMarkedIncomplete) {
  const std::string path = Path("trace.h5");
  std::unique_ptr<RunWriter> live;
  {
    TraceFile file(path, false, "unfinished", kVersion);
    {
      auto dropped = file.BeginRun("dropped", "", 1u, 1);
      for (long k = 0; k < 1500; ++k) dropped->OnSample(MakeSample(k));
    }  // destroyed without Finish
    live = file.BeginRun("live", "", 2u, 1);
    for (long k = 0; k < 30; ++k) live->OnSample(MakeSample(k));
    file.Commit();  // flushes the live writer's rows
  }
  // The writer outlived its file: it refuses further samples.
  EXPECT_THROW(live->OnSample(MakeSample(30)), OutputError);
  EXPECT_THROW(live->Finish(MakeMetrics(), MakeCounters(), RunStatus{}), OutputError);
  live.reset();

  TraceReader reader(path);
  CheckRun(reader, "dropped", 1500, 1);
  CheckRun(reader, "live", 30, 1);
  for (const char* group : {"dropped", "live"}) {
    EXPECT_EQ(reader.ReadStringAttribute(group, "status"), "failed") << group;
    EXPECT_EQ(reader.ReadStringAttribute(group, "message"), "incomplete: the run did not finish")
        << group;
    EXPECT_FALSE(reader.Exists(std::string(group) + "/metrics")) << group;
  }
}

TEST_F(Hdf5Test, SummaryTableRoundTrips) {
  const std::string path = Path("trace.h5");
  SummaryTable table;
  table.string_columns = {"run", "sensors.point_std"};
  table.number_columns = {"peak_z", "force_settle_time"};
  table.strings = {{"sweep/0", "0.01"}, {"sweep/1", "[0.05, 0.1]"}, {"sweep/10", "θ"}};
  table.numbers = {{1e-3, 0.25}, {2e-3, std::numeric_limits<double>::quiet_NaN()}, {-3.5, 1e300}};
  {
    TraceFile file(path, false, "sweep", kVersion);
    file.WriteSummary(table);
    EXPECT_THROW(file.WriteSummary(table), OutputError);  // only one /summary
    file.Commit();
  }
  TraceReader reader(path);
  const SummaryTable read = reader.ReadSummary();
  EXPECT_EQ(read.string_columns, table.string_columns);
  EXPECT_EQ(read.number_columns, table.number_columns);
  EXPECT_EQ(read.strings, table.strings);
  ASSERT_EQ(read.numbers.size(), 3u);
  EXPECT_EQ(read.numbers[0], table.numbers[0]);
  EXPECT_EQ(read.numbers[1][0], 2e-3);
  EXPECT_TRUE(std::isnan(read.numbers[1][1]));
  EXPECT_EQ(read.numbers[2], table.numbers[2]);
  EXPECT_EQ(reader.ReadShape("summary"), (std::vector<std::uint64_t>{3}));
  EXPECT_TRUE(reader.ListRuns().empty());
}

TEST_F(Hdf5Test, EmptySummaryAndBadTables) {
  const std::string path = Path("trace.h5");
  TraceFile file(path, false, "sweep", kVersion);
  SummaryTable bad;
  bad.string_columns = {"run"};
  bad.number_columns = {"x"};
  bad.strings = {{"a"}};
  bad.numbers = {{1.0, 2.0}};  // two numbers for one column
  EXPECT_THROW(file.WriteSummary(bad), std::invalid_argument);
  bad.numbers = {};
  EXPECT_THROW(file.WriteSummary(bad), std::invalid_argument);  // row counts differ
  SummaryTable repeated;
  repeated.string_columns = {"x"};
  repeated.number_columns = {"x"};
  EXPECT_THROW(file.WriteSummary(repeated), std::invalid_argument);
  EXPECT_THROW(file.WriteSummary(SummaryTable{}), std::invalid_argument);  // no columns

  SummaryTable empty;
  empty.string_columns = {"run"};
  empty.number_columns = {"peak_z"};
  file.WriteSummary(empty);
  file.Commit();
  TraceReader reader(path);
  const SummaryTable read = reader.ReadSummary();
  EXPECT_EQ(read.string_columns, empty.string_columns);
  EXPECT_EQ(read.number_columns, empty.number_columns);
  EXPECT_EQ(read.rows(), 0u);
}

TEST_F(Hdf5Test, MatricesAndStrings) {
  const std::string path = Path("trace.h5");
  Eigen::MatrixXd k(2, 3);
  k << 1, 2, 3, 4, 5, 6.5;  // not symmetric: a transposed write would show
  const std::string markdown = "| a | θ̇ |\n|---|---|\n| 1 | 2 |\n";
  {
    TraceFile file(path, false, "analysis", kVersion);
    file.WriteMatrix("/analysis/K", k, "N/m");
    file.WriteMatrix("analysis/empty", Eigen::MatrixXd(0, 4), "1");
    file.WriteString("/analysis/table1", markdown);
    EXPECT_THROW(file.WriteMatrix("/analysis/K", k, "N/m"), OutputError);
    EXPECT_THROW(file.WriteString("analysis//x", "y"), std::invalid_argument);
    file.Commit();
  }
  TraceReader reader(path);
  EXPECT_EQ(reader.ReadShape("analysis/K"), (std::vector<std::uint64_t>{2, 3}));
  EXPECT_TRUE(reader.ReadDataset("analysis/K") == k);
  EXPECT_EQ(reader.ReadUnits("analysis/K"), "N/m");
  EXPECT_EQ(reader.ReadShape("analysis/empty"), (std::vector<std::uint64_t>{0, 4}));
  EXPECT_EQ(reader.ReadString("analysis/table1"), markdown);
}

TEST_F(Hdf5Test, LargeSpecAttribute) {
  // Larger than the 64 KiB limit of attributes kept in an object header.
  const std::string path = Path("trace.h5");
  std::string yaml;
  while (yaml.size() < 200000) yaml += "key_" + std::to_string(yaml.size()) + ": 1.0\n";
  {
    TraceFile file(path, false, "big", kVersion);
    auto run = file.BeginRun("run", yaml, 1u, 1);
    run->Finish(MakeMetrics(), MakeCounters(), RunStatus{});
    file.Commit();
  }
  EXPECT_EQ(TraceReader(path).ReadStringAttribute("run", "spec"), yaml);
}

TEST_F(Hdf5Test, TemporaryFileUntilCommit) {
  const std::string path = Path("trace.h5");
  TraceFile file(path, false, "t", kVersion);
  const std::string temporary = file.temporary_path();
  EXPECT_EQ(fs::path(temporary).parent_path(), fs::path(dir_));
  EXPECT_TRUE(Exists(temporary));
  EXPECT_FALSE(Exists(path));
  WriteRun(&file, "hover", 100, 1);
  EXPECT_FALSE(file.committed());
  file.Commit();
  EXPECT_TRUE(file.committed());
  EXPECT_FALSE(Exists(temporary));
  EXPECT_TRUE(Exists(path));
  EXPECT_TRUE(Temporaries().empty());
  EXPECT_THROW(file.Commit(), OutputError);
  EXPECT_THROW(file.BeginRun("again", "", 0u, 1), OutputError);
  file.Abort();  // after Commit: does nothing
  EXPECT_TRUE(Exists(path));
}

TEST_F(Hdf5Test, ExistingTargetKeptUnlessOverwrite) {
  const std::string path = Path("trace.h5");
  WriteText(path, "old results");
  try {
    TraceFile file(path, false, "t", kVersion);
    ADD_FAILURE() << "expected OutputError";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr("already exists"));
  }
  EXPECT_EQ(ReadText(path), "old results");
  EXPECT_TRUE(Temporaries().empty());

  {
    TraceFile file(path, true, "t", kVersion);
    EXPECT_EQ(ReadText(path), "old results");  // untouched until Commit
    WriteRun(&file, "hover", 10, 1);
    file.Commit();
  }
  TraceReader reader(path);
  CheckRun(reader, "hover", 10, 1);
}

TEST_F(Hdf5Test, TargetAppearingDuringRunIsNotReplaced) {
  const std::string path = Path("trace.h5");
  TraceFile file(path, false, "t", kVersion);
  WriteRun(&file, "hover", 10, 1);
  WriteText(path, "someone else's");
  try {
    file.Commit();
    ADD_FAILURE() << "expected OutputError";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr(file.temporary_path()));
  }
  EXPECT_EQ(ReadText(path), "someone else's");
  // The complete results are kept in the temporary file, even after Abort.
  file.Abort();
  ASSERT_TRUE(Exists(file.temporary_path()));
  CheckRun(TraceReader(file.temporary_path()), "hover", 10, 1);
}

TEST_F(Hdf5Test, AbortAndDestructorRemoveTemporary) {
  const std::string path = Path("trace.h5");
  std::string temporary;
  {
    TraceFile file(path, false, "t", kVersion);
    temporary = file.temporary_path();
    WriteRun(&file, "hover", 10, 1);
    ASSERT_TRUE(Exists(temporary));
    file.Abort();
    EXPECT_FALSE(Exists(temporary));
    file.Abort();  // idempotent
    EXPECT_THROW(file.Commit(), OutputError);
    EXPECT_THROW(file.WriteString("x", "y"), OutputError);
  }
  std::unique_ptr<RunWriter> run;
  {
    TraceFile file(path, false, "t", kVersion);
    temporary = file.temporary_path();
    run = file.BeginRun("hover", "", 0u, 1);
    run->OnSample(MakeSample(0));
    ASSERT_TRUE(Exists(temporary));
  }  // the file goes before its writer, which then refuses samples
  EXPECT_FALSE(Exists(temporary));
  EXPECT_THROW(run->OnSample(MakeSample(1)), OutputError);
  run.reset();
  EXPECT_FALSE(Exists(path));
  EXPECT_TRUE(Temporaries().empty());
}

TEST_F(Hdf5Test, RemoveAllTemporaries) {
  TraceFile a(Path("a.h5"), false, "a", kVersion);
  TraceFile b(Path("b.h5"), false, "b", kVersion);
  WriteRun(&a, "hover", 10, 1);
  ASSERT_TRUE(Exists(a.temporary_path()));
  ASSERT_TRUE(Exists(b.temporary_path()));
  TraceFile::RemoveAllTemporaries();
  EXPECT_FALSE(Exists(a.temporary_path()));
  EXPECT_FALSE(Exists(b.temporary_path()));
  EXPECT_TRUE(Temporaries().empty());
}  // the destructors then close the unlinked files quietly

TEST_F(Hdf5Test, CheckWritableRejectsBadTargets) {
  auto message = [](const std::string& path, bool overwrite) -> std::string {
    try {
      TraceFile::CheckWritable(path, overwrite);
    } catch (const OutputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string missing = Path("no/such/folder/out.h5");
  EXPECT_THAT(message(missing, true), HasSubstr(missing));
  EXPECT_THAT(message(missing, true), HasSubstr("does not exist"));
  EXPECT_THAT(message(dir_, true), HasSubstr("is a folder"));
  EXPECT_THAT(message(dir_ + "/", true), HasSubstr("folder"));
  EXPECT_THAT(message("", true), HasSubstr("empty"));
  WriteText(Path("file.txt"), "x");
  EXPECT_THAT(message(Path("file.txt/out.h5"), true), HasSubstr(Path("file.txt/out.h5")));
  EXPECT_THAT(message(Path("file.txt"), false), HasSubstr("already exists"));
  EXPECT_EQ(message(Path("file.txt"), true), "");
  EXPECT_EQ(message(Path("new.h5"), false), "");
  for (const std::string& m : {message(missing, true), message(dir_, true)}) {
    EXPECT_EQ(m.find('\n'), std::string::npos) << "one line: " << m;
  }
  // The constructor checks the same.
  EXPECT_THROW(TraceFile(missing, true, "t", kVersion), OutputError);
}

TEST_F(Hdf5Test, CheckWritableRejectsReadOnlyFolder) {
  if (::geteuid() == 0) {
    GTEST_SKIP() << "running as root, which may write into a 0500 folder: the check cannot fail";
  }
  const std::string folder = Path("read_only");
  ASSERT_EQ(::mkdir(folder.c_str(), 0500), 0);
  EXPECT_THROW(TraceFile::CheckWritable(folder + "/out.h5", false), OutputError);
  try {
    TraceFile::CheckWritable(folder + "/out.h5", false);
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("not writable"));
  }
}

TEST_F(Hdf5Test, BadRunsAndMisuse) {
  TraceFile file(Path("trace.h5"), false, "t", kVersion);
  EXPECT_THROW(file.BeginRun("hover", "", 0u, 0), std::invalid_argument);
  EXPECT_THROW(file.BeginRun("", "", 0u, 1), std::invalid_argument);
  EXPECT_THROW(file.BeginRun("a//b", "", 0u, 1), std::invalid_argument);
  EXPECT_THROW(file.BeginRun("a/../b", "", 0u, 1), std::invalid_argument);
  auto run = file.BeginRun("hover", "", 0u, 1);
  EXPECT_THROW(file.BeginRun("hover", "", 0u, 1), OutputError);  // exists
  file.WriteMatrix("/m", Eigen::MatrixXd::Identity(2, 2), "1");
  try {
    file.BeginRun("m/x", "", 0u, 1);
    ADD_FAILURE() << "expected OutputError";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'/m'"));
    EXPECT_THAT(e.what(), HasSubstr("is not a group"));
  }
  run->OnSample(MakeSample(0));
  run->Finish(MakeMetrics(), MakeCounters(), RunStatus{});
  EXPECT_THROW(run->OnSample(MakeSample(1)), std::logic_error);
  EXPECT_THROW(run->Finish(MakeMetrics(), MakeCounters(), RunStatus{}), std::logic_error);
  file.Commit();
}

TEST_F(Hdf5Test, ReaderErrorsNameThePathAndPrintNothing) {
  const std::string path = Path("trace.h5");
  {
    TraceFile file(path, false, "t", kVersion);
    WriteRun(&file, "hover", 5, 1);
    file.Commit();
  }
  WriteText(Path("not.h5"), "plain text, not HDF5");
  ::testing::internal::CaptureStderr();
  auto message = [](auto&& call) -> std::string {
    try {
      call();
    } catch (const OutputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string missing_file = message([&] { TraceReader r(Path("missing.h5")); });
  const std::string not_hdf5 = message([&] { TraceReader r(Path("not.h5")); });
  TraceReader reader(path);
  const std::string missing_dataset = message([&] { reader.ReadDataset("hover/zzz"); });
  const std::string group_as_dataset = message([&] { reader.ReadDataset("hover"); });
  const std::string missing_attribute = message([&] { reader.ReadStringAttribute("hover", "zzz"); });
  const std::string wrong_type = message([&] { reader.ReadStringAttribute("hover", "seed"); });
  const std::string not_integer = message([&] { reader.ReadInteger("hover/metrics/peak_z"); });
  const std::string not_table = message([&] { reader.ReadSummary("hover/t"); });
  const std::string bad_copy = message([&] {
    TraceFile other(Path("other.h5"), false, "t", kVersion);
    other.CopyFrom(Path("not.h5"), "/hover", "/hover");
  });
  const std::string printed = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(printed, "") << "HDF5 must not print";

  EXPECT_THAT(missing_file, HasSubstr(Path("missing.h5")));
  EXPECT_THAT(not_hdf5, HasSubstr(Path("not.h5")));
  EXPECT_THAT(missing_dataset, HasSubstr("/hover/zzz"));
  EXPECT_THAT(missing_dataset, HasSubstr(path));
  EXPECT_THAT(group_as_dataset, HasSubstr("not a dataset"));
  EXPECT_THAT(missing_attribute, HasSubstr("zzz"));
  EXPECT_THAT(wrong_type, HasSubstr("not a string"));
  EXPECT_THAT(not_integer, HasSubstr("not an integer"));
  EXPECT_THAT(not_table, HasSubstr("not a table"));
  EXPECT_THAT(bad_copy, HasSubstr(Path("not.h5")));
  for (const std::string& m : {missing_file, not_hdf5, missing_dataset, bad_copy}) {
    EXPECT_EQ(m.find('\n'), std::string::npos) << "one line: " << m;
  }
}

TEST_F(Hdf5Test, CopyFromAnotherFile) {
  const std::string source = Path("source.h5");
  {
    TraceFile file(source, false, "source", kVersion);
    WriteRun(&file, "hover", 1100, 1);
    file.Commit();
  }
  const std::string merged = Path("merged.h5");
  {
    TraceFile file(merged, false, "merged", kVersion);
    file.CopyFrom(source, "hover", "/first/hover");
    EXPECT_THROW(file.CopyFrom(source, "hover", "/first/hover"), OutputError);  // exists
    EXPECT_THROW(file.CopyFrom(source, "zzz", "/zzz"), OutputError);            // missing
    file.Commit();
  }
  TraceReader reader(merged);
  EXPECT_EQ(reader.ListRuns(), (std::vector<std::string>{"first/hover"}));
  CheckRun(reader, "first/hover", 1100, 1);
  EXPECT_EQ(reader.ReadStringAttribute("first/hover", "status"), "ok");
  EXPECT_EQ(reader.ReadInteger("first/hover/metrics/steps"), MakeCounters().steps);
  EXPECT_EQ(reader.ReadStringAttribute("/", "spec_name"), "merged");
}

TEST_F(Hdf5Test, ConstantTraceIsCompressed) {
  // 20,000 identical samples: 20,000 × 77 float64 = 12.3 MB raw; deflate
  // makes repeated chunks tiny. 1 MB is a loose bound far above the
  // compressed size and far below the raw one.
  constexpr long kLong = 20000;
  constexpr std::uintmax_t kBoundBytes = 1'000'000;
  const std::string path = Path("trace.h5");
  {
    TraceFile file(path, false, "t", kVersion);
    auto run = file.BeginRun("still", "", 0u, 1);
    Sample s = MakeSample(0);
    for (long k = 0; k < kLong; ++k) {
      s.index = k;
      run->OnSample(s);
    }
    run->Finish(MakeMetrics(), MakeCounters(), RunStatus{});
    file.Commit();
  }
  EXPECT_LT(fs::file_size(path), kBoundBytes);
  EXPECT_EQ(TraceReader(path).ReadShape("still/x_hat"), (std::vector<std::uint64_t>{kLong, 18}));
}

TEST_F(Hdf5Test, ConcurrentWritersAreSerialised) {
  const std::string path = Path("trace.h5");
  const std::string other = Path("other.h5");
  {
    TraceFile file(path, false, "t", kVersion);
    TraceFile second(other, false, "t", kVersion);
    std::vector<std::thread> threads;
    for (int i = 0; i < 3; ++i) {
      threads.emplace_back([&file, i] { WriteRun(&file, "run" + std::to_string(i), 3000, 1 + i); });
    }
    threads.emplace_back([&second] { WriteRun(&second, "alone", 3000, 1); });
    for (auto& t : threads) t.join();
    file.Commit();
    second.Commit();
  }
  TraceReader reader(path);
  EXPECT_EQ(reader.ListRuns(), (std::vector<std::string>{"run0", "run1", "run2"}));
  for (int i = 0; i < 3; ++i) CheckRun(reader, "run" + std::to_string(i), 3000, 1 + i);
  CheckRun(TraceReader(other), "alone", 3000, 1);
}

// A sample of incompressible noise, so that a small disk fills quickly.
Sample NoisySample(long k, std::mt19937* rng) {
  std::uniform_real_distribution<double> noise(-1, 1);
  auto fill = [&](auto& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) v.data()[i] = noise(*rng);
  };
  Sample s = MakeSample(k);
  fill(s.chi), fill(s.y), fill(s.x_hat), fill(s.P), fill(s.u), fill(s.u_ff), fill(s.f), fill(s.r);
  return s;
}

// Chunks mix deflated byte planes (smooth signals: exponents, high mantissa
// bytes) with stored ones (noise): every kind must read back exactly,
// through HDF5's own inflate + unshuffle. Columns of noise, constants and
// smooth signals side by side, over several chunks and a partial last one.
TEST_F(Hdf5Test, MixedEntropyChunksRoundTripExactly) {
  const std::string path = Path("trace.h5");
  constexpr long kRows = 2 * 1024 + 300;
  std::mt19937 rng(7);
  std::vector<Sample> written;
  {
    TraceFile file(path, false, "t", kVersion);
    auto run = file.BeginRun("mixed", "", 0u, 1);
    for (long k = 0; k < kRows; ++k) {
      Sample s = k % 2 == 0 ? NoisySample(k, &rng) : MakeSample(k);
      s.f.setConstant(3.0);  // a constant column
      written.push_back(s);
      run->OnSample(s);
    }
    run->Finish(MakeMetrics(), MakeCounters(), RunStatus{});
    file.Commit();
  }
  TraceReader reader(path);
  const Eigen::MatrixXd q = reader.ReadDataset("mixed/q");
  const Eigen::MatrixXd x_hat = reader.ReadDataset("mixed/x_hat");
  const Eigen::MatrixXd f = reader.ReadDataset("mixed/f");
  const Eigen::MatrixXd t = reader.ReadDataset("mixed/t");
  ASSERT_EQ(q.rows(), kRows);
  ASSERT_EQ(x_hat.rows(), kRows);
  for (long k = 0; k < kRows; ++k) {
    const Sample& s = written[static_cast<std::size_t>(k)];
    ASSERT_TRUE(q.row(k).transpose() == s.chi.head<6>()) << "row " << k;
    ASSERT_TRUE(x_hat.row(k).transpose() == s.x_hat) << "row " << k;
    ASSERT_TRUE(f.row(k).transpose() == s.f) << "row " << k;
    ASSERT_EQ(t(k, 0), s.t) << "row " << k;
  }
}

// Child-process exit codes of FullDiskFailsCleanly.
constexpr int kChildPassed = 0;
constexpr int kChildFailed = 1;
constexpr int kChildCannotMount = 77;

// Writes to a nearly full disk until an OutputError; checks that nothing is
// left behind. Returns false (after printing why) on a failed expectation.
bool FillDiskScenario(const std::string& path, long samples_per_run, int max_runs) {
  std::mt19937 rng(1);
  std::string temporary;
  std::string error;
  try {
    TraceFile file(path, false, "full", kVersion);
    temporary = file.temporary_path();
    for (int j = 0; j < max_runs; ++j) {
      auto run = file.BeginRun("run/" + std::to_string(j), "", 0u, 1);
      for (long k = 0; k < samples_per_run; ++k) run->OnSample(NoisySample(k, &rng));
      run->Finish(MakeMetrics(), MakeCounters(), RunStatus{});
    }
    file.Commit();
  } catch (const OutputError& e) {
    error = e.what();
  }
  bool ok = true;
  if (error.find("No space left on device") == std::string::npos) {
    std::cerr << "expected a full-disk OutputError, got: '" << error << "'\n";
    ok = false;
  }
  if (Exists(temporary) || Exists(path)) {
    std::cerr << "left behind: " << temporary << " or " << path << "\n";
    ok = false;
  }
  return ok;
}

// A full disk: the write fails with one OutputError, the temporary file is
// removed, and the process then exits normally. (HDF5 1.10 crashes in its
// exit handler after a close whose final flush failed, unless the writer
// avoids such closes; the normal exit of the child checks that.) The child
// mounts a 256 KiB tmpfs over the test folder in a mount namespace of its
// own, which needs CAP_SYS_ADMIN; without it the test is skipped.
TEST_F(Hdf5Test, FullDiskFailsCleanly) {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (::unshare(CLONE_NEWNS) != 0 ||
        ::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0 ||
        ::mount("tmpfs", dir_.c_str(), "tmpfs", 0, "size=256k") != 0) {
      ::_exit(kChildCannotMount);
    }
    // The rows of one long run overflow the disk while samples stream in;
    // many short runs fill it at a run's Finish or at Commit instead.
    const bool ok = FillDiskScenario(dir_ + "/long.h5", 20000, 1) &&
                    FillDiskScenario(dir_ + "/short.h5", 150, 200);
    std::exit(ok ? kChildPassed : kChildFailed);  // runs HDF5's exit handlers
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  if (WIFEXITED(status) && WEXITSTATUS(status) == kChildCannotMount) {
    GTEST_SKIP() << "cannot mount a small tmpfs in a private mount namespace (needs CAP_SYS_ADMIN)";
  }
  ASSERT_FALSE(WIFSIGNALED(status)) << "the child died of signal " << WTERMSIG(status);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), kChildPassed);
}

// The same file read with h5py, as the scripts and plots will.
TEST_F(Hdf5Test, ReadableByH5py) {
  const std::string path = Path("trace.h5");
  SummaryTable table;
  table.string_columns = {"run", "sensors.point_std"};
  table.number_columns = {"peak_z"};
  table.strings = {{"sweep/0", "0.01"}, {"sweep/1", "0.05"}};
  table.numbers = {{1e-3}, {2.5e-3}};
  {
    TraceFile file(path, false, "h5py-check", kVersion);
    WriteRun(&file, "hover", kSamples, 1);
    WriteRun(&file, "circle/3", 5, 1);  // fewer samples than a chunk
    file.WriteSummary(table);
    file.Commit();
  }
  const std::string json = Path("trace.json");
  const std::string errors = Path("trace.err");
  const std::string command = std::string(STEWART_PYTHON) + " " STEWART_READ_TRACE_PY " '" + path +
                              "' > '" + json + "' 2> '" + errors + "'";
  const int status = std::system(command.c_str());
  ASSERT_NE(status, -1) << "cannot run " << command;
  ASSERT_TRUE(WIFEXITED(status)) << command;
  if (WEXITSTATUS(status) == 3) {
    GTEST_SKIP() << "h5py is not importable by " STEWART_PYTHON ": " << ReadText(errors);
  }
  ASSERT_EQ(WEXITSTATUS(status), 0) << command << "\n" << ReadText(errors);
  const std::string out = ReadText(json);

  EXPECT_THAT(out, HasSubstr(R"("/hover/t": {"chunks": [1024], "compression": "gzip", )"
                             R"("compression_opts": 1, "dtype": "float64", "shape": [2500], "units": "s"})"));
  EXPECT_THAT(out, HasSubstr(R"("/hover/q": {"chunks": [1024, 6], "compression": "gzip", )"
                             R"("compression_opts": 1, "dtype": "float64", "shape": [2500, 6], )"
                             R"("units": "m, m, m, rad, rad, rad"})"));
  EXPECT_THAT(out, HasSubstr(R"("/hover/x_hat": {"chunks": [1024, 18])"));
  EXPECT_THAT(out, HasSubstr(R"("shape": [2500, 18], "units": "m^2, m^2, m^2, rad^2)"));
  EXPECT_THAT(out, HasSubstr(R"("/hover/y": {"chunks": [1024, 9])"));
  EXPECT_THAT(out, HasSubstr(R"("/hover/nis": {"chunks": [1024])"));
  EXPECT_THAT(out, HasSubstr(R"("/circle/3/qdot": {"chunks": [5, 6], "compression": "gzip", )"
                             R"("compression_opts": 1, "dtype": "float64", "shape": [5, 6], )"
                             R"("units": "m/s, m/s, m/s, rad/s, rad/s, rad/s"})"));
  EXPECT_THAT(out, HasSubstr(R"("/hover/metrics/steps": {"chunks": null, "compression": null, )"
                             R"("compression_opts": null, "dtype": "int64", "shape": [], "units": "1"})"));
  EXPECT_THAT(out, HasSubstr(R"("/hover/metrics/peak_z": {"chunks": null, "compression": null, )"
                             R"("compression_opts": null, "dtype": "float64", "shape": [], "units": "m"})"));
  // Attributes arrive as Python str and int.
  EXPECT_THAT(out, HasSubstr(R"("seed": {"type": "int", "value": 42})"));
  EXPECT_THAT(out, HasSubstr(R"("status": {"type": "str", "value": "ok"})"));
  EXPECT_THAT(out, HasSubstr(R"("spec_name": {"type": "str", "value": "h5py-check"})"));
  EXPECT_THAT(out, HasSubstr(R"("version": {"type": "str", "value": "0.1.0-test"})"));
  // /summary as a structured array.
  EXPECT_THAT(out, HasSubstr(R"("summary": {"names": ["run", "sensors.point_std", "peak_z"], )"
                             R"("rows": [["sweep/0", "0.01", 0.001], ["sweep/1", "0.05", 0.0025]]})"));
}

}  // namespace
}  // namespace stewart
