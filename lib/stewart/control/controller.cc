#include "stewart/control/controller.h"

#include <limits>
#include <stdexcept>

#include <Eigen/Dense>

#include "stewart/control/design_cache.h"
#include "stewart/model/kinematics.h"

namespace stewart {

void ControllerOptions::Validate() const {
  ValidatePoles(poles);
  if (kind == Kind::kLqr) lqr.Validate();
  if (integral) {
    ValidateIntegralPole(poles, integral_pole);
    if (kind == Kind::kLqr) lqr.ValidateIntegralWeights();
  }
}

namespace {

// Validate before the members are built, so that bad options are reported
// as such and not as a failure of the design.
const ControllerOptions& Validated(const ControllerOptions& options) {
  options.Validate();
  return options;
}

}  // namespace

LinearController::LinearController(const PlatformModel& model, const ControllerOptions& options)
    : model_(model), options_(Validated(options)), operating_point_(CalcOperatingPoint(model_)) {
  const PlantJacobians jac = LinearizeAtOperatingPoint(model_);
  design_ = CachedPlacePoles(jac.A, jac.D, options_.poles);
  const bool lqr = options_.kind == ControllerOptions::Kind::kLqr;
  if (options_.integral) {
    integral_ = DesignIntegralAction(jac, options_.poles, options_.integral_pole,
                                     lqr ? &options_.lqr : nullptr);
  } else if (lqr) {
    lqr_ = DesignLqr(jac.A, jac.D, options_.lqr, design_.K);
  }
}

Vector6d LinearController::Compute(const Vector18d& x_hat, Vector6d* u_ff) const {
  return Compute(x_hat, operating_point_.chi0, u_ff);
}

Vector6d LinearController::Compute(const Vector18d& x_hat, const Vector12d& chi_ref, Vector6d* u_ff,
                                   const Vector3d& bias_force) const {
  const Vector12d delta_chi = x_hat.head<state::kPlantSize>() - chi_ref;
  Vector6d feedforward = Vector6d::Zero();
  if (options_.feedforward) {
    const Vector3d f = x_hat.segment<3>(state::kForce);
    const Vector3d r = x_hat.segment<3>(state::kPoint);
    Vector6d wrench;
    wrench << f + bias_force, r.cross(f);
    // LU with partial pivoting, which costs about two thirds of full
    // pivoting's factorisation and solve (doc/benchmarks.md, "Measurements
    // behind design choices"); singular when a pivot is below FullPivLU's
    // own threshold for invertibility: 6 ε times the largest pivot.
    const Eigen::PartialPivLU<Matrix6d> lu(CalcInputMatrix(model_, x_hat.segment<6>(state::kPose)));
    const Vector6d pivots = lu.matrixLU().diagonal().cwiseAbs();
    const double threshold = 6 * std::numeric_limits<double>::epsilon() * pivots.maxCoeff();
    if (!(pivots.minCoeff() > threshold)) {
      throw std::runtime_error(
          "LinearController::Compute: B(q) is singular at the estimated pose; "
          "the feedforward leg forces are undefined");
    }
    feedforward = -lu.solve(wrench);
  }
  if (u_ff != nullptr) *u_ff = feedforward;
  if (integral_) {
    return operating_point_.u0 + K() * delta_chi + feedforward + integral_->K_integral * xi_;
  }
  return operating_point_.u0 + K() * delta_chi + feedforward;
}

bool LinearController::AdvanceIntegrator(const Vector6d& q_ref, const Vector6d& q_hat,
                                         const Vector6d& u_command, double u_limit, double dt) {
  if (!integral_) return false;
  bool held = false;
  xi_ = NextIntegratorState(xi_, q_ref - q_hat, integral_->K_integral, u_command, u_limit, dt,
                            options_.anti_windup, &held);
  return held;
}

}  // namespace stewart
