// Force profiles (events, ramps, oscillation, CSV histories), their spec
// keys and their bad inputs (doc/model.md "Force profiles, initial state,
// reference trajectories"). The expected forces are written from the
// definitions (sample index k, t_k = k·Δt), not from the implementation.
#include <cmath>
#include <fstream>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "sample_recorder.h"
#include "stewart/experiment/runner.h"
#include "stewart/experiment/spec.h"
#include "stewart/sim/closed_loop.h"
#include "temp_folder_test.h"

namespace stewart {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(ForceEvents, EdgesAndRampsFallOnTheirSamples) {
  ScenarioConfig c;
  c.duration = 2.5;
  c.force.ramp = 0.1;  // 100 samples
  c.force.events = {ForceEvent{Vector3d(0, 0, 5), 0.5, 1.0, true, Vector3d(0.1, 0, 0)},
                    ForceEvent{Vector3d(2, 0, 0), 1.2, 1.5, true, Vector3d(0, 0.2, 0), 0.05},
                    ForceEvent{Vector3d(0, -1, 0), 1.8, 2.0, true, Vector3d(0, 0, 0.1), 0.0}};
  const std::vector<Sample> s = RunAndRecord(c);
  ASSERT_EQ(s.size(), 2501u);
  // Event 0: on at k = 500, up by 5 N/100 samples until 600, flat, down from
  // 900, off at k = 1000.
  for (long k : {0L, 499L, 500L, 1000L, 1100L, 1200L, 1500L, 1799L, 2000L, 2400L}) {
    EXPECT_EQ(s[k].f, Vector3d::Zero()) << k;
  }
  EXPECT_NEAR(s[501].f.z(), 0.05, 1e-12);
  EXPECT_NEAR(s[550].f.z(), 2.5, 1e-12);
  // (t − t_on)/ρ rounds to 1 − 2⁻⁵² at the corners.
  EXPECT_LT((s[600].f - Vector3d(0, 0, 5)).norm(), 1e-12);
  EXPECT_EQ(s[700].f, Vector3d(0, 0, 5));
  EXPECT_LT((s[900].f - Vector3d(0, 0, 5)).norm(), 1e-12);
  EXPECT_NEAR(s[950].f.z(), 2.5, 1e-12);
  EXPECT_NEAR(s[999].f.z(), 0.05, 1e-12);
  // Event 1: its own ramp of 50 samples from k = 1200; event 2 a step.
  EXPECT_NEAR(s[1225].f.x(), 1.0, 1e-12);
  EXPECT_LT((s[1250].f - Vector3d(2, 0, 0)).norm(), 1e-12);
  EXPECT_NEAR(s[1475].f.x(), 1.0, 1e-12);
  EXPECT_EQ(s[1800].f, Vector3d(0, -1, 0));
  EXPECT_EQ(s[1999].f, Vector3d(0, -1, 0));
  // r: the first event's point before it, the latest event's between events.
  EXPECT_EQ(s[0].r, Vector3d(0.1, 0, 0));
  EXPECT_EQ(s[1100].r, Vector3d(0.1, 0, 0));
  EXPECT_EQ(s[1199].r, Vector3d(0.1, 0, 0));
  EXPECT_EQ(s[1200].r, Vector3d(0, 0.2, 0));
  EXPECT_EQ(s[1700].r, Vector3d(0, 0.2, 0));
  EXPECT_EQ(s[2400].r, Vector3d(0, 0, 0.1));
}

TEST(ForceEvents, ThePaperStepIsUnchangedAndARampOnItSwitchesOnTheSameSamples) {
  ScenarioConfig c;
  c.duration = 4.5;
  const std::vector<Sample> step = RunAndRecord(c);
  for (const Sample& x : step) {
    EXPECT_EQ(x.f, (x.index >= 2000 && x.index < 4000) ? c.force.vector : Vector3d::Zero());
  }
  c.force.ramp = 0.2;
  const std::vector<Sample> ramped = RunAndRecord(c);
  EXPECT_EQ(ramped[2000].f, Vector3d::Zero());
  EXPECT_LT((ramped[2100].f - 0.5 * c.force.vector).norm(), 1e-12);
  EXPECT_LT((ramped[2200].f - c.force.vector).norm(), 1e-12);
  EXPECT_LT((ramped[3900].f - 0.5 * c.force.vector).norm(), 1e-12);
  EXPECT_EQ(ramped[4000].f, Vector3d::Zero());
}

// Fits c + A sin(ωt) + B cos(ωt) to (t, y): a grid over ω for the start,
// then Gauss–Newton on (c, A, B, ω). Returns (c, A, B, ω).
Eigen::Vector4d FitSinusoid(const std::vector<double>& t, const std::vector<double>& y) {
  const Eigen::Index n = static_cast<Eigen::Index>(t.size());
  const Eigen::Map<const Eigen::VectorXd> Y(y.data(), n);
  auto linear = [&](double w, double* cost) {
    Eigen::MatrixXd X(n, 3);
    for (Eigen::Index i = 0; i < n; ++i) X.row(i) << 1, std::sin(w * t[i]), std::cos(w * t[i]);
    const Eigen::Vector3d p = X.colPivHouseholderQr().solve(Y);
    *cost = (X * p - Y).squaredNorm();
    return p;
  };
  double best_w = 0, best_cost = INFINITY;
  for (double f = 0.2; f < 20; f += 0.01) {
    double cost;
    linear(2 * kPi * f, &cost);
    if (cost < best_cost) best_cost = cost, best_w = 2 * kPi * f;
  }
  double cost;
  Eigen::Vector4d p;
  p << linear(best_w, &cost), best_w;
  for (int iteration = 0; iteration < 50; ++iteration) {
    Eigen::MatrixXd J(n, 4);
    Eigen::VectorXd r(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double s = std::sin(p(3) * t[i]), co = std::cos(p(3) * t[i]);
      r(i) = Y(i) - (p(0) + p(1) * s + p(2) * co);
      J.row(i) << 1, s, co, t[i] * (p(1) * co - p(2) * s);
    }
    const Eigen::Vector4d step = J.colPivHouseholderQr().solve(r);
    p += step;
    if (step.norm() < 1e-15) break;
  }
  return p;
}

TEST(ForceOscillation, AmplitudeFrequencyAndPhaseAreRecoveredFromTheTrace) {
  ScenarioConfig c;
  c.duration = 2.0;
  c.force.vector = Vector3d(1, 0, 2);
  c.force.on = 0.5;
  c.force.off = INFINITY;
  c.force.oscillation.amplitude = Vector3d(0.3, -0.2, 0.5);
  c.force.oscillation.frequency = 3.0;
  c.force.oscillation.phase = 0.4;
  const std::vector<Sample> s = RunAndRecord(c);
  for (int axis = 0; axis < 3; ++axis) {
    SCOPED_TRACE(axis);
    std::vector<double> t, y;
    for (const Sample& x : s) {
      if (x.index >= 500) {
        t.push_back(x.t);
        y.push_back(x.f(axis));
      }
    }
    EXPECT_EQ(s[499].f(axis), 0.0);
    const Eigen::Vector4d p = FitSinusoid(t, y);
    // Noise-free samples of an exact sinusoid: only rounding is left (1e-9).
    const double a = c.force.oscillation.amplitude(axis);
    EXPECT_NEAR(p(3) / (2 * kPi), 3.0, 1e-9);
    EXPECT_NEAR(std::hypot(p(1), p(2)), std::abs(a), 1e-9);
    EXPECT_NEAR(std::atan2(p(2) * (a < 0 ? -1 : 1), p(1) * (a < 0 ? -1 : 1)), 0.4, 1e-9);
    EXPECT_NEAR(p(0), c.force.vector(axis), 1e-9);
  }
}

class ScenarioFiles : public TempFolderTest {
 protected:
  void Write(const std::string& name, const std::string& text) {
    std::ofstream(Path(name), std::ios::binary) << text;
  }
  ExperimentSpec Load(const std::string& spec_text) {
    Write("spec.yaml", spec_text);
    return LoadExperimentSpec(Path("spec.yaml"));
  }
};

TEST_F(ScenarioFiles, CsvProfileIsReproducedAtItsKnotsAndZeroOutside) {
  Write("push.csv",
        "t,fx,fy,fz,rx,ry,rz\n"
        "0.2, 0, 0, 0, 0.1, 0, 0\n"
        "0.4, 1.5, 0, 3, 0.1, 0.05, 0\n"
        "0.65, -2, 1, 4, 0, 0.1, 0\n"
        "0.9, 0.5, 0, 0, 0, 0.1, 0.02\n");
  const ExperimentSpec spec = Load("duration: 1.2\nforce: {profile: push.csv}\n");
  const std::vector<Sample> s = RunAndRecord(spec.runs.at(0).config);
  const double knots[4][7] = {{0.2, 0, 0, 0, 0.1, 0, 0},
                              {0.4, 1.5, 0, 3, 0.1, 0.05, 0},
                              {0.65, -2, 1, 4, 0, 0.1, 0},
                              {0.9, 0.5, 0, 0, 0, 0.1, 0.02}};
  for (const auto& k : knots) {
    const Sample& x = s.at(static_cast<std::size_t>(std::lround(k[0] / 1e-3)));
    EXPECT_LT((x.f - Vector3d(k[1], k[2], k[3])).norm(), 1e-12) << k[0];
    EXPECT_LT((x.r - Vector3d(k[4], k[5], k[6])).norm(), 1e-12) << k[0];
  }
  // Linear between knots, zero before and after.
  EXPECT_LT((s[525].f - Vector3d(-0.25, 0.5, 3.5)).norm(), 1e-12);
  EXPECT_EQ(s[100].f, Vector3d::Zero());
  EXPECT_EQ(s[1000].f, Vector3d::Zero());
  EXPECT_LT((s[1000].r - Vector3d(0, 0.1, 0.02)).norm(), 1e-15);
  // The resolved YAML names the file and leaves out the step's keys.
  const std::string& yaml = spec.runs[0].resolved_yaml;
  EXPECT_NE(yaml.find("profile: push.csv"), std::string::npos) << yaml;
  EXPECT_EQ(yaml.find("  on: "), std::string::npos) << yaml;
}

TEST_F(ScenarioFiles, ReferenceProfileIsTrackedThroughItsKnots) {
  Write("path.csv",
        "t,x,y,z,theta_x,theta_y,theta_z\n"
        "0.0, 0, 0, 1.0, 0, 0, 0\n"
        "0.3, 0.002, 0, 1.004, 0.01, 0, 0\n"
        "0.6, 0, -0.001, 1.0, 0, 0.005, 0\n");
  const ExperimentSpec spec =
      Load("duration: 0.8\nreference: {path: profile, profile: path.csv}\n");
  const std::vector<Sample> s = RunAndRecord(spec.runs.at(0).config);
  EXPECT_LT((s[300].q_ref - (Vector6d() << 0.002, 0, 1.004, 0.01, 0, 0).finished()).norm(), 1e-15);
  EXPECT_LT((s[700].q_ref - (Vector6d() << 0, -0.001, 1.0, 0, 0.005, 0).finished()).norm(), 1e-15);
  EXPECT_EQ(s[0].q_ref, (Vector6d() << 0, 0, 1.0, 0, 0, 0).finished());
}

TEST_F(ScenarioFiles, TheSpecHashCoversTheCsvContent) {
  const std::string text = "duration: 1\nforce: {profile: push.csv}\n";
  Write("push.csv", "t,fx,fy,fz,rx,ry,rz\n0,0,0,1,0,0,0\n1,0,0,2,0,0,0\n");
  const std::string a = ExperimentHash(Load(text));
  Write("push.csv", "t,fx,fy,fz,rx,ry,rz\n0,0,0,1,0,0,0\n1,0,0,2.5,0,0,0\n");
  const std::string b = ExperimentHash(Load(text));
  Write("push.csv", "t,fx,fy,fz,rx,ry,rz\n0,0,0,1,0,0,0\n1,0,0,2,0,0,0\n");
  EXPECT_NE(a, b);
  EXPECT_EQ(a, ExperimentHash(Load(text)));
}

TEST_F(ScenarioFiles, EventsRoundTripThroughTheResolvedYaml) {
  const ExperimentSpec spec = Load(
      "force:\n  ramp: 0.1\n  events:\n    - {vector: [0, 0, 5], on: 0.5, off: 1.0}\n"
      "    - {vector: [1, 0, 0], on: 2, off: null, point: [0, 0.1, 0], ramp: 0.2}\n"
      "initial: {pose: [0, 0, 1.01, 0, 0, 0], filter_from_truth: true}\n"
      "reference: {path: sinusoid, amplitude: [0, 0, 0.01, 0.02, 0, 0], frequency: 0.5}\n"
      "controller: {reference_feedforward: true}\n");
  const ScenarioConfig& c = spec.runs.at(0).config;
  ASSERT_EQ(c.force.events.size(), 2u);
  EXPECT_EQ(c.force.events[1].point, Vector3d(0, 0.1, 0));
  EXPECT_TRUE(std::isinf(c.force.events[1].off));
  EXPECT_TRUE(std::isnan(c.force.events[0].ramp));
  EXPECT_EQ(c.force.events[1].ramp, 0.2);
  EXPECT_EQ(c.initial.pose(2), 1.01);
  EXPECT_TRUE(c.controller.reference_feedforward);
  const ExperimentSpec again = ParseExperimentSpec(spec.runs[0].resolved_yaml, Path("r.yaml"));
  EXPECT_EQ(again.runs.at(0).resolved_yaml, spec.runs[0].resolved_yaml);
}

struct BadCase {
  std::string what;
  std::string spec;     // spec.yaml
  std::string csv;      // written to data.csv when not empty
  std::string file;     // "spec.yaml" or "data.csv" (in the folder)
  int line;             // expected line
  std::string key;      // expected key
  std::string message;  // expected part of the message
};

TEST_F(ScenarioFiles, CatalogueOfBadInputsNamesFileLineColumnAndKey) {
  const std::string force_csv = "t,fx,fy,fz,rx,ry,rz\n";
  const std::vector<BadCase> cases = {
      {"overlapping events",
       "force:\n  events:\n    - {vector: [0, 0, 1], on: 1, off: 3}\n"
       "    - {vector: [0, 0, 1], on: 2, off: 4}\n",
       "", "spec.yaml", 4, "force.events.1.on", "before event 0 ends"},
      {"unordered events",
       "force:\n  events:\n    - {vector: [0, 0, 1], on: 5, off: 6}\n"
       "    - {vector: [0, 0, 1], on: 1, off: 2}\n",
       "", "spec.yaml", 4, "force.events.1.on", "in time order"},
      {"event off before on", "force:\n  events:\n    - {vector: [0, 0, 1], on: 2, off: 1}\n", "",
       "spec.yaml", 3, "force.events.0.off", "later than on"},
      {"event without a vector", "force:\n  events:\n    - {on: 1, off: 2}\n", "", "spec.yaml", 3,
       "force.events.0.vector", "needs a vector"},
      {"unknown event key", "force:\n  events:\n    - {vector: [0, 0, 1], on: 1, strength: 2}\n",
       "", "spec.yaml", 3, "force.events.0.strength", "unknown key"},
      {"event not a map", "force:\n  events: [3]\n", "", "spec.yaml", 2, "force.events.0",
       "expected a map"},
      {"events not a sequence", "force:\n  events: {on: 1}\n", "", "spec.yaml", 2, "force.events",
       "expected a sequence of events"},
      {"event ramp longer than half the event",
       "force:\n  events:\n    - {vector: [0, 0, 1], on: 1, off: 2, ramp: 0.6}\n", "", "spec.yaml",
       3, "force.events.0.ramp", "do not fit"},
      {"event vector of two numbers", "force:\n  events:\n    - {vector: [0, 1], on: 1}\n", "",
       "spec.yaml", 3, "force.events.0.vector", "expected a sequence of 3 numbers"},
      {"negative ramp", "force: {ramp: -0.1}\n", "", "spec.yaml", 1, "force.ramp", ">= 0"},
      {"ramp longer than the step", "force: {on: 2, off: 3, ramp: 0.7}\n", "", "spec.yaml", 1,
       "force.ramp", "do not fit"},
      {"oscillation without a frequency",
       "force:\n  oscillation: {amplitude: [0, 0, 1], frequency: 0}\n", "", "spec.yaml", 2,
       "force.oscillation.frequency", "positive"},
      {"oscillation amplitude of two numbers", "force:\n  oscillation: {amplitude: [0, 1]}\n", "",
       "spec.yaml", 2, "force.oscillation.amplitude", "3 numbers"},
      {"step keys beside events", "force:\n  on: 1\n  events:\n    - {vector: [0, 0, 1], on: 1}\n",
       "", "spec.yaml", 2, "force.on", "not used with force.events"},
      {"step keys beside a profile", "force:\n  vector: [0, 0, 1]\n  profile: data.csv\n",
       force_csv + "0,0,0,0,0,0,0\n1,0,0,1,0,0,0\n", "spec.yaml", 2, "force.vector",
       "not used with force.profile"},
      {"profile file missing", "force:\n  profile: nothere.csv\n", "", "spec.yaml", 2,
       "force.profile", "cannot read"},
      {"profile a device", "force:\n  profile: /dev/zero\n", "", "spec.yaml", 2, "force.profile",
       "not a regular file"},
      {"profile missing a column", "force: {profile: data.csv}\n",
       "t,fx,fy,fz,rx,ry\n0,0,0,0,0,0\n1,0,0,0,0,0\n", "data.csv", 1, "force.profile",
       "column rz: missing from the header"},
      {"profile unknown column", "force: {profile: data.csv}\n",
       "t,fx,fy,fz,rx,ry,rz,w\n0,0,0,0,0,0,0,0\n1,0,0,0,0,0,0,0\n", "data.csv", 1, "force.profile",
       "unknown column 'w'"},
      {"profile non-number", "force: {profile: data.csv}\n",
       force_csv + "0,0,0,0,0,0,0\n1,0,abc,0,0,0,0\n", "data.csv", 3, "force.profile",
       "column fy: expected a number, got 'abc'"},
      {"profile NaN", "force: {profile: data.csv}\n",
       force_csv + "0,0,0,nan,0,0,0\n1,0,0,0,0,0,0\n", "data.csv", 2, "force.profile",
       "column fz: must be finite"},
      {"profile t not increasing", "force: {profile: data.csv}\n",
       force_csv + "0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n1,0,0,0,0,0,0\n", "data.csv", 4, "force.profile",
       "column t: must increase strictly"},
      {"profile row too short", "force: {profile: data.csv}\n",
       force_csv + "0,0,0,0,0,0,0\n1,0,0,0\n", "data.csv", 3, "force.profile", "expected 7 fields"},
      {"profile of one row", "force: {profile: data.csv}\n", force_csv + "0,0,0,0,0,0,0\n",
       "data.csv", 1, "force.profile", "at least two data rows"},
      {"initial pose of five numbers", "initial: {pose: [0, 0, 1, 0, 0]}\n", "", "spec.yaml", 1,
       "initial.pose", "6 numbers"},
      {"initial pose not finite", "initial:\n  pose: [0, 0, .inf, 0, 0, 0]\n", "", "spec.yaml", 2,
       "initial.pose", "must be finite"},
      {"initial twist with text", "initial: {twist: [0, 0, fast, 0, 0, 0]}\n", "", "spec.yaml", 1,
       "initial.twist[2]", "expected a number"},
      {"unknown reference path", "reference: {path: circle}\n", "", "spec.yaml", 1,
       "reference.path", "expected one of: hold, sinusoid, profile"},
      {"non-positive reference frequency", "reference:\n  path: sinusoid\n  frequency: -1\n", "",
       "spec.yaml", 3, "reference.frequency", "positive"},
      {"sinusoid keys on hold", "reference:\n  amplitude: [0, 0, 0.01, 0, 0, 0]\n", "", "spec.yaml",
       2, "reference.amplitude", "applies only to reference.path: sinusoid"},
      {"reference profile path without file", "reference: {path: profile}\n", "", "spec.yaml", 1,
       "reference.path", "needs reference.profile"},
      {"reference profile missing a column", "reference: {path: profile, profile: data.csv}\n",
       "t,x,y,z,theta_x,theta_y\n0,0,0,1,0,0\n1,0,0,1,0,0\n", "data.csv", 1, "reference.profile",
       "column theta_z: missing"},
      {"reference feedforward not a bool", "controller: {reference_feedforward: yes}\n", "",
       "spec.yaml", 1, "controller.reference_feedforward", "expected true or false"},
  };
  ASSERT_GE(cases.size(), 15u);
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.what);
    std::filesystem::remove(Path("data.csv"));
    if (!c.csv.empty()) Write("data.csv", c.csv);
    try {
      Load(c.spec);
      ADD_FAILURE() << "no SpecError for: " << c.what;
    } catch (const SpecError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.file(), Path(c.file)) << what;
      EXPECT_EQ(e.line(), c.line) << what;
      EXPECT_GT(e.column(), 0) << what;
      EXPECT_EQ(e.key(), c.key) << what;
      EXPECT_EQ(what.rfind(Path(c.file) + ":" + std::to_string(c.line) + ":", 0), 0u) << what;
      EXPECT_NE(what.find(": " + c.key + ": "), std::string::npos) << what;
      EXPECT_NE(what.find(c.message), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

TEST_F(ScenarioFiles, CsvErrorsPointAtTheField) {
  Write("data.csv", "t, fx,fy,fz,rx,ry,rz\n0,0,0,0,0,0,0\n1,0,0, x ,0,0,0\n");
  try {
    Load("force: {profile: data.csv}\n");
    FAIL() << "no SpecError";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.column(), 8) << e.what();  // the x, after "1,0,0, "
  }
  try {
    Load(
        "force:\n  events:\n    - {vector: [0, 0, 1], on: 1, off: 3}\n"
        "    - {vector: [0, 0, 1], on: 2, off: 4}\n");
    FAIL() << "no SpecError";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.column(), 31) << e.what();  // the 2 of the second event's on
  }
}

}  // namespace
}  // namespace stewart
