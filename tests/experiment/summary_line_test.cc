// The summary line of a run (FormatSummaryLine, experiment/runner.h): its
// headline metrics are picked by the run's scenario.
#include <string>

#include <gtest/gtest.h>

#include "stewart/experiment/runner.h"

namespace stewart {
namespace {

RunOutcome Outcome() {
  RunOutcome o;
  o.name = "r";
  o.metrics.peak_z = 0.0859;
  o.metrics.steady_angle_error = 0.0178;
  o.metrics.rms_tracking_position_error = 0.03423;
  o.metrics.rms_tracking_angle_error = 0.0294;
  o.metrics.false_alarms = 2;
  o.samples = 8001;
  return o;
}

bool Has(const std::string& line, const std::string& part) {
  return line.find(part) != std::string::npos;
}

TEST(SummaryLine, AHoldRunShowsTheSteadyAngle) {
  const std::string line = FormatSummaryLine(Outcome());
  EXPECT_TRUE(Has(line, "r: ok  peak_z 0.0859 m")) << line;
  EXPECT_TRUE(Has(line, "steady_angle 0.01780 rad")) << line;
  EXPECT_FALSE(Has(line, "tracking")) << line;
  EXPECT_FALSE(Has(line, "false_alarms")) << line;
  EXPECT_FALSE(Has(line, "mode_switches")) << line;
  EXPECT_TRUE(Has(line, "(8001 samples, ")) << line;
}

TEST(SummaryLine, ATrackingRunShowsItsTrackingErrorsInstead) {
  RunOutcome o = Outcome();
  o.tracking = true;
  const std::string line = FormatSummaryLine(o);
  EXPECT_TRUE(Has(line, "tracking_position 0.03423 m  tracking_angle 0.02940 rad")) << line;
  EXPECT_FALSE(Has(line, "steady_angle")) << line;
}

TEST(SummaryLine, AnMhEkfRunShowsItsHypothesisChanges) {
  RunOutcome o = Outcome();
  o.multiple_hypothesis = true;
  const std::string line = FormatSummaryLine(o);
  bool has_switches = false;
  for (const auto& [name, value] : o.metrics.Named()) has_switches |= name == "mode_switches";
  EXPECT_TRUE(Has(line, has_switches ? "  mode_switches " : "  false_alarms 2")) << line;
}

}  // namespace
}  // namespace stewart
