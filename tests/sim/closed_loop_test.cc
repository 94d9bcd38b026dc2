// Scenario checks of the closed loop (doc/model.md "Scenarios", "Metrics"), each
// band written beside it with its reason.
#include "stewart/sim/closed_loop.h"

#include <cmath>
#include <map>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "stewart/sim/metrics.h"

namespace stewart {
namespace {

// Records what the checks need from every sample, and whether P stayed
// symmetric positive definite throughout.
class Recorder : public SampleSink {
 public:
  void OnSample(const Sample& s) override {
    ++samples;
    const double asym = (s.P - s.P.transpose()).cwiseAbs().maxCoeff();
    max_asymmetry = std::max(max_asymmetry, asym);
    if (Eigen::LLT<Matrix18d>(s.P).info() != Eigen::Success) ++not_positive_definite;
    y_sum += s.y.sum();
    x_hat_last = s.x_hat;
    if (s.index == 1) y1 = s.y;
  }
  long samples = 0, not_positive_definite = 0;
  double max_asymmetry = 0, y_sum = 0;
  Vector18d x_hat_last;
  Vector9d y1;
};

struct ScenarioRun {
  Metrics metrics;
  ClosedLoopResult result;
  Recorder recorder;
};

ScenarioRun RunScenario(const ScenarioConfig& config) {
  ScenarioRun run;
  const PlatformModel model(config.platform);
  MetricsAccumulator metrics(model.home(), config.steady_from);
  struct Tee : SampleSink {
    SampleSink* a;
    SampleSink* b;
    void OnSample(const Sample& s) override {
      a->OnSample(s);
      b->OnSample(s);
    }
  } tee;
  tee.a = &metrics;
  tee.b = &run.recorder;
  run.result = RunClosedLoop(config, &tee);
  run.metrics = metrics.Result();
  return run;
}

// The paper's scenarios run once and shared by the checks below (each takes
// about a second).
const ScenarioRun& Scenario(const std::string& name) {
  static std::map<std::string, ScenarioRun> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, RunScenario(PaperScenario(name))).first;
  return it->second;
}

void ExpectHealthy(const ScenarioRun& run, long expected_samples) {
  ASSERT_TRUE(run.result.status.ok()) << run.result.status.message;
  EXPECT_EQ(run.result.samples, expected_samples);
  EXPECT_EQ(run.recorder.samples, expected_samples);
  // P symmetric (the filter symmetrises after each update: exactly 0) and
  // positive definite (Cholesky succeeds) at every sample.
  EXPECT_EQ(run.recorder.not_positive_definite, 0);
  EXPECT_LE(run.recorder.max_asymmetry, 0.0);
  // Consistent or cautious, never overconfident (doc/model.md mean_nees: ≈ 12
  // for a consistent filter of the 12 motion states, less when cautious).
  EXPECT_GE(run.metrics.mean_nees, 1.0);
  EXPECT_LE(run.metrics.mean_nees, 20.0);
}

TEST(Scenario, LinearRegimeReproducesThePapersNoFeedforwardPeaks) {
  // At 1% of the paper's force the platform stays in the linear regime, where
  // each axis obeys q̈ + 5q̇ + 6q = wrench/inertia: δz → 7/(6·1.5)·(1 − 3e⁻⁴ +
  // 2e⁻⁶) = 0.739 m at the 2 s the force lasts. Band ±3% of the paper's
  // figures (0.75 m, −0.4 rad): the paper reads its peaks off a plot.
  ScenarioConfig c = PaperScenario("step-without-feedforward");
  c.force.vector *= 0.01;
  const ScenarioRun run = RunScenario(c);
  ExpectHealthy(run, 8001);
  EXPECT_NEAR(100 * run.metrics.peak_z, 0.75, 0.03 * 0.75);
  EXPECT_NEAR(100 * run.metrics.peak_theta_y, -0.4, 0.03 * 0.4);
}

TEST(Scenario, FullForceWithoutFeedforwardPeaksInTheNonlinearBand) {
  // At the full force the platform moves 0.7 m and turns 0.4 rad: leg
  // geometry and gravity's moment change along the way, so the peaks depart
  // from the linear figures. Band from the issue: 0.55–0.80 m, −0.50 to −0.35 rad.
  const ScenarioRun& run = Scenario("step-without-feedforward");
  ExpectHealthy(run, 8001);
  std::printf("full force, no feedforward: peak z %.4f m, peak theta_y %.4f rad\n",
              run.metrics.peak_z, run.metrics.peak_theta_y);
  EXPECT_GE(run.metrics.peak_z, 0.55);
  EXPECT_LE(run.metrics.peak_z, 0.80);
  EXPECT_GE(run.metrics.peak_theta_y, -0.50);
  EXPECT_LE(run.metrics.peak_theta_y, -0.35);
}

TEST(Scenario, FeedforwardShrinksThePeaksAndTheForceEstimateSettles) {
  const ScenarioRun& off = Scenario("step-without-feedforward");
  const ScenarioRun& on = Scenario("step-with-feedforward");
  ExpectHealthy(on, 8001);
  std::printf("feedforward: peak z %.4f m, peak theta_y %.4f rad, settle %.3f s\n",
              on.metrics.peak_z, on.metrics.peak_theta_y, on.metrics.force_settle_time);
  // The paper reports ≈ 8×; at least 6× per the issue.
  EXPECT_GE(off.metrics.peak_z / on.metrics.peak_z, 6.0);
  EXPECT_GE(off.metrics.peak_theta_y / on.metrics.peak_theta_y, 6.0);
  // The paper's ≈ 0.15 s; the tuning puts it near 0.17 s. Band 0.10–0.30 s.
  EXPECT_GE(on.metrics.force_settle_time, 0.10);
  EXPECT_LE(on.metrics.force_settle_time, 0.30);
  // After the force is gone (4 s) and 4 s of recovery, the estimate is back near 0.
  EXPECT_LT(on.recorder.x_hat_last.segment<3>(state::kForce).norm(), 0.1);
}

TEST(Scenario, CircleFollowingErrorIsSmall) {
  const ScenarioRun& run = Scenario("circle");
  ExpectHealthy(run, 10001);
  std::printf("circle: steady angle error %.5f rad\n", run.metrics.steady_angle_error);
  // The paper: "varies around 0.005 rad"; the bound is < 0.005.
  EXPECT_LT(run.metrics.steady_angle_error, 0.005);
}

TEST(Scenario, NoisyCircleFollowingErrorIsSmall) {
  const ScenarioRun& run = Scenario("circle-noisy");
  ExpectHealthy(run, 10001);
  std::printf("noisy circle: steady angle error %.5f rad\n", run.metrics.steady_angle_error);
  // 50 mm of point noise: worse than the clean circle, bound 0.02 rad (issue).
  EXPECT_LT(run.metrics.steady_angle_error, 0.02);
}

TEST(Scenario, SameSeedIsBitIdenticalAndOtherSeedsDiffer) {
  ScenarioConfig c = PaperScenario("step-with-feedforward");
  c.duration = 0.5;
  const ScenarioRun a = RunScenario(c), b = RunScenario(c);
  EXPECT_EQ(a.recorder.y_sum, b.recorder.y_sum);  // bit for bit
  EXPECT_EQ(a.recorder.x_hat_last, b.recorder.x_hat_last);
  c.seed = 2;
  const ScenarioRun d = RunScenario(c);
  EXPECT_NE(a.recorder.y1, d.recorder.y1);
  // The noise differs by about σ_l = 1e-5 m per leg: it is noise, not an offset.
  EXPECT_LT((a.recorder.y1 - d.recorder.y1).head<6>().cwiseAbs().maxCoeff(), 1e-4);
}

TEST(Scenario, ForceSwitchesOnSampleBoundaries) {
  const ForceProfile f = PaperScenario("step-with-feedforward").force;
  EXPECT_EQ(f.OnSample(1e-3), 2000);
  EXPECT_EQ(f.OffSample(1e-3), 4000);
  const ExternalLoad load = f.MakeLoad(1e-3);
  EXPECT_EQ(load.force(1999 * 1e-3), Vector3d::Zero());
  EXPECT_EQ(load.force(2000 * 1e-3), f.vector);
  EXPECT_EQ(load.force(4000 * 1e-3), Vector3d::Zero());
}

}  // namespace
}  // namespace stewart
