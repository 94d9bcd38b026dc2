// The trace file on disk: the temporary until Commit, the checks of the
// target, Abort and signals, a full disk; and the objects other than runs
// (/summary, matrices, scalars, strings, attributes, copies).
#include "stewart/io/hdf5_writer.h"

#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/small_disk.h"
#include "io/trace_test_support.h"

namespace stewart::trace_test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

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
    EXPECT_THAT(e.what(), HasSubstr(file.kept_path()));
    EXPECT_THAT(e.what(), HasSubstr("appeared while the experiment ran"));
  }
  EXPECT_EQ(ReadText(path), "someone else's");
  // The complete results are kept, even after Abort, under a name that is
  // not a temporary's (no clean-up of dead runs' temporaries removes it).
  file.Abort();
  const std::string kept = file.kept_path();
  EXPECT_THAT(kept, ::testing::StartsWith(Path("trace.kept.")));
  EXPECT_THAT(kept, ::testing::EndsWith(".h5"));
  EXPECT_FALSE(Exists(file.temporary_path()));
  EXPECT_TRUE(Temporaries().empty());
  ASSERT_TRUE(Exists(kept));
  CheckRun(TraceReader(kept), "hover", 10, 1);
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
  EXPECT_THAT(message("-", true), HasSubstr("standard output"));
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
  run->Finish(MakeMetrics(), MakeCounters(), Status{});
  EXPECT_THROW(run->OnSample(MakeSample(1)), std::logic_error);
  EXPECT_THROW(run->Finish(MakeMetrics(), MakeCounters(), Status{}), std::logic_error);
  file.Commit();
}

TEST_F(Hdf5Test, SummaryTableRoundTrips) {
  const std::string path = Path("trace.h5");
  SummaryTable table;
  table.string_columns = {"run", "sensors.point_std"};
  table.number_columns = {"peak_z", "force_settle_time"};
  table.integer_columns = {"status_ok"};
  table.strings = {{"sweep/0", "0.01"}, {"sweep/1", "[0.05, 0.1]"}, {"sweep/10", "θ"}};
  table.numbers = {{1e-3, 0.25}, {2e-3, std::numeric_limits<double>::quiet_NaN()}, {-3.5, 1e300}};
  table.integers = {{1}, {0}, {std::numeric_limits<std::int64_t>::min()}};
  table.order = {"run", "peak_z", "status_ok", "sensors.point_std", "force_settle_time"};
  table.units = {"", "m", "1", "m", "s"};
  {
    TraceFile file(path, false, "sweep", kVersion);
    file.WriteSummary(table);
    EXPECT_THROW(file.WriteSummary(table), OutputError);  // only one /summary
    file.Commit();
  }
  TraceReader reader(path);
  const SummaryTable read = reader.ReadSummary();
  EXPECT_EQ(read.order, table.order);
  EXPECT_EQ(read.units, table.units);
  EXPECT_EQ(reader.ReadUnits("summary"), ", m, 1, m, s");
  EXPECT_EQ(read.string_columns, table.string_columns);
  EXPECT_EQ(read.number_columns, table.number_columns);
  EXPECT_EQ(read.integer_columns, table.integer_columns);
  EXPECT_EQ(read.strings, table.strings);
  EXPECT_EQ(read.integers, table.integers);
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
  SummaryTable unordered;
  unordered.string_columns = {"run"};
  unordered.order = {"run", "zzz"};
  EXPECT_THROW(file.WriteSummary(unordered), std::invalid_argument);  // unknown column
  SummaryTable units;
  units.string_columns = {"run"};
  units.number_columns = {"x"};
  units.units = {"m"};  // one unit for two columns
  EXPECT_THROW(file.WriteSummary(units), std::invalid_argument);
  units.units = {"", "m, rad"};  // the separator inside a unit
  EXPECT_THROW(file.WriteSummary(units), std::invalid_argument);

  SummaryTable empty;
  empty.string_columns = {"run"};
  empty.number_columns = {"peak_z"};
  file.WriteSummary(empty);
  file.Commit();
  TraceReader reader(path);
  const SummaryTable read = reader.ReadSummary();
  EXPECT_EQ(read.string_columns, empty.string_columns);
  EXPECT_EQ(read.number_columns, empty.number_columns);
  EXPECT_TRUE(read.units.empty());  // none given: no attribute
  EXPECT_EQ(read.rows(), 0u);
}

TEST_F(Hdf5Test, MatricesScalarsStringsAndAttributes) {
  const std::string path = Path("trace.h5");
  Eigen::MatrixXd k(2, 3);
  k << 1, 2, 3, 4, 5, 6.5;  // not symmetric: a transposed write would show
  Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic> ranks(3, 2);
  ranks << 12, 11, 10, 9, 8, std::numeric_limits<std::int64_t>::max();
  const std::string markdown = "| a | θ̇ |\n|---|---|\n| 1 | 2 |\n";
  {
    TraceFile file(path, false, "analysis", kVersion);
    file.WriteMatrix("/analysis/K", k, "N/m", "a, b, c");
    file.WriteMatrix("analysis/empty", Eigen::MatrixXd(0, 4), "1");
    file.WriteIntegerMatrix("analysis/ranks", ranks, "1");
    file.WriteScalar("analysis/gain", -0.125, "N/m");
    file.WriteInteger("analysis/rank", 18, "1");
    file.WriteString("/analysis/table1", markdown);
    file.WriteStringAttribute("/", "spec_hash", "abc");
    file.WriteStringAttribute("/", "spec_hash", "def");  // replaced
    file.WriteIntegerAttribute("analysis/K", "shard_index", 3);
    EXPECT_THROW(file.WriteMatrix("/analysis/K", k, "N/m"), OutputError);
    EXPECT_THROW(file.WriteScalar("analysis/gain/x", 1, "1"), OutputError);  // not a group
    EXPECT_THROW(file.WriteString("analysis//x", "y"), std::invalid_argument);
    EXPECT_THROW(file.WriteStringAttribute("/nothing", "a", "b"), OutputError);
    file.Commit();
  }
  TraceReader reader(path);
  EXPECT_EQ(reader.ReadShape("analysis/K"), (std::vector<std::uint64_t>{2, 3}));
  EXPECT_TRUE(reader.ReadDataset("analysis/K") == k);
  EXPECT_EQ(reader.ReadUnits("analysis/K"), "N/m");
  EXPECT_EQ(reader.ReadStringAttribute("analysis/K", "columns"), "a, b, c");
  EXPECT_EQ(reader.ReadNumberAttribute("analysis/K", "shard_index"), 3.0);
  EXPECT_EQ(reader.ReadShape("analysis/empty"), (std::vector<std::uint64_t>{0, 4}));
  EXPECT_FALSE(reader.HasAttribute("analysis/empty", "columns"));
  EXPECT_EQ(reader.ReadShape("analysis/ranks"), (std::vector<std::uint64_t>{3, 2}));
  EXPECT_EQ(reader.ReadInteger("analysis/rank"), 18);
  EXPECT_EQ(reader.ReadScalar("analysis/gain"), -0.125);
  EXPECT_EQ(reader.ReadUnits("analysis/gain"), "N/m");
  EXPECT_EQ(reader.ReadString("analysis/table1"), markdown);
  EXPECT_EQ(reader.ReadStringAttribute("/", "spec_hash"), "def");
  // Through float64 (exact below 2^53): the small entries of the int64 table.
  const Eigen::MatrixXd ranks_read = reader.ReadDataset("analysis/ranks");
  EXPECT_EQ(ranks_read(0, 0), 12.0);
  EXPECT_EQ(ranks_read(2, 0), 8.0);
}

TEST_F(Hdf5Test, CopyFromAnotherFile) {
  const std::string source = WriteOneRunFile("source.h5", "source", "hover", 1100);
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
      run->Finish(MakeMetrics(), MakeCounters(), Status{});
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
// avoids such closes; the normal exit of the child checks that.)
TEST_F(Hdf5Test, FullDiskFailsCleanly) {
  RunOnSmallDisk(dir_, "256k", [this] {
    // The rows of one long run overflow the disk while samples stream in;
    // many short runs fill it at a run's Finish or at Commit instead.
    return FillDiskScenario(dir_ + "/long.h5", 20000, 1) &&
           FillDiskScenario(dir_ + "/short.h5", 150, 200);
  });
}

// The same from a thread other than the first to call HDF5: a thread-safe
// HDF5 keeps its error handler per thread, and nothing may reach stderr
// from any of them (the one line is the caller's to print).
TEST_F(Hdf5Test, FullDiskOnAnotherThreadPrintsNothing) {
  RunOnSmallDisk(dir_, "256k", [this] {
    const int original = ::dup(STDERR_FILENO);
    const int captured = ::memfd_create("stderr", 0);
    if (original < 0 || captured < 0 || ::dup2(captured, STDERR_FILENO) < 0) return false;
    WriteOneRunFile("first.h5", "t", "run", 10);  // HDF5 used by this thread first
    bool ok = false;
    std::thread writer([&] { ok = FillDiskScenario(dir_ + "/long.h5", 20000, 1); });
    writer.join();
    std::fflush(stderr);
    ::dup2(original, STDERR_FILENO);
    const std::string printed = ReadText("/proc/self/fd/" + std::to_string(captured));
    if (!printed.empty()) std::cerr << "printed on stderr:\n" << printed.substr(0, 2000) << "\n";
    return ok && printed.empty();
  });
}

}  // namespace
}  // namespace stewart::trace_test
