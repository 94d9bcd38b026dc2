// A generic discrete-time extended Kalman filter (MODEL.md "Extended Kalman
// filter", paper eqs 29–37), templated on its model so that the algebra can
// be tested on a linear model apart from the platform.
//
// A Model provides
//   static constexpr int kStates, kMeasurements;
//   using Input = ...;                                      // held over a step
//   StateVector Predict(const StateVector& x, const Input& u, double dt,
//                       StateMatrix* Phi) const;             // x⁻ and Φ = ∂x⁻/∂x
//   MeasVector Measure(const StateVector& x, MeasJacobian* H) const;  // h(x) and H = ∂h/∂x
// with StateVector = Eigen::Matrix<double, kStates, 1> etc. as below.
//
// Within a sample k the caller measures y_k, calls Predict(u_{k−1}, Δt)
// (skipped at k = 0), then Update(y_k).
#pragma once

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Dense>

namespace stewart {

template <class Model>
class ExtendedKalmanFilter {
 public:
  static constexpr int kStates = Model::kStates;
  static constexpr int kMeasurements = Model::kMeasurements;
  using Input = typename Model::Input;
  using StateVector = Eigen::Matrix<double, kStates, 1>;
  using StateMatrix = Eigen::Matrix<double, kStates, kStates>;
  using MeasVector = Eigen::Matrix<double, kMeasurements, 1>;
  using MeasMatrix = Eigen::Matrix<double, kMeasurements, kMeasurements>;
  using MeasJacobian = Eigen::Matrix<double, kMeasurements, kStates>;
  using GainMatrix = Eigen::Matrix<double, kStates, kMeasurements>;

  /// The outcome of one measurement update.
  struct UpdateResult {
    /// ν = y − h(x⁻) (kMeasurements, units of y). Non-finite when y or h(x⁻) is.
    MeasVector innovation;
    /// Normalised innovation squared νᵀS⁻¹ν (dimensionless; χ² with
    /// kMeasurements degrees of freedom for a consistent filter). NaN when !ok.
    double nis;
    /// False when S = HP⁻Hᵀ + R is not positive definite or anything (y,
    /// h(x⁻), H, the new state or covariance) is non-finite; the filter's
    /// state and covariance are then left unchanged.
    bool ok;
    /// S = HP⁻Hᵀ + R (kMeasurements × kMeasurements), as used for the gain.
    MeasMatrix innovation_covariance;
  };

  /// Starts from the estimate x0 with covariance P0. Q is the process-noise
  /// covariance added once per Predict step (a per-step covariance, not a
  /// density); R the measurement-noise covariance. Throws
  /// std::invalid_argument when any entry is non-finite, P0 or Q is not
  /// symmetric positive semi-definite, or R is not symmetric positive definite.
  ExtendedKalmanFilter(Model model, const StateVector& x0, const StateMatrix& P0,
                       const StateMatrix& Q, const MeasMatrix& R)
      : model_(std::move(model)) {
    set_state(x0);
    set_covariance(P0);
    set_process_noise(Q);
    set_measurement_noise(R);
  }

  /// Time update over dt with the input u held over the step:
  ///   x⁻ = model.Predict(x⁺, u, dt, &Φ),   P⁻ = Φ P⁺ Φᵀ + Q,
  /// then P⁻ is symmetrised (rounding in the products breaks symmetry at the
  /// ulp level and would otherwise accumulate). Returns false, leaving the
  /// state and covariance unchanged, when x⁻, Φ or P⁻ is non-finite (e.g. a
  /// diverged estimate). The model may throw for an invalid dt.
  bool Predict(const Input& u, double dt) {
    StateMatrix Phi;
    const StateVector x_pred = model_.Predict(x_, u, dt, &Phi);
    if (!x_pred.allFinite() || !Phi.allFinite()) return false;
    StateMatrix P_pred = Phi * P_ * Phi.transpose() + Q_;
    Symmetrise(&P_pred);
    if (!P_pred.allFinite()) return false;
    x_ = x_pred;
    P_ = P_pred;
    return true;
  }

  /// Measurement update with y (kMeasurements, units of h):
  ///   H = ∂h/∂x at x⁻,  S = HP⁻Hᵀ + R,  K = P⁻HᵀS⁻¹ (Cholesky solve, no
  ///   explicit inverse),  x⁺ = x⁻ + Kν,
  ///   P⁺ = (I − KH)P⁻(I − KH)ᵀ + KRKᵀ (Joseph form: symmetric positive
  ///   semi-definite by construction, for any gain and despite rounding),
  /// then P⁺ is symmetrised. See UpdateResult for the failure outcome; no
  /// exception is thrown for bad data.
  UpdateResult Update(const MeasVector& y) {
    UpdateResult result;
    result.nis = std::numeric_limits<double>::quiet_NaN();
    result.ok = false;
    MeasJacobian H;
    const MeasVector y_pred = model_.Measure(x_, &H);
    result.innovation = y - y_pred;
    const GainMatrix PHt = P_ * H.transpose();
    result.innovation_covariance = H * PHt + R_;
    if (!result.innovation.allFinite() || !H.allFinite() ||
        !result.innovation_covariance.allFinite()) {
      return result;
    }
    Symmetrise(&result.innovation_covariance);
    const Eigen::LLT<MeasMatrix> llt(result.innovation_covariance);
    if (llt.info() != Eigen::Success) return result;
    // K = P⁻HᵀS⁻¹ ⇔ Kᵀ = S⁻¹(HP⁻) since S and P⁻ are symmetric.
    const GainMatrix K = llt.solve(PHt.transpose()).transpose();
    const double nis = result.innovation.dot(llt.solve(result.innovation));
    const StateVector x_new = x_ + K * result.innovation;
    const StateMatrix I_KH = StateMatrix::Identity() - K * H;
    StateMatrix P_new = I_KH * P_ * I_KH.transpose() + K * R_ * K.transpose();
    Symmetrise(&P_new);
    if (!std::isfinite(nis) || !K.allFinite() || !x_new.allFinite() || !P_new.allFinite()) {
      return result;
    }
    x_ = x_new;
    P_ = P_new;
    result.nis = nis;
    result.ok = true;
    return result;
  }

  /// The current estimate x̂ (kStates): x⁺ after Update, x⁻ after Predict.
  const StateVector& state() const { return x_; }
  /// The current covariance P (kStates × kStates), symmetric.
  const StateMatrix& covariance() const { return P_; }
  /// Per-step process-noise covariance Q.
  const StateMatrix& process_noise() const { return Q_; }
  /// Measurement-noise covariance R.
  const MeasMatrix& measurement_noise() const { return R_; }
  const Model& model() const { return model_; }

  /// Replaces the estimate. Throws std::invalid_argument if non-finite.
  void set_state(const StateVector& x) {
    if (!x.allFinite()) throw std::invalid_argument("ExtendedKalmanFilter: state is not finite");
    x_ = x;
  }
  /// Replaces P. Throws std::invalid_argument unless finite, symmetric and
  /// positive semi-definite.
  void set_covariance(const StateMatrix& P) { P_ = CheckedCovariance(P, "covariance", false); }
  /// Replaces Q. Throws std::invalid_argument unless finite, symmetric and
  /// positive semi-definite (zero is allowed: a perfectly known model).
  void set_process_noise(const StateMatrix& Q) { Q_ = CheckedCovariance(Q, "process noise", false); }
  /// Replaces R. Throws std::invalid_argument unless finite, symmetric and
  /// positive definite (S must be invertible even when P⁻ is singular).
  void set_measurement_noise(const MeasMatrix& R) {
    R_ = CheckedCovariance(R, "measurement noise", true);
  }

 private:
  template <class Matrix>
  static void Symmetrise(Matrix* M) {
    *M = (0.5 * (*M + M->transpose())).eval();
  }

  // Validates a user-supplied covariance and returns it exactly symmetrised.
  // Asymmetry up to kSymmetryTol of the largest entry is taken as rounding
  // from however the caller built the matrix.
  template <class Matrix>
  static Matrix CheckedCovariance(const Matrix& M, const char* what, bool definite) {
    constexpr double kSymmetryTol = 1e-9;
    const std::string name = std::string("ExtendedKalmanFilter: ") + what;
    if (!M.allFinite()) throw std::invalid_argument(name + " is not finite");
    const double scale = M.cwiseAbs().maxCoeff();
    if ((M - M.transpose()).cwiseAbs().maxCoeff() > kSymmetryTol * scale) {
      throw std::invalid_argument(name + " is not symmetric");
    }
    Matrix S = M;
    Symmetrise(&S);
    if (definite) {
      if (Eigen::LLT<Matrix>(S).info() != Eigen::Success) {
        throw std::invalid_argument(name + " is not positive definite");
      }
    } else if (scale > 0 && !Eigen::LDLT<Matrix>(S).isPositive()) {
      throw std::invalid_argument(name + " is not positive semi-definite");
    }
    return S;
  }

  Model model_;
  StateVector x_;
  StateMatrix P_;
  StateMatrix Q_;
  MeasMatrix R_;
};

}  // namespace stewart
