// Eigen types and the named slices of the plant and filter states
// (doc/model.md, "Frames, state and units").
#pragma once

#include <Eigen/Core>

namespace stewart {

template <typename T, int N>
using Vec = Eigen::Matrix<T, N, 1>;
template <typename T, int R, int C>
using Mat = Eigen::Matrix<T, R, C>;

using Vector3d = Eigen::Vector3d;
using Matrix3d = Eigen::Matrix3d;
using Vector6d = Vec<double, 6>;
using Matrix6d = Mat<double, 6, 6>;
using Vector9d = Vec<double, 9>;
using Vector12d = Vec<double, 12>;
using Vector18d = Vec<double, 18>;
using Matrix12d = Mat<double, 12, 12>;
using Matrix18d = Mat<double, 18, 18>;

/// Layout of the plant state χ = [q; q̇] = [t; θ; ṫ; ω] (12) and of the filter
/// state x = [q; q̇; f; r] (18). Offsets into the vectors, never magic indices.
namespace state {
inline constexpr int kPosition = 0;         // t, m, in W
inline constexpr int kAngle = 3;            // θ = (θx, θy, θz), rad, X-Y-Z fixed angles
inline constexpr int kVelocity = 6;         // ṫ, m/s, in W
inline constexpr int kAngularVelocity = 9;  // ω, rad/s, in W axes (not θ̇)
inline constexpr int kForce = 12;           // f, N, in W (filter only)
inline constexpr int kPoint = 15;           // r, m, from the platform origin, W axes (filter only)
inline constexpr int kPose = 0;             // q = [t; θ] (6)
inline constexpr int kTwist = 6;            // q̇ = [ṫ; ω] (6)
inline constexpr int kPlantSize = 12;
inline constexpr int kFilterSize = 18;
}  // namespace state

/// Layout of the measurement y = [l₁ … l₆; r] (9).
namespace measurement {
inline constexpr int kLegLengths = 0;
inline constexpr int kPoint = 6;
inline constexpr int kSize = 9;
}  // namespace measurement

inline constexpr int kLegs = 6;

/// One 3-vector of each leg, leg i in row i (a column holds one axis of all six).
using Matrix6x3d = Mat<double, kLegs, 3>;

}  // namespace stewart
