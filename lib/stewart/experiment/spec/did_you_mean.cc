#include "stewart/experiment/spec/did_you_mean.h"

#include <algorithm>
#include <limits>
#include <vector>

#include "stewart/experiment/spec.h"
#include "stewart/experiment/spec/key_table.h"

namespace stewart {

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

namespace spec_detail {

std::string Suggest(const std::string& key, bool with_structure) {
  std::vector<std::string> candidates;
  for (const KeySpec& k : KeyTable()) candidates.push_back(k.key);
  candidates.insert(candidates.end(), MapKeys().begin(), MapKeys().end());
  if (with_structure) {
    candidates.push_back("runs");
    candidates.push_back("sweep");
  }
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const std::string& c : candidates) {
    const std::size_t d = EditDistance(key, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

void FailUnknownKey(const Location& loc, const std::string& key, bool with_structure) {
  Fail(loc, key, "unknown key; did you mean '" + Suggest(key, with_structure) + "'?");
}

}  // namespace spec_detail
}  // namespace stewart
