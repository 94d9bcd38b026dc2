#include "estimate_command.h"

#include <cstdlib>
#include <iostream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "exit_codes.h"

#include "stewart/experiment/recording.h"
#include "stewart/experiment/runner.h"
#include "stewart/experiment/spec.h"
#include "stewart/io/hdf5_writer.h"
#include "stewart/model/platform_model.h"
#include "stewart/sim/metrics.h"
#include "stewart/sim/replay.h"
#include "stewart/version.h"

namespace stewart_app {
namespace {

using stewart::Recording;
using stewart::RunSpec;

// The datasets of the plant and the controller, absent from a filter trace.
constexpr const char* kNotReplayed[] = {"q", "qdot", "u_ff", "f", "r", "q_ref", "nees"};

// Every metric NaN: they need the true motion and force, which a recording
// does not have.
stewart::Metrics NoMetrics() {
  static_assert(sizeof(stewart::Metrics) == 22 * sizeof(double),
                "a metric was added: set it here too");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  stewart::Metrics m;
  m.peak_z = m.peak_theta_y = m.peak_angle = m.rms_position_error = m.rms_angle_error = nan;
  m.force_settle_time = m.rms_force_error = m.rms_angular_velocity_error = m.mean_nees = nan;
  m.steady_angle_error = m.saturated_samples = m.rms_tracking_position_error = nan;
  m.rms_tracking_angle_error = m.detection_delay = m.false_alarms = m.steady_force_error = nan;
  m.peak_z_onset = m.peak_z_release = m.steady_position_error = m.mode_switches = nan;
  m.mean_nis = m.nis_above_999 = nan;
  return m;
}

std::string Names(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + ("'" + n + "'");
  return s;
}

// The spec's run: `run`, else its only one, else the recording's only group
// when the spec has a run of that name.
const RunSpec& PickRun(const stewart::ExperimentSpec& spec, const std::string& run,
                       const std::vector<std::string>& groups) {
  std::vector<std::string> names;
  for (const RunSpec& r : spec.runs) names.push_back(r.name);
  std::string wanted = run;
  if (wanted.empty() && spec.runs.size() == 1) wanted = spec.runs.front().name;
  if (wanted.empty() && groups.size() == 1) wanted = groups.front();
  for (const RunSpec& r : spec.runs) {
    if (r.name == wanted) return r;
  }
  if (wanted.empty()) {
    throw stewart::UserError(spec.source + " has runs " + Names(names) +
                             ": name the one to replay with --run");
  }
  throw stewart::UserError("--run: " + spec.source + " has no run '" + wanted + "' (it has " +
                           Names(names) + ")");
}

// The recording's group: the run's name, else its only group.
std::string PickGroup(const std::string& path, const std::string& run,
                      const std::vector<std::string>& groups) {
  for (const std::string& g : groups) {
    if (g == run) return g;
  }
  if (groups.size() == 1) return groups.front();
  throw stewart::UserError("--measurements: '" + path + "' has " +
                           (groups.empty() ? std::string("no group with a dataset 't'")
                                           : "no group '" + run + "' (it has " + Names(groups) +
                                                 "); name it with --run"));
}

int Estimate(const std::string& spec_path, const std::vector<std::string>& sets,
             const std::string& run_name, const std::string& measurements,
             const std::string& output, bool force, bool quiet) {
  const stewart::ExperimentSpec spec = stewart::LoadExperimentSpec(spec_path, sets);
  const bool hdf5 = stewart::IsHdf5File(measurements);
  const std::vector<std::string> groups =
      hdf5 ? stewart::RecordingGroups(measurements) : std::vector<std::string>{};
  const RunSpec& run = PickRun(spec, run_name, groups);
  const Recording rec =
      hdf5 ? stewart::ReadHdf5Recording(measurements, PickGroup(measurements, run.name, groups))
           : stewart::ReadCsvRecording(measurements);
  run.config.Validate();
  stewart::CheckRecording(run.config, rec);  // before the output is created

  stewart::TraceFile::CheckWritable(output, force);
  stewart::TraceFile file(output, force, spec.name, stewart::kVersion);
  file.WriteStringAttribute("/", stewart::root_attribute::kSpecHash, stewart::ExperimentHash(spec));
  std::unique_ptr<stewart::RunWriter> writer =
      file.BeginRun(run.name, run.resolved_yaml, run.config.seed, 1);
  for (const char* name : kNotReplayed) writer->OmitDataset(name);
  const stewart::ReplayResult result = stewart::ReplayFilter(run.config, rec, writer.get());
  writer->Finish(NoMetrics(), stewart::IntegratorCounters{}, result.status);
  writer.reset();
  file.Commit();
  if (!result.status.ok()) {
    std::cerr << "stewart-run: run '" << run.name << "' " << stewart::FormatStatus(result.status)
              << "\n";
  }
  if (!quiet) {
    std::cout << "wrote " << output << " (run '" << run.name << "': the filter on "
              << result.samples << " samples of " << measurements << ")\n";
  }
  return result.status.ok() ? 0 : 3;
}

}  // namespace

int EstimateMain(int argc, char** argv) {
  CLI::App app{
      "Replay a run's filter alone on recorded measurements y and leg forces u (an "
      "HDF5 group with t, y, u, such as a trace's, or a CSV with the columns "
      "t,l1..l6,rx,ry,rz,u1..u6) into a trace of the filter",
      "stewart-run estimate"};
  std::string spec_path, run, measurements, output;
  std::vector<std::string> sets;
  bool force = false, quiet = false;
  app.add_option("spec", spec_path, "experiment spec (YAML) whose run's filter to replay")
      ->required();
  app.add_option("--run", run,
                 "the run of the spec, and the group of an HDF5 recording (default: the only "
                 "one, or the spec's run)");
  app.add_option("--measurements", measurements, "the recording: HDF5 (t, y, u) or CSV")
      ->required();
  app.add_option("-o,--output", output, "the trace of the filter (HDF5)")->required();
  app.add_option("--set", sets, "override a spec key, as for a run; repeatable");
  app.add_flag("--force", force, "overwrite an existing output file (default: refuse)");
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "stewart-run estimate: " << e.what() << " (see --help)\n";
    return 2;
  }
  return WithExitCodes(spec_path, [&] {
    return Estimate(spec_path, sets, run, measurements, output, force, quiet);
  });
}

}  // namespace stewart_app
