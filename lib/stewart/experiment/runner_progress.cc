#include "stewart/experiment/runner_progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace stewart {
namespace runner {

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds)) return "?";
  char buf[64];
  const long s = std::lround(seconds);
  if (seconds < 60) {
    std::snprintf(buf, sizeof buf, "%.1f s", seconds);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  }
  return buf;
}

Reporter::Reporter(std::ostream* out, bool progress, bool aggregate, std::size_t points,
                   long total_samples)
    : out_(out),
      draw_(progress && out != nullptr),
      aggregate_(aggregate),
      points_(points),
      total_samples_(total_samples),
      start_(Clock::now()),
      last_(start_) {}

void Reporter::Tick(const RunView& run, const Sample& s, long delta) {
  samples_done_.fetch_add(delta, std::memory_order_relaxed);
  if (!draw_) return;
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // another run is drawing
  const Clock::time_point now = Clock::now();
  if (Seconds(last_, now) < 0.2) return;
  last_ = now;
  char line[256];
  if (aggregate_) {
    const double elapsed = Seconds(start_, now);
    const double fraction = static_cast<double>(samples_done_.load(std::memory_order_relaxed)) /
                            static_cast<double>(std::max(1L, total_samples_));
    const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : NAN;
    std::snprintf(line, sizeof line, "\rpoints %zu / %zu done, %zu running, %s elapsed, ETA %s   ",
                  points_done_, points_, in_flight_, FormatDuration(elapsed).c_str(),
                  FormatDuration(eta).c_str());
  } else {
    const double elapsed = Seconds(run.start, now);
    std::snprintf(line, sizeof line, "\r%s: t = %.2f / %.2f s, %.0f samples/s   ",
                  run.name->c_str(), s.t, run.duration,
                  elapsed > 0 ? (s.index + 1) / elapsed : 0.0);
  }
  *out_ << line << std::flush;
  drawn_ = true;
}

void Reporter::Started() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++in_flight_;
}

void Reporter::Ended(const RunOutcome& run, long remaining, bool print) {
  samples_done_.fetch_add(remaining, std::memory_order_relaxed);
  std::lock_guard<std::mutex> lock(mutex_);
  --in_flight_;
  ++points_done_;
  if (print && out_ != nullptr) {
    ClearLocked();
    *out_ << FormatSummaryLine(run) << "\n" << std::flush;
  }
}

void Reporter::Clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  ClearLocked();
}

void Reporter::ClearLocked() {
  if (drawn_) *out_ << "\r\033[K" << std::flush;
  drawn_ = false;
}

}  // namespace runner

namespace {

// v to `digits` decimals; "n/a" for NaN.
std::string Fixed(double v, int digits) {
  if (std::isnan(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

std::string FormatSummaryLine(const RunOutcome& run) {
  const std::vector<std::pair<std::string, double>> named = run.metrics.Named();
  // "  LABEL VALUE UNIT" for the metric `name`, if the metrics have it.
  auto show = [&](const char* name, const char* label, int digits, const char* unit) {
    for (const auto& [n, value] : named) {
      if (n == name) return std::string("  ") + label + " " + Fixed(value, digits) + unit;
    }
    return std::string();
  };
  std::string line = run.name + (run.label.empty() ? "" : " (" + run.label + ")") + ": " +
                     (run.status.ok() ? "ok" : "FAILED") + show("peak_z", "peak_z", 4, " m") +
                     show("peak_theta_y", "peak_theta_y", 4, " rad") +
                     show("force_settle_time", "force_settle", 3, " s");
  if (run.tracking) {
    line += show("rms_tracking_position_error", "tracking_position", 5, " m") +
            show("rms_tracking_angle_error", "tracking_angle", 5, " rad");
  } else {
    line += show("steady_angle_error", "steady_angle", 5, " rad");
  }
  line += show("mean_nees", "nees", 2, "");
  if (run.multiple_hypothesis) {
    const std::string switches = show("mode_switches", "mode_switches", 0, "");
    line += switches.empty() ? show("false_alarms", "false_alarms", 0, "") : switches;
  }
  line += "  (" + std::to_string(run.samples) + " samples, " + Fixed(run.wall_seconds, 2) + " s)";
  if (!run.status.ok()) {
    line += "  ";
    line += StopReasonName(run.status.reason);
    line += " at t = " + Fixed(run.status.time, 4) + " s: " + run.status.message;
  }
  return line;
}

}  // namespace stewart
