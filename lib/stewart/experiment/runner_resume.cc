#include "stewart/experiment/runner_resume.h"

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>

#include "stewart/experiment/output_size.h"
#include "stewart/experiment/runner_pool.h"
#include "stewart/experiment/runner_shard.h"
#include "stewart/experiment/runner_summary.h"
#include "stewart/io/hdf5_writer.h"
#include "stewart/io/stale_temporaries.h"

namespace stewart {
namespace runner {
namespace {

// The outcome of a point kept in its resume file, read back.
RunOutcome ReadKeptPoint(const std::string& path, const RunSpec& run, const std::string& hash) {
  const TraceReader reader(path);
  if (reader.ReadStringAttribute("/", root_attribute::kSpecHash) != hash ||
      !reader.Exists(run.name)) {
    throw OutputError("cannot resume: " + path +
                      " holds a point of another experiment (the spec "
                      "or a --set changed); remove its folder to start afresh");
  }
  RunOutcome o;
  o.name = run.name;
  o.label = PointLabel(run);
  o.resumed = true;
  // A kept point is a finished one: "ok" with no reason, or "failed" with one.
  const bool ok = reader.ReadStringAttribute(run.name, "status") == "ok";
  const std::string quantity = reader.ReadStringAttribute(run.name, "status_quantity");
  const std::optional<StopReason> reason = ParseStopReason(quantity);
  if (!reason || ok != (*reason == StopReason::kNone)) {
    throw OutputError("cannot resume: " + path + " holds point '" + run.name +
                      "' with an unknown status_quantity '" + quantity +
                      "'; remove its folder to start afresh");
  }
  o.status.reason = *reason;
  o.status.message = reader.ReadStringAttribute(run.name, "message");
  o.status.time = reader.ReadNumberAttribute(run.name, "status_time");
  if (const std::string missing = MissingMetric(reader, run.name); !missing.empty()) {
    throw OutputError("cannot resume: " + path + " was written by an older stewart-run (" +
                      reader.ReadStringAttribute("/", "version") + "): its point has no metric '" +
                      missing + "'; remove its folder to start afresh");
  }
  for (const auto& [name, value] : Metrics{}.Named()) {
    o.stored_metrics.emplace_back(name, reader.ReadScalar(run.name + "/metrics/" + name));
  }
  for (const auto& [name, value] : IntegratorCounters{}.Named()) {
    o.stored_counters.emplace_back(
        name, static_cast<long>(reader.ReadInteger(run.name + "/metrics/" + name)));
  }
  o.samples = static_cast<long>(reader.ReadShape(run.name + "/t").at(0));
  return o;
}

// The output from the points' files at `paths` (of the points at
// `positions`), then the folder removed. False, the points left in place,
// when `cancel` comes first.
bool Assemble(const ExperimentSpec& spec, const RunnerOptions& options,
              const std::vector<std::size_t>& positions, const std::vector<std::string>& paths,
              const std::vector<RunOutcome>& outcomes, const std::atomic<bool>* cancel) {
  std::vector<const RunSpec*> runs;
  for (std::size_t p : positions) runs.push_back(&spec.runs[p]);
  TraceFile file(options.output_path, options.overwrite, spec.name, options.version);
  WriteRootAttributes(spec, options.shard, &file);
  for (std::size_t k = 0; k < positions.size(); ++k) {
    // The points stay; the file's destructor removes the temporary.
    if (cancel != nullptr && cancel->load()) return false;
    file.CopyFrom(paths[k], runs[k]->name, runs[k]->name);
  }
  if (spec.is_sweep) file.WriteSummary(SweepSummary(spec, runs, outcomes));
  file.Commit();
  std::error_code ec;
  for (const std::string& path : paths) std::filesystem::remove(path, ec);
  std::filesystem::remove(options.resume_dir, ec);  // only when empty
  return true;
}

}  // namespace

std::string MissingMetric(const TraceReader& reader, const std::string& group) {
  for (const auto& [name, value] : Metrics{}.Named()) {
    if (!reader.Exists(group + "/metrics/" + name)) return name;
  }
  for (const auto& [name, value] : IntegratorCounters{}.Named()) {
    if (!reader.Exists(group + "/metrics/" + name)) return name;
  }
  return {};
}

void RemoveDeadTemporaries(const RunnerOptions& options) {
  const auto report = [&options](const TemporaryCleanup& cleanup) {
    if (!cleanup.empty() && options.note) options.note(DescribeCleanup(cleanup));
  };
  report(stewart::RemoveDeadTemporaries(options.output_path));
  std::error_code ec;
  if (!options.resume_dir.empty() && std::filesystem::is_directory(options.resume_dir, ec)) {
    report(RemoveDeadTemporariesIn(options.resume_dir));
  }
}

ExperimentOutcome RunResumable(const ExperimentSpec& spec, const RunnerOptions& options,
                               const std::vector<std::size_t>& positions, int jobs,
                               const std::atomic<bool>* cancel) {
  const std::string& dir = options.resume_dir;
  TraceFile::CheckWritable(options.output_path, options.overwrite);
  RemoveDeadTemporaries(options);
  std::error_code ec;
  const std::string hash = ExperimentHash(spec);
  std::vector<RunOutcome> outcomes(positions.size());
  std::vector<std::string> paths;
  std::vector<const RunSpec*> todo;
  std::vector<std::string> todo_paths;
  std::vector<std::size_t> todo_index;
  std::vector<std::size_t> todo_positions;
  long total_samples = 0;
  for (std::size_t k = 0; k < positions.size(); ++k) {
    const RunSpec& run = spec.runs[positions[k]];
    paths.push_back(dir + "/" + std::to_string(positions[k]) + ".h5");
    if (std::filesystem::exists(paths.back(), ec)) {
      outcomes[k] = ReadKeptPoint(paths.back(), run, hash);
      if (options.out != nullptr) *options.out << run.name << ": kept from the interrupted run\n";
      continue;
    }
    todo.push_back(&run);
    todo_paths.push_back(paths.back());
    todo_index.push_back(k);
    todo_positions.push_back(positions[k]);
    total_samples += CountSamples(run.config);
  }
  // Checked before the folder is made, so that a refusal leaves nothing.
  RequireRoomFor(spec, positions, options.shard, options.output_path, &todo_positions);
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir)) {
    throw OutputError("cannot create the resume folder '" + dir + "'");
  }
  const int used = std::max(1, std::min(jobs, static_cast<int>(todo.size())));
  Reporter reporter(options.out, options.progress, used > 1, todo.size(), total_samples);
  Scheduler scheduler(todo, nullptr, &reporter, cancel, &todo_paths, &hash, &options.version,
                      &spec.name);
  scheduler.Run(used);
  ExperimentOutcome outcome;
  const bool signalled = cancel != nullptr && cancel->load();
  for (std::size_t j = 0; j < todo.size(); ++j) outcomes[todo_index[j]] = scheduler.outcomes()[j];
  const bool all_completed = scheduler.AllCompleted();
  for (std::size_t k = 0; k < positions.size(); ++k) {
    if (!outcomes[k].name.empty()) outcome.runs.push_back(outcomes[k]);
  }
  outcome.interrupted = signalled && !all_completed;
  if (!all_completed) return outcome;  // the finished points stay in the folder
  outcome.committed = Assemble(spec, options, positions, paths, outcomes, cancel);
  outcome.interrupted = !outcome.committed;
  return outcome;
}

}  // namespace runner

std::string ResumeFolder(const std::string& output_path) {
  const std::size_t slash = output_path.find_last_of('/');
  const std::string folder = slash == std::string::npos ? "" : output_path.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? output_path : output_path.substr(slash + 1);
  return folder + "." + base + ".resume";
}

}  // namespace stewart
