// Accuracy of the plant's integration methods: which of
// plant.method bdf and adams (rtol 1e-8, atol 1e-10, the defaults) the
// program should use, by accuracy first and cost second.
//
// For each of the paper's scenarios (sim/scenario.h PaperScenario, the same
// runs as experiments/step.yaml, circle.yaml and circle-noisy.yaml):
//
//  1. One-sample error. The closed loop is run once with the default plant
//     and every sample's true state χ_k and held input u_k recorded. Each
//     interval [t_k, t_k+1) is then integrated again from χ_k under u_k and
//     the scenario's load by (a) CvodePlant BDF, (b) CvodePlant Adams,
//     (c) CvodePlant BDF at rtol 1e-12, atol 1e-14 and (d) the reference:
//     classical RK4 with Δt/1000 substeps, the load evaluated as the plant
//     does (frozen at the piece's last instant, split at its jumps), the
//     increment χ − χ_k summed apart from χ_k so that rounding stays at the
//     ulp of χ. The error of each against (d) is reported, max and RMS over
//     the samples, of the pose q (m, rad) and the twist q̇ (m/s, rad/s), with
//     (d) at Δt/500 against Δt/1000 as the reference's own uncertainty and the
//     re-run BDF against the recorded χ_k+1 as a check (must be 0: the same
//     inputs, the same CVODE calls).
//  2. Whole run. The closed loop is run with each method and with the tight
//     BDF (c); the largest state difference over the run against (c) and the
//     metrics (sim/metrics.h) of each are reported.
//
// Usage: plant_accuracy [SCENARIO...] (default: the four paper scenarios).
// Prints Markdown. The CPU times are of this process, one pass: indicative.
#include <algorithm>
#include <cmath>
#include <ctime>
#include <iostream>
#include <string>
#include <vector>

#include "stewart/common/number_format.h"
#include "stewart/model/dynamics.h"
#include "stewart/sim/closed_loop.h"
#include "stewart/sim/cvode_plant.h"
#include "stewart/sim/metrics.h"
#include "stewart/sim/scenario.h"

namespace stewart {
namespace {

constexpr int kReferenceSubsteps = 1000;  // RK4 steps per sample of the reference
constexpr int kCheckSubsteps = 500;       // the reference's own check

struct Recorded {
  double t;
  Vector12d chi;
  Vector6d u;  // held over [t, t + Δt)
};

// Records each sample's state and input, and accumulates the run's metrics.
class Recorder : public SampleSink {
 public:
  explicit Recorder(const ScenarioConfig& config)
      : metrics_(PlatformModel(config.platform).home(), config.steady_from) {}
  void OnSample(const Sample& s) override {
    samples_.push_back({s.t, s.chi, s.u});
    metrics_.OnSample(s);
  }
  const std::vector<Recorded>& samples() const { return samples_; }
  Metrics metrics() const { return metrics_.Result(); }

 private:
  MetricsAccumulator metrics_;
  std::vector<Recorded> samples_;
};

PlantOptions Options(PlantOptions::Method method, double rtol, double atol) {
  PlantOptions options;
  options.method = method;
  options.rtol = rtol;
  options.atol = atol;
  return options;
}

struct Method {
  std::string name;
  PlantOptions options;
};

// The defaults of both methods, both at 100× looser tolerances (what a
// cheaper default would give up), and the tight BDF reference of the whole
// runs (last).
std::vector<Method> Methods() {
  return {{"bdf", Options(PlantOptions::Method::kBdf, 1e-8, 1e-10)},
          {"adams", Options(PlantOptions::Method::kAdams, 1e-8, 1e-10)},
          {"bdf rtol 1e-6", Options(PlantOptions::Method::kBdf, 1e-6, 1e-8)},
          {"adams rtol 1e-6", Options(PlantOptions::Method::kAdams, 1e-6, 1e-8)},
          {"bdf-tight", Options(PlantOptions::Method::kBdf, 1e-12, 1e-14)}};
}

// Three significant digits, for the tables.
std::string Num(double v) { return FormatNumber(v, 3); }

// RK4 over the piece [a, b) with n steps, the load frozen at nextafter(b, a)
// beyond it like CvodePlant's; the increment is accumulated in *delta.
void Rk4Piece(const PlatformModel& model, const Vector12d& chi0, const Vector6d& u,
              const ExternalLoad& load, double a, double b, int n, Vector12d* delta) {
  const double last = std::nextafter(b, a);
  const auto f = [&](double t, const Vector12d& d) {
    const double t_load = std::min(t, last);
    return CalcStateDerivative(model, Vector12d(chi0 + d), u, load.force(t_load),
                               load.point(t_load));
  };
  const double h = (b - a) / n;
  for (int i = 0; i < n; ++i) {
    const double t = a + i * h;
    const Vector12d& d = *delta;
    const Vector12d k1 = f(t, d);
    const Vector12d k2 = f(t + 0.5 * h, d + 0.5 * h * k1);
    const Vector12d k3 = f(t + 0.5 * h, d + 0.5 * h * k2);
    const Vector12d k4 = f(t + h, d + h * k3);
    *delta += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
}

// The reference χ(t1) from χ(t0) = chi: RK4 with `substeps` steps per sample
// period dt, split at the load's jumps inside (t0, t1).
Vector12d Rk4Reference(const PlatformModel& model, const Vector12d& chi, const Vector6d& u,
                       const ExternalLoad& load, double t0, double t1, double dt, int substeps) {
  std::vector<double> cuts{t0};
  for (double d : load.discontinuities) {
    if (d > t0 && d < t1) cuts.push_back(d);
  }
  cuts.push_back(t1);
  Vector12d delta = Vector12d::Zero();
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double len = cuts[i + 1] - cuts[i];
    const int n = std::max(1, static_cast<int>(std::ceil(substeps * len / dt)));
    Rk4Piece(model, chi, u, load, cuts[i], cuts[i + 1], n, &delta);
  }
  return chi + delta;
}

// Max and RMS over samples of the largest |component| of the pose and the
// twist parts of an error.
class ErrorStats {
 public:
  void Add(const Vector12d& e) {
    const double q = e.head<6>().cwiseAbs().maxCoeff(), qd = e.tail<6>().cwiseAbs().maxCoeff();
    max_q_ = std::max(max_q_, q);
    max_qd_ = std::max(max_qd_, qd);
    sum_q2_ += q * q;
    sum_qd2_ += qd * qd;
    ++n_;
  }
  double max_q() const { return max_q_; }
  double max_qd() const { return max_qd_; }
  double rms_q() const { return n_ ? std::sqrt(sum_q2_ / n_) : 0.0; }
  double rms_qd() const { return n_ ? std::sqrt(sum_qd2_ / n_) : 0.0; }

 private:
  double max_q_ = 0, max_qd_ = 0, sum_q2_ = 0, sum_qd2_ = 0;
  long n_ = 0;
};

double CpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// Prints a Markdown table row.
void Row(const std::vector<std::string>& cells) {
  std::string line = "|";
  for (const std::string& c : cells) line += " " + c + " |";
  std::cout << line << "\n";
}

void Header(const std::vector<std::string>& cells) {
  Row(cells);
  Row(std::vector<std::string>(cells.size(), "---"));
}

// The end states of every interval of `run` integrated again by `method`
// from the recorded state and input; adds its cost per sample to *row.
std::vector<Vector12d> Replay(const PlatformModel& model, const Method& method,
                              const ExternalLoad& load, const std::vector<Recorded>& run,
                              std::vector<std::string>* row) {
  CvodePlant plant(model, method.options, run[0].chi, 0.0);
  std::vector<Vector12d> end(run.size() - 1);
  const double cpu0 = CpuSeconds();
  for (size_t k = 0; k + 1 < run.size(); ++k) {
    plant.Reset(run[k].chi, run[k].t);
    const Status status = plant.Advance(run[k + 1].t, run[k].u, load);
    if (!status.ok()) std::cout << method.name << " failed at t = " << run[k].t << "\n";
    end[k] = plant.state();
  }
  const double samples = static_cast<double>(end.size());
  const IntegratorCounters c = plant.counters();
  *row = {method.name, Num(c.steps / samples), Num(c.rhs_evals / samples),
          Num(1e6 * (CpuSeconds() - cpu0) / samples)};
  return end;
}

std::vector<Vector12d> ReferenceEnds(const PlatformModel& model, const ScenarioConfig& config,
                                     const ExternalLoad& load, const std::vector<Recorded>& run,
                                     int substeps) {
  std::vector<Vector12d> end(run.size() - 1);
  for (size_t k = 0; k + 1 < run.size(); ++k) {
    end[k] = Rk4Reference(model, run[k].chi, run[k].u, load, run[k].t, run[k + 1].t,
                          config.sample_period, substeps);
  }
  return end;
}

ErrorStats Compare(const std::vector<Vector12d>& a, const std::vector<Vector12d>& b) {
  ErrorStats stats;
  for (size_t k = 0; k < a.size(); ++k) stats.Add(a[k] - b[k]);
  return stats;
}

std::vector<std::string> ErrorCells(const ErrorStats& e) {
  return {Num(e.max_q()), Num(e.rms_q()), Num(e.max_qd()), Num(e.rms_qd())};
}

// Section 1: every interval of `run` again by each method and by RK4.
void OneSampleStudy(const ScenarioConfig& config, const std::vector<Recorded>& run) {
  const PlatformModel model(config.platform);
  const ExternalLoad load = config.force.MakeLoad(config.sample_period);
  const double cpu0 = CpuSeconds();
  const std::vector<Vector12d> reference =
      ReferenceEnds(model, config, load, run, kReferenceSubsteps);
  const double rk4_us = 1e6 * (CpuSeconds() - cpu0) / static_cast<double>(reference.size());
  const ErrorStats reference_check =
      Compare(ReferenceEnds(model, config, load, run, kCheckSubsteps), reference);
  std::vector<Vector12d> recorded_next(reference.size());
  for (size_t k = 0; k < reference.size(); ++k) recorded_next[k] = run[k + 1].chi;

  std::cout << "\none-sample error against RK4 with Δt/" << kReferenceSubsteps << " substeps ("
            << reference.size() << " samples), pose q (m, rad) and twist q̇ (m/s, rad/s):\n\n";
  Header({"method", "steps/sample", "f/sample", "CPU µs/sample", "max |Δq|", "RMS |Δq|", "max |Δq̇|",
          "RMS |Δq̇|"});
  ErrorStats replay_check;
  for (const Method& method : Methods()) {
    std::vector<std::string> row;
    const std::vector<Vector12d> end = Replay(model, method, load, run, &row);
    if (method.name == "bdf") replay_check = Compare(end, recorded_next);
    for (const std::string& cell : ErrorCells(Compare(end, reference))) row.push_back(cell);
    Row(row);
  }
  std::vector<std::string> row{"RK4 Δt/" + std::to_string(kCheckSubsteps) + " (reference)",
                               std::to_string(kReferenceSubsteps),
                               std::to_string(4 * kReferenceSubsteps), Num(rk4_us)};
  for (const std::string& cell : ErrorCells(reference_check)) row.push_back(cell);
  Row(row);
  std::cout << "\n(last row: RK4 Δt/" << kCheckSubsteps << " against Δt/" << kReferenceSubsteps
            << ", the reference's own uncertainty; its cost is that of Δt/" << kReferenceSubsteps
            << ".) bdf again against the recorded χ_k+1: max |Δq| " << Num(replay_check.max_q())
            << ", max |Δq̇| " << Num(replay_check.max_qd()) << " (0: the same computation)\n";
}

struct WholeRun {
  std::vector<Recorded> samples;
  Metrics metrics;
  double cpu_us = 0;  // per sample, the whole closed loop
};

WholeRun RunWith(const ScenarioConfig& base, const PlantOptions& plant) {
  ScenarioConfig config = base;
  config.plant = plant;
  Recorder recorder(config);
  const double cpu0 = CpuSeconds();
  const ClosedLoopResult result = RunClosedLoop(config, &recorder);
  const double cpu_us = 1e6 * (CpuSeconds() - cpu0) / static_cast<double>(result.samples);
  if (!result.status.ok()) std::cout << "run failed: " << result.status.message << "\n";
  return {recorder.samples(), recorder.metrics(), cpu_us};
}

// Section 2: the closed loop with each method against the tight BDF run
// (the last method), and each metric's relative change from bdf to adams
// (Regression.Paper holds the metrics at 1e-6 relative).
void WholeRunStudy(const ScenarioConfig& base) {
  const std::vector<Method> methods = Methods();
  std::vector<WholeRun> runs;
  for (const Method& m : methods) runs.push_back(RunWith(base, m.options));
  const WholeRun& tight = runs.back();
  std::cout << "\nwhole closed-loop run against the run with " << methods.back().name << ":\n\n";
  Header({"method", "max |Δq|", "max |Δq̇|", "closed loop CPU µs/sample"});
  for (size_t m = 0; m < runs.size(); ++m) {
    ErrorStats diff;
    const size_t n = std::min(runs[m].samples.size(), tight.samples.size());
    for (size_t k = 0; k < n; ++k) diff.Add(runs[m].samples[k].chi - tight.samples[k].chi);
    Row({methods[m].name, Num(diff.max_q()), Num(diff.max_qd()), Num(runs[m].cpu_us)});
  }
  std::vector<std::string> header{"metric", methods.back().name};
  for (size_t m = 0; m + 1 < methods.size(); ++m) header.push_back(methods[m].name + " − tight");
  header.push_back("(adams − bdf) / |bdf|");
  std::cout << "\n";
  Header(header);
  std::vector<std::vector<std::pair<std::string, double>>> named;
  for (const WholeRun& r : runs) named.push_back(r.metrics.Named());
  for (size_t i = 0; i < named.back().size(); ++i) {
    const double ref = named.back()[i].second;
    if (std::isnan(ref)) continue;  // a metric this scenario does not define
    std::vector<std::string> row{named.back()[i].first, FormatNumber(ref, 10)};
    for (size_t m = 0; m + 1 < named.size(); ++m) row.push_back(Num(named[m][i].second - ref));
    const double bdf = named[0][i].second, adams = named[1][i].second;
    row.push_back(bdf == adams ? "0" : Num((adams - bdf) / std::abs(bdf)));
    Row(row);
  }
}

void Study(const std::string& name) {
  const ScenarioConfig config = PaperScenario(name);
  Recorder recorder(config);
  const ClosedLoopResult result = RunClosedLoop(config, &recorder);
  std::cout << "\n## " << name << " (recorded with plant.method bdf, rtol "
            << FormatNumber(config.plant.rtol) << ", atol " << FormatNumber(config.plant.atol)
            << ": " << result.samples << " samples)\n";
  if (!result.status.ok()) std::cout << "run failed: " << result.status.message << "\n";
  OneSampleStudy(config, recorder.samples());
  WholeRunStudy(config);
}

}  // namespace
}  // namespace stewart

int main(int argc, char** argv) {
  std::vector<std::string> names(argv + 1, argv + argc);
  if (names.empty()) names = stewart::PaperScenarioNames();
  std::cout << "# Plant integration accuracy (bench/plant_accuracy.cc)\n"
            << "CVODE: " << STEWART_CVODE_BUILD << "\n";
  for (const std::string& name : names) stewart::Study(name);
  return 0;
}
