// Numerical failure is an outcome, not a crash: each mode provoked, with the
// quantity, the time and the message checked.
#include <atomic>
#include <limits>

#include <string>

#include <gtest/gtest.h>

#include "stewart/sim/closed_loop.h"
#include "stewart/sim/metrics.h"

namespace stewart {
namespace {

ScenarioConfig Short() {
  ScenarioConfig c = PaperScenario("step-with-feedforward");
  c.duration = 0.5;
  c.force.on = 0.1;
  c.force.off = 0.4;
  return c;
}

class Counter : public SampleSink {
 public:
  void OnSample(const Sample& s) override {
    ++n;
    last_t = s.t;
    saturated += s.saturated;
    max_u = std::max(max_u, s.u.cwiseAbs().maxCoeff());
  }
  long n = 0, saturated = 0;
  double last_t = -1, max_u = 0;
};

TEST(Failure, IntegratorFailureStopsTheRunWithCvodesFlag) {
  ScenarioConfig c = Short();
  c.plant.max_steps = 1;
  Counter sink;
  const ClosedLoopResult r = RunClosedLoop(c, &sink);
  EXPECT_EQ(r.status.reason, StopReason::kPlant);
  EXPECT_NE(r.status.message.find("CV_TOO_MUCH_WORK"), std::string::npos) << r.status.message;
  EXPECT_LT(r.status.time, c.sample_period);  // the first sample already needs more steps
  EXPECT_EQ(r.samples, sink.n);               // the trace holds every sample up to the failure
}

TEST(Failure, AnEstimateThatLosesThePoseIsFilterDivergence) {
  // A filter that believes the force constant and known (no process noise,
  // tiny initial std) cannot explain a 7 N step: its pose prediction runs
  // away from what the legs measure.
  ScenarioConfig c = Short();
  c.duration = 4.0;
  c.force.on = 0.5;
  c.force.off = 3.9;
  c.estimator.process_std.force = 0.0;
  c.estimator.initial_std.force = 1e-9;
  c.controller.feedforward = false;
  // Steered by the diverging estimate, the true platform tumbles (a nearly
  // singular B(q) at t ≈ 2.17 s, θy near −π/2 at 2.27 s) before the NIS
  // window ends: the physical-validity monitors are off here.
  c.monitor.min_conditioning = 0;
  c.monitor.angle_chart_margin = 0;
  c.monitor.min_joint_height = -std::numeric_limits<double>::infinity();
  const ClosedLoopResult r = RunClosedLoop(c, nullptr);
  EXPECT_EQ(r.status.reason, StopReason::kFilter);
  EXPECT_NE(r.status.message.find("the filter diverged: its prediction missed a measured leg by"),
            std::string::npos)
      << r.status.message;
  // Detected one window (0.5 s) after the prediction first misses a leg by
  // 2 cm, within 0.2 s of the onset at 0.5 s.
  EXPECT_GE(r.status.time, 0.5 + c.monitor.divergence_window);
  EXPECT_LE(r.status.time, 0.7 + c.monitor.divergence_window);
  // The NIS monitor, when asked for, stops it as an inconsistency earlier.
  c.monitor.nis_limit = 2788;
  c.monitor.nis_window = 0.1;
  const ClosedLoopResult strict = RunClosedLoop(c, nullptr);
  EXPECT_NE(strict.status.message.find("inconsistent"), std::string::npos) << strict.status.message;
  EXPECT_LT(strict.status.time, r.status.time);
}

TEST(Failure, PaperScenariosStayFarFromTheDivergenceMonitor) {
  // Neither bound comes near on the paper's scenarios: half the innovation
  // bound (the EKF's pose prediction lags the push at an onset and misses a
  // leg by up to 6 mm) and a fifth of the force bound, over a window of one
  // sample, still pass.
  for (const std::string& name : PaperScenarioNames()) {
    ScenarioConfig c = PaperScenario(name);
    c.monitor.divergence_innovation = 1e-2;
    c.monitor.divergence_force = 0.2 * 10 * (1.5 * 9.81 + c.force.vector.norm());
    c.monitor.divergence_window = c.sample_period;
    const Status status = RunClosedLoop(c, nullptr).status;
    EXPECT_TRUE(status.ok()) << name << ": " << status.message << " at " << status.time;
  }
}

TEST(Failure, StrokeRangeStopsTheRun) {
  ScenarioConfig c = Short();
  c.controller.feedforward = false;
  c.actuator.stroke_max = 1.12;  // home legs are ≈ 1.09 m; the force lifts the platform
  const ClosedLoopResult r = RunClosedLoop(c, nullptr);
  EXPECT_EQ(r.status.reason, StopReason::kStroke);
  EXPECT_NE(r.status.message.find("above the stroke range"), std::string::npos) << r.status.message;
  EXPECT_GT(r.status.time, c.force.on);
}

TEST(Failure, DegeneratePoseStopsTheRun) {
  ScenarioConfig c = Short();
  c.monitor.min_leg_length = 5.0;  // longer than any leg: every pose counts as degenerate
  const ClosedLoopResult r = RunClosedLoop(c, nullptr);
  EXPECT_EQ(r.status.reason, StopReason::kPose);
  EXPECT_EQ(r.status.time, 0.0);
  EXPECT_EQ(r.samples, 0);
}

TEST(Failure, ForceLimitSaturatesAndCounts) {
  ScenarioConfig c = Short();
  Counter free_sink;
  RunClosedLoop(c, &free_sink);
  ASSERT_EQ(free_sink.saturated, 0);
  c.actuator.force_limit = 0.9 * free_sink.max_u;  // clip only the largest commands
  Counter sink;
  const ClosedLoopResult r = RunClosedLoop(c, &sink);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_GT(r.saturated_samples, 0);
  EXPECT_EQ(r.saturated_samples, sink.saturated);
  EXPECT_LE(sink.max_u, c.actuator.force_limit);  // what the plant received
  const Metrics m = ComputeMetrics(c);
  EXPECT_EQ(m.saturated_samples, static_cast<double>(r.saturated_samples));
}

TEST(Failure, CancelStopsAtTheNextSample) {
  const ScenarioConfig c = Short();
  const std::atomic<bool> cancel{true};
  const ClosedLoopResult r = RunClosedLoop(c, nullptr, &cancel);
  EXPECT_EQ(r.status.reason, StopReason::kInterrupted);
  EXPECT_EQ(r.samples, 0);
}

// Validate() rejects `c`, naming `field`.
void ExpectRejected(const ScenarioConfig& c, const std::string& field, const char* what) {
  try {
    c.Validate();
    ADD_FAILURE() << "accepted " << what;
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.field(), field);
  }
}

TEST(Failure, LimitsAndMonitorAreValidated) {
  ScenarioConfig c = Short();
  c.actuator.stroke_min = 1.2;
  c.actuator.stroke_max = 1.1;
  ExpectRejected(c, "actuator.stroke_max", "stroke_max < stroke_min");
  c = Short();
  c.monitor.nis_window = 0;
  ExpectRejected(c, "monitor.nis_window", "a zero window");
}

}  // namespace
}  // namespace stewart
