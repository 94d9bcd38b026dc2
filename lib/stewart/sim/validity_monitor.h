// The physical-validity monitors of a run (doc/model.md "Physical
// validity"): the motion stops counting as a result when the X-Y-Z angle
// chart nears its singularity θy = ±π/2 (for the truth or the filter's
// estimate), when the platform goes below the base plane, or when the true
// leg Jacobian B(q) nears a singular configuration. Each is a numerical
// failure of the run, like a CVODE error: the closed loop's SampleMonitor
// (sim/sample_monitor.h) calls these once per sample, so a failure is caught
// at the first sample past its threshold.
#pragma once

#include "stewart/common/status.h"
#include "stewart/model/platform_model.h"
#include "stewart/model/types.h"
#include "stewart/sim/scenario.h"

namespace stewart {

/// Distance (rad) from θy to the nearest singularity of the angle chart,
/// π/2 + kπ (θy is integrated, not wrapped, so it may pass ±π/2).
double AngleChartDistance(double theta_y);

/// Lowest height (m) above the base plane z = 0 of the platform at pose q:
/// the least z of its six joints t + R p_i and of its origin t. Sets
/// `*which` to the joint (1…6), or 0 for the origin.
double LowestPlatformHeight(const PlatformModel& model, const Vector6d& q, int* which = nullptr);

/// σ_min / σ_max of B(q) (1 for a perfectly conditioned B, 0 at a singular
/// configuration).
double InputMatrixConditioning(const PlatformModel& model, const Vector6d& q);

/// A sufficient test of σ_min/σ_max ≥ min_conditioning for the B whose Gram
/// matrix is `BtB` = BᵀB, without its eigenvalues: G − s·I positive definite
/// (a Cholesky), s = (c² + 1e-12)·trace G. True proves the ratio, as the
/// eigenvalues would compute it, is ≥ c (the argument is in the .cc); false
/// decides nothing.
bool ConditioningCertified(const Matrix6d& BtB, double min_conditioning);

/// The checks of the true pose q at time t, in this order: "angle-chart"
/// (θy within monitor.angle_chart_margin of ±π/2), "below-base" (a platform
/// joint or the origin below monitor.min_joint_height) and "singular"
/// (σ_min/σ_max of B(q) below monitor.min_conditioning). Returns an ok
/// status when none trips.
Status CheckTrueValidity(const PlatformModel& model, const FailureMonitor& monitor,
                         const Vector6d& q, double t);

/// The check of the filter's estimate x̂ at time t: "angle-chart" when its
/// θy is within monitor.angle_chart_margin of ±π/2.
Status CheckEstimateValidity(const FailureMonitor& monitor, const Vector18d& x_hat, double t);

/// Throws InvalidParameter ("monitor.angle_chart_margin",
/// "monitor.min_joint_height", "monitor.min_conditioning") for a margin
/// outside [0, π/2), a NaN or +∞ joint height, or a conditioning outside
/// [0, 1).
void ValidateValidityMonitor(const FailureMonitor& monitor);

}  // namespace stewart
