#include "stewart/model/linearization.h"

#include "stewart/model/dynamics.h"

namespace stewart {

OperatingPoint CalcOperatingPoint(const PlatformModel& model) {
  OperatingPoint op;
  op.chi0.setZero();
  op.chi0.segment<6>(state::kPose) = model.home();
  op.u0 = CalcHoverForces(model, model.home());
  return op;
}

PlantJacobians LinearizeAtOperatingPoint(const PlatformModel& model) {
  const OperatingPoint op = CalcOperatingPoint(model);
  // The controller is designed for the unloaded platform: the load enters
  // only through the feedforward term of the control law.
  return CalcAutoDiffJ_chidot_chi_u(model, op.chi0, op.u0, Vector3d::Zero(), Vector3d::Zero());
}

}  // namespace stewart
