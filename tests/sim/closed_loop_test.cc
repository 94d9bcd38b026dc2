// Scenario checks of the closed loop (doc/model.md "Scenarios", "Metrics"), each
// band written beside it with its reason; the sample order of ClosedLoop
// against the plant, filter and controller stepped by hand.
#include "stewart/sim/closed_loop.h"

#include <cmath>
#include <map>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "sample_recorder.h"
#include "stewart/estimation/motion_nees.h"
#include "stewart/sim/metrics.h"

namespace stewart {
namespace {

// Records what the checks need from every sample, and whether P stayed
// symmetric throughout. (Not whether P stayed positive definite: the loop
// stops the run as "filter" when it does not, so a run that ends ok has.)
class Recorder : public SampleSink {
 public:
  void OnSample(const Sample& s) override {
    ++samples;
    const double asym = (s.P - s.P.transpose()).cwiseAbs().maxCoeff();
    max_asymmetry = std::max(max_asymmetry, asym);
    y_sum += s.y.sum();
    x_hat_last = s.x_hat;
    if (s.index == 1) y1 = s.y;
  }
  long samples = 0;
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

// t_0 … t_N with N = duration / Δt, for durations that are whole multiples of Δt.
long WholeSamples(const ScenarioConfig& c) { return std::lround(c.duration / c.sample_period) + 1; }

void ExpectHealthy(const ScenarioRun& run, long expected_samples) {
  ASSERT_TRUE(run.result.status.ok()) << run.result.status.message;
  EXPECT_EQ(run.result.samples, expected_samples);
  EXPECT_EQ(run.recorder.samples, expected_samples);
  // P symmetric at every sample (the filter symmetrises after each update:
  // exactly 0).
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
  ExpectHealthy(run, WholeSamples(c));  // 8 s / 1 ms + 1
  EXPECT_NEAR(100 * run.metrics.peak_z, 0.75, 0.03 * 0.75);
  EXPECT_NEAR(100 * run.metrics.peak_theta_y, -0.4, 0.03 * 0.4);
}

TEST(Scenario, FullForceWithoutFeedforwardPeaksInTheNonlinearBand) {
  // At the full force the platform moves 0.7 m and turns 0.4 rad: leg
  // geometry and gravity's moment change along the way, so the peaks depart
  // from the linear figures. The required band: 0.55–0.80 m, −0.50 to −0.35 rad.
  const ScenarioRun& run = Scenario("step-without-feedforward");
  ExpectHealthy(run, WholeSamples(PaperScenario("step-without-feedforward")));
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
  ExpectHealthy(on, WholeSamples(PaperScenario("step-with-feedforward")));
  std::printf("feedforward: peak z %.4f m, peak theta_y %.4f rad, settle %.3f s\n",
              on.metrics.peak_z, on.metrics.peak_theta_y, on.metrics.force_settle_time);
  // The paper reports ≈ 8×; at least 6× is required.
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
  ExpectHealthy(run, WholeSamples(PaperScenario("circle")));  // 10 s / 1 ms + 1
  std::printf("circle: steady angle error %.5f rad\n", run.metrics.steady_angle_error);
  // The paper: "varies around 0.005 rad"; the required bound is < 0.005.
  EXPECT_LT(run.metrics.steady_angle_error, 0.005);
}

TEST(Scenario, NoisyCircleFollowingErrorIsSmall) {
  const ScenarioRun& run = Scenario("circle-noisy");
  ExpectHealthy(run, WholeSamples(PaperScenario("circle-noisy")));
  std::printf("noisy circle: steady angle error %.5f rad\n", run.metrics.steady_angle_error);
  // 50 mm of point noise: worse than the clean circle, required bound 0.02 rad.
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

TEST(ClosedLoop, CountsTheSamplesUpToTheDuration) {
  // t_N = N·Δt ≤ duration: N = ⌊duration / Δt⌋, the samples t_0 … t_N.
  ScenarioConfig c = PaperScenario("step-with-feedforward");
  c.duration = 0.3;  // 0.3 / 0.001 = 299.99999999999994 in floating point: still 300 periods
  EXPECT_EQ(CountSamples(c), 301);
  c.duration = 0.0105;  // t_10 = 0.010 ≤ 0.0105 < t_11
  EXPECT_EQ(CountSamples(c), 11);
  c.duration = 1.0;
  c.sample_period = 0.3;  // 0, 0.3, 0.6, 0.9
  EXPECT_EQ(CountSamples(c), 4);
  c.sample_period = 2.0;  // longer than the run: t_0 alone
  EXPECT_EQ(CountSamples(c), 1);
}

TEST(ClosedLoop, StepMakesEverySampleAtItsTimeThenIsDone) {
  ScenarioConfig c = PaperScenario("step-with-feedforward");
  c.duration = 0.0105;
  ClosedLoop loop(c);
  long k = 0;
  while (!loop.done()) {
    ASSERT_TRUE(loop.Step().ok()) << loop.status().message;
    EXPECT_EQ(loop.sample().index, k);
    EXPECT_EQ(loop.sample().t, static_cast<double>(k) * 1e-3);  // k·Δt, not a running sum
    ++k;
    EXPECT_EQ(loop.samples(), k);
  }
  EXPECT_EQ(k, 11);  // t_0 … t_10 (0.010 s ≤ 0.0105 s)
  EXPECT_EQ(loop.status().time, 0.010);
  EXPECT_THROW(loop.Step(), std::logic_error);
}

TEST(ClosedLoop, PartsOutOfOrderAreRefused) {
  ClosedLoop loop(PaperScenario("step-with-feedforward"));
  EXPECT_THROW(loop.Estimate(), std::logic_error);  // before AdvancePlant and Sense
  loop.AdvancePlant();
  EXPECT_THROW(loop.Control(), std::logic_error);
}

TEST(ClosedLoop, SamplesFollowThePlantFilterAndControllerSteppedByHand) {
  // The loop's order (doc/model.md): u_k computed from x̂ after the update with
  // y_k, held over [t_k, t_k+1) by the plant; the filter predicted with u_{k−1}
  // before that update. Replayed here with separate objects from each
  // sample's recorded y and u: the same operations on the same values, so
  // the same bits (tolerance 0).
  ScenarioConfig c = PaperScenario("step-with-feedforward");
  c.duration = 0.05;
  c.force.on = 0.01;  // the force acts inside the window
  const std::vector<Sample> samples = RunAndRecord(c);
  ASSERT_EQ(samples.size(), 51u);
  const PlatformModel model(c.platform);
  const ExternalLoad load = c.force.MakeLoad(c.sample_period);
  CvodePlant plant(model, c.plant, samples[0].chi, 0.0);
  const std::unique_ptr<Estimator> filter =
      MakeEstimator(model, c.estimator, c.sensors, samples[0].y, c.sample_period);
  const LinearController controller(model, c.controller);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const Sample& s = samples[k];
    if (k > 0) {
      const Sample& prev = samples[k - 1];
      plant.Reset(prev.chi, prev.t);
      ASSERT_TRUE(plant.Advance(s.t, prev.u, load).ok());
      EXPECT_EQ(plant.state(), s.chi) << "k = " << k;
      ASSERT_TRUE(filter->Predict(prev.u, c.sample_period).ok());
    }
    ASSERT_TRUE(filter->Update(s.y).status.ok());
    EXPECT_EQ(filter->estimate(), s.x_hat) << "k = " << k;
    // From the factor of the update's positive-definiteness check: the same
    // bits as factoring the motion block again.
    EXPECT_EQ(s.nees, MotionNees(s.x_hat, s.chi, s.P)) << "k = " << k;
    Vector6d u_ff;
    EXPECT_EQ(controller.Compute(s.x_hat, &u_ff), s.u) << "k = " << k;
    EXPECT_EQ(s.f, load.force(s.t)) << "k = " << k;
  }
}

TEST(ClosedLoop, MhEkfSamplesCarryTheNeesOfTheirComposedCovariance) {
  // mh-ekf hands out no factor (its covariance is composed from the
  // hypotheses): the NEES is that of the sample's own P and x̂.
  ScenarioConfig c = PaperScenario("step-with-feedforward");
  c.duration = 0.05;
  c.force.on = 0.01;
  c.estimator.kind = EstimatorOptions::Kind::kMhEkf;
  const std::vector<Sample> samples = RunAndRecord(c);
  ASSERT_EQ(samples.size(), 51u);
  for (const Sample& s : samples) {
    EXPECT_EQ(s.nees, MotionNees(s.x_hat, s.chi, s.P)) << "k = " << s.index;
    EXPECT_FALSE(std::isnan(s.nees)) << "k = " << s.index;
  }
}

}  // namespace
}  // namespace stewart
