// The poses checked before a run (sim/pose_preflight.h) against the run
// itself: a start pose FindPoseProblem reports is what the closed loop stops
// at sample 0, with the same reason and message; a reference is checked at
// every sample time, for combined phases and between the knots of a profile.
#include "stewart/sim/pose_preflight.h"

#include <chrono>
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "stewart/sim/closed_loop.h"

namespace stewart {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kChartEdge = kPi / 2 - 0.2;  // θy where the default angle-chart margin starts

ScenarioConfig Short(double duration) {
  ScenarioConfig c;
  c.duration = duration;
  c.force.on = 10 * duration;  // no force: only the poses matter
  c.force.off = 20 * duration;
  return c;
}

// The closed loop's own status after `samples` samples (or at its end).
Status RunFor(const ScenarioConfig& c, long samples) {
  ClosedLoop loop(c);
  for (long k = 0; k < samples && !loop.done(); ++k) {
    if (!loop.Step().ok()) break;
  }
  return loop.status();
}

TEST(PosePreflight, TheDefaultScenarioPasses) { EXPECT_FALSE(FindPoseProblem(Short(1.0))); }

TEST(PosePreflight, AnInitialPoseInDegreesIsWhatTheRunStopsAtSampleZero) {
  ScenarioConfig c = Short(0.1);
  c.initial.pose << 0, 0, 1, 0, 90, 0;
  const auto p = FindPoseProblem(c);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->source, PoseSource::kInitialPose);
  const Status run = RunFor(c, 1);
  EXPECT_EQ(run.reason, p->status.reason);
  EXPECT_EQ(run.time, 0.0);
  EXPECT_EQ(run.message, p->status.message);
}

TEST(PosePreflight, ADesignHomeInMillimetresIsFound) {
  ScenarioConfig c = Short(0.1);
  c.design = c.platform;
  c.design->home[2] = 1000;
  const auto p = FindPoseProblem(c);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->source, PoseSource::kDesignHome);
  EXPECT_EQ(p->pose(2), 1000);
}

TEST(PosePreflight, ATinyPlatformRadiusIsFoundAtHome) {
  ScenarioConfig c = Short(0.1);
  c.platform.platform_radius = 0.01;
  const auto p = FindPoseProblem(c);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->source, PoseSource::kPlatformHome);
  EXPECT_EQ(p->status.reason, StopReason::kSingular);
  EXPECT_EQ(RunFor(c, 1).reason, StopReason::kSingular);
}

// A sinusoid in θy whose crest passes the chart's margin: found at the first
// sample past it, the sample the run itself stops at.
TEST(PosePreflight, AReferencePastTheChartIsFoundAtTheSampleTheRunStops) {
  ScenarioConfig c = Short(2.0);
  c.reference.path = ReferenceOptions::Path::kSinusoid;
  c.reference.amplitude << 0, 0, 0, 0, 1.45, 0;
  c.reference.frequency = 0.25;  // crest at t = 1 s
  c.initial.filter_from_truth = true;
  const auto p = FindPoseProblem(c);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->source, PoseSource::kReference);
  EXPECT_EQ(p->status.reason, StopReason::kAngleChart);
  const double t_edge = std::asin(kChartEdge / 1.45) / (2 * kPi * 0.25);
  EXPECT_GE(p->status.time, t_edge);
  EXPECT_LT(p->status.time, t_edge + c.sample_period + 1e-12);
  EXPECT_NEAR(p->pose(4), 1.45 * std::sin(2 * kPi * 0.25 * p->status.time), 1e-12);
  // The run, allowed to start, stops at the chart too.
  EXPECT_EQ(RunFor(c, CountSamples(c)).reason, StopReason::kAngleChart);
}

// An hour of a 0.5 Hz sinusoid: one period of samples (2000) stands for all
// 3.6 million (they repeat), so the check stays cheap; its finding is the
// same as for the first period alone.
TEST(PosePreflight, ALongSinusoidIsCheckedOverOnePeriod) {
  ScenarioConfig c = Short(3600.0);
  c.reference.path = ReferenceOptions::Path::kSinusoid;
  c.reference.amplitude << 0, 0, 0, 0, 1.45, 0;
  c.reference.frequency = 0.5;
  const auto p = FindPoseProblem(c);
  ASSERT_TRUE(p);
  c.duration = 2.0;
  const auto one_period = FindPoseProblem(c);
  ASSERT_TRUE(one_period);
  EXPECT_EQ(p->status.time, one_period->status.time);
  c.reference.amplitude(4) = 0.3;  // a tilt the legs follow throughout: passes
  c.duration = 3600.0;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(FindPoseProblem(c));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 0.5);  // 3.6 million checks take over a second (tens under ASan)
}

// Two sinusoids that are harmless apart: z down by 0.3 m, θx by 0.5 rad
// (joints 0.4 m out: ±0.19 m). In phase the lowest joint reaches 0.51 m at
// the trough; a quarter period apart it stays above 0.7 m.
TEST(PosePreflight, CombinedPhasesAreCheckedAtEverySample) {
  ScenarioConfig c = Short(2.0);
  c.monitor.min_joint_height = 0.6;
  c.reference.path = ReferenceOptions::Path::kSinusoid;
  c.reference.amplitude << 0, 0, 0.3, 0.5, 0, 0;
  c.reference.frequency = 0.5;
  const auto in_phase = FindPoseProblem(c);
  ASSERT_TRUE(in_phase);
  EXPECT_EQ(in_phase->status.reason, StopReason::kBelowBase);
  EXPECT_GT(in_phase->status.time, 1.0);  // on the way down to the trough at 1.5 s
  EXPECT_LT(in_phase->status.time, 1.5);
  c.reference.phase(3) = kPi / 2;
  EXPECT_FALSE(FindPoseProblem(c));
}

// A profile whose knots are all inside the chart but whose cubic Hermite
// overshoots between them: t = 0, 1, 2 s at θy = 0, 1.3, 1.3 rad gives the
// middle knot the tangent 0.65 rad/s, and the last segment rises to
// 1.3 + 0.65·4/27 = 1.396 rad near t = 1.33 s, past the edge at 1.371 rad.
// The same knots 5 s later (the first pose held until then) are found 5 s
// later.
TEST(PosePreflight, AProfileThatOvershootsBetweenKnotsIsFound) {
  for (const double offset : {0.0, 5.0}) {
    SCOPED_TRACE(offset);
    ScenarioConfig c = Short(2.0 + offset);
    auto table = std::make_shared<PoseTable>();
    for (const double t : {0.0, 1.0, 2.0}) {
      Vector6d q = c.platform.home[2] * Vector6d::Unit(2);
      q(4) = t == 0.0 ? 0.0 : 1.3;
      table->t.push_back(t + offset);
      table->q.push_back(q);
    }
    ASSERT_LT(1.3, kChartEdge);
    c.reference.path = ReferenceOptions::Path::kProfile;
    c.reference.profile_file = "knots.csv";
    c.reference.profile = table;
    const auto p = FindPoseProblem(c);
    ASSERT_TRUE(p);
    EXPECT_EQ(p->source, PoseSource::kReference);
    EXPECT_EQ(p->status.reason, StopReason::kAngleChart);
    EXPECT_GT(p->status.time, 1.0 + offset);
    EXPECT_LT(p->status.time, 1.34 + offset);
    c.duration = 1.0 + offset;  // ends before the overshoot: passes
    EXPECT_FALSE(FindPoseProblem(c));
  }
}

}  // namespace
}  // namespace stewart
