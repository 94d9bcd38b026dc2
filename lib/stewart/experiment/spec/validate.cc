#include "stewart/experiment/spec/validate.h"

#include <stdexcept>

#include "stewart/control/controller.h"
#include "stewart/experiment/spec/field_location.h"
#include "stewart/experiment/spec/pose_keys.h"
#include "stewart/experiment/spec/serialise.h"
#include "stewart/model/geometry_check.h"
#include "stewart/model/platform_model.h"

namespace stewart::spec_detail {
namespace {

/// Fails at the line that set `field`.
class FieldFailure {
 public:
  FieldFailure(const Layer& leaves, const Location& fallback, const std::string& context)
      : leaves_(leaves), fallback_(fallback), context_(context) {}

  [[noreturn]] void operator()(const std::string& field, const std::string& message) const {
    Location loc = LocateField(field, leaves_, fallback_);
    loc.suffix = context_ + loc.suffix;
    Fail(loc, field, message);
  }

 private:
  const Layer& leaves_;
  const Location& fallback_;
  const std::string& context_;
};

/// Keys that contradict each other (doc/model.md "Force profiles, initial
/// state, reference trajectories"): the step's keys beside force.events or
/// force.profile, a reference key of another path.
void CheckKeyCombinations(const Resolved& r, const Layer& leaves, const FieldFailure& fail) {
  for (const auto& [key, leaf] : leaves) {
    if (UsedByConfig(key, r.config)) continue;
    if (key.rfind("reference.", 0) == 0) {
      fail(key, "applies only to reference.path: " +
                    std::string(key == "reference.profile" ? "profile" : "sinusoid") +
                    ", but the path is " + ChoiceName(*FindLeaf("reference.path"), r));
    }
    fail(key, r.config.force.profile_file.empty()
                  ? "not used with force.events (give each event its own vector, on and off)"
                  : "not used with force.profile (the CSV file is the whole force)");
  }
  if (r.config.reference.path == ReferenceOptions::Path::kProfile &&
      r.config.reference.profile_file.empty()) {
    fail("reference.path", "profile needs reference.profile: FILE.csv");
  }
}

// Builds the model of `params` and checks its conditioning at home; a
// failure of the legs at home names the geometry key most likely wrong.
void CheckGeometry(const std::string& prefix, const PlatformParameters& params,
                   const Layer& leaves) {
  std::string problem;
  try {
    const PlatformModel model(params);  // the legs at the home pose
    problem = HomeConditioningProblem(model);
  } catch (const InvalidParameter& e) {
    if (e.field() != "platform.home") throw;
    problem = std::string(e.what()).substr(e.field().size() + 2);
  }
  if (!problem.empty()) FailGeometry(prefix, params, leaves, problem);
}

/// The config's own checks; throws InvalidParameter.
void CheckConfig(const Resolved& r, const Layer& leaves) {
  try {
    r.config.Validate();
  } catch (const InvalidParameter& e) {
    // The design's legs at its home: named by its geometry keys, as the platform's.
    if (e.field() != "design.home" || !r.config.design) throw;
    CheckGeometry("design", *r.config.design, leaves);
    throw;
  }
  CheckGeometry("platform", r.config.platform, leaves);
  if (r.config.design) CheckGeometry("design", *r.config.design, leaves);
  CheckRunPoses(r.config, leaves);
  const bool lqr = r.config.controller.kind == ControllerOptions::Kind::kLqr;
  if (lqr || r.config.controller.integral) {
    // The LQR design can fail only through its weights (checked above) or
    // its accuracy, the integral action's pole placement only through a
    // design model whose augmented pair lacks indices 3: build it now, so
    // that a failure is bad input.
    try {
      const LinearController controller(PlatformModel(r.config.DesignPlatform()),
                                        r.config.controller);
    } catch (const std::runtime_error& e) {
      throw InvalidParameter(lqr ? "controller.lqr.state_weights" : "controller.integral",
                             e.what());
    }
  }
}

}  // namespace

void ValidateRun(const Resolved& r, const Layer& leaves, const Location& fallback,
                 const std::string& context) {
  const FieldFailure fail(leaves, fallback, context);
  CheckKeyCombinations(r, leaves, fail);
  try {
    CheckConfig(r, leaves);
  } catch (const InvalidParameter& e) {
    std::string message = e.what();
    const std::string prefix = e.field() + ": ";
    if (message.rfind(prefix, 0) == 0) message = message.substr(prefix.size());
    fail(e.field(), message);
  }
  if (r.output_every < 1) {
    fail("output.every", "must be a positive integer, got " + std::to_string(r.output_every));
  }
}

}  // namespace stewart::spec_detail
