// The plant: CVODE integrating the platform's dynamics (model/dynamics.h)
// under a held input. CVODE talks to it through the RHS and Jacobian
// callbacks and one error handler, all fed the Impl through user_data; its
// handles (sundials_handles.h), vectors (fixed_size_vector.h) and Newton
// solver (newton_solver.h) are this folder's.
#include "stewart/sim/cvode_plant.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <utility>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "stewart/common/number_format.h"
#include "stewart/model/augmented_model.h"
#include "stewart/model/dynamics.h"
#include "stewart/sim/cvode/fixed_size_vector.h"
#include "stewart/sim/cvode/newton_solver.h"
#include "stewart/sim/cvode/sundials_handles.h"

namespace stewart {

void PlantOptions::Validate() const {
  auto require_positive = [](const char* field, double value) {
    if (!(std::isfinite(value) && value > 0)) {
      throw InvalidParameter(field, "expected a finite value > 0, got " + FormatNumber(value));
    }
  };
  require_positive("plant.rtol", rtol);
  require_positive("plant.atol", atol);
  if (max_steps <= 0) {
    throw InvalidParameter("plant.max_steps", "expected > 0, got " + std::to_string(max_steps));
  }
}

namespace {

using cvode::FlagName;
using cvode::NewtonMatrixOf;

// RHS return codes understood by CVODE: > 0 asks it to retry with a smaller
// step, < 0 stops the integration.
constexpr int kRhsOk = 0;
constexpr int kRhsRecoverable = 1;
constexpr int kRhsUnrecoverable = -1;

// CVODE refuses an interval shorter than 2 ulps of t (CV_TOO_CLOSE) and its
// first step would underflow just above that; a piece this short (≲1e-14 s at
// t ~ 1 s) is taken as one Euler step, whose O(h²) error is far below rounding.
constexpr double kMinPieceUlps = 64;

// cvHin's lower bound on the first step, 100 ulps of t (CVODE's HLB_FACTOR):
// a smaller first step would hardly move t.
constexpr double kMinInitialStepUlps = 100;

void RequireFiniteState(const Vector12d& chi, double t) {
  if (!chi.allFinite()) throw InvalidParameter("plant.chi0", "state must be finite");
  if (!std::isfinite(t)) throw InvalidParameter("plant.t0", "time must be finite");
}

}  // namespace

struct CvodePlant::Impl {
  Impl(const PlatformModel& model_in, const PlantOptions& options_in, const Vector12d& chi0,
       double t0)
      : model(model_in), options(options_in), state(chi0), time(t0) {
    options.Validate();
    RequireFiniteState(chi0, t0);
    SUNContext raw_ctx = nullptr;
    // MPI-enabled build: the first argument is a communicator; none is used.
    if (SUNContext_Create(nullptr, &raw_ctx) != 0) Fail("SUNContext_Create");
    ctx.reset(raw_ctx);
    y.reset(N_VNew_Serial(state::kPlantSize, ctx.get()));
    if (!y) Fail("N_VNew_Serial");
    cvode::UseFixedSizeVectorOps(y.get());  // before CVodeInit clones it
    y_data = N_VGetArrayPointer(y.get());
    YMap() = chi0;

    const bool bdf = options.method == PlantOptions::Method::kBdf;
    cvode.reset(CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx.get()));
    if (!cvode) Fail("CVodeCreate");
    // Before anything else can fail: CVODE's messages go to the status, not stderr.
    Check(CVodeSetErrHandlerFn(cvode.get(), &Impl::ErrorHandler, this), "CVodeSetErrHandlerFn");
    Check(CVodeInit(cvode.get(), &Impl::Rhs, t0, y.get()), "CVodeInit");
    Check(CVodeSetUserData(cvode.get(), this), "CVodeSetUserData");
    Check(CVodeSStolerances(cvode.get(), options.rtol, options.atol), "CVodeSStolerances");
    Check(CVodeSetMaxNumSteps(cvode.get(), options.max_steps), "CVodeSetMaxNumSteps");
    if (bdf) {
      // Newton on the dense 12×12 system with the exact Jacobian (EvalJacobian),
      // solved directly by LU (NewNewtonSolver).
      matrix.reset(cvode::NewNewtonMatrix(ctx.get()));
      if (!matrix) Fail("NewNewtonMatrix");
      linear_solver.reset(cvode::NewNewtonSolver(ctx.get()));
      if (!linear_solver) Fail("NewNewtonSolver");
      Check(CVodeSetLinearSolver(cvode.get(), linear_solver.get(), matrix.get()),
            "CVodeSetLinearSolver");
      Check(CVodeSetJacFn(cvode.get(), &Impl::Jacobian), "CVodeSetJacFn");
    } else {
      // Plain fixed-point (no Anderson acceleration): Adams needs no Jacobian.
      nonlinear_solver.reset(SUNNonlinSol_FixedPoint(y.get(), 0, ctx.get()));
      if (!nonlinear_solver) Fail("SUNNonlinSol_FixedPoint");
      Check(CVodeSetNonlinearSolver(cvode.get(), nonlinear_solver.get()),
            "CVodeSetNonlinearSolver");
    }
  }

  // Setup failures are not numerical events of a run: they throw.
  [[noreturn]] void Fail(const std::string& what) const {
    throw std::runtime_error("CvodePlant: " + what + " failed" +
                             (message.empty() ? "" : ": " + message));
  }
  void Check(int flag, const char* what) const {
    if (flag < 0) Fail(std::string(what) + " (" + FlagName(flag) + ")");
  }

  Eigen::Map<Vector12d> YMap() { return Eigen::Map<Vector12d>(y_data); }

  static int Rhs(sunrealtype t, N_Vector y_in, N_Vector ydot, void* user_data) {
    return static_cast<Impl*>(user_data)->EvalRhs(t, N_VGetArrayPointer(y_in),
                                                  N_VGetArrayPointer(ydot));
  }

  // The load f(t), r(t) frozen at the last instant of the current piece (see
  // Advance), for the right-hand side and its Jacobian. Returns kRhsOk or the
  // CVODE code to return; never lets an exception cross into CVODE's C code.
  int EvalLoad(double t, Vector3d* f, Vector3d* r) {
    const double t_load = std::min(t, piece_last);
    try {
      *f = load->force(t_load);
      *r = load->point(t_load);
    } catch (...) {
      pending_exception = std::current_exception();
      return kRhsUnrecoverable;
    }
    // No step size will make a non-finite input finite: stop.
    if (!u_finite || !f->allFinite() || !r->allFinite()) {
      non_finite_input = true;
      return kRhsUnrecoverable;
    }
    return kRhsOk;
  }

  // χ̇ at (t, y).
  int EvalRhs(double t, const double* y_in, double* ydot) {
    const Eigen::Map<const Vector12d> chi(y_in);
    // A non-finite trial state comes from a step too large (e.g. near the
    // θy = ±90° singularity of E(θ)): let CVODE retry with a smaller one.
    if (!chi.allFinite()) return kRhsRecoverable;
    Vector3d f, r;
    if (const int flag = EvalLoad(t, &f, &r); flag != kRhsOk) return flag;
    Eigen::Map<Vector12d> chi_dot(ydot);
    chi_dot = CalcStateDerivative(model, Vector12d(chi), lagged ? input.At(t) : u, f, r);
    return chi_dot.allFinite() ? kRhsOk : kRhsRecoverable;
  }

  static int Jacobian(sunrealtype t, N_Vector y_in, N_Vector /*fy*/, SUNMatrix jac, void* user_data,
                      N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
    return static_cast<Impl*>(user_data)->EvalJacobian(t, N_VGetArrayPointer(y_in),
                                                       &NewtonMatrixOf(jac));
  }

  // ∂χ̇/∂χ at (t, y), exact (CalcClosedFormJ_chidot_x): CVODE's difference
  // quotients would cost 12 χ̇ evaluations and carry O(√eps) relative errors
  // into the Newton matrix.
  int EvalJacobian(double t, const double* y_in, Matrix12d* jac) {
    const Eigen::Map<const Vector12d> chi(y_in);
    if (!chi.allFinite()) return kRhsRecoverable;
    Vector3d f, r;
    if (const int flag = EvalLoad(t, &f, &r); flag != kRhsOk) return flag;
    *jac = CalcClosedFormJ_chidot_x(model, Vector12d(chi), lagged ? input.At(t) : u, f, r)
               .leftCols<state::kPlantSize>();
    return jac->allFinite() ? kRhsOk : kRhsRecoverable;
  }

  // Keeps CVODE's error message for the status. Warnings (error_code > 0,
  // e.g. "t + h = t") are dropped: if they matter, a failure follows.
  static void ErrorHandler(int error_code, const char* module, const char* function, char* msg,
                           void* user_data) {
    if (error_code >= 0) return;
    auto* impl = static_cast<Impl*>(user_data);
    impl->message.assign(module != nullptr ? module : "CVODE");
    impl->message.append(" ").append(function != nullptr ? function : "?").append(": ");
    impl->message.append(msg != nullptr ? msg : "");
  }

  IntegratorCounters ReadCounters() const {
    IntegratorCounters c;
    void* mem = cvode.get();
    long value = 0;
    CVodeGetNumSteps(mem, &c.steps);
    CVodeGetNumRhsEvals(mem, &c.rhs_evals);
    CVodeGetNumErrTestFails(mem, &c.error_test_fails);
    CVodeGetNumNonlinSolvIters(mem, &c.nonlinear_iterations);
    CVodeGetNumNonlinSolvConvFails(mem, &c.nonlinear_conv_fails);
    CVodeGetNumLinSolvSetups(mem, &c.linear_solver_setups);
    if (options.method == PlantOptions::Method::kBdf) {
      CVodeGetNumJacEvals(mem, &c.jacobian_evals);
      if (CVodeGetNumLinRhsEvals(mem, &value) >= 0) c.rhs_evals += value;
    }
    return c;
  }

  // A failure: "FLAG_NAME: CVODE's message" (flag_name: CVODE's name of its
  // return flag, or NON_FINITE_STATE when the state stopped being finite).
  Status Failure(const std::string& flag_name, double t_reached) const {
    Status status{StopReason::kPlant, t_reached, flag_name + ": " + message};
    if (non_finite_input) status.message += " [plant: non-finite u, f or r]";
    return status;
  }

  // The first step of the piece [a, b) for CVodeSetInitStep; 0 asks CVODE to
  // estimate it (cvHin), as for a piece too short for a small step.
  double InitialStep(double a, double b) const {
    if (options.initial_step == PlantOptions::InitialStep::kAuto) return 0;
    constexpr double kEps = std::numeric_limits<double>::epsilon();
    const double h0 = PlantOptions::kInitialStepFraction * (b - a);
    return h0 >= kMinInitialStepUlps * kEps * std::max(std::abs(a), std::abs(b)) ? h0 : 0;
  }

  // Integrates the piece [a, b) (a == time) under the current u and load.
  Status IntegratePiece(double a, double b) {
    message.clear();
    non_finite_input = false;
    piece_last = std::nextafter(b, a);
    constexpr double kEps = std::numeric_limits<double>::epsilon();
    if (b - a <= kMinPieceUlps * kEps * std::max(std::abs(a), std::abs(b))) {
      Vector12d chi_dot;
      if (EvalRhs(a, state.data(), chi_dot.data()) != kRhsOk) {
        if (pending_exception) std::rethrow_exception(std::exchange(pending_exception, nullptr));
        message = "plant: right-hand side failed on a sub-ulp piece";
        return Failure(FlagName(CV_RHSFUNC_FAIL), a);
      }
      const Vector12d next = state + (b - a) * chi_dot;
      if (!next.allFinite()) return Failure("NON_FINITE_STATE", a);
      state = next;
      time = b;
      return Status{StopReason::kNone, b, {}};
    }

    YMap() = state;
    // CVodeReInit zeroes CVODE's counters: bank them first.
    totals += ReadCounters();
    int flag = CVodeReInit(cvode.get(), a, y.get());
    ++totals.reinits;
    // The stop time outlives ReInit and there is no way to clear it: set it
    // for every piece so CVODE never steps (or evaluates χ̇) beyond b.
    if (flag >= 0) flag = CVodeSetStopTime(cvode.get(), b);
    // The initial step outlives ReInit too: set it (or 0, estimate) every piece.
    if (flag >= 0) flag = CVodeSetInitStep(cvode.get(), InitialStep(a, b));
    sunrealtype t_reached = a;
    if (flag >= 0) flag = CVode(cvode.get(), b, y.get(), &t_reached, CV_NORMAL);
    if (pending_exception) std::rethrow_exception(std::exchange(pending_exception, nullptr));

    const bool finite = YMap().allFinite();
    if (flag < 0) {
      // CVODE returns the last state it reached; keep it if it is usable.
      if (finite) {
        state = YMap();
        time = t_reached;
      }
      return Failure(FlagName(flag), t_reached);
    }
    if (!finite) {
      message = "plant: CVODE returned a non-finite state";
      return Failure("NON_FINITE_STATE", t_reached);
    }
    state = YMap();
    time = b;  // exactly b: CVODE stops at tstop, never at a rounded time
    return Status{StopReason::kNone, b, {}};
  }

  // Declaration order is destruction order reversed: CVODE memory goes first,
  // the context it was created in goes last.
  const PlatformModel model;
  PlantOptions options;
  Vector12d state;
  double time;
  IntegratorCounters totals;

  // Inputs of the current Advance call, read by the RHS. `load` points to the
  // caller's object only for the duration of the call.
  Vector6d u = Vector6d::Zero();
  LaggedInput input;    // the lagged forces u(t) when `lagged` (u is then input.u_cmd)
  bool lagged = false;  // τ > 0: the RHS evaluates input.At(t) instead of u
  bool u_finite = true;
  const ExternalLoad* load = nullptr;
  double piece_last = 0;  // nextafter(b, a): the last instant of the piece
  bool non_finite_input = false;
  std::exception_ptr pending_exception;
  std::string message;

  cvode::ContextPtr ctx;
  cvode::VectorPtr y;
  double* y_data = nullptr;
  cvode::MatrixPtr matrix;
  cvode::LinearSolverPtr linear_solver;
  cvode::NonlinearSolverPtr nonlinear_solver;
  cvode::CvodePtr cvode;
};

CvodePlant::CvodePlant(const PlatformModel& model, const PlantOptions& options,
                       const Vector12d& chi0, double t0)
    : impl_(std::make_unique<Impl>(model, options, chi0, t0)) {}

CvodePlant::~CvodePlant() = default;
CvodePlant::CvodePlant(CvodePlant&&) noexcept = default;
CvodePlant& CvodePlant::operator=(CvodePlant&&) noexcept = default;

Status CvodePlant::Advance(double t1, const Vector6d& u, const ExternalLoad& load) {
  return Advance(t1, LaggedInput{u, u, impl_->time, 0.0}, load);
}

Status CvodePlant::Advance(double t1, const LaggedInput& input, const ExternalLoad& load) {
  Impl& impl = *impl_;
  if (!(std::isfinite(t1) && t1 >= impl.time)) {
    throw std::invalid_argument("CvodePlant::Advance: t1 = " + FormatNumber(t1) +
                                " must be finite and >= time() = " + FormatNumber(impl.time));
  }
  if (!load.force || !load.point) {
    throw std::invalid_argument("CvodePlant::Advance: load.force and load.point must be set");
  }
  if (t1 == impl.time) return Status{StopReason::kNone, t1, {}};

  impl.u = input.u_cmd;
  impl.input = input;
  impl.lagged = input.time_constant > 0;
  impl.u_finite = input.u_cmd.allFinite() && (!impl.lagged || input.u_start.allFinite());
  impl.load = &load;
  // Never leave a dangling pointer to the caller's load, whatever happens.
  struct LoadReset {
    Impl& impl;
    ~LoadReset() { impl.load = nullptr; }
  } load_reset{impl};

  // Pieces [a, b) between the discontinuities strictly inside (time, t1).
  const std::vector<double>& jumps = load.discontinuities;
  auto next_jump = std::upper_bound(jumps.begin(), jumps.end(), impl.time);
  double a = impl.time;
  while (true) {
    while (next_jump != jumps.end() && *next_jump <= a) ++next_jump;  // repeated entries
    const double b = (next_jump != jumps.end() && *next_jump < t1) ? *next_jump : t1;
    Status status = impl.IntegratePiece(a, b);
    if (!status.ok() || b == t1) return status;
    a = b;
  }
}

void CvodePlant::Reset(const Vector12d& chi, double t) {
  RequireFiniteState(chi, t);
  impl_->state = chi;
  impl_->time = t;
}

const Vector12d& CvodePlant::state() const { return impl_->state; }
double CvodePlant::time() const { return impl_->time; }
const PlantOptions& CvodePlant::options() const { return impl_->options; }
const PlatformModel& CvodePlant::model() const { return impl_->model; }

IntegratorCounters CvodePlant::counters() const {
  IntegratorCounters c = impl_->ReadCounters();  // since the last ReInit (reinits 0)
  c += impl_->totals;
  return c;
}

}  // namespace stewart
