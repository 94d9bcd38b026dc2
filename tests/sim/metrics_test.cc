// The metrics of a run's onset and release, hypothesis switches, steady
// position and NIS consistency (sim/metrics.h), on hand-built samples whose
// values are known.
#include "stewart/sim/metrics.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "stewart/estimation/chi_square.h"

namespace stewart {
namespace {

constexpr double kDt = 0.01;

Sample At(long k, const Vector6d& home) {
  Sample s;
  s.index = k;
  s.t = k * kDt;
  s.chi = Vector12d::Zero();
  s.chi.head<6>() = home;
  s.x_hat = Vector18d::Zero();
  s.x_hat.head<12>() = s.chi;
  s.f = Vector3d::Zero();
  s.q_ref = home;
  s.nis = 6;
  s.nis_dof = 6;
  return s;
}

// A push over samples [10, 20): z is displaced by 1 mm per sample of the
// push before the release and by 0.5 mm (decaying) after it.
TEST(Metrics, OnsetAndReleasePeaksAreThoseOfTheirIntervals) {
  const Vector6d home = PlatformModel().home();
  MetricsAccumulator acc(home, 0.25);
  for (long k = 0; k < 40; ++k) {
    Sample s = At(k, home);
    if (k >= 10 && k < 20) {
      s.f = Vector3d(0, 0, 7);
      s.chi(2) += 1e-3 * (k - 9);  // 1 … 10 mm
    } else if (k >= 20) {
      s.chi(2) -= 5e-3 / (k - 19);  // −5 mm, then decaying
    }
    acc.OnSample(s);
  }
  const Metrics m = acc.Result();
  constexpr double kTol = 1e-15;  // z − z₀ of 1.0 + 1e-2: rounding of the sum
  EXPECT_NEAR(m.peak_z_onset, 10e-3, kTol);
  EXPECT_NEAR(m.peak_z_release, 5e-3, kTol);
  // steady window t ≥ 0.25 s: samples 25 … 39, z errors 5e-3 / (k − 19).
  double sum = 0;
  for (long k = 25; k < 40; ++k) sum += std::pow(5e-3 / (k - 19), 2);
  EXPECT_NEAR(m.steady_position_error, std::sqrt(sum / 15), 1e-15);
  EXPECT_EQ(m.mode_switches, 0);  // a single filter
}

TEST(Metrics, WithoutAPushThereAreNoOnsetAndReleasePeaks) {
  const Vector6d home = PlatformModel().home();
  MetricsAccumulator acc(home, 0.0);
  for (long k = 0; k < 10; ++k) acc.OnSample(At(k, home));
  EXPECT_TRUE(std::isnan(acc.Result().peak_z_onset));
  EXPECT_TRUE(std::isnan(acc.Result().peak_z_release));
}

TEST(Metrics, ModeSwitchesCountEveryChangeOfTheMostProbableHypothesis) {
  const Vector6d home = PlatformModel().home();
  MetricsAccumulator acc(home, 0.0);
  const double force_probability[] = {0.1, 0.2, 0.7, 0.9, 0.4, 0.4, 0.6, 0.3};  // 4 changes
  for (long k = 0; k < 8; ++k) {
    Sample s = At(k, home);
    s.mode_probability = Eigen::Vector2d(1 - force_probability[k], force_probability[k]);
    acc.OnSample(s);
  }
  EXPECT_EQ(acc.Result().mode_switches, 4);
}

// A NIS between χ²(6)'s and χ²(9)'s 99.9 % quantiles is above for six rows
// measured and not for nine: 2 of the 299 updates count.
TEST(Metrics, NisAboveTheQuantileOfTheRowsMeasured) {
  const Vector6d home = PlatformModel().home();
  MetricsAccumulator acc(home, 0.0);
  const double between = 0.5 * (ChiSquareQuantile999(6) + ChiSquareQuantile999(9));
  double sum = 0;
  for (long k = 0; k < 300; ++k) {
    Sample s = At(k, home);
    s.nis_dof = k < 200 ? 6 : 9;
    s.nis = k % 100 == 7 ? between : 5.0;  // samples 7, 107 (6 dof) and 207 (9 dof)
    if (k == 150) s.nis = std::numeric_limits<double>::quiet_NaN();  // no update: left out
    acc.OnSample(s);
    if (std::isfinite(s.nis)) sum += s.nis;
  }
  const Metrics m = acc.Result();
  EXPECT_DOUBLE_EQ(m.nis_above_999, 2.0 / 299);
  EXPECT_NEAR(m.mean_nis, sum / 299, 1e-12);
}

TEST(Metrics, TheSecondAfterAForceEventIsLeftOutOfTheNis) {
  const Vector6d home = PlatformModel().home();
  MetricsAccumulator acc(home, 0.0);
  const long on = 50, off = 300;  // samples; 1 s = 100 samples
  long counted = 0;
  for (long k = 0; k < 500; ++k) {
    Sample s = At(k, home);
    if (k >= on && k < off) s.f = Vector3d(0, 0, 7);
    const bool transient = (k >= on && k < on + 100) || (k >= off && k < off + 100);
    s.nis = transient ? 1e6 : 5.0;
    counted += !transient;
    acc.OnSample(s);
  }
  EXPECT_EQ(acc.Result().nis_above_999, 0);
  EXPECT_DOUBLE_EQ(acc.Result().mean_nis, 5.0);
  EXPECT_EQ(counted, 300);
}

}  // namespace
}  // namespace stewart
