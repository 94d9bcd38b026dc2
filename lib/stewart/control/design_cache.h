// The pole placement of the 12-state plant, remembered: the runs and sweep
// points of an experiment that share the design platform and the poles
// share the design (control/pole_placement.h), computed once.
#pragma once

#include <array>
#include <cstddef>

#include "stewart/control/pole_placement.h"

namespace stewart {

/// PlacePoles(A, D, poles), bit for bit: the design of the last
/// kDesignCacheSize distinct inputs is kept and handed out again when A, D
/// and the poles equal a kept one's exactly (every bit compared; no hash
/// decides). Any thread (a lock guards the kept designs; the design itself
/// is computed outside it). Throws as PlacePoles does; a failed design is
/// not kept.
PolePlacement CachedPlacePoles(const Matrix12d& A, const Matrix12x6d& D,
                               const std::array<double, 2>& poles);

/// How many designs CachedPlacePoles keeps: a sweep of the poles or of the
/// design platform misses, any other sweep hits after its first point.
inline constexpr std::size_t kDesignCacheSize = 8;

/// The number of CachedPlacePoles calls answered from the kept designs and
/// of those computed, since the start of the process (for tests).
struct DesignCacheCounts {
  long hits = 0;
  long misses = 0;
};
DesignCacheCounts GetDesignCacheCounts();

}  // namespace stewart
