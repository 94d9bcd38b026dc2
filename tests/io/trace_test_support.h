// What the tests of lib/stewart/io/ share: synthetic samples, metrics and
// counters, the rows they must become, and a fixture with a fresh folder.
#pragma once

#include <sys/stat.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "stewart/io/hdf5_writer.h"
#include "temp_folder_test.h"

namespace stewart::trace_test {

// Values go through HDF5 as IEEE float64 both ways with no conversion, so
// every comparison of written and read numbers in these tests is exact (==).

constexpr long kSamples = 2500;  // > 2 chunks of 1024 rows, with a partial last chunk
constexpr char kVersion[] = "0.1.0-test";

// A synthetic sample whose every entry differs and depends on k. Its
// `nees` is left NaN (as for a covariance that is not positive definite),
// its covariance is not positive definite, and it has no mode
// probabilities (so no `mode_probability` dataset).
inline Sample MakeSample(long k) {
  Sample s;
  s.index = k;
  s.t = 1e-3 * static_cast<double>(k);
  const double a = 1e-3 * static_cast<double>(k);
  for (int i = 0; i < 12; ++i) s.chi(i) = std::sin(a + i);
  for (int i = 0; i < 9; ++i) s.y(i) = 0.5 + std::cos(a * (i + 1));
  for (int i = 0; i < 18; ++i) s.x_hat(i) = std::sin(2 * a + 0.1 * i) + i;
  for (int i = 0; i < 18; ++i) {
    for (int j = 0; j < 18; ++j)
      s.P(i, j) = (i == j) ? 1e-6 * (i + 1) + a : 1e3 + i - j;  // off-diagonal must not leak
  }
  s.nis = 0.25 * static_cast<double>(k);
  for (int i = 0; i < 6; ++i) s.u(i) = 100 * std::sin(a + 3 * i);
  for (int i = 0; i < 6; ++i) s.u_ff(i) = -10 * std::cos(a + 3 * i);
  for (int i = 0; i < 3; ++i) s.f(i) = (k >= 1000) ? 5.0 * (i + 1) : 0.0;
  for (int i = 0; i < 3; ++i) s.r(i) = 0.01 * (i + 1) + a;
  for (int i = 0; i < 6; ++i) s.q_ref(i) = 0.1 * i - a;
  return s;
}

inline Metrics MakeMetrics() {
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

inline IntegratorCounters MakeCounters() {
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

// A sample of incompressible noise, so that a small disk fills quickly.
inline Sample NoisySample(long k, std::mt19937* rng) {
  std::uniform_real_distribution<double> noise(-1, 1);
  auto fill = [&](auto& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) v.data()[i] = noise(*rng);
  };
  Sample s = MakeSample(k);
  fill(s.chi), fill(s.y), fill(s.x_hat), fill(s.P), fill(s.u), fill(s.u_ff), fill(s.f), fill(s.r);
  return s;
}

inline bool Exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

// Writes `samples` samples to run `group` of `file`, keeping every `every`-th.
inline void WriteRun(TraceFile* file, const std::string& group, long samples, int every,
                     const Status& status = Status{}) {
  auto run = file->BeginRun(group, "name: " + group + "\n", 42u, every);
  for (long k = 0; k < samples; ++k) run->OnSample(MakeSample(k));
  run->Finish(MakeMetrics(), MakeCounters(), status);
}

// The datasets CheckRun compares, and the values of sample `s` in a row of
// dataset `name`.
const char* const kDatasets[] = {"t", "q",    "qdot", "x_hat", "P_diag", "y",
                                 "u", "u_ff", "f",    "r",     "nis",    "q_ref"};

inline Eigen::VectorXd RowOf(const std::string& name, const Sample& s) {
  if (name == "t") return Eigen::VectorXd::Constant(1, s.t);
  if (name == "nis") return Eigen::VectorXd::Constant(1, s.nis);
  if (name == "q") return s.chi.head<6>();
  if (name == "qdot") return s.chi.tail<6>();
  if (name == "x_hat") return s.x_hat;
  if (name == "P_diag") return s.P.diagonal();
  if (name == "y") return s.y;
  if (name == "u") return s.u;
  if (name == "u_ff") return s.u_ff;
  if (name == "f") return s.f;
  if (name == "r") return s.r;
  if (name == "q_ref") return s.q_ref;
  ADD_FAILURE() << "no row for dataset " << name;
  return {};
}

// The rows expected in dataset `name` for samples 0, every, 2·every, … < samples.
inline Eigen::MatrixXd Expected(const std::string& name, long samples, int every) {
  const long rows = (samples + every - 1) / every;
  Eigen::MatrixXd m(rows, RowOf(name, MakeSample(0)).size());
  for (long j = 0; j < rows; ++j) m.row(j) = RowOf(name, MakeSample(j * every)).transpose();
  return m;
}

// Compares every dataset of kDatasets in run `group` with Expected().
inline void CheckRun(const TraceReader& reader, const std::string& group, long samples, int every) {
  SCOPED_TRACE("run " + group);
  const auto rows = static_cast<std::uint64_t>((samples + every - 1) / every);
  for (const char* name : kDatasets) {
    const std::string path = group + "/" + name;
    const bool rank1 = std::string(name) == "t" || std::string(name) == "nis";
    const Eigen::MatrixXd expected = Expected(name, samples, every);
    const std::vector<std::uint64_t> shape = reader.ReadShape(path);
    if (rank1) {
      EXPECT_EQ(shape, (std::vector<std::uint64_t>{rows})) << path;
    } else {
      EXPECT_EQ(shape,
                (std::vector<std::uint64_t>{rows, static_cast<std::uint64_t>(expected.cols())}))
          << path;
    }
    const Eigen::MatrixXd actual = reader.ReadDataset(path);
    ASSERT_EQ(actual.rows(), expected.rows()) << path;
    ASSERT_EQ(actual.cols(), expected.cols()) << path;
    EXPECT_TRUE(actual == expected) << path;  // exact: float64 in, float64 out
  }
}

class Hdf5Test : public TempFolderTest {
 protected:
  // Files in the test folder whose name starts with '.' (temporaries).
  std::vector<std::string> Temporaries() const {
    std::vector<std::string> out;
    for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
      const std::string name = entry.path().filename().string();
      if (!name.empty() && name[0] == '.') out.push_back(name);
    }
    return out;
  }

  // Writes and commits the file `name` (spec name `spec_name`) holding the
  // one run `group` of `samples` samples; returns its path.
  std::string WriteOneRunFile(const std::string& name, const std::string& spec_name,
                              const std::string& group, long samples, int every = 1) const {
    const std::string path = Path(name);
    TraceFile file(path, false, spec_name, kVersion);
    WriteRun(&file, group, samples, every);
    file.Commit();
    return path;
  }
};

}  // namespace stewart::trace_test
