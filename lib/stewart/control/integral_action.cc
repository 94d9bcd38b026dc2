#include "stewart/control/integral_action.h"

#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "stewart/model/platform_model.h"

namespace stewart {

void ValidateIntegralPole(const std::array<double, 2>& poles, double integral_pole) {
  std::ostringstream os;
  os.precision(10);
  if (!std::isfinite(integral_pole) || !(integral_pole < 0)) {
    os << "must be finite and strictly negative (1/s), got " << integral_pole;
    throw InvalidParameter("controller.integral_pole", os.str());
  }
  for (int k = 0; k < 2; ++k) {
    if (std::abs(integral_pole - poles[k]) < kMinIntegralPoleSeparation * std::abs(poles[k])) {
      os << "must differ from pole " << k + 1 << " of controller.poles (" << poles[k]
         << ") by at least " << 100 * kMinIntegralPoleSeparation
         << " % (a repeated pole makes the closed loop defective), got " << integral_pole;
      throw InvalidParameter("controller.integral_pole", os.str());
    }
  }
}

IntegralPlant AugmentWithIntegrator(const PlantJacobians& plant) {
  IntegralPlant p;
  p.A.setZero();
  p.A.topLeftCorner<12, 12>() = plant.A;
  p.A.block<6, 6>(12, state::kPose) = -Matrix6d::Identity();  // ξ̇ = q_ref − q = −δq
  p.D.setZero();
  p.D.topRows<12>() = plant.D;
  return p;
}

IntegralDesign DesignIntegralAction(const PlantJacobians& plant, const std::array<double, 2>& poles,
                                    double integral_pole, const LqrWeights* lqi_weights) {
  ValidatePoles(poles);
  ValidateIntegralPole(poles, integral_pole);
  IntegralDesign d;
  d.plant = AugmentWithIntegrator(plant);
  d.placement = PlacePoles(d.plant.A, d.plant.D, {poles[0], poles[1], integral_pole});
  Mat<double, 6, 18> K = d.placement.K;
  if (lqi_weights != nullptr) {
    d.lqi = DesignLqi(d.plant.A, d.plant.D, *lqi_weights, d.placement.K);
    K = d.lqi->K;
  }
  d.K = K.leftCols<12>();
  d.K_integral = K.rightCols<6>();
  d.closed_loop_A = d.plant.A + d.plant.D * K;
  d.closed_loop_eigenvalues =
      d.lqi ? d.lqi->closed_loop_eigenvalues : d.placement.closed_loop_eigenvalues;
  return d;
}

Vector6d NextIntegratorState(const Vector6d& xi, const Vector6d& pose_error,
                             const Matrix6d& K_integral, const Vector6d& u_command, double u_limit,
                             double dt, bool anti_windup, bool* held) {
  const Vector6d step = dt * pose_error;
  bool hold = false;
  if (anti_windup) {
    const Vector6d du = K_integral * step;  // what the step adds to every leg's command
    for (int j = 0; j < kLegs; ++j) {
      const bool saturated = std::abs(u_command(j)) > u_limit;
      if (saturated && (u_command(j) > 0 ? du(j) > 0 : du(j) < 0)) hold = true;
    }
  }
  if (held != nullptr) *held = hold;
  return hold ? xi : Vector6d(xi + step);
}

}  // namespace stewart
