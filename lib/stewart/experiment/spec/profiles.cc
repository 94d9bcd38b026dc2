#include "stewart/experiment/spec/profiles.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "stewart/experiment/spec.h"

namespace stewart::spec_detail {
namespace {

std::shared_ptr<const CsvTable> ReadProfile(const std::string& key, const std::string& file,
                                            const std::vector<std::string>& columns,
                                            const Layer& leaves, const std::string& spec_file,
                                            ProfileCache& cache) {
  std::filesystem::path path(file);
  if (path.is_relative()) path = std::filesystem::path(spec_file).parent_path() / path;
  const std::string resolved = path.lexically_normal().string();
  if (const auto it = cache.find(key + "\n" + resolved); it != cache.end()) return it->second;
  try {
    auto table = std::make_shared<const CsvTable>(ReadNumericCsv(resolved, columns));
    cache.emplace(key + "\n" + resolved, table);
    return table;
  } catch (const CsvError& e) {
    if (e.line() == 0) {  // unreadable: point at the key that names the file
      Fail(LocationOf(leaves.at(key)), key, "'" + resolved + "': " + e.reason());
    }
    throw SpecError(
        e.file(), e.line(), e.column(), key,
        (e.column_name().empty() ? "" : "column " + e.column_name() + ": ") + e.reason());
  }
}

std::string Fnv1a(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(hash));
  return buf;
}

}  // namespace

std::string LoadProfiles(Resolved& r, const Layer& leaves, const std::string& spec_file,
                         ProfileCache& cache) {
  std::string digest;
  ForceProfile& force = r.config.force;
  if (!force.profile_file.empty()) {
    const auto csv =
        ReadProfile("force.profile", force.profile_file, {"t", "fx", "fy", "fz", "rx", "ry", "rz"},
                    leaves, spec_file, cache);
    auto table = std::make_shared<ForceTable>();
    for (const std::vector<double>& row : csv->rows) {
      table->t.push_back(row[0]);
      table->f.emplace_back(row[1], row[2], row[3]);
      table->r.emplace_back(row[4], row[5], row[6]);
    }
    force.profile = table;
    digest += "force.profile " + Fnv1a(csv->content) + "\n";
  }
  ReferenceOptions& reference = r.config.reference;
  if (!reference.profile_file.empty() && reference.path == ReferenceOptions::Path::kProfile) {
    const auto csv = ReadProfile("reference.profile", reference.profile_file,
                                 {"t", "x", "y", "z", "theta_x", "theta_y", "theta_z"}, leaves,
                                 spec_file, cache);
    auto table = std::make_shared<PoseTable>();
    for (const std::vector<double>& row : csv->rows) {
      table->t.push_back(row[0]);
      Vector6d q;
      q << row[1], row[2], row[3], row[4], row[5], row[6];
      table->q.push_back(q);
    }
    reference.profile = table;
    digest += "reference.profile " + Fnv1a(csv->content) + "\n";
  }
  return digest;
}

}  // namespace stewart::spec_detail
