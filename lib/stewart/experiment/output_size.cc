#include "stewart/experiment/output_size.h"

#include <algorithm>
#include <sstream>

#include "stewart/io/hdf5_writer.h"
#include "stewart/io/message_text.h"
#include "stewart/io/trace_size.h"
#include "stewart/sim/closed_loop.h"

namespace stewart {
namespace {

// The plan of `run` with `thin` times its output.every.
RunSizePlan PlanOf(const RunSpec& run, long thin) {
  RunSizePlan plan;
  const long every = static_cast<long>(run.output_every) * thin;
  plan.kept_rows = (CountSamples(run.config) + every - 1) / every;
  plan.name_bytes = run.name.size();
  plan.spec_bytes = run.resolved_yaml.size();
  return plan;
}

// The root attributes' text: spec name, version, hash and, in a shard, the
// names of every point.
std::size_t RootTextBytes(const ExperimentSpec& spec, const std::optional<Shard>& shard) {
  constexpr std::size_t kFixed = 512;  // version, spec_hash, the integer marks
  std::size_t bytes = kFixed + spec.name.size();
  if (shard) {
    for (const RunSpec& run : spec.runs) bytes += run.name.size() + 1;
  }
  return bytes;
}

// A row of /summary at most: 8 bytes a number and each string column as
// wide as its widest cell (run, base_run, swept values written as text).
std::size_t SummaryRowBytes(const ExperimentSpec& spec, const std::vector<std::size_t>& positions) {
  if (!spec.is_sweep) return 0;
  const std::size_t numbers = Metrics{}.Named().size() + IntegratorCounters{}.Named().size() + 2;
  std::size_t name = 0, base = 0;
  std::vector<std::size_t> swept(spec.sweep_keys.size(), 8);
  for (std::size_t p : positions) {
    const RunSpec& run = spec.runs[p];
    name = std::max(name, run.name.size());
    base = std::max(base, run.base_run.size());
    for (std::size_t k = 0; k < run.swept_values.size() && k < swept.size(); ++k) {
      swept[k] = std::max(swept[k], run.swept_values[k].second.size());
    }
  }
  std::size_t row = 8 * numbers + name + base;
  for (std::size_t w : swept) row += w;
  return row;
}

std::uint64_t FileBound(const ExperimentSpec& spec, const std::vector<std::size_t>& positions,
                        const std::optional<Shard>& shard, long thin) {
  std::vector<RunSizePlan> plans;
  for (std::size_t p : positions) plans.push_back(PlanOf(spec.runs[p], thin));
  return FileBoundBytes(plans, RootTextBytes(spec, shard), SummaryRowBytes(spec, positions));
}

std::uint64_t PointBound(const ExperimentSpec& spec, const RunSpec& run, long thin) {
  return FileBoundBytes({PlanOf(run, thin)}, RootTextBytes(spec, std::nullopt), 0);
}

// The bytes needed by the output of `positions` (and the points `todo` of a
// resume folder), every run keeping `thin` times fewer samples.
std::uint64_t Needed(const ExperimentSpec& spec, const std::vector<std::size_t>& positions,
                     const std::optional<Shard>& shard, const std::vector<std::size_t>* todo,
                     long thin) {
  std::uint64_t bytes = FileBound(spec, positions, shard, thin);
  if (todo != nullptr) {
    for (std::size_t p : *todo) bytes += PointBound(spec, spec.runs[p], thin);
  }
  return bytes;
}

std::string Plural(std::size_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

}  // namespace

long KeptRows(const RunSpec& run) { return PlanOf(run, 1).kept_rows; }

std::uint64_t RunTraceBound(const RunSpec& run) { return RunBoundBytes(PlanOf(run, 1)); }

std::uint64_t TraceFileBound(const ExperimentSpec& spec, const std::vector<std::size_t>& positions,
                             const std::optional<Shard>& shard) {
  return FileBound(spec, positions, shard, 1);
}

void RequireRoomFor(const ExperimentSpec& spec, const std::vector<std::size_t>& positions,
                    const std::optional<Shard>& shard, const std::string& output_path,
                    const std::vector<std::size_t>* resume_todo) {
  const std::uint64_t needed = Needed(spec, positions, shard, resume_todo, 1);
  const std::size_t slash = output_path.find_last_of('/');
  const std::string folder = slash == std::string::npos ? "."
                             : slash == 0               ? "/"
                                                        : output_path.substr(0, slash);
  const std::uint64_t free = FreeBytes(folder);
  if (needed <= free) return;
  long kept = 0;
  for (std::size_t p : positions) kept += KeptRows(spec.runs[p]);
  std::ostringstream message;
  message << "output file '" << output_path << "': the experiment may write up to "
          << FormatBytes(needed) << " ("
          << (resume_todo != nullptr ? "the resume folder and the final file, " : "")
          << Plural(positions.size(), "run") << ", "
          << Plural(static_cast<std::size_t>(kept), "kept sample") << "), more than the "
          << FormatBytes(free) << " free on its file system; keep fewer "
          << "samples with output.every";
  // The smallest thinning in steps of 1, 2, 5 × 10^k that fits.
  const int every = positions.empty() ? 1 : spec.runs[positions[0]].output_every;
  const bool uniform = std::all_of(positions.begin(), positions.end(), [&](std::size_t p) {
    return spec.runs[p].output_every == every;
  });
  for (long decade = 1; decade <= 1'000'000'000L; decade *= 10) {
    bool found = false;
    for (long step : {2L, 5L, 10L}) {
      const long thin = decade * step;
      if (Needed(spec, positions, shard, resume_todo, thin) > free) continue;
      if (uniform) {
        message << " (--set output.every=" << every * thin << " would fit)";
      } else {
        message << " (" << thin << " times larger would fit)";
      }
      found = true;
      break;
    }
    if (found) break;
  }
  message << ", or free space";
  throw OutputError(message.str());
}

std::string FormatTraceSizes(const ExperimentSpec& spec) {
  std::ostringstream os;
  os << "\nestimated trace size (an upper bound: uncompressed samples plus HDF5's overhead)\n\n"
     << "| # | run | kept samples | trace size |\n|---|---|---|---|\n";
  std::vector<std::size_t> all(spec.runs.size());
  std::uint64_t resume = 0;
  for (std::size_t i = 0; i < spec.runs.size(); ++i) {
    const RunSpec& run = spec.runs[i];
    all[i] = i;
    resume += PointBound(spec, run, 1);
    os << "| " << i << " | " << run.name << " | " << KeptRows(run) << " | "
       << FormatBytes(RunTraceBound(run)) << " |\n";
  }
  const std::uint64_t file = TraceFileBound(spec, all, std::nullopt);
  os << "\ntotal: " << FormatBytes(file) << " (" << file << " bytes); with --resume "
     << FormatBytes(file + resume) << " (" << file + resume
     << " bytes: the resume folder and the final file)\n";
  return os.str();
}

}  // namespace stewart
