#include "stewart/experiment/spec/pose_keys.h"

#include <cmath>
#include <optional>

#include "stewart/common/math_constants.h"
#include "stewart/common/number_format.h"
#include "stewart/model/kinematics.h"
#include "stewart/model/platform_model.h"
#include "stewart/sim/pose_preflight.h"

namespace stewart::spec_detail {
namespace {

// A length of at least this many metres is read as millimetres: ~17 times the
// reference platform's base radius, and as millimetres still a centimetre.
constexpr double kMillimetreHint = 10.0;
// An X-Y-Z angle beyond ±π rad is read as degrees (the chart needs |θ| ≤ π).
constexpr double kDegreeHint = kPi;
// Joint angles all within ±2π "degrees" are read as radians.
constexpr double kRadianHint = 2 * kPi;

const char* const kAxes[6] = {"x", "y", "z", "θx", "θy", "θz"};

bool Given(const Layer& leaves, const std::string& key) { return leaves.count(key) > 0; }

std::string MillimetreHint(const std::string& what, double metres) {
  return "; lengths are in metres: " + what + " = " + FormatNumber(metres, 6) +
         " m looks like millimetres (" + FormatNumber(metres / 1000, 6) + " m?)";
}

// The unit hint for a pose (or a reference amplitude) [t; θ] in m and rad.
std::string PoseHint(const Vector6d& q) {
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(q(k)) >= kMillimetreHint) return MillimetreHint(kAxes[k], q(k));
  }
  for (int k = 3; k < 6; ++k) {
    if (std::fabs(q(k)) > kDegreeHint) {
      return std::string("; angles are in radians: ") + kAxes[k] + " = " + FormatNumber(q(k), 6) +
             " rad looks like degrees (" + FormatNumber(q(k), 6) +
             "° = " + FormatNumber(q(k) * kPi / 180, 4) + " rad?)";
    }
  }
  return "";
}

Vector6d PoseOf(const std::array<double, 6>& values) {
  Vector6d q;
  for (int k = 0; k < 6; ++k) q(k) = values[static_cast<std::size_t>(k)];
  return q;
}

bool LooksLikeRadians(const std::array<double, 6>& angles_deg) {
  for (double a : angles_deg) {
    if (!(std::fabs(a) <= kRadianHint)) return false;
  }
  return true;
}

// "[0, 0, 1, 0, 90, 0]".
std::string FormatPose(const Vector6d& q) {
  std::string text = "[";
  for (int k = 0; k < 6; ++k) text += (k ? ", " : "") + FormatNumber(q(k), 6);
  return text + "]";
}

// The limit behind a monitor's stop: the key to name when the pose's own
// keys were not given (the defaults are a valid pose, so the limit is at
// fault). Empty for a reason without a key.
std::string LimitKey(const PlatformModel& model, const Vector6d& pose, StopReason reason,
                     const ScenarioConfig& config) {
  switch (reason) {
    case StopReason::kAngleChart:
      return "monitor.angle_chart_margin";
    case StopReason::kBelowBase:
      return "monitor.min_joint_height";
    case StopReason::kSingular:
      return "monitor.min_conditioning";
    case StopReason::kPose:
      return "monitor.min_leg_length";
    case StopReason::kStroke: {
      const Vector6d l = CalcLegLengths(model, pose);
      return l.minCoeff() < config.actuator.stroke_min ? "actuator.stroke_min"
                                                       : "actuator.stroke_max";
    }
    default:
      return "";
  }
}

bool GeometryReason(StopReason reason) {
  return reason == StopReason::kSingular || reason == StopReason::kPose ||
         reason == StopReason::kStroke;
}

}  // namespace

void FailGeometry(const std::string& prefix, const PlatformParameters& params, const Layer& leaves,
                  const std::string& problem) {
  const std::string base_radius = prefix + ".base_radius",
                    platform_radius = prefix + ".platform_radius";
  const std::string home = prefix + ".home";
  const std::string base_angles = prefix + ".base_angles_deg";
  const std::string platform_angles = prefix + ".platform_angles_deg";
  for (const auto& [key, value] : {std::pair{base_radius, params.base_radius},
                                   std::pair{platform_radius, params.platform_radius}}) {
    if (Given(leaves, key) && value >= kMillimetreHint) {
      throw InvalidParameter(key, problem + MillimetreHint(key, value));
    }
  }
  if (Given(leaves, home)) {
    if (const std::string hint = PoseHint(PoseOf(params.home)); !hint.empty()) {
      throw InvalidParameter(home, problem + hint);
    }
  }
  for (const auto& [key, angles] : {std::pair{base_angles, params.base_angles_deg},
                                    std::pair{platform_angles, params.platform_angles_deg}}) {
    if (Given(leaves, key) && LooksLikeRadians(angles)) {
      throw InvalidParameter(key,
                             problem + "; the joint angles are in degrees: were radians given?");
    }
  }
  for (const std::string& key :
       {home, base_angles, platform_angles, base_radius, platform_radius}) {
    if (Given(leaves, key)) throw InvalidParameter(key, problem);
  }
  throw InvalidParameter(home, problem);
}

void CheckRunPoses(const ScenarioConfig& config, const Layer& leaves) {
  const std::optional<PoseProblem> p = FindPoseProblem(config);
  if (!p) return;
  const Status& s = p->status;
  const std::string stop = " would stop the run at t = " + FormatNumber(s.time, 6) + " s (" +
                           std::string(StopReasonName(s.reason)) + "): " + s.message;
  const bool design = p->source == PoseSource::kDesignHome;
  const std::string prefix = design ? "design" : "platform";
  const PlatformParameters& params = design ? config.DesignPlatform() : config.platform;
  std::string problem;
  std::string key;
  std::string hint;
  bool pose_keys_given = true;
  switch (p->source) {
    case PoseSource::kInitialPose:
      key = "initial.pose";
      problem = "the initial pose " + FormatPose(p->pose) + stop;
      hint = PoseHint(p->pose);
      break;
    case PoseSource::kPlatformHome:
    case PoseSource::kDesignHome: {
      problem =
          std::string(p->design_model ? "the design model at its home pose " : "the home pose ") +
          FormatPose(p->pose) + (design && !p->design_model ? " of the design" : "") + stop;
      pose_keys_given = false;
      for (const char* k : {".home", ".base_radius", ".platform_radius", ".base_angles_deg",
                            ".platform_angles_deg"}) {
        pose_keys_given = pose_keys_given || Given(leaves, prefix + k);
      }
      if (pose_keys_given && GeometryReason(s.reason))
        FailGeometry(prefix, params, leaves, problem);
      key = prefix + ".home";
      hint = PoseHint(p->pose);
      break;
    }
    case PoseSource::kReference: {
      const bool profile = config.reference.path == ReferenceOptions::Path::kProfile;
      key = profile ? "reference.profile" : "reference.amplitude";
      problem = "the reference pose " + FormatPose(p->pose) + stop;
      if (!profile) hint = PoseHint(config.reference.amplitude);
      break;
    }
  }
  if (!pose_keys_given) {
    const PlatformModel model(p->design_model ? config.DesignPlatform() : config.platform);
    if (const std::string limit = LimitKey(model, p->pose, s.reason, config);
        !limit.empty() && Given(leaves, limit)) {
      key = limit;
    }
  }
  throw InvalidParameter(key, problem + hint);
}

}  // namespace stewart::spec_detail
