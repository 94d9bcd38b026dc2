#include "stewart/common/status.h"

#include "stewart/common/number_format.h"

namespace stewart {

std::string_view StopReasonName(StopReason reason) {
  switch (reason) {  // no default: -Wswitch names a reason left out
    case StopReason::kNone:
      return "";
    case StopReason::kPlant:
      return "plant";
    case StopReason::kFilter:
      return "filter";
    case StopReason::kPose:
      return "pose";
    case StopReason::kStroke:
      return "stroke";
    case StopReason::kController:
      return "controller";
    case StopReason::kAngleChart:
      return "angle-chart";
    case StopReason::kBelowBase:
      return "below-base";
    case StopReason::kSingular:
      return "singular";
    case StopReason::kInterrupted:
      return "interrupted";
  }
  return "unknown";
}

std::optional<StopReason> ParseStopReason(std::string_view name) {
  for (int i = 0; i <= static_cast<int>(StopReason::kInterrupted); ++i) {
    const auto reason = static_cast<StopReason>(i);
    if (StopReasonName(reason) == name) return reason;
  }
  return std::nullopt;
}

std::string FormatStatus(const Status& status) {
  if (status.ok()) return "ok";
  std::string line = "failed at t = " + FormatNumber(status.time, 6) + " s: ";
  line += StopReasonName(status.reason);
  return line + ": " + status.message;
}

}  // namespace stewart
