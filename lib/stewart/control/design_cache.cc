#include "stewart/control/design_cache.h"

#include <cstring>
#include <deque>
#include <mutex>

namespace stewart {
namespace {

struct Inputs {
  Matrix12d A;
  Matrix12x6d D;
  std::array<double, 2> poles;
};

// Every bit of the inputs (so -0.0 and 0.0 differ, and a NaN equals only
// the same NaN): equal inputs give PlacePoles the same arithmetic.
bool SameBits(const Inputs& a, const Matrix12d& A, const Matrix12x6d& D,
              const std::array<double, 2>& poles) {
  return std::memcmp(a.A.data(), A.data(), sizeof(double) * 144) == 0 &&
         std::memcmp(a.D.data(), D.data(), sizeof(double) * 72) == 0 &&
         std::memcmp(a.poles.data(), poles.data(), sizeof(double) * 2) == 0;
}

struct Kept {
  Inputs inputs;
  PolePlacement design;
};

struct Cache {
  std::mutex mutex;
  std::deque<Kept> kept;  // the newest first
  DesignCacheCounts counts;
};

Cache& TheCache() {
  // Never destroyed: a thread may still design while the process exits.
  static Cache* cache = new Cache;
  return *cache;
}

}  // namespace

PolePlacement CachedPlacePoles(const Matrix12d& A, const Matrix12x6d& D,
                               const std::array<double, 2>& poles) {
  Cache& cache = TheCache();
  {
    std::lock_guard<std::mutex> lock(cache.mutex);
    for (const Kept& k : cache.kept) {
      if (SameBits(k.inputs, A, D, poles)) {
        ++cache.counts.hits;
        return k.design;
      }
    }
    ++cache.counts.misses;
  }
  PolePlacement design = PlacePoles(A, D, poles);  // outside the lock: threads design at once
  std::lock_guard<std::mutex> lock(cache.mutex);
  for (const Kept& k : cache.kept) {
    if (SameBits(k.inputs, A, D, poles)) return design;  // another thread kept it meanwhile
  }
  cache.kept.push_front({{A, D, poles}, design});
  if (cache.kept.size() > kDesignCacheSize) cache.kept.pop_back();
  return design;
}

DesignCacheCounts GetDesignCacheCounts() {
  Cache& cache = TheCache();
  std::lock_guard<std::mutex> lock(cache.mutex);
  return cache.counts;
}

}  // namespace stewart
