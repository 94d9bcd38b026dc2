// The stop reasons' names (stored in traces as status_quantity, printed on
// stderr: they must not change) and the one-line message.
#include "stewart/common/status.h"

#include <sstream>
#include <string>
#include <utility>

#include <gtest/gtest.h>

namespace stewart {
namespace {

const std::pair<StopReason, const char*> kNames[] = {
    {StopReason::kNone, ""},
    {StopReason::kPlant, "plant"},
    {StopReason::kFilter, "filter"},
    {StopReason::kPose, "pose"},
    {StopReason::kStroke, "stroke"},
    {StopReason::kController, "controller"},
    {StopReason::kAngleChart, "angle-chart"},
    {StopReason::kBelowBase, "below-base"},
    {StopReason::kSingular, "singular"},
    {StopReason::kInterrupted, "interrupted"},
};

TEST(Status, EveryReasonHasItsStableNameAndReadsBack) {
  for (const auto& [reason, name] : kNames) {
    EXPECT_EQ(StopReasonName(reason), name);
    EXPECT_EQ(ParseStopReason(name), reason) << name;
  }
  EXPECT_FALSE(ParseStopReason("Plant").has_value());
  EXPECT_FALSE(ParseStopReason("numerical").has_value());
}

TEST(Status, OkIsNoReason) {
  EXPECT_TRUE(Status{}.ok());
  EXPECT_FALSE((Status{StopReason::kPlant, 0, ""}.ok()));
}

TEST(Status, TheLineNamesTimeReasonAndMessage) {
  EXPECT_EQ(FormatStatus(Status{}), "ok");
  EXPECT_EQ(FormatStatus({StopReason::kStroke, 0.247, "leg 3 length 1.12036 m"}),
            "failed at t = 0.247 s: stroke: leg 3 length 1.12036 m");
  // The time as an std::ostream prints it by default (6 significant digits),
  // as the stderr line always did.
  for (const double t : {7.94677123e-10, 2.51, 1234567.0, 0.0}) {
    std::ostringstream expected;
    expected << "failed at t = " << t << " s: plant: m";
    EXPECT_EQ(FormatStatus({StopReason::kPlant, t, "m"}), expected.str());
  }
}

}  // namespace
}  // namespace stewart
