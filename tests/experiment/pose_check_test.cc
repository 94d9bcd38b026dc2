// A spec the reader accepts never stops at its first sample: random poses,
// geometries, limits and references (a fixed-seed generator) either fail the
// spec checks or run past sample 0 (experiment/spec/pose_keys.h,
// sim/pose_preflight.h).
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "stewart/experiment/spec.h"
#include "stewart/sim/closed_loop.h"

namespace stewart {
namespace {

// A spec of 20 ms with random values where the mistakes of the spec
// checks live: the start pose, the radii, the stroke, the monitors'
// limits and a reference.
std::string RandomSpec(std::mt19937& rng) {
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<>(lo, hi)(rng);
  };
  std::ostringstream y;
  y << "duration: 0.02\nforce: {on: 1, off: 2}\n";
  y << "platform: {base_radius: " << uniform(0.05, 1.5)
    << ", platform_radius: " << uniform(0.005, 1.2) << "}\n";
  y << "initial: {pose: [" << uniform(-0.5, 0.5) << ", " << uniform(-0.5, 0.5) << ", "
    << uniform(-0.2, 2.0) << ", " << uniform(-1, 1) << ", " << uniform(-1.6, 1.6) << ", "
    << uniform(-1, 1) << "], filter_from_truth: " << (uniform(0, 1) < 0.5 ? "true" : "false")
    << "}\n";
  y << "monitor: {min_conditioning: " << uniform(0, 0.1)
    << ", min_joint_height: " << uniform(0, 0.5) << "}\n";
  if (uniform(0, 1) < 0.5) y << "actuator: {stroke_max: " << uniform(0.5, 2.5) << "}\n";
  if (uniform(0, 1) < 0.5) {
    y << "reference: {path: sinusoid, frequency: 20, amplitude: [0, 0, " << uniform(-0.5, 0.5)
      << ", " << uniform(-1, 1) << ", " << uniform(-1.5, 1.5) << ", 0]}\n";
  }
  return y.str();
}

TEST(PoseChecks, NoAcceptedSpecStopsAtItsFirstSample) {
  std::mt19937 rng(28);
  int accepted = 0, rejected = 0;
  for (int i = 0; i < 300; ++i) {
    const std::string yaml = RandomSpec(rng);
    ExperimentSpec spec;
    try {
      spec = ParseExperimentSpec(yaml, "random.yaml", {});
    } catch (const SpecError&) {
      ++rejected;
      continue;
    }
    ++accepted;
    ClosedLoop loop(spec.runs.at(0).config);
    const Status& first = loop.Step();
    EXPECT_TRUE(first.ok()) << FormatStatus(first) << "\n" << yaml;
  }
  // Both sides are exercised: the test can fail either way.
  EXPECT_GE(accepted, 30);
  EXPECT_GE(rejected, 30);
}

}  // namespace
}  // namespace stewart
