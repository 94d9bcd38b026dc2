// The simulated plant: the platform's rigid-body dynamics (model/dynamics.h)
// integrated by SUNDIALS CVODE under a zero-order-hold input. SUNDIALS stays
// behind a pImpl: only the files of sim/cvode/ include its headers, so users
// of the plant depend on Eigen alone.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "stewart/common/status.h"
#include "stewart/model/platform_model.h"
#include "stewart/model/types.h"
#include "stewart/sim/actuator_lag.h"
#include "stewart/sim/external_load.h"

namespace stewart {

/// Integrator settings of the plant.
struct PlantOptions {
  /// kBdf: variable-order BDF with Newton iterations on a dense direct linear
  /// solver (LU with partial pivoting) and the exact Jacobian; robust if the
  /// dynamics turn stiff. kAdams (the default): Adams–Moulton with fixed-point
  /// iterations, no Jacobian. The closed loop is not stiff at the paper's
  /// poles: against a fixed-step RK4 reference (Δt/1000) over the paper's
  /// scenarios Adams is 3–4× more accurate than BDF at the same tolerances
  /// (one-sample max |Δq| 6.5e-9 against 1.9e-8 on the step without
  /// feedforward; with InitialStep::kAuto) at half the plant's cost
  /// (bench/plant_accuracy.cc, doc/model.md "Sampling, plant and noise").
  /// BDF stays one key away: plant.method: bdf.
  enum class Method { kBdf, kAdams };
  Method method = Method::kAdams;
  /// The first step CVODE tries after each re-initialisation (every sample and
  /// every load discontinuity restarts it at order 1). kSmall (the default):
  /// kInitialStepFraction of the piece, taken without estimating anything;
  /// CVODE's step-growth limits (×10⁴ after the first step, ×10 after the
  /// next ones) then carry the step up to what its error test allows. kAuto:
  /// CVODE's own estimate (cvHin, two extra χ̇ evaluations a piece), after
  /// which the second step jumps ~10³× at order 1 in the quiet phases of
  /// the step, and under the force the first order-2 step fails the error
  /// test. Over the paper's scenarios kSmall is both cheaper (fewer χ̇
  /// evaluations, no error-test failures) and more accurate against RK4
  /// (bench/plant_accuracy.cc; doc/model.md "Sampling, plant and noise";
  /// the figures in doc/benchmarks.md, "Measurements behind design
  /// choices"). plant.initial_step: auto selects CVODE's estimate.
  enum class InitialStep { kAuto, kSmall };
  InitialStep initial_step = InitialStep::kSmall;
  /// kSmall's first step, a fraction of the piece (1e-10 s on a 1 ms sample):
  /// the fewest χ̇ evaluations a sample on the step with feedforward; a
  /// smaller one takes more steps to grow, a larger one makes the ×10⁴
  /// growth overshoot what order 1 allows (doc/benchmarks.md).
  static constexpr double kInitialStepFraction = 1e-7;
  double rtol = 1e-8;      // relative tolerance, dimensionless
  double atol = 1e-10;     // absolute tolerance, in the units of each state component
  int max_steps = 100000;  // max internal steps within one integration piece

  /// Throws InvalidParameter naming the field ("plant.rtol", "plant.atol",
  /// "plant.max_steps") when a tolerance is not finite and positive or
  /// max_steps is not positive.
  void Validate() const;
};

/// Integrator statistics summed over every (re)initialisation of CVODE.
struct IntegratorCounters {
  long steps = 0;                 // internal steps taken
  long rhs_evals = 0;             // χ̇ evaluations (the Jacobian is exact: none go into it)
  long linear_solver_setups = 0;  // BDF only
  long error_test_fails = 0;
  long nonlinear_iterations = 0;
  long nonlinear_conv_fails = 0;
  long jacobian_evals = 0;  // BDF only
  long reinits = 0;         // CVodeReInit calls: one per Advance plus one per split

  /// Adds every counter of `other`.
  IntegratorCounters& operator+=(const IntegratorCounters& other) {
    steps += other.steps;
    rhs_evals += other.rhs_evals;
    linear_solver_setups += other.linear_solver_setups;
    error_test_fails += other.error_test_fails;
    nonlinear_iterations += other.nonlinear_iterations;
    nonlinear_conv_fails += other.nonlinear_conv_fails;
    jacobian_evals += other.jacobian_evals;
    reinits += other.reinits;
    return *this;
  }

  /// (name, value) in the order of the HDF5 `metrics` group.
  std::vector<std::pair<std::string, long>> Named() const {
    return {{"steps", steps},
            {"rhs_evals", rhs_evals},
            {"linear_solver_setups", linear_solver_setups},
            {"error_test_fails", error_test_fails},
            {"nonlinear_iterations", nonlinear_iterations},
            {"nonlinear_conv_fails", nonlinear_conv_fails},
            {"jacobian_evals", jacobian_evals},
            {"reinits", reinits}};
  }
};

/// The platform plant χ̇ = CalcStateDerivative(model, χ, u, f(t), r(t)) with
/// χ = [t; θ; ṫ; ω] (see state:: in types.h), integrated by CVODE.
///
/// Each Advance holds u constant over the interval (zero-order hold) and
/// restarts CVODE there, because u in general jumps between samples; it also
/// restarts at every discontinuity of the load inside the interval, so that
/// CVODE never steps across a jump of the right-hand side.
///
/// Non-copyable (it owns the CVODE memory); movable. A moved-from plant may
/// only be destroyed or assigned to.
class CvodePlant {
 public:
  /// Builds the integrator for `model` (copied) starting at state `chi0` at
  /// time `t0` (s). Throws InvalidParameter if `options` is invalid
  /// (PlantOptions::Validate) or `chi0`/`t0` is not finite, and
  /// std::runtime_error if SUNDIALS cannot allocate its objects.
  CvodePlant(const PlatformModel& model, const PlantOptions& options, const Vector12d& chi0,
             double t0);
  ~CvodePlant();
  CvodePlant(CvodePlant&&) noexcept;
  CvodePlant& operator=(CvodePlant&&) noexcept;
  CvodePlant(const CvodePlant&) = delete;
  CvodePlant& operator=(const CvodePlant&) = delete;

  /// Advances the state from time() to `t1` (s) under the leg forces `u` (N),
  /// held constant, and the external `load`. CVODE is re-initialised at
  /// time() and at each load.discontinuities entry d with time() < d < t1,
  /// which splits the interval into pieces [a, b). Within a piece the load is
  /// evaluated at min(t, nextafter(b, a)): a jump at the piece end b belongs
  /// to the next piece (the load is right-continuous), so the piece ending at
  /// b never sees it. A piece too short for CVODE to resolve (a few ulps of
  /// t) is taken as one explicit Euler step.
  ///
  /// `load` is used only during the call (no copy is kept). On success the
  /// status is ok with time t1, the state is χ(t1) and time() == t1. A
  /// failure is an expected numerical event (too much work, step too small,
  /// non-finite state), returned and never printed: reason kPlant, the time
  /// CVODE last reached, and the message "FLAG: CVODE's message", FLAG being
  /// CVODE's name of its return flag ("CV_TOO_MUCH_WORK", ...) or
  /// "NON_FINITE_STATE" when the integrated state stopped being finite (with
  /// " [plant: non-finite u, f or r]" appended when the input was). The state
  /// and time are then those CVODE last reached (kept only while finite).
  /// Throws std::invalid_argument if t1 < time() or `load` has an empty
  /// function; rethrows an exception thrown by load.force/load.point.
  Status Advance(double t1, const Vector6d& u, const ExternalLoad& load);

  /// The same under the time-varying leg forces input.At(t) of a first-order
  /// actuator lag (sim/actuator_lag.h); input.t_start is normally time().
  /// With input.time_constant = 0 this is Advance(t1, input.u_cmd, load),
  /// bit for bit.
  Status Advance(double t1, const LaggedInput& input, const ExternalLoad& load);

  /// Restarts from state `chi` at time `t` (s); counters keep accumulating.
  /// Throws InvalidParameter if `chi` or `t` is not finite.
  void Reset(const Vector12d& chi, double t);

  /// Current state χ = [t (m, W); θ (rad); ṫ (m/s, W); ω (rad/s, W)].
  const Vector12d& state() const;
  /// Current time (s).
  double time() const;
  /// Integrator statistics summed over all Advance calls since construction.
  IntegratorCounters counters() const;
  const PlantOptions& options() const;
  const PlatformModel& model() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stewart
