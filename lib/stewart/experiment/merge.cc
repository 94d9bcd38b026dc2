#include "stewart/experiment/merge.h"

#include <algorithm>
#include <map>

#include "stewart/experiment/runner.h"
#include "stewart/experiment/runner_resume.h"
#include "stewart/io/hdf5_writer.h"
#include "stewart/io/message_text.h"

namespace stewart {
namespace {

constexpr std::size_t kNoShard = static_cast<std::size_t>(-1);
constexpr std::size_t kShownPoints = 8;  // point names listed in a message

// The non-empty lines of `text`.
std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    if (end > start) lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

// What a shard file says about itself.
struct ShardInfo {
  std::string path;
  std::string spec_name, version, spec_hash;
  std::vector<std::string> all_points;  // of the whole experiment, in spec order
  std::vector<char> holds;              // per point of all_points: its group is here
  bool has_summary = false;
  SummaryTable summary;
};

// The version line a file was written with.
std::string WrittenBy(const TraceReader& reader) {
  return reader.ReadStringAttribute("/", "version");
}

ShardInfo ReadShard(const std::string& path) {
  namespace ra = root_attribute;
  const TraceReader reader(path);
  for (const char* mark : {ra::kSpecHash, ra::kShardIndex, ra::kShardCount, ra::kShardTotalPoints,
                           ra::kShardAllPoints}) {
    if (!reader.HasAttribute("/", mark)) {
      throw MergeError("cannot merge: " + Quote(path) + " is not a shard of stewart-run (no root " +
                       "attribute " + Quote(mark) + "; shards are written with --shard I/N)");
    }
  }
  ShardInfo info;
  info.path = path;
  info.spec_name = reader.ReadStringAttribute("/", "spec_name");
  info.version = reader.ReadStringAttribute("/", "version");
  info.spec_hash = reader.ReadStringAttribute("/", ra::kSpecHash);
  info.all_points = SplitLines(reader.ReadStringAttribute("/", ra::kShardAllPoints));
  const double total = reader.ReadNumberAttribute("/", ra::kShardTotalPoints);
  if (total != static_cast<double>(info.all_points.size())) {
    throw MergeError("cannot merge: " + Quote(path) + " lists " +
                     std::to_string(info.all_points.size()) + " points but its " +
                     ra::kShardTotalPoints + " is " + std::to_string(total));
  }
  for (const std::string& point : info.all_points) {
    info.holds.push_back(reader.Exists(point));
    if (!info.holds.back()) continue;
    if (const std::string missing = runner::MissingMetric(reader, point); !missing.empty()) {
      throw MergeError("cannot merge: " + Quote(path) + " was written by an older stewart-run (" +
                       WrittenBy(reader) + "): its point " + Quote(point) + " has no metric " +
                       Quote(missing) + "; run its shard again with this version");
    }
  }
  info.has_summary = reader.Exists("summary");
  if (info.has_summary) info.summary = reader.ReadSummary();
  return info;
}

void CheckSameExperiment(const ShardInfo& first, const ShardInfo& other) {
  auto require_equal = [&](const char* what, const std::string& a, const std::string& b) {
    if (a != b) {
      throw MergeError("cannot merge: " + Quote(other.path) + " and " + Quote(first.path) +
                       " come from different experiments (" + what + " " + Quote(b) + " vs " +
                       Quote(a) + ")");
    }
  };
  require_equal("spec_name", first.spec_name, other.spec_name);
  require_equal("spec_hash", first.spec_hash, other.spec_hash);
  require_equal("version", first.version, other.version);
  if (first.all_points != other.all_points || first.has_summary != other.has_summary) {
    throw MergeError("cannot merge: " + Quote(other.path) + " and " + Quote(first.path) +
                     " list different points");
  }
}

// The shard holding each point. Throws MergeError naming the points no shard
// holds and those held by more than one.
std::vector<std::size_t> AssignPoints(const std::vector<ShardInfo>& shards) {
  const std::vector<std::string>& points = shards.front().all_points;
  std::vector<std::size_t> owner(points.size(), kNoShard);
  std::vector<std::string> missing, duplicate;
  for (std::size_t p = 0; p < points.size(); ++p) {
    std::vector<std::string> holders;
    for (std::size_t s = 0; s < shards.size(); ++s) {
      if (!shards[s].holds[p]) continue;
      if (owner[p] == kNoShard) owner[p] = s;
      holders.push_back(shards[s].path);
    }
    if (holders.empty()) missing.push_back(points[p]);
    if (holders.size() > 1) {
      std::string where;
      for (const std::string& h : holders) where += (where.empty() ? "" : " and ") + Quote(h);
      duplicate.push_back(points[p] + " (in " + where + ")");
    }
  }
  if (missing.empty() && duplicate.empty()) return owner;
  std::string message = "cannot merge: ";
  if (!missing.empty()) {
    message += std::to_string(missing.size()) + " of " + std::to_string(points.size()) +
               " points in no shard: " + ListSome(missing, kShownPoints);
  }
  if (!duplicate.empty()) {
    message += std::string(missing.empty() ? "" : "; ") + std::to_string(duplicate.size()) +
               " points in more than one shard: " + ListSome(duplicate, kShownPoints);
  }
  throw MergeError(message);
}

// The rows of the shards' /summary in spec order. Throws MergeError if the
// tables' columns differ or a table's rows do not match its shard's groups.
SummaryTable MergeSummaries(const std::vector<ShardInfo>& shards,
                            const std::vector<std::size_t>& owner) {
  const std::vector<std::string>& points = shards.front().all_points;
  std::map<std::string, std::size_t> position;
  for (std::size_t p = 0; p < points.size(); ++p) position[points[p]] = p;
  SummaryTable merged;
  merged.string_columns = shards.front().summary.string_columns;
  merged.number_columns = shards.front().summary.number_columns;
  merged.integer_columns = shards.front().summary.integer_columns;
  merged.order = shards.front().summary.order;
  merged.units = shards.front().summary.units;
  const auto run_column =
      std::find(merged.string_columns.begin(), merged.string_columns.end(), "run");
  if (run_column == merged.string_columns.end()) {
    throw MergeError("cannot merge: /summary of " + Quote(shards.front().path) +
                     " has no 'run' column");
  }
  const std::size_t run_index =
      static_cast<std::size_t>(run_column - merged.string_columns.begin());
  merged.strings.resize(points.size());
  merged.numbers.resize(points.size());
  if (!merged.integer_columns.empty()) merged.integers.resize(points.size());
  std::vector<char> filled(points.size(), 0);
  for (std::size_t s = 0; s < shards.size(); ++s) {
    const SummaryTable& table = shards[s].summary;
    const std::string where = "/summary of " + Quote(shards[s].path);
    if (table.string_columns != merged.string_columns ||
        table.number_columns != merged.number_columns ||
        table.integer_columns != merged.integer_columns || table.order != merged.order) {
      throw MergeError("cannot merge: the columns of " + where + " differ from those of " +
                       Quote(shards.front().path));
    }
    for (std::size_t r = 0; r < table.rows(); ++r) {
      const std::string& run = table.strings[r][run_index];
      const auto it = position.find(run);
      if (it == position.end() || owner[it->second] != s || filled[it->second]) {
        throw MergeError("cannot merge: " + where + " has a row for " + Quote(run) +
                         ", which is not one of its points or appears twice");
      }
      merged.strings[it->second] = table.strings[r];
      merged.numbers[it->second] = table.numbers[r];
      if (!merged.integer_columns.empty()) merged.integers[it->second] = table.integers[r];
      filled[it->second] = 1;
    }
  }
  for (std::size_t p = 0; p < points.size(); ++p) {
    if (!filled[p]) {
      throw MergeError("cannot merge: /summary of " + Quote(shards[owner[p]].path) +
                       " has no row for " + Quote(points[p]));
    }
  }
  return merged;
}

}  // namespace

MergeOutcome MergeShards(const std::string& output_path,
                         const std::vector<std::string>& shard_paths, bool overwrite,
                         const std::atomic<bool>* cancel) {
  if (shard_paths.empty()) throw MergeError("cannot merge: no shard files given");
  TraceFile::CheckWritable(output_path, overwrite);
  std::vector<ShardInfo> shards;
  for (const std::string& path : shard_paths) {
    shards.push_back(ReadShard(path));
    CheckSameExperiment(shards.front(), shards.back());
  }
  const std::vector<std::size_t> owner = AssignPoints(shards);
  const ShardInfo& first = shards.front();
  const SummaryTable summary = first.has_summary ? MergeSummaries(shards, owner) : SummaryTable{};

  MergeOutcome outcome;
  TraceFile file(output_path, overwrite, first.spec_name, first.version);
  file.WriteStringAttribute("/", root_attribute::kSpecHash, first.spec_hash);
  for (std::size_t p = 0; p < first.all_points.size(); ++p) {
    if (cancel != nullptr && cancel->load()) {
      outcome.interrupted = true;
      return outcome;  // the file's destructor removes the temporary
    }
    file.CopyFrom(shards[owner[p]].path, first.all_points[p], first.all_points[p]);
  }
  if (first.has_summary) file.WriteSummary(summary);
  file.Commit();
  outcome.points = first.all_points.size();
  outcome.committed = true;
  return outcome;
}

}  // namespace stewart
