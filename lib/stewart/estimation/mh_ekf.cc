#include "stewart/estimation/mh_ekf.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "stewart/estimation/jacobian_products.h"
#include "stewart/estimation/small_products.h"
#include "stewart/model/linearization.h"
#include "stewart/model/augmented_model.h"
#include "stewart/model/dynamics.h"
#include "stewart/model/kinematics.h"

namespace stewart {
namespace {

constexpr int kMotion = state::kPlantSize;  // 12
constexpr int kFull = state::kFilterSize;   // 18
static_assert(kFull <= kMaxHypothesisStates, "the moments hold the 18 states");

HypothesisMoments EmptyMoments() {
  HypothesisMoments m;
  m.x = HypothesisMoments::Vector::Zero(kFull);
  m.P = HypothesisMoments::Matrix::Zero(kFull, kFull);
  m.carried = HypothesisMoments::Flags::Constant(kFull, false);
  return m;
}

// G = ∂χ/∂f of a force held over the last τ seconds, at (χ, u, r):
// ∫₀^τ e^{As} ds ∂χ̇/∂f ≈ (τ + Aτ²/2 + A²τ³/6) ∂χ̇/∂f, A = ∂χ̇/∂χ.
// With `rate`, the derivative dG/dτ = e^{Aτ} ∂χ̇/∂f ≈ (I + Aτ + A²τ²/2) ∂χ̇/∂f.
Eigen::Matrix<double, kMotion, 3> LagSensitivity(const PlatformModel& model, const Vector12d& chi,
                                                 const Vector6d& u, const Vector3d& r, double tau,
                                                 Eigen::Matrix<double, kMotion, 3>* rate = nullptr) {
  const Matrix12x18d J_chidot_x = CalcClosedFormJ_chidot_x(model, chi, u, Vector3d::Zero(), r);
  const Matrix12d A = J_chidot_x.leftCols<kMotion>();
  using Motion3 = Eigen::Matrix<double, kMotion, 3>;
  // The series applied to the three columns of ∂χ̇/∂f, A (A J) rather than
  // (A A) J (issue #16: LagSensitivity 16.1 k → 9.5 k instructions a sample of mh-ekf).
  const Motion3 J = J_chidot_x.middleCols<3>(state::kForce);  // ∂χ̇/∂f
  // Column by column (small_products.h): A * J at 12×12×3 is past Eigen's
  // coefficient-based threshold and went through its blocked GEMM.
  const Motion3 AJ = internal::ProductByColumns(A, J);
  const Motion3 AAJ = internal::ProductByColumns(A, AJ);
  if (rate != nullptr) *rate = J + AJ * tau + AAJ * (tau * tau / 2);
  return J * tau + AJ * (tau * tau / 2) + AAJ * (tau * tau * tau / 6);
}

// H0: no force. Carries the motion states only.
class NoForceHypothesis : public Hypothesis<Vector6d, Vector9d> {
 public:
  NoForceHypothesis(MotionEkf ekf, const PlatformModel& model, double lag)
      : ekf_(std::move(ekf)), model_(model), lag_(lag), last_u_(CalcOperatingPoint(model).u0) {}

  bool Predict(const Vector6d& u, double dt) override {
    last_u_ = u;
    return ekf_.Predict(u, dt);
  }

  HypothesisUpdate Update(const Vector9d& y) override {
    const auto result = ekf_.Update(y.head<kLegs>());
    nis_ = result.nis;
    leg_innovation_ = result.innovation.cwiseAbs().maxCoeff();
    HypothesisUpdate out;
    out.ok = result.status.ok();
    if (out.ok) out.log_likelihood = LogGaussian<kLegs>(result.innovation, result.innovation_covariance);
    return out;
  }

  HypothesisMoments Moments() const override {
    HypothesisMoments m = EmptyMoments();
    m.x.head<kMotion>() = ekf_.state();
    m.P.topLeftCorner<kMotion, kMotion>() = ekf_.covariance();
    m.carried.head<kMotion>().setConstant(true);
    return m;
  }

  // The motion block of any source: H0 carries nothing the source could
  // lack. From a source with a force, the release jump: had the force
  // stopped τ = onset_lag ago, the motion would differ by −G f, so
  // χ' = χ − G f (a linear map of the source's Gaussian, doc/model.md).
  HypothesisMoments Augment(const HypothesisMoments& source) const override {
    HypothesisMoments m = EmptyMoments();
    m.x.head<kMotion>() = source.x.head<kMotion>();
    m.P.topLeftCorner<kMotion, kMotion>() = source.P.topLeftCorner<kMotion, kMotion>();
    if (source.carried.segment<3>(state::kForce).all() && lag_ > 0) {
      Eigen::Matrix<double, kMotion, 3> dG;
      const Eigen::Matrix<double, kMotion, 3> G =
          LagSensitivity(model_, source.x.head<kMotion>(), last_u_,
                         source.x.segment<3>(state::kPoint), lag_, &dG);
      const Eigen::Matrix<double, kMotion, 3> P_xf = source.P.block<kMotion, 3>(0, state::kForce);
      const Matrix3d P_ff = source.P.block<3, 3>(state::kForce, state::kForce);
      m.x.head<kMotion>() -= G * source.x.segment<3>(state::kForce);
      Matrix12d P = source.P.topLeftCorner<kMotion, kMotion>();
      const Matrix12d G_Pxf = internal::ProductByColumns(G, P_xf.transpose());  // G P_fx
      const Eigen::Matrix<double, kMotion, 3> G_Pff = internal::ProductByColumns(G, P_ff);
      P += -G_Pxf - G_Pxf.transpose() + internal::ProductByColumns(G_Pff, G.transpose());
      // The release time is known to about τ: χ' varies by dG/dτ f δτ.
      const Vector12d spread = dG * source.x.segment<3>(state::kForce) * lag_;
      P += spread * spread.transpose();
      m.P.topLeftCorner<kMotion, kMotion>() = 0.5 * (P + P.transpose());
    }
    m.carried.head<kMotion>().setConstant(true);
    return m;
  }

  void Reset(const HypothesisMoments& m) override {
    ekf_.set_state(m.x.head<kMotion>());
    ekf_.set_covariance(m.P.topLeftCorner<kMotion, kMotion>());
  }

  const MotionEkf& filter() const { return ekf_; }
  double nis() const { return nis_; }
  double leg_innovation() const { return leg_innovation_; }

 private:
  MotionEkf ekf_;
  PlatformModel model_;
  double lag_;
  Vector6d last_u_;
  double nis_ = 0;
  double leg_innovation_ = 0;
};

// H1: force. The paper's 18 states; seeded with f ~ N(0, σ_on²) and r from
// the latest measured point (its prior on an unmeasured axis).
class ForceHypothesis : public Hypothesis<Vector6d, Vector9d> {
 public:
  ForceHypothesis(PlatformEkf ekf, const EstimatorOptions& estimator, const SensorOptions& sensors,
                  const Vector9d& y0)
      : ekf_(std::move(ekf)),
        point_axes_(sensors.point_axes),
        point_bound_(estimator.unmeasured_point_std),
        onset_std_(estimator.mh.onset_force_std),
        onset_lag_(estimator.mh.onset_lag),
        point_var_(CalcMeasurementNoiseCovariance(sensors)(measurement::kPoint, measurement::kPoint)),
        last_point_(FilterInput(y0, sensors.point_axes).segment<3>(measurement::kPoint)),
        last_u_(CalcOperatingPoint(ekf_.model().platform()).u0) {}

  bool Predict(const Vector6d& u, double dt) override {
    last_u_ = u;
    if (!ekf_.Predict(u, dt)) return false;
    BoundUnmeasuredPoint(point_axes_, point_bound_, &ekf_);
    return true;
  }

  HypothesisUpdate Update(const Vector9d& y) override {
    PlatformEkf::UpdateResult result;
    last_update_ = EkfEstimator::UpdateFilter(&ekf_, y, &result);
    const Vector3d point = FilterInput(y, point_axes_).segment<3>(measurement::kPoint);
    if (point.allFinite()) last_point_ = point;
    HypothesisUpdate out;
    out.ok = result.status.ok();
    // Compared on the leg lengths: the point reading says nothing about
    // whether a force acts, and H0 has no point state (doc/model.md).
    if (out.ok) {
      out.log_likelihood = LogGaussian<kLegs>(
          result.innovation.head<kLegs>(),
          result.innovation_covariance.topLeftCorner<kLegs, kLegs>().eval());
    }
    return out;
  }

  HypothesisMoments Moments() const override {
    HypothesisMoments m;
    m.x = ekf_.state();
    m.P = ekf_.covariance();
    m.carried = HypothesisMoments::Flags::Constant(kFull, true);
    return m;
  }

  HypothesisMoments Augment(const HypothesisMoments& source) const override {
    HypothesisMoments m = source;
    for (int i = 0; i < kFull; ++i) {
      if (source.carried(i)) continue;
      m.x(i) = 0;
      m.P.row(i).setZero();
      m.P.col(i).setZero();
      if (i >= state::kForce && i < state::kForce + 3) {
        m.P(i, i) = onset_std_ * onset_std_;
      } else {
        const int a = i - state::kPoint;
        m.x(i) = point_axes_[a] ? last_point_(a) : 0.0;
        m.P(i, i) = point_axes_[a] ? point_var_ : point_bound_ * point_bound_;
      }
    }
    m.carried.setConstant(true);
    if (!source.carried.segment<3>(state::kForce).any() && onset_lag_ > 0) {
      // The jump prior: a force f ~ N(0, σ_on²) that started τ = onset_lag
      // ago has moved the motion states by G f, G = ∫₀^τ e^{As} ds ∂χ̇/∂f
      // ≈ (τ + Aτ²/2 + A²τ³/6) ∂χ̇/∂f, which the source (no force) did not
      // follow: P_χχ += G σ² Gᵀ, P_χf = G σ² (doc/model.md).
      const Eigen::Matrix<double, kMotion, 3> G =
          LagSensitivity(ekf_.model().platform(), m.x.head<kMotion>(), last_u_,
                         m.x.segment<3>(state::kPoint), onset_lag_);
      const double var = onset_std_ * onset_std_;
      m.P.topLeftCorner<kMotion, kMotion>() += var * internal::ProductByColumns(G, G.transpose());
      m.P.block<kMotion, 3>(0, state::kForce) = var * G;
      m.P.block<3, kMotion>(state::kForce, 0) = var * G.transpose();
    }
    return m;
  }

  // The seeds are positive semi-definite by construction: Augment's are
  // T diag(P_χχ, σ_on² I, the point's variances) Tᵀ with T = [I G; 0 I]
  // (or a copy of a filter's covariance), kImm's mixtures are sums of such
  // with weights ≥ 0 and outer products; and UpdateFilter factors P⁺ after
  // every update, stopping the run if it is not positive definite. So the
  // reset does not factorise P again (ExtendedKalmanFilter::Restart).
  void Reset(const HypothesisMoments& m) override {
    ekf_.Restart(m.x, m.P);
    if (shared_ != nullptr) shared_->next_point = m.x.segment<3>(state::kPoint);
  }

  /// H0's predictions for this hypothesis's, when re-seeded without a
  /// force (ZeroForcePrediction).
  void ShareZeroForcePrediction(std::shared_ptr<ZeroForcePrediction> shared) {
    shared_ = shared;
    ekf_.mutable_model().set_shared_prediction(std::move(shared));
  }

  const PlatformEkf& filter() const { return ekf_; }
  const EstimatorUpdate& last_update() const { return last_update_; }

 private:
  PlatformEkf ekf_;
  std::array<bool, 3> point_axes_;
  double point_bound_, onset_std_, onset_lag_, point_var_;
  Vector3d last_point_;
  Vector6d last_u_;
  EstimatorUpdate last_update_;
  std::shared_ptr<ZeroForcePrediction> shared_;
};

double SwitchProbability(const char* field, double rate, double dt) {
  const double p = rate * dt;
  if (!(p <= 1)) {
    throw InvalidParameter(field, "times the sample period must be <= 1, got " + std::to_string(p));
  }
  return p;
}

MultipleModelFilter<Vector6d, Vector9d> MakeBank(const PlatformModel& model,
                                                 const EstimatorOptions& estimator,
                                                 const SensorOptions& sensors, const Vector9d& y0,
                                                 double dt, const Vector12d* initial_motion) {
  estimator.Validate();
  const double p_on = SwitchProbability("estimator.mh.onset_rate", estimator.mh.onset_rate, dt);
  const double p_off = SwitchProbability("estimator.mh.release_rate", estimator.mh.release_rate, dt);
  auto motion = MakeMotionEkf(model, estimator, sensors);
  if (initial_motion != nullptr) motion.set_state(*initial_motion);
  auto shared = std::make_shared<ZeroForcePrediction>();
  motion.mutable_model().set_shared_prediction(shared);
  auto h0 = std::make_unique<NoForceHypothesis>(std::move(motion), model, estimator.mh.onset_lag);
  auto h1 = std::make_unique<ForceHypothesis>(MakePlatformEkf(model, estimator, sensors, y0),
                                              estimator, sensors, y0);
  h1->ShareZeroForcePrediction(shared);
  h1->Reset(h1->Augment(h0->Moments()));  // H1 starts as a seed of H0
  std::vector<std::unique_ptr<Hypothesis<Vector6d, Vector9d>>> bank;
  bank.push_back(std::move(h0));
  bank.push_back(std::move(h1));
  Eigen::Matrix2d transition;
  transition << 1 - p_on, p_on, p_off, 1 - p_off;
  const Eigen::Vector2d initial(1 - p_on, p_on);
  const Mixing mixing = estimator.mh.mixing == EstimatorOptions::MultipleHypothesis::Mixing::kImm
                            ? Mixing::kImm
                            : Mixing::kPrune;
  return MultipleModelFilter<Vector6d, Vector9d>(std::move(bank), transition, initial, mixing);
}

}  // namespace

MotionFilterModel::MotionFilterModel(const PlatformModel& model, int prediction_substeps)
    : model_(model), substeps_(prediction_substeps) {
  CheckPredictionSubsteps(prediction_substeps);
}

Vector12d MotionFilterModel::Predict(const Vector12d& x, const Vector6d& u, double dt,
                                     Matrix12d* Phi) const {
  if (!std::isfinite(dt) || !(dt > 0)) {
    throw std::invalid_argument("MotionFilterModel::Predict: dt must be finite and > 0");
  }
  // χ̇ with f = r = 0: the evaluation the EKF's CalcAugmentedStateDerivative
  // makes of its motion block, without the 18-state vectors around it.
  auto derivative = [&](const Vector12d& chi) {
    return CalcStateDerivative(model_, chi, u, Vector3d::Zero(), Vector3d::Zero());
  };
  Matrix12x18d M;
  Matrix12d series, series_M11;
  if (Phi != nullptr) {
    // ∂χ̇/∂x at f = 0 and r = H1's point when shared (its columns of χ do not
    // depend on r at f = 0: ZeroForcePrediction), else r = 0.
    const Vector3d r = shared_ != nullptr ? shared_->next_point : Vector3d::Zero();
    M = CalcClosedFormJ_chidot_x(model_, x, u, Vector3d::Zero(), r) * dt;
    // The series of PlatformFilterModel::Predict with M = M₁₁ (jacobian_products.h).
    const Matrix12d M11 = M.leftCols<kMotion>();
    series = internal::MotionSeries(M11);
    series_M11 = internal::TimesMotionJacobian(series, M11);
    Phi->setIdentity();
    *Phi += series_M11;
  }
  const double h = dt / substeps_;
  Vector12d x_end = x;
  for (int n = 0; n < substeps_; ++n) {
    const Vector12d k1 = derivative(x_end);
    const Vector12d k2 = derivative(x_end + 0.5 * h * k1);
    const Vector12d k3 = derivative(x_end + 0.5 * h * k2);
    const Vector12d k4 = derivative(x_end + h * k3);
    x_end += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  if (Phi != nullptr && shared_ != nullptr) {
    ZeroForcePrediction& share = *shared_;
    share.chi = x;
    share.u = u;
    share.dt = dt;
    share.substeps = substeps_;
    share.point = share.next_point;
    share.chi_end = x_end;
    share.M = M;
    share.series = series;
    share.series_M11 = series_M11;
    share.valid = true;
  }
  return x_end;
}

Vector6d MotionFilterModel::Measure(const Vector12d& x, Matrix6x12d* H) const {
  if (H == nullptr) return CalcLegLengths(model_, x.head<6>());
  Matrix6d J_l;
  const Vector6d l = CalcLegLengthsAndJacobian(model_, x.head<6>(), &J_l);
  H->setZero();
  H->leftCols<6>() = J_l;
  return l;
}

MotionEkf MakeMotionEkf(const PlatformModel& model, const EstimatorOptions& estimator,
                        const SensorOptions& sensors) {
  estimator.Validate();
  sensors.Validate();
  Vector12d x0 = Vector12d::Zero();
  x0.head<6>() = model.home();
  return MotionEkf(MotionFilterModel(model, estimator.prediction_substeps), x0,
                   CalcInitialCovariance(estimator, sensors).topLeftCorner<kMotion, kMotion>(),
                   CalcProcessNoiseCovariance(estimator).topLeftCorner<kMotion, kMotion>(),
                   CalcMeasurementNoiseCovariance(sensors).topLeftCorner<kLegs, kLegs>());
}

MhEkfEstimator::MhEkfEstimator(const PlatformModel& model, const EstimatorOptions& estimator,
                               const SensorOptions& sensors, const Vector9d& y0,
                               double sample_period, const Vector12d* initial_motion)
    : bank_(MakeBank(model, estimator, sensors, y0, sample_period, initial_motion)) {
  Compose();
}

Status MhEkfEstimator::Predict(const Vector6d& u, double dt) {
  if (!bank_.Predict(u, dt)) return EkfEstimator::PredictionFailure();
  Compose();
  return {};
}

EstimatorUpdate MhEkfEstimator::Update(const Vector9d& y) {
  EstimatorUpdate out;
  if (!bank_.Update(y)) {
    out.status = {StopReason::kFilter, 0,
                  "the filter update failed (innovation covariance not positive definite or "
                  "non-finite values)"};
    return out;
  }
  const int best = bank_.most_probable();
  if (best == kForce) {
    // Its motion factor is the composed covariance's (Compose: P = H1's).
    out = static_cast<const ForceHypothesis&>(bank_.hypothesis(kForce)).last_update();
  } else {
    const auto& h0 = static_cast<const NoForceHypothesis&>(bank_.hypothesis(kNoForce));
    out.nis = h0.nis();
    out.nis_dof = kLegs;
    out.leg_innovation = h0.leg_innovation();
    // The check's factor is the composed covariance's motion block's
    // (Compose: H0's P), for the NEES (issue #16: no second factorisation).
    Matrix12d L = h0.filter().covariance();
    if (FactorCholeskyInPlace(&L)) {
      out.motion_factor = L;
    } else {
      out.status = {StopReason::kFilter, 0, "the filter covariance lost positive definiteness"};
    }
  }
  Compose();
  return out;
}

void MhEkfEstimator::Compose() {
  const auto& h1 = static_cast<const ForceHypothesis&>(bank_.hypothesis(kForce)).filter();
  if (bank_.most_probable() == kForce) {
    x_ = h1.state();
    P_ = h1.covariance();
    return;
  }
  const auto& h0 = static_cast<const NoForceHypothesis&>(bank_.hypothesis(kNoForce)).filter();
  x_.setZero();
  P_.setZero();
  x_.head<kMotion>() = h0.state();
  P_.topLeftCorner<kMotion, kMotion>() = h0.covariance();
  x_.segment<3>(state::kPoint) = h1.state().segment<3>(state::kPoint);
  P_.block<3, 3>(state::kPoint, state::kPoint) =
      h1.covariance().block<3, 3>(state::kPoint, state::kPoint);
}

EstimatorDiagnostics MhEkfEstimator::diagnostics() const {
  EstimatorDiagnostics d;
  d.mode_probability = bank_.probabilities();
  return d;
}

}  // namespace stewart
