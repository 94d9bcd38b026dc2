#include "stewart/sim/replay.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "stewart/common/number_format.h"
#include "stewart/common/user_error.h"
#include "stewart/estimation/latency_compensation.h"
#include "stewart/model/linearization.h"
#include "stewart/model/platform_model.h"
#include "stewart/sim/filter_sample.h"
#include "stewart/sim/sample_monitor.h"

namespace stewart {
namespace {

constexpr const char* kYColumns[9] = {"l1", "l2", "l3", "l4", "l5", "l6", "rx", "ry", "rz"};
constexpr const char* kUColumns[6] = {"u1", "u2", "u3", "u4", "u5", "u6"};

[[noreturn]] void Refuse(const Recording& rec, const std::string& what) {
  throw UserError((rec.source.empty() ? "" : rec.source + ": ") + what);
}

std::string Seconds(double t) { return FormatNumber(t, 12) + " s"; }

// "y column 3 (l3)" for arrays and HDF5, "l3" for a CSV.
std::string Column(const Recording& rec, const char* matrix, const char* name, Eigen::Index j) {
  if (rec.csv_columns) return name;
  return std::string(matrix) + " column " + std::to_string(j + 1) + " (" + name + ")";
}

void CheckShape(const Recording& rec, const Eigen::MatrixXd& m, const char* name, int width) {
  const Eigen::Index n = rec.t.size();
  if (m.rows() != n || m.cols() != width) {
    Refuse(rec, std::string(name) + ": " + std::to_string(m.rows()) + "×" +
                    std::to_string(m.cols()) + " values, expected " + std::to_string(n) + "×" +
                    std::to_string(width) + " (one row per sample time t)");
  }
}

void CheckGrid(const ScenarioConfig& config, const Recording& rec) {
  const Eigen::VectorXd& t = rec.t;
  const double dt = config.sample_period;
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k])) Refuse(rec, "t: non-finite value at row " + std::to_string(k + 1));
    if (k > 0 && !(t[k] > t[k - 1])) {
      Refuse(rec, "t: not increasing at row " + std::to_string(k + 1) + " (" + Seconds(t[k]) +
                      " after " + Seconds(t[k - 1]) + ")");
    }
  }
  const double m0 = std::round(t[0] / dt);
  if (t.size() > 1) {
    const double step = (t[1] - t[0]) / dt;
    const double every = std::round(step);
    if (every > 1 && std::abs(step - every) <= 1e-9 * every) {
      const std::string n = FormatNumber(every, 12);
      Refuse(rec, "t: samples " + n + "·Δt apart (Δt = " + Seconds(dt) +
                      "): a recording of one "
                      "sample in " +
                      n +
                      " (output.every > 1) cannot be replayed; record every "
                      "sample");
    }
  }
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    const double m = m0 + static_cast<double>(k);
    if (std::abs(t[k] / dt - m) > 1e-9 * std::max(1.0, std::abs(m))) {
      Refuse(rec, "t: " + Seconds(t[k]) + " at row " + std::to_string(k + 1) +
                      " is not on the spec's grid (expected " + Seconds(m * dt) +
                      ", Δt = " + Seconds(dt) + ", to 1e-9 relative)");
    }
  }
}

}  // namespace

void CheckRecording(const ScenarioConfig& config, const Recording& rec) {
  if (rec.t.size() == 0) Refuse(rec, "t: no samples");
  CheckShape(rec, rec.y, "y", 9);
  CheckShape(rec, rec.u, "u", 6);
  CheckGrid(config, rec);
  for (Eigen::Index k = 0; k < rec.t.size(); ++k) {
    for (Eigen::Index j = 0; j < 9; ++j) {
      if (std::isinf(rec.y(k, j))) {
        Refuse(rec, Column(rec, "y", kYColumns[j], j) + ": infinite value at t = " +
                        Seconds(rec.t[k]) + " (NaN marks an axis not measured)");
      }
    }
    for (Eigen::Index j = 0; j < 6; ++j) {
      if (!std::isfinite(rec.u(k, j))) {
        Refuse(rec, Column(rec, "u", kUColumns[j], j) +
                        ": non-finite value at t = " + Seconds(rec.t[k]));
      }
    }
  }
  if (config.initial.filter_from_truth && !rec.initial_truth) {
    Refuse(rec,
           "initial.filter_from_truth needs the true initial state (q and qdot at t_0), "
           "which the recording does not have; set initial.filter_from_truth: false");
  }
}

ReplayResult ReplayFilter(const ScenarioConfig& config, const Recording& rec, SampleSink* sink) {
  config.Validate();
  CheckRecording(config, rec);
  const PlatformModel design(config.DesignPlatform());
  const double dt = config.sample_period;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Sample s;
  s.chi.setConstant(nan);
  s.f.setConstant(nan);
  s.r.setConstant(nan);
  s.q_ref.setConstant(nan);
  s.u_ff.setConstant(nan);
  s.y = rec.y.row(0).transpose();
  const Vector12d* truth = config.initial.filter_from_truth ? &*rec.initial_truth : nullptr;
  std::unique_ptr<Estimator> estimator = MakeBelievingEstimator(
      design, config.estimator, config.sensors, config.actuator.time_constant,
      CalcOperatingPoint(design).u0, s.y, dt, truth);
  ReplayResult result;
  for (Eigen::Index k = 0; k < rec.t.size(); ++k) {
    s.index = static_cast<long>(k);
    s.t = rec.t[k];
    if (k > 0) {  // with the u held over the last sample
      Status predicted = SampleMonitor::CheckFilter(estimator->Predict(s.u, dt), s.t);
      if (!predicted.ok()) {
        result.status = std::move(predicted);
        return result;
      }
      s.y = rec.y.row(k).transpose();
    }
    EstimatorUpdate update = estimator->Update(s.y);
    RecordFilterUpdate(*estimator, update, config.estimator, &s);
    if (Status stop = SampleMonitor::CheckFilter(std::move(update.status), s.t); !stop.ok()) {
      result.status = std::move(stop);
      return result;
    }
    s.u = rec.u.row(k).transpose();
    if (sink != nullptr) sink->OnSample(s);
    ++result.samples;
    result.status.time = s.t;
  }
  return result;
}

}  // namespace stewart
