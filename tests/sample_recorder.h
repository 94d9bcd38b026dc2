// Test utility: a sink that keeps every sample of a closed-loop run, and a
// run that returns them (expecting it to end ok).
#pragma once

#include <vector>

#include <gtest/gtest.h>

#include "stewart/sim/closed_loop.h"

namespace stewart {

class SampleRecorder : public SampleSink {
 public:
  void OnSample(const Sample& s) override { samples.push_back(s); }
  std::vector<Sample> samples;
};

/// Every sample of RunClosedLoop(config); a failed run is a test failure
/// (with its message) and returns the samples up to the failure.
inline std::vector<Sample> RunAndRecord(const ScenarioConfig& config) {
  SampleRecorder recorder;
  const ClosedLoopResult result = RunClosedLoop(config, &recorder);
  EXPECT_TRUE(result.status.ok()) << result.status.message;
  return recorder.samples;
}

}  // namespace stewart
