#include "stewart/experiment/runner_shard.h"

#include <cstdint>
#include <cstdio>
#include <string>

#include "stewart/common/user_error.h"

namespace stewart {
namespace {

// Parses a non-empty string of decimal digits; false if it is not one (or
// too large for an int).
bool ParseCount(const std::string& text, int* value) {
  if (text.empty() || text.size() > 9) return false;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
  }
  *value = std::stoi(text);
  return true;
}

}  // namespace

namespace runner {

void WriteRootAttributes(const ExperimentSpec& spec, const std::optional<Shard>& shard,
                         TraceFile* file) {
  file->WriteStringAttribute("/", root_attribute::kSpecHash, ExperimentHash(spec));
  if (!shard) return;
  std::string names;
  for (const RunSpec& run : spec.runs) names += run.name + "\n";
  file->WriteIntegerAttribute("/", root_attribute::kShardIndex, shard->index);
  file->WriteIntegerAttribute("/", root_attribute::kShardCount, shard->count);
  file->WriteIntegerAttribute("/", root_attribute::kShardTotalPoints,
                              static_cast<std::int64_t>(spec.runs.size()));
  file->WriteStringAttribute("/", root_attribute::kShardAllPoints, names);
}

}  // namespace runner

Shard ParseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  Shard shard;
  if (slash == std::string::npos || !ParseCount(text.substr(0, slash), &shard.index) ||
      !ParseCount(text.substr(slash + 1), &shard.count) || shard.count < 1 ||
      shard.index >= shard.count) {
    throw UserError("--shard: expected I/N with 0 <= I < N (e.g. 0/4), got '" + text + "'");
  }
  return shard;
}

bool InShard(const ExperimentSpec& /*spec*/, std::size_t position, const Shard& shard) {
  return static_cast<long>(position % static_cast<std::size_t>(shard.count)) == shard.index;
}

std::string ExperimentHash(const ExperimentSpec& spec) {
  std::uint64_t hash = 14695981039346656037ull;  // FNV-1a, 64 bits
  auto add = [&](const std::string& text) {
    // Length first, so that field boundaries count.
    std::uint64_t size = text.size();
    for (int i = 0; i < 8; ++i, size >>= 8) {
      hash = (hash ^ (size & 0xff)) * 1099511628211ull;
    }
    for (unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  };
  add(spec.name);
  for (const RunSpec& run : spec.runs) {
    add(run.name);
    add(run.resolved_yaml);
    if (!run.input_digest.empty()) add(run.input_digest);  // the CSV files' contents
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(hash));
  return buf;
}

}  // namespace stewart
