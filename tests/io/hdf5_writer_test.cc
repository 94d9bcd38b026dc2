// A run's group as RunWriter writes it and TraceReader reads it back: every
// dataset, its units and columns, the metrics, the status, the sampling.
#include "stewart/io/hdf5_writer.h"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/trace_test_support.h"
#include "stewart/sim/metric_units.h"

namespace stewart::trace_test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST_F(Hdf5Test, EveryDatasetRoundTripsWithUnits) {
  const std::string path = WriteOneRunFile("trace.h5", "unit-test", "hover", kSamples);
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
  EXPECT_EQ(reader.ReadUnits("hover/q_ref"), "m, m, m, rad, rad, rad");
  EXPECT_EQ(reader.ReadUnits("hover/nees"), "1");
  EXPECT_EQ(reader.ReadStringAttribute("hover/q", "columns"), "x, y, z, θx, θy, θz");
  EXPECT_EQ(reader.ReadStringAttribute("hover/y", "columns"), "l1, l2, l3, l4, l5, l6, rx, ry, rz");
  EXPECT_FALSE(reader.HasAttribute("hover/t", "columns"));  // N datasets have none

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

// The order of doc/trace-layout.md, which readers see (h5py, export).
TEST_F(Hdf5Test, DatasetsAreListedInTheOrderWritten) {
  const std::string path = WriteOneRunFile("trace.h5", "unit-test", "hover", 10);
  TraceReader reader(path);
  EXPECT_EQ(reader.ListChildren("hover", /*creation_order=*/true),
            (std::vector<std::string>{"t", "q", "qdot", "x_hat", "P_diag", "y", "u", "u_ff", "f",
                                      "r", "nis", "q_ref", "nees", "metrics"}));
  std::vector<std::string> by_name = reader.ListChildren("hover", true);
  std::sort(by_name.begin(), by_name.end());
  EXPECT_EQ(reader.ListChildren("hover"), by_name);
}

TEST_F(Hdf5Test, MetricsAndCountersRoundTrip) {
  const std::string path = WriteOneRunFile("trace.h5", "unit-test", "hover", 10);
  TraceReader reader(path);
  for (const auto& [name, value] : MakeMetrics().Named()) {
    const std::string p = "hover/metrics/" + name;
    if (std::isnan(value)) {
      EXPECT_TRUE(std::isnan(reader.ReadScalar(p))) << p;
    } else {
      EXPECT_EQ(reader.ReadScalar(p), value) << p;
    }
    EXPECT_TRUE(reader.ReadShape(p).empty()) << p << " is a scalar";
    EXPECT_EQ(reader.ReadUnits(p), MetricUnit(name)) << p;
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
  // Every metric and the 8 counters, nothing else.
  EXPECT_EQ(reader.ListChildren("hover/metrics").size(), MakeMetrics().Named().size() + 8);
}

// `nees` is the sample's (the closed loop computes it once: motion_nees_test),
// written as it is, and `mode_probability` written only for a run whose
// first sample has them (mh-ekf).
TEST_F(Hdf5Test, NeesAndModeProbabilities) {
  const std::string path = Path("trace.h5");
  constexpr long kRows = 30;
  std::vector<double> nees;
  {
    TraceFile file(path, false, "mh", kVersion);
    auto mh = file.BeginRun("mh", "", 0u, 1);
    for (long k = 0; k < kRows; ++k) {
      Sample s = MakeSample(k);
      s.nees = 11.5 + 0.37 * k;
      nees.push_back(s.nees);
      s.mode_probability << 1 - 0.01 * k, 0.01 * k;
      mh->OnSample(s);
    }
    mh->Finish(MakeMetrics(), MakeCounters(), Status{});
    WriteRun(&file, "ekf", kRows, 1);
    file.Commit();
  }
  TraceReader reader(path);
  const Eigen::MatrixXd read_nees = reader.ReadDataset("mh/nees");
  const Eigen::MatrixXd probability = reader.ReadDataset("mh/mode_probability");
  ASSERT_EQ(read_nees.rows(), kRows);
  ASSERT_EQ(probability.rows(), kRows);
  for (long k = 0; k < kRows; ++k) {
    EXPECT_EQ(read_nees(k, 0), nees[static_cast<std::size_t>(k)]) << k;
    EXPECT_EQ(probability(k, 0), 1 - 0.01 * k) << k;
    EXPECT_EQ(probability(k, 1), 0.01 * k) << k;
  }
  EXPECT_EQ(reader.ReadStringAttribute("mh/mode_probability", "columns"), "no_force, force");
  EXPECT_FALSE(reader.Exists("ekf/mode_probability"));
  // MakeSample leaves nees NaN (a covariance that is not positive definite).
  EXPECT_TRUE(std::isnan(reader.ReadDataset("ekf/nees")(0, 0)));
}

TEST_F(Hdf5Test, KeepsEveryTenthSampleInNestedGroups) {
  const std::string path = Path("trace.h5");
  {
    TraceFile file(path, false, "sweep", kVersion);
    auto run = file.BeginRun("circle/3", "x: 1\n", 7u, 10);
    for (long k = 0; k < kSamples; ++k) run->OnSample(MakeSample(k));
    EXPECT_EQ(run->rows(), kSamples / 10);
    EXPECT_EQ(run->group(), "circle/3");
    run->Finish(MakeMetrics(), MakeCounters(), Status{});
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
  TraceReader reader(WriteOneRunFile("trace.h5", "empty", "nothing", 0));
  EXPECT_EQ(reader.ReadShape("nothing/t"), (std::vector<std::uint64_t>{0}));
  EXPECT_EQ(reader.ReadShape("nothing/x_hat"), (std::vector<std::uint64_t>{0, 18}));
  EXPECT_EQ(reader.ReadDataset("nothing/q").rows(), 0);
  EXPECT_EQ(reader.ReadUnits("nothing/q"), "m, m, m, rad, rad, rad");
}

// A run stopped by a numerical failure keeps its samples and says why.
TEST_F(Hdf5Test, FailedStatusIsRecorded) {
  const std::string path = Path("trace.h5");
  {
    TraceFile file(path, false, "failures", kVersion);
    Status with_message;
    with_message.time = 1.5;
    with_message.reason = StopReason::kPlant;
    with_message.message = "CV_TOO_MUCH_WORK at t = 1.5 s";
    WriteRun(&file, "a", 20, 1, with_message);
    Status without_message = with_message;
    without_message.reason = StopReason::kFilter;
    without_message.message.clear();
    WriteRun(&file, "b", 20, 1, without_message);
    without_message.time = 1.9730000000000001;  // printed to 6 digits
    WriteRun(&file, "c", 20, 1, without_message);
    file.Commit();
  }
  TraceReader reader(path);
  EXPECT_EQ(reader.ReadStringAttribute("a", "status"), "failed");
  EXPECT_EQ(reader.ReadStringAttribute("a", "message"), "CV_TOO_MUCH_WORK at t = 1.5 s");
  EXPECT_EQ(reader.ReadStringAttribute("a", "status_quantity"), "plant");
  EXPECT_EQ(reader.ReadNumberAttribute("a", "status_time"), 1.5);
  EXPECT_EQ(reader.ReadStringAttribute("b", "status"), "failed");
  EXPECT_EQ(reader.ReadStringAttribute("b", "message"), "filter failed at t = 1.5 s");
  EXPECT_EQ(reader.ReadStringAttribute("c", "message"), "filter failed at t = 1.973 s");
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
  EXPECT_THROW(live->Finish(MakeMetrics(), MakeCounters(), Status{}), OutputError);
  live.reset();

  TraceReader reader(path);
  CheckRun(reader, "dropped", 1500, 1);
  CheckRun(reader, "live", 30, 1);
  for (const char* group : {"dropped", "live"}) {
    EXPECT_EQ(reader.ReadStringAttribute(group, "status"), "failed") << group;
    EXPECT_EQ(reader.ReadStringAttribute(group, "message"), "incomplete: the run did not finish")
        << group;
    EXPECT_EQ(reader.ReadStringAttribute(group, "status_quantity"), "incomplete") << group;
    EXPECT_FALSE(reader.Exists(std::string(group) + "/metrics")) << group;
  }
}

TEST_F(Hdf5Test, LargeSpecAttribute) {
  // Larger than the 64 KiB limit of attributes kept in an object header.
  const std::string path = Path("trace.h5");
  std::string yaml;
  while (yaml.size() < 200000) yaml += "key_" + std::to_string(yaml.size()) + ": 1.0\n";
  {
    TraceFile file(path, false, "big", kVersion);
    auto run = file.BeginRun("run", yaml, 1u, 1);
    run->Finish(MakeMetrics(), MakeCounters(), Status{});
    file.Commit();
  }
  EXPECT_EQ(TraceReader(path).ReadStringAttribute("run", "spec"), yaml);
}

TEST_F(Hdf5Test, ConstantTraceIsCompressed) {
  // 20,000 identical samples: 20,000 × 84 float64 = 13.4 MB raw; deflate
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
    run->Finish(MakeMetrics(), MakeCounters(), Status{});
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
    run->Finish(MakeMetrics(), MakeCounters(), Status{});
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

// The same file read with h5py, as the scripts and plots will: chunks of
// 1024 rows (kTraceChunks), gzip level 1, float64, units.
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

  EXPECT_THAT(
      out,
      HasSubstr(R"("/hover/t": {"chunks": [1024], "compression": "gzip", )"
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
  EXPECT_THAT(
      out, HasSubstr(R"("/hover/metrics/steps": {"chunks": null, "compression": null, )"
                     R"("compression_opts": null, "dtype": "int64", "shape": [], "units": "1"})"));
  EXPECT_THAT(
      out,
      HasSubstr(R"("/hover/metrics/peak_z": {"chunks": null, "compression": null, )"
                R"("compression_opts": null, "dtype": "float64", "shape": [], "units": "m"})"));
  // Attributes arrive as Python str and int.
  EXPECT_THAT(out, HasSubstr(R"("seed": {"type": "int", "value": 42})"));
  EXPECT_THAT(out, HasSubstr(R"("status": {"type": "str", "value": "ok"})"));
  EXPECT_THAT(out, HasSubstr(R"("spec_name": {"type": "str", "value": "h5py-check"})"));
  EXPECT_THAT(out, HasSubstr(R"("version": {"type": "str", "value": "0.1.0-test"})"));
  // /summary as a structured array.
  EXPECT_THAT(out,
              HasSubstr(R"("summary": {"names": ["run", "sensors.point_std", "peak_z"], )"
                        R"("rows": [["sweep/0", "0.01", 0.001], ["sweep/1", "0.05", 0.0025]]})"));
}

}  // namespace
}  // namespace stewart::trace_test
