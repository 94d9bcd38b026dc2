#include "stewart/estimation/mh_ekf.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "stewart/common/small_products.h"
#include "stewart/estimation/quantisation_floor.h"
#include "stewart/model/augmented_model.h"
#include "stewart/model/linearization.h"

namespace stewart {
namespace {

constexpr int kMotion = state::kPlantSize;  // 12
constexpr int kFull = state::kFilterSize;   // 18
// The common space of the hypotheses: [q; q̇; f; r] (18), and with
// estimator.bias the bias force b after them (21).
constexpr int kBias = kFull;
constexpr int kWithBias = kFull + 3;
static_assert(kWithBias <= kMaxHypothesisStates, "the moments hold the 21 states");

HypothesisMoments EmptyMoments(int size) {
  HypothesisMoments m;
  m.x = HypothesisMoments::Vector::Zero(size);
  m.P = HypothesisMoments::Matrix::Zero(size, size);
  m.carried = HypothesisMoments::Flags::Constant(size, false);
  return m;
}

// G = ∂χ/∂f of a force held over the last τ seconds, at (χ, u, r):
// ∫₀^τ e^{As} ds ∂χ̇/∂f ≈ (τ + Aτ²/2 + A²τ³/6) ∂χ̇/∂f, A = ∂χ̇/∂χ.
// With `rate`, the derivative dG/dτ = e^{Aτ} ∂χ̇/∂f ≈ (I + Aτ + A²τ²/2) ∂χ̇/∂f.
Eigen::Matrix<double, kMotion, 3> LagSensitivity(
    const PlatformModel& model, const Vector12d& chi, const Vector6d& u, const Vector3d& r,
    double tau, Eigen::Matrix<double, kMotion, 3>* rate = nullptr) {
  const Matrix12x18d J_chidot_x = CalcClosedFormJ_chidot_x(model, chi, u, Vector3d::Zero(), r);
  const Matrix12d A = J_chidot_x.leftCols<kMotion>();
  using Motion3 = Eigen::Matrix<double, kMotion, 3>;
  // The series applied to the three columns of ∂χ̇/∂f, A (A J) rather than
  // (A A) J: two 12×12×3 products instead of a 12×12×12 one.
  const Motion3 J = J_chidot_x.middleCols<3>(state::kForce);  // ∂χ̇/∂f
  // Column by column (common/small_products.h): A * J at 12×12×3 is past Eigen's
  // coefficient-based threshold and went through its blocked GEMM.
  const Motion3 AJ = internal::ProductByColumns(A, J);
  const Motion3 AAJ = internal::ProductByColumns(A, AJ);
  if (rate != nullptr) *rate = J + AJ * tau + AAJ * (tau * tau / 2);
  return J * tau + AJ * (tau * tau / 2) + AAJ * (tau * tau * tau / 6);
}

// The update of a platform hypothesis's filter with y (NaN where
// unmeasured): EkfEstimator's, with the pose covariance floored at
// `leg_floor` m² along each leg (FloorLegVariance; 0: none) before the
// checks of the closed loop.
template <class Filter>
EstimatorUpdate UpdateHypothesisFilter(Filter* ekf, const Vector9d& y, double leg_floor,
                                       typename Filter::UpdateResult* result) {
  *result = ekf->Update(FilterInput(y, ekf->model().point_axes()));
  if (result->status.ok()) FloorFilterLegVariance(ekf->model().platform(), leg_floor, ekf);
  return EkfEstimator::UpdateOutcome(result->status, result->nis, result->innovation,
                                     ekf->model().measured_point_axes(), ekf->covariance());
}

// The hypothesis update of a platform filter's update, compared on the leg
// lengths: the point reading says nothing about whether a force acts, and
// the no-force hypothesis has no point state (doc/model.md).
template <class Result>
HypothesisUpdate LegLikelihood(const Result& result) {
  HypothesisUpdate out;
  out.ok = result.status.ok();
  if (out.ok) {
    const auto& S = result.innovation_covariance;
    out.log_likelihood = LogGaussian<kLegs>(result.innovation.template head<kLegs>(),
                                            S.template topLeftCorner<kLegs, kLegs>().eval());
  }
  return out;
}

// H0's seed from any source, in a common space of `size` states: the
// motion block. From a source with a force, the release jump: had the force
// stopped τ = lag ago, the motion would differ by −G f, so χ' = χ − G f (a
// linear map of the source's Gaussian, doc/model.md), at the input u last
// held.
HypothesisMoments ReleaseSeed(const PlatformModel& model, const Vector6d& u, double lag,
                              const HypothesisMoments& source, int size) {
  HypothesisMoments m = EmptyMoments(size);
  m.x.head<kMotion>() = source.x.head<kMotion>();
  m.P.topLeftCorner<kMotion, kMotion>() = source.P.topLeftCorner<kMotion, kMotion>();
  if (source.carried.segment<3>(state::kForce).all() && lag > 0) {
    Eigen::Matrix<double, kMotion, 3> dG;
    const Eigen::Matrix<double, kMotion, 3> G = LagSensitivity(
        model, source.x.head<kMotion>(), u, source.x.segment<3>(state::kPoint), lag, &dG);
    const Eigen::Matrix<double, kMotion, 3> P_xf = source.P.block<kMotion, 3>(0, state::kForce);
    const Matrix3d P_ff = source.P.block<3, 3>(state::kForce, state::kForce);
    m.x.head<kMotion>() -= G * source.x.segment<3>(state::kForce);
    Matrix12d P = source.P.topLeftCorner<kMotion, kMotion>();
    const Matrix12d G_Pxf = internal::ProductByColumns(G, P_xf.transpose());  // G P_fx
    const Eigen::Matrix<double, kMotion, 3> G_Pff = internal::ProductByColumns(G, P_ff);
    P += -G_Pxf - G_Pxf.transpose() + internal::ProductByColumns(G_Pff, G.transpose());
    // The release time is known to about τ: χ' varies by dG/dτ f δτ.
    const Vector12d spread = dG * source.x.segment<3>(state::kForce) * lag;
    P += spread * spread.transpose();
    m.P.topLeftCorner<kMotion, kMotion>() = 0.5 * (P + P.transpose());
  }
  m.carried.head<kMotion>().setConstant(true);
  return m;
}

// H0: no force. Carries the motion states only.
class NoForceHypothesis : public Hypothesis<Vector6d, Vector9d> {
 public:
  NoForceHypothesis(MotionEkf ekf, const PlatformModel& model, double lag, double leg_floor)
      : ekf_(std::move(ekf)),
        model_(model),
        lag_(lag),
        leg_floor_(leg_floor),
        last_u_(CalcOperatingPoint(model).u0) {}
  static constexpr int kSize = kFull;  // the common space without a bias

  bool Predict(const Vector6d& u, double dt) override {
    last_u_ = u;
    return ekf_.Predict(u, dt);
  }

  HypothesisUpdate Update(const Vector9d& y) override {
    const auto result = ekf_.Update(y.head<kLegs>());
    if (result.status.ok()) FloorFilterLegVariance(model_, leg_floor_, &ekf_);
    nis_ = result.nis;
    leg_innovation_ = result.innovation.cwiseAbs().maxCoeff();
    HypothesisUpdate out;
    out.ok = result.status.ok();
    if (out.ok)
      out.log_likelihood = LogGaussian<kLegs>(result.innovation, result.innovation_covariance);
    return out;
  }

  HypothesisMoments Moments() const override {
    HypothesisMoments m = EmptyMoments(kSize);
    m.x.head<kMotion>() = ekf_.state();
    m.P.topLeftCorner<kMotion, kMotion>() = ekf_.covariance();
    m.carried.head<kMotion>().setConstant(true);
    return m;
  }

  // The motion block of any source: H0 carries nothing the source could
  // lack (ReleaseSeed).
  HypothesisMoments Augment(const HypothesisMoments& source) const override {
    return ReleaseSeed(model_, last_u_, lag_, source, kSize);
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
  double leg_floor_;
  Vector6d last_u_;
  double nis_ = 0;
  double leg_innovation_ = 0;
};

// H0 with a bias: no push, and a bias force b at the centre of mass, a
// slow random walk (estimator.bias). Its filter is the platform's EKF with
// the point pinned at the origin (std kPinnedPointStd, no process noise, not
// measured), so that its force is b and acts at the centre of mass; in the
// common space b sits after the 18 states.
class BiasedNoForceHypothesis : public Hypothesis<Vector6d, Vector9d> {
 public:
  static constexpr double kPinnedPointStd = 1e-6;  // m: r × b < 1e-6 N·m per newton of bias

  BiasedNoForceHypothesis(PlatformHypothesisEkf ekf, const PlatformModel& model, double lag,
                          double leg_floor)
      : ekf_(std::move(ekf)),
        model_(model),
        lag_(lag),
        leg_floor_(leg_floor),
        last_u_(CalcOperatingPoint(model).u0) {}

  bool Predict(const Vector6d& u, double dt) override {
    last_u_ = u;
    return ekf_.Predict(u, dt);
  }

  HypothesisUpdate Update(const Vector9d& y) override {
    PlatformHypothesisEkf::UpdateResult result;
    last_update_ = UpdateHypothesisFilter(&ekf_, y, leg_floor_, &result);
    return LegLikelihood(result);
  }

  HypothesisMoments Moments() const override {
    HypothesisMoments m = EmptyMoments(kWithBias);
    const Vector18d& x = ekf_.state();
    const Matrix18d& P = ekf_.covariance();
    m.x.head<kMotion>() = x.head<kMotion>();
    m.x.segment<3>(kBias) = x.segment<3>(state::kForce);
    m.P.topLeftCorner<kMotion, kMotion>() = P.topLeftCorner<kMotion, kMotion>();
    m.P.block<kMotion, 3>(0, kBias) = P.block<kMotion, 3>(0, state::kForce);
    m.P.block<3, kMotion>(kBias, 0) = P.block<3, kMotion>(state::kForce, 0);
    m.P.block<3, 3>(kBias, kBias) = P.block<3, 3>(state::kForce, state::kForce);
    m.carried.head<kMotion>().setConstant(true);
    m.carried.segment<3>(kBias).setConstant(true);
    return m;
  }

  // The motion of ReleaseSeed, and the bias the source held.
  HypothesisMoments Augment(const HypothesisMoments& source) const override {
    HypothesisMoments m = ReleaseSeed(model_, last_u_, lag_, source, kWithBias);
    m.x.segment<3>(kBias) = source.x.segment<3>(kBias);
    m.P.block<3, 3>(kBias, kBias) = source.P.block<3, 3>(kBias, kBias);
    m.carried.segment<3>(kBias).setConstant(true);
    return m;
  }

  // A seed of ReleaseSeed is positive semi-definite (see ForceHypothesis::Reset),
  // its motion and bias blocks uncorrelated.
  void Reset(const HypothesisMoments& m) override {
    Vector18d x = Vector18d::Zero();
    Matrix18d P = Matrix18d::Zero();
    x.head<kMotion>() = m.x.head<kMotion>();
    x.segment<3>(state::kForce) = m.x.segment<3>(kBias);
    P.topLeftCorner<kMotion, kMotion>() = m.P.topLeftCorner<kMotion, kMotion>();
    P.block<kMotion, 3>(0, state::kForce) = m.P.block<kMotion, 3>(0, kBias);
    P.block<3, kMotion>(state::kForce, 0) = m.P.block<3, kMotion>(kBias, 0);
    P.block<3, 3>(state::kForce, state::kForce) = m.P.block<3, 3>(kBias, kBias);
    P.block<3, 3>(state::kPoint, state::kPoint) =
        Matrix3d::Identity() * (kPinnedPointStd * kPinnedPointStd);
    ekf_.Restart(x, P);
  }

  const PlatformHypothesisEkf& filter() const { return ekf_; }
  const EstimatorUpdate& last_update() const { return last_update_; }
  Vector3d bias() const { return ekf_.state().segment<3>(state::kForce); }

 private:
  PlatformHypothesisEkf ekf_;
  PlatformModel model_;
  double lag_;
  double leg_floor_;
  Vector6d last_u_;
  EstimatorUpdate last_update_;
};

// The options and sensors of H0's filter with a bias: the force is the bias
// (its random walk and prior), the point pinned at the origin.
PlatformHypothesisEkf MakeBiasedNoForceEkf(const PlatformModel& model,
                                           const EstimatorOptions& estimator,
                                           const SensorOptions& sensors, const Vector9d& y0) {
  EstimatorOptions options = estimator;
  options.process_std.force = estimator.bias.process_std;
  options.initial_std.force = estimator.bias.initial_std;
  options.process_std.point = 0;
  options.unmeasured_point_std = BiasedNoForceHypothesis::kPinnedPointStd;
  SensorOptions pinned = sensors;
  pinned.point_axes = {false, false, false};
  const PlatformEkf ekf = MakePlatformEkf(model, options, pinned, y0);
  return PlatformHypothesisEkf(ekf.model(), ekf);
}

// H1's filter: MakePlatformEkf's, on a model that can take H0's predictions.
ForceEkf MakeForceEkf(const PlatformModel& model, const EstimatorOptions& estimator,
                      const SensorOptions& sensors, const Vector9d& y0) {
  const PlatformEkf ekf = MakePlatformEkf(model, estimator, sensors, y0);
  return ForceEkf(ForceFilterModel(ekf.model()), ekf);
}

// H1: force. The paper's 18 states; seeded with f ~ N(0, σ_on²) and r from
// the latest measured point (its prior on an unmeasured axis).
class ForceHypothesis : public Hypothesis<Vector6d, Vector9d> {
 public:
  ForceHypothesis(ForceEkf ekf, const EstimatorOptions& estimator, const SensorOptions& sensors,
                  const Vector9d& y0)
      : size_(estimator.bias.process_std > 0 ? kWithBias : kFull),
        ekf_(std::move(ekf)),
        point_axes_(sensors.point_axes),
        point_bound_(estimator.unmeasured_point_std),
        onset_std_(estimator.mh.onset_force_std),
        onset_lag_(estimator.mh.onset_lag),
        point_var_(
            CalcMeasurementNoiseCovariance(sensors)(measurement::kPoint, measurement::kPoint)),
        last_point_(FilterInput(y0, sensors.point_axes).segment<3>(measurement::kPoint)),
        last_u_(CalcOperatingPoint(ekf_.model().platform()).u0),
        leg_floor_(LegVarianceFloor(sensors.leg_length_std, sensors.leg_length_resolution)) {}

  bool Predict(const Vector6d& u, double dt) override {
    last_u_ = u;
    if (!ekf_.Predict(u, dt)) return false;
    BoundUnmeasuredPoint(point_axes_, point_bound_, &ekf_);
    return true;
  }

  HypothesisUpdate Update(const Vector9d& y) override {
    ForceEkf::UpdateResult result;
    last_update_ = UpdateHypothesisFilter(&ekf_, y, leg_floor_, &result);
    const Vector3d point = FilterInput(y, point_axes_).segment<3>(measurement::kPoint);
    if (point.allFinite()) last_point_ = point;
    return LegLikelihood(result);
  }

  // With a bias, the bias force it holds fixed follows the 18 states, with
  // the variance it had when it was taken over and no correlation.
  HypothesisMoments Moments() const override {
    HypothesisMoments m = EmptyMoments(size_);
    m.x.head<kFull>() = ekf_.state();
    m.P.topLeftCorner<kFull, kFull>() = ekf_.covariance();
    if (size_ == kWithBias) {
      m.x.segment<3>(kBias) = ekf_.model().known_force();
      m.P.block<3, 3>(kBias, kBias) = bias_covariance_;
    }
    m.carried.setConstant(true);
    return m;
  }

  HypothesisMoments Augment(const HypothesisMoments& source) const override {
    HypothesisMoments m = source;
    if (size_ == kWithBias) {
      // The bias is held fixed while the push acts: known, uncorrelated (the
      // block-diagonal part of a covariance is one too).
      const Matrix3d P_bb = m.P.block<3, 3>(kBias, kBias);
      m.P.bottomRows<3>().setZero();
      m.P.rightCols<3>().setZero();
      m.P.block<3, 3>(kBias, kBias) = P_bb;
    }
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
  // with weights ≥ 0 and outer products; and UpdateHypothesisFilter factors
  // P⁺ after every update, stopping the run if it is not positive definite.
  // So the reset does not factorise P again (HypothesisFilter::Restart).
  void Reset(const HypothesisMoments& m) override {
    ekf_.Restart(m.x.head<kFull>(), m.P.topLeftCorner<kFull, kFull>());
    if (size_ == kWithBias) {
      ekf_.mutable_model().set_known_force(m.x.segment<3>(kBias));
      bias_covariance_ = m.P.block<3, 3>(kBias, kBias);
    }
    if (shared_ != nullptr) shared_->next_point = m.x.segment<3>(state::kPoint);
  }

  /// H0's predictions for this hypothesis's, when re-seeded without a
  /// force (ZeroForcePrediction).
  void ShareZeroForcePrediction(std::shared_ptr<ZeroForcePrediction> shared) {
    shared_ = shared;
    ekf_.mutable_model().set_shared_prediction(std::move(shared));
  }

  const ForceEkf& filter() const { return ekf_; }
  const EstimatorUpdate& last_update() const { return last_update_; }

 private:
  int size_;
  Matrix3d bias_covariance_ = Matrix3d::Zero();
  ForceEkf ekf_;
  std::array<bool, 3> point_axes_;
  double point_bound_, onset_std_, onset_lag_, point_var_;
  Vector3d last_point_;
  Vector6d last_u_;
  double leg_floor_;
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
  const double p_off =
      SwitchProbability("estimator.mh.release_rate", estimator.mh.release_rate, dt);
  const double leg_floor = LegVarianceFloor(sensors.leg_length_std, sensors.leg_length_resolution);
  std::vector<std::unique_ptr<Hypothesis<Vector6d, Vector9d>>> bank;
  auto h1 = std::make_unique<ForceHypothesis>(MakeForceEkf(model, estimator, sensors, y0),
                                              estimator, sensors, y0);
  if (estimator.bias.process_std > 0) {
    PlatformHypothesisEkf biased = MakeBiasedNoForceEkf(model, estimator, sensors, y0);
    if (initial_motion != nullptr) {
      Vector18d x = biased.state();
      x.head<kMotion>() = *initial_motion;
      biased.set_state(x);
    }
    auto h0 = std::make_unique<BiasedNoForceHypothesis>(std::move(biased), model,
                                                        estimator.mh.onset_lag, leg_floor);
    h1->Reset(h1->Augment(h0->Moments()));  // H1 starts as a seed of H0
    bank.push_back(std::move(h0));
  } else {
    auto motion = MakeMotionEkf(model, estimator, sensors);
    if (initial_motion != nullptr) motion.set_state(*initial_motion);
    auto shared = std::make_shared<ZeroForcePrediction>();
    motion.mutable_model().set_shared_prediction(shared);
    auto h0 = std::make_unique<NoForceHypothesis>(std::move(motion), model, estimator.mh.onset_lag,
                                                  leg_floor);
    h1->ShareZeroForcePrediction(shared);
    h1->Reset(h1->Augment(h0->Moments()));  // H1 starts as a seed of H0
    bank.push_back(std::move(h0));
  }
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

MhEkfEstimator::MhEkfEstimator(const PlatformModel& model, const EstimatorOptions& estimator,
                               const SensorOptions& sensors, const Vector9d& y0,
                               double sample_period, const Vector12d* initial_motion)
    : bank_(MakeBank(model, estimator, sensors, y0, sample_period, initial_motion)),
      biased_(estimator.bias.process_std > 0) {
  Compose();
}

Vector3d MhEkfEstimator::bias_force() const {
  if (!biased_) return Vector3d::Zero();
  if (bank_.most_probable() == kForce) {
    return static_cast<const ForceHypothesis&>(bank_.hypothesis(kForce))
        .filter()
        .model()
        .known_force();
  }
  return static_cast<const BiasedNoForceHypothesis&>(bank_.hypothesis(kNoForce)).bias();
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
  } else if (biased_) {
    out = static_cast<const BiasedNoForceHypothesis&>(bank_.hypothesis(kNoForce)).last_update();
    out.nis_dof = kLegs;
  } else {
    const auto& h0 = static_cast<const NoForceHypothesis&>(bank_.hypothesis(kNoForce));
    out.nis = h0.nis();
    out.nis_dof = kLegs;
    out.leg_innovation = h0.leg_innovation();
    // The check's factor is the composed covariance's motion block's
    // (Compose: H0's P), for the NEES without a second factorisation.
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
  x_.setZero();
  P_.setZero();
  if (biased_) {
    const auto& h0 =
        static_cast<const BiasedNoForceHypothesis&>(bank_.hypothesis(kNoForce)).filter();
    x_.head<kMotion>() = h0.state().head<kMotion>();
    P_.topLeftCorner<kMotion, kMotion>() = h0.covariance().topLeftCorner<kMotion, kMotion>();
  } else {
    const auto& h0 = static_cast<const NoForceHypothesis&>(bank_.hypothesis(kNoForce)).filter();
    x_.head<kMotion>() = h0.state();
    P_.topLeftCorner<kMotion, kMotion>() = h0.covariance();
  }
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
