// The spec-time check of a platform's geometry: B(q₀) well conditioned.
// PlatformModel itself accepts any B(q₀) with condition number below 1e8
// (what the numerics survive); a spec is held to a far stricter bound, which
// catches joint angles given in radians where degrees are expected.
#pragma once

#include <string>

#include "stewart/model/platform_model.h"

namespace stewart {

/// σ_min / σ_max of B(q₀) (1 for a perfectly conditioned B, 0 singular).
double HomeConditioning(const PlatformModel& model);

/// The smallest HomeConditioning a spec may have. The reference platform has
/// 0.154 (condition number 6.5); joint angles given in radians instead of
/// degrees (e.g. base_angles_deg: [0.17, …]) give 1e-6 … 1e-4, since the six
/// joints of a circle then crowd within a few degrees. 1e-3 (condition number
/// 1000) is 150 times below the reference and 10 times above those mistakes.
inline constexpr double kMinHomeConditioning = 1e-3;

/// Empty if HomeConditioning(model) ≥ kMinHomeConditioning, else the reason
/// (one line; the spec reader adds the hint about units, knowing the keys).
std::string HomeConditioningProblem(const PlatformModel& model);

}  // namespace stewart
