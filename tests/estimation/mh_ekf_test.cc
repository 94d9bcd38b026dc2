// The multiple-hypothesis filter (estimation/multiple_model.h, mh_ekf.h):
// the bank's IMM mixing against a textbook two-model IMM written here in
// plain probabilities, the log-domain probabilities under extreme
// likelihoods, H0 against the EKF's motion block with f ≡ 0, and runs
// without force with unmeasured point axes (consistent and bounded).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "stewart/estimation/estimator.h"
#include "stewart/estimation/mh_ekf.h"
#include "stewart/estimation/multiple_model.h"
#include "stewart/model/kinematics.h"
#include "stewart/model/linearization.h"
#include "stewart/sim/closed_loop.h"
#include "stewart/sim/scenario.h"
#include "stewart/sim/sensors.h"

namespace stewart {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// x_{k+1} = a x_k + w (var q), z = x + v (var r), through the library's EKF.
struct ScalarModel {
  static constexpr int kStates = 1;
  static constexpr int kMeasurements = 1;
  using Input = double;
  double a;
  Eigen::Matrix<double, 1, 1> Predict(const Eigen::Matrix<double, 1, 1>& x, double, double,
                                      Eigen::Matrix<double, 1, 1>* Phi) const {
    if (Phi != nullptr) (*Phi)(0, 0) = a;
    return a * x;
  }
  Eigen::Matrix<double, 1, 1> Measure(const Eigen::Matrix<double, 1, 1>& x,
                                      Eigen::Matrix<double, 1, 1>* H) const {
    if (H != nullptr) (*H)(0, 0) = 1;
    return x;
  }
};
using Vec1 = Eigen::Matrix<double, 1, 1>;

class ScalarHypothesis : public Hypothesis<double, double> {
 public:
  ScalarHypothesis(double a, double q, double r, double x0, double p0)
      : ekf_(ScalarModel{a}, Vec1(x0), Vec1(p0), Vec1(q), Vec1(r)) {}
  bool Predict(const double& u, double dt) override { return ekf_.Predict(u, dt); }
  HypothesisUpdate Update(const double& z) override {
    const auto res = ekf_.Update(Vec1(z));
    return {res.status.ok(), LogGaussian<1>(res.innovation, res.innovation_covariance)};
  }
  HypothesisMoments Moments() const override {
    HypothesisMoments m;
    m.x = ekf_.state();
    m.P = ekf_.covariance();
    m.carried = Eigen::Array<bool, 1, 1>::Constant(true);
    return m;
  }
  HypothesisMoments Augment(const HypothesisMoments& source) const override { return source; }
  void Reset(const HypothesisMoments& m) override {
    ekf_.set_state(m.x);
    ekf_.set_covariance(m.P);
  }
  double x() const { return ekf_.state()(0); }
  double P() const { return ekf_.covariance()(0, 0); }

 private:
  ExtendedKalmanFilter<ScalarModel> ekf_;
};

// The textbook IMM (Bar-Shalom, Li & Kirubarajan 2001, §11.6.6) for two
// scalar linear models, in plain probabilities.
struct TextbookImm {
  double a[2], q[2], r;
  double pi[2][2];
  double x[2], P[2], mu[2];
  void Step(double z) {
    double cbar[2], x0[2], P0[2];
    for (int j = 0; j < 2; ++j) {
      cbar[j] = pi[0][j] * mu[0] + pi[1][j] * mu[1];
      double w[2];
      for (int i = 0; i < 2; ++i) w[i] = pi[i][j] * mu[i] / cbar[j];
      x0[j] = w[0] * x[0] + w[1] * x[1];
      P0[j] = 0;
      for (int i = 0; i < 2; ++i) P0[j] += w[i] * (P[i] + (x[i] - x0[j]) * (x[i] - x0[j]));
    }
    double L[2];
    for (int j = 0; j < 2; ++j) {
      const double xp = a[j] * x0[j], Pp = a[j] * a[j] * P0[j] + q[j];
      const double S = Pp + r, K = Pp / S, nu = z - xp;
      L[j] = std::exp(-0.5 * nu * nu / S) / std::sqrt(2 * M_PI * S);
      x[j] = xp + K * nu;
      P[j] = (1 - K) * Pp * (1 - K) + K * r * K;  // Joseph form, as the library
    }
    const double c = L[0] * cbar[0] + L[1] * cbar[1];
    for (int j = 0; j < 2; ++j) mu[j] = L[j] * cbar[j] / c;
  }
};

TEST(MultipleModel, ImmMixingEqualsTheTextbookTwoModelImm) {
  TextbookImm ref{{1.0, 0.95}, {1e-4, 0.5}, 0.04,      {{0.97, 0.03}, {0.1, 0.9}},
                  {0.2, -0.1}, {1.0, 2.0},  {0.6, 0.4}};
  std::vector<std::unique_ptr<Hypothesis<double, double>>> bank;
  bank.push_back(std::make_unique<ScalarHypothesis>(1.0, 1e-4, 0.04, 0.2, 1.0));
  bank.push_back(std::make_unique<ScalarHypothesis>(0.95, 0.5, 0.04, -0.1, 2.0));
  Eigen::Matrix2d pi;
  pi << 0.97, 0.03, 0.1, 0.9;
  MultipleModelFilter<double, double> imm(std::move(bank), pi, Eigen::Vector2d(0.6, 0.4),
                                          Mixing::kImm);
  std::mt19937_64 gen(7);
  std::normal_distribution<double> n(0, 1);
  double truth = 0;
  for (int k = 0; k < 200; ++k) {
    truth += (k > 80 && k < 120 ? 0.7 : 0.01) * n(gen);  // a manoeuvre in the middle
    const double z = truth + 0.2 * n(gen);
    ref.Step(z);
    ASSERT_TRUE(imm.Predict(0.0, 1.0));
    ASSERT_TRUE(imm.Update(z));
    const Eigen::VectorXd mu = imm.probabilities();
    for (int j = 0; j < 2; ++j) {
      const auto& h = static_cast<const ScalarHypothesis&>(imm.hypothesis(j));
      // 1e-12: the same sums in another order (log domain, Eigen).
      EXPECT_NEAR(h.x(), ref.x[j], 1e-12 * (1 + std::abs(ref.x[j]))) << k;
      EXPECT_NEAR(h.P(), ref.P[j], 1e-12 * ref.P[j]) << k;
      EXPECT_NEAR(mu(j), ref.mu[j], 1e-12) << k;
    }
  }
}

TEST(MultipleModel, ProbabilitiesStayInTheUnitIntervalUnderExtremeLikelihoods) {
  const Eigen::Vector2d log_prior(std::log(0.9999), std::log(1e-4));
  const std::vector<Eigen::Vector2d> cases = {
      {-1e6, -1e6 - 50}, {-1e6 - 50, -1e6},    {1e300, 1e300}, {-kInf, -3.0},
      {-3.0, -kInf},     {std::nan(""), -1e8}, {-kInf, -kInf}, {-7e5, 2e5}};
  for (const Eigen::Vector2d& log_l : cases) {
    SCOPED_TRACE(::testing::Message() << log_l.transpose());
    const Eigen::VectorXd log_mu = PosteriorLogProbabilities(log_prior, log_l);
    const Eigen::VectorXd mu = log_mu.array().exp().matrix();
    EXPECT_TRUE(mu.allFinite());
    EXPECT_NEAR(mu.sum(), 1.0, 1e-15);
    EXPECT_TRUE((mu.array() >= 0).all() && (mu.array() <= 1).all());
  }
  // The ratio survives where exp() of either likelihood underflows:
  // log μ0 − log μ1 = log-prior ratio + 50 exactly (to rounding).
  const Eigen::VectorXd log_mu =
      PosteriorLogProbabilities(log_prior, Eigen::Vector2d(-1e6, -1e6 - 50));
  EXPECT_NEAR(log_mu(0) - log_mu(1), log_prior(0) - log_prior(1) + 50, 1e-9);
  // Pruning: the surviving predecessor per destination, probabilities as the
  // max, never NaN with a zero transition (log 0 = −∞).
  Eigen::Matrix2d log_pi;
  log_pi << 0.0, -kInf, std::log(0.5), std::log(0.5);
  const Interaction in =
      Interact(Eigen::Vector2d(std::log(0.3), std::log(0.7)), log_pi, Mixing::kPrune);
  EXPECT_EQ(in.source[0], 1);  // 0.7·0.5 > 0.3·1
  EXPECT_EQ(in.source[1], 1);
  EXPECT_NEAR(in.log_prior(0), std::log(0.35), 1e-15);
  EXPECT_TRUE(in.weight.allFinite());
}

// A few hundred samples of the platform at hover with small input steps.
struct Drive {
  PlatformModel model{PlatformParameters{}};
  Vector6d u0 = CalcOperatingPoint(model).u0;
  Vector6d Input(int k) const {
    Vector6d u = u0;
    u(k % 6) += 0.05 * std::sin(0.01 * k);
    return u;
  }
};

TEST(MhEkf, SharedNoForcePredictionIsTheFullOneBitForBit) {
  // H1 takes H0's no-force prediction (ZeroForcePrediction) when its inputs
  // match: χ⁻ and Φ equal PlatformFilterModel's own (== on every entry:
  // the same bits, up to the sign of an exact zero), at random states near
  // home, with 1 and 2 RK4 substeps; any other input (u, Δt, f ≠ 0, the
  // point) falls back to the full computation. A planted χ⁻ in the store
  // shows that a match is taken from it.
  const PlatformModel model{PlatformParameters{}};
  const Vector6d u0 = CalcOperatingPoint(model).u0;
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> d(-1, 1);
  for (const int substeps : {1, 2}) {
    auto shared = std::make_shared<ZeroForcePrediction>();
    MotionFilterModel h0(model, substeps);
    h0.set_shared_prediction(shared);
    PlatformFilterModel full(model, substeps);
    ForceFilterModel h1{PlatformFilterModel(model, substeps)};
    h1.set_shared_prediction(shared);
    for (int k = 0; k < 50; ++k) {
      Vector18d x = Vector18d::Zero();
      x.head<6>() = model.home();
      for (int i = 0; i < 12; ++i) x(i) += 0.02 * d(rng);
      x.segment<3>(state::kPoint) = Vector3d(0.1 * d(rng), 0.1 * d(rng), 0.02 * d(rng));
      Vector6d u = u0;
      for (int i = 0; i < 6; ++i) u(i) += 5 * d(rng);
      const double dt = 1e-3;
      shared->next_point = x.segment<3>(state::kPoint);
      Matrix12d Phi0;
      const Vector12d chi_end = h0.Predict(x.head<12>(), u, dt, &Phi0);
      Matrix18d Phi_full, Phi_shared;
      const Vector18d x_full = full.Predict(x, u, dt, &Phi_full);
      ASSERT_TRUE(shared->Matches(x, u, dt, substeps));
      EXPECT_TRUE(h1.Predict(x, u, dt, &Phi_shared) == x_full) << k;
      EXPECT_TRUE(Phi_shared == Phi_full) << k;
      EXPECT_TRUE(x_full.head<12>() == chi_end) << k;
      EXPECT_TRUE((Phi_full.topLeftCorner<12, 12>() == Phi0)) << k;
      // Other inputs: not a match, the full computation.
      Vector18d x_f = x;
      x_f(state::kForce + 1) = 0.5;
      Vector18d x_r = x;
      x_r(state::kPoint) += 1e-3;
      Vector6d u_other = u;
      u_other(2) += 1e-9;
      for (const auto& [xi, ui, dti] : {std::tuple(x_f, u, dt), std::tuple(x_r, u, dt),
                                        std::tuple(x, u_other, dt), std::tuple(x, u, 2 * dt)}) {
        EXPECT_FALSE(shared->Matches(xi, ui, dti, substeps));
        Matrix18d Phi_a, Phi_b;
        EXPECT_TRUE(h1.Predict(xi, ui, dti, &Phi_a) == full.Predict(xi, ui, dti, &Phi_b)) << k;
        EXPECT_TRUE(Phi_a == Phi_b) << k;
      }
    }
    // A match reads the store: a planted χ⁻ comes out.
    Vector18d x = Vector18d::Zero();
    x.head<6>() = model.home();
    shared->next_point = Vector3d(0.1, 0, 0);
    x.segment<3>(state::kPoint) = shared->next_point;
    Matrix12d Phi0;
    h0.Predict(x.head<12>(), u0, 1e-3, &Phi0);
    shared->chi_end(0) += 1.0;
    Matrix18d Phi;
    EXPECT_EQ(h1.Predict(x, u0, 1e-3, &Phi)(0), shared->chi_end(0));
  }
}

TEST(MhEkf, NoForceHypothesisEqualsTheEkfMotionBlockWithZeroForce) {
  const Drive drive;
  EstimatorOptions est;
  SensorOptions sensors;
  SensorSimulator sim(drive.model, sensors, 3);
  Vector12d chi = Vector12d::Zero();
  chi.head<6>() = drive.model.home();
  const Vector9d y0 = sim.Measure(chi, Vector3d(0.1, 0, 0));
  // The EKF with f ≡ 0: zero initial and process variance of f.
  PlatformEkf ekf = MakePlatformEkf(drive.model, est, sensors, y0);
  Matrix18d P0 = ekf.covariance(), Q = ekf.process_noise();
  P0.block<3, 3>(state::kForce, state::kForce).setZero();
  Q.block<3, 3>(state::kForce, state::kForce).setZero();
  ekf.set_covariance(P0);
  ekf.set_process_noise(Q);
  MotionEkf h0 = MakeMotionEkf(drive.model, est, sensors);
  ekf.Update(y0);
  h0.Update(y0.head<6>());
  for (int k = 1; k < 300; ++k) {
    chi.head<6>() += 1e-5 * Vector6d::Constant(std::sin(0.02 * k));  // any measurements will do
    const Vector9d y = sim.Measure(chi, Vector3d(0.1, 0, 0));
    ASSERT_TRUE(ekf.Predict(drive.Input(k), 1e-3));
    ASSERT_TRUE(h0.Predict(drive.Input(k), 1e-3));
    ASSERT_TRUE(ekf.Update(y).status.ok());
    ASSERT_TRUE(h0.Update(y.head<6>()).status.ok());
    EXPECT_EQ(ekf.state().segment<3>(state::kForce), Vector3d::Zero());
    // 1e-12 relative: the same equations, products with the f and r blocks'
    // exact zeros in another summation order.
    const Vector12d dx = ekf.state().head<12>() - h0.state();
    EXPECT_LT(dx.cwiseAbs().maxCoeff(), 1e-12 * ekf.state().head<12>().cwiseAbs().maxCoeff()) << k;
    const Matrix12d dP = ekf.covariance().topLeftCorner<12, 12>() - h0.covariance();
    EXPECT_LT(dP.cwiseAbs().maxCoeff(), 1e-12 * h0.covariance().cwiseAbs().maxCoeff()) << k;
  }
}

TEST(PointAxes, UnmeasuredRowsLeaveTheUpdateOfTheMeasuredOnes) {
  // A filter fed a y whose unmeasured point axis holds garbage gives the
  // same numbers as one fed NaN there: the row is out of the update.
  const Drive drive;
  EstimatorOptions est;
  SensorOptions sensors;
  sensors.point_axes = {true, false, true};
  Vector9d y0;
  y0.head<6>() = CalcLegLengths(drive.model, drive.model.home());
  y0.tail<3>() << 0.1, std::nan(""), 0.0;
  EkfEstimator a(drive.model, est, sensors, y0), b(drive.model, est, sensors, y0);
  Vector9d y1 = y0;
  y1(7) = 123.0;
  a.Update(y0);
  b.Update(FilterInput(y1, {true, false, true}));
  EXPECT_EQ(a.estimate(), b.estimate());
  EXPECT_EQ(a.covariance(), b.covariance());
  EXPECT_EQ(a.estimate()(state::kPoint + 1), 0.0);                               // the prior mean
  EXPECT_DOUBLE_EQ(a.covariance()(state::kPoint + 1, state::kPoint + 1), 0.25);  // 0.5²
}

// NEES of the motion states and the unmeasured point's variance, per sample.
class ConsistencySink : public SampleSink {
 public:
  explicit ConsistencySink(std::array<bool, 3> axes) : axes_(axes) {}
  void OnSample(const Sample& s) override {
    const Vector12d e = s.x_hat.head<12>() - s.chi;
    const Eigen::LLT<Matrix12d> llt(s.P.topLeftCorner<12, 12>());
    ASSERT_EQ(llt.info(), Eigen::Success);
    sum_nees += e.dot(llt.solve(e));
    ++n;
    for (int a = 0; a < 3; ++a) {
      if (!axes_[a])
        max_point_var = std::max(max_point_var, s.P(state::kPoint + a, state::kPoint + a));
    }
    finite = finite && s.x_hat.allFinite();
  }
  std::array<bool, 3> axes_;
  double sum_nees = 0, max_point_var = 0;
  long n = 0;
  bool finite = true;
};

TEST(PointAxes, RunsWithoutForceStayConsistentAndBoundedOverAMinute) {
  for (const auto kind : {EstimatorOptions::Kind::kEkf, EstimatorOptions::Kind::kMhEkf}) {
    {
      const std::array<bool, 3> axes{false, false, false};  // no point sensor: the worst case
      SCOPED_TRACE(::testing::Message() << "kind " << static_cast<int>(kind));
      ScenarioConfig config = PaperScenario("step-with-feedforward");
      config.force.vector.setZero();
      config.duration = 60.0;
      config.estimator.kind = kind;
      config.sensors.point_axes = axes;
      ConsistencySink sink(axes);
      const ClosedLoopResult r = RunClosedLoop(config, &sink);
      ASSERT_TRUE(r.status.ok()) << r.status.message;
      EXPECT_TRUE(sink.finite);
      // The time-averaged NEES of the 12 motion states within the 95% band
      // of one χ²(12) draw, [4.404, 23.337] (the average of correlated
      // samples is not tighter than one; the EKF's tuning is pessimistic).
      const double mean_nees = sink.sum_nees / sink.n;
      EXPECT_GT(mean_nees, 4.404);
      EXPECT_LT(mean_nees, 23.337);
      // The unobservable point coordinates: bounded by the prior's variance.
      EXPECT_LE(sink.max_point_var,
                std::pow(config.estimator.unmeasured_point_std, 2) * (1 + 1e-12));
    }
  }
}

}  // namespace
}  // namespace stewart
