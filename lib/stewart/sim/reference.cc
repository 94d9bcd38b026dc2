#include "stewart/sim/reference.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "stewart/common/math_constants.h"
#include "stewart/model/kinematics.h"
#include "stewart/model/platform_model.h"

namespace stewart {
namespace {

// Ė(θ, θ̇) for E of kinematics.h (columns Rz·Ry·e_x, Rz·e_y, e_z; depends on
// θy = β and θz = γ only).
Matrix3d AngularVelocityMapRate(const Vector3d& theta, const Vector3d& theta_dot) {
  const double cb = std::cos(theta(1)), sb = std::sin(theta(1));
  const double cg = std::cos(theta(2)), sg = std::sin(theta(2));
  const double db = theta_dot(1), dg = theta_dot(2);
  Matrix3d dE;
  dE << -cg * sb * db - sg * cb * dg, -cg * dg, 0,  //
      -sg * sb * db + cg * cb * dg, -sg * dg, 0,    //
      -cb * db, 0, 0;
  return dE;
}

}  // namespace

void ReferenceOptions::Validate() const {
  if (!amplitude.allFinite()) throw InvalidParameter("reference.amplitude", "must be finite");
  if (!phase.allFinite()) throw InvalidParameter("reference.phase", "must be finite");
  if (!std::isfinite(frequency) || !(frequency > 0)) {
    std::ostringstream got;
    got << frequency;
    throw InvalidParameter("reference.frequency",
                           "must be a positive finite number, got " + got.str());
  }
  if (path == Path::kProfile && (!profile || profile->t.size() < 2)) {
    throw InvalidParameter("reference.profile",
                           "reference.path: profile needs a CSV file (t,x,y,z,theta_x,theta_y,"
                           "theta_z) of at least two rows");
  }
}

Vector12d ReferencePoint::Chi() const {
  Vector12d chi;
  chi << q, twist;
  return chi;
}

ReferencePoint ReferenceFromPoseDerivatives(const Vector6d& q, const Vector6d& q_dot,
                                            const Vector6d& q_ddot) {
  const Vector3d theta = q.tail<3>(), theta_dot = q_dot.tail<3>();
  const Matrix3d E = CalcAngularVelocityMap<double>(theta);
  ReferencePoint p;
  p.q = q;
  p.twist << q_dot.head<3>(), E * theta_dot;
  p.acceleration << q_ddot.head<3>(),
      E * q_ddot.tail<3>() + AngularVelocityMapRate(theta, theta_dot) * theta_dot;
  return p;
}

ReferenceTrajectory::ReferenceTrajectory(const ReferenceOptions& options, const Vector6d& home)
    : options_(options), home_(home) {
  options_.Validate();
  if (options_.path != ReferenceOptions::Path::kProfile) return;
  // Tangents: the slope of the parabola through each interior knot and its
  // neighbours (exact for quadratics); zero at the ends, so that holding the
  // end poses outside the table keeps the velocity continuous.
  const std::vector<double>& t = options_.profile->t;
  const std::vector<Vector6d>& q = options_.profile->q;
  const std::size_t n = t.size();
  tangents_.assign(n, Vector6d::Zero());
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
    const Vector6d d0 = (q[i] - q[i - 1]) / h0, d1 = (q[i + 1] - q[i]) / h1;
    tangents_[i] = (h1 * d0 + h0 * d1) / (h0 + h1);
  }
}

ReferencePoint ReferenceTrajectory::At(double time) const {
  switch (options_.path) {
    case ReferenceOptions::Path::kHold:
      return ReferenceFromPoseDerivatives(home_, Vector6d::Zero(), Vector6d::Zero());
    case ReferenceOptions::Path::kSinusoid: {
      const double w = 2 * kPi * options_.frequency;
      Vector6d s, c;
      for (int i = 0; i < 6; ++i) {
        s(i) = std::sin(w * time + options_.phase(i));
        c(i) = std::cos(w * time + options_.phase(i));
      }
      const Vector6d& a = options_.amplitude;
      return ReferenceFromPoseDerivatives(home_ + a.cwiseProduct(s), w * a.cwiseProduct(c),
                                          -w * w * a.cwiseProduct(s));
    }
    case ReferenceOptions::Path::kProfile:
      break;
  }
  const std::vector<double>& t = options_.profile->t;
  const std::vector<Vector6d>& q = options_.profile->q;
  if (time <= t.front() || time >= t.back()) {
    const Vector6d& end = time <= t.front() ? q.front() : q.back();
    return ReferenceFromPoseDerivatives(end, Vector6d::Zero(), Vector6d::Zero());
  }
  const auto it = std::upper_bound(t.begin(), t.end(), time);
  const std::size_t i = static_cast<std::size_t>(it - t.begin()) - 1;
  const double h = t[i + 1] - t[i], s = (time - t[i]) / h;
  const Vector6d &p0 = q[i], &p1 = q[i + 1];
  const Vector6d m0 = h * tangents_[i], m1 = h * tangents_[i + 1];
  const double s2 = s * s, s3 = s2 * s;
  const Vector6d pos = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 +
                       (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
  const Vector6d vel = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 +
                        (3 * s2 - 2 * s) * m1) /
                       h;
  const Vector6d acc =
      ((12 * s - 6) * p0 + (6 * s - 4) * m0 + (-12 * s + 6) * p1 + (6 * s - 2) * m1) / (h * h);
  return ReferenceFromPoseDerivatives(pos, vel, acc);
}

}  // namespace stewart
