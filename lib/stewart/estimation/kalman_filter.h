// A generic discrete-time extended Kalman filter (doc/model.md "Extended Kalman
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
// Optionally, to let the filter skip products with known zeros (the same
// sums without their zero terms), a model may declare
//   static constexpr int kConstantStates = c;
// when its last c states are constant parameters (ẋ = 0 for them, so Φ's last
// c rows are [0 I]), and
//   static constexpr std::array<int, m> kMeasuredStates = {i₁, …, i_m};
// (ascending) when h depends on those states only, so that H's other columns
// are zero. The filter checks both against each Φ and H and falls back to the
// dense products when they do not hold.
//
// Within a sample k the caller measures y_k, calls Predict(u_{k−1}, Δt)
// (skipped at k = 0), then Update(y_k).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include <Eigen/Dense>

#include "stewart/model/status.h"

namespace stewart {
namespace internal {

// Model::kConstantStates if the model declares it, else 0.
template <class Model, class = void>
struct ConstantStatesOf : std::integral_constant<int, 0> {};
template <class Model>
struct ConstantStatesOf<Model, std::void_t<decltype(Model::kConstantStates)>>
    : std::integral_constant<int, Model::kConstantStates> {};

// Whether the model declares Model::kMeasuredStates.
template <class Model, class = void>
struct HasMeasuredStates : std::false_type {};
template <class Model>
struct HasMeasuredStates<Model, std::void_t<decltype(Model::kMeasuredStates)>> : std::true_type {};

// True when `list` is strictly ascending within [0, n).
template <std::size_t m>
constexpr bool IsStateList(const std::array<int, m>& list, int n) {
  for (std::size_t k = 0; k < m; ++k) {
    if (list[k] < 0 || list[k] >= n || (k > 0 && list[k] <= list[k - 1])) return false;
  }
  return true;
}

// The states of [0, n) not in the strictly ascending `list`, ascending.
template <int n, std::size_t m>
constexpr std::array<int, n - m> ComplementOf(const std::array<int, m>& list) {
  std::array<int, n - m> out{};
  std::size_t k = 0, next = 0;
  for (int i = 0; i < n; ++i) {
    if (next < m && list[next] == i) {
      ++next;
    } else {
      out[k++] = i;
    }
  }
  return out;
}

// The states of a model with kMeasuredStates, M, and the n − m others, Z.
template <class Model, int n>
struct MeasuredStates {
  static constexpr auto& kMeasured = Model::kMeasuredStates;
  static constexpr int m = static_cast<int>(kMeasured.size());
  static_assert(IsStateList(kMeasured, n),
                "Model::kMeasuredStates must be strictly ascending states");
  static constexpr std::array<int, n - m> kOthers = ComplementOf<n>(kMeasured);
};

}  // namespace internal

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
  /// Trailing states declared constant by the model (0 if it declares none).
  static constexpr int kConstantStates = internal::ConstantStatesOf<Model>::value;
  static_assert(kConstantStates >= 0 && kConstantStates < kStates,
                "Model::kConstantStates must be in [0, kStates)");

  /// The outcome of one measurement update.
  struct UpdateResult {
    /// ν = y − h(x⁻) (kMeasurements, units of y). Non-finite when y or h(x⁻) is.
    MeasVector innovation;
    /// Normalised innovation squared νᵀS⁻¹ν (dimensionless; χ² with
    /// kMeasurements degrees of freedom for a consistent filter). NaN when
    /// the update failed.
    double nis;
    /// ok; or kFilter when S = HP⁻Hᵀ + R is not positive definite or
    /// anything (y, h(x⁻), H, the new state or covariance) is non-finite, the
    /// filter's state and covariance then left unchanged.
    Status status;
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
    StateMatrix P_pred = PropagateCovariance(Phi) + Q_;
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
    const auto failed = [&result] {
      result.status = {StopReason::kFilter, 0,
                       "the filter update failed (innovation covariance not positive definite "
                       "or non-finite values)"};
      return result;
    };
    MeasJacobian H;
    const MeasVector y_pred = model_.Measure(x_, &H);
    result.innovation = y - y_pred;
    const bool sparse_H = HasZerosOutsideMeasuredStates(H);
    const GainMatrix PHt = TimesHTranspose(P_, H, sparse_H);
    result.innovation_covariance = HTimes(H, PHt, sparse_H) + R_;
    if (!result.innovation.allFinite() || !H.allFinite() ||
        !result.innovation_covariance.allFinite()) {
      return failed();
    }
    Symmetrise(&result.innovation_covariance);
    const Eigen::LLT<MeasMatrix> llt(result.innovation_covariance);
    if (llt.info() != Eigen::Success) return failed();
    const GainMatrix K = SolveGain(llt, PHt);
    const double nis = result.innovation.dot(llt.solve(result.innovation));
    const StateVector x_new = x_ + K * result.innovation;
    StateMatrix P_new = JosephForm(K, H, sparse_H);
    Symmetrise(&P_new);
    if (!std::isfinite(nis) || !K.allFinite() || !x_new.allFinite() || !P_new.allFinite()) {
      return failed();
    }
    x_ = x_new;
    P_ = P_new;
    result.nis = nis;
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

  /// Whether Predict takes the reduced product ΦPΦᵀ for this Φ: the model
  /// declares kConstantStates = c > 0 and Φ's last c rows are exactly [0 I].
  static bool HasConstantStateRows(const StateMatrix& Phi) {
    if constexpr (kConstantStates > 0) {
      constexpr int c = kConstantStates;
      constexpr int d = kStates - c;
      return (Phi.template bottomLeftCorner<c, d>().array() == 0.0).all() &&
             (Phi.template bottomRightCorner<c, c>().array() ==
              Eigen::Matrix<double, c, c>::Identity().array())
                 .all();
    } else {
      return false;
    }
  }

  /// Whether Update takes the reduced products with this H: the model
  /// declares kMeasuredStates and H is exactly zero in every other column.
  static bool HasZerosOutsideMeasuredStates(const MeasJacobian& H) {
    if constexpr (kHasMeasuredStates) {
      using S = internal::MeasuredStates<Model, kStates>;
      for (const int z : S::kOthers) {
        if (!(H.col(z).array() == 0.0).all()) return false;
      }
      return true;
    } else {
      return false;
    }
  }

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
  // ΦPΦᵀ. When the model declares its last c states constant and Φ's last c
  // rows are indeed [0 I], Φ = [Φ₁; 0 I] with Φ₁ its top n − c rows, and
  //   ΦPΦᵀ = [Y Φ₁ᵀ, Y₂; Y₂ᵀ, P₂₂],  Y = Φ₁P, Y₂ = Y's last c columns
  // (P symmetric): the products of Φ₁ alone, about 45% fewer operations for
  // 6 constant states of 18. Otherwise, the dense product.
  StateMatrix PropagateCovariance(const StateMatrix& Phi) const {
    if constexpr (kConstantStates > 0) {
      constexpr int c = kConstantStates;
      constexpr int d = kStates - c;
      if (HasConstantStateRows(Phi)) {
        const auto Phi1 = Phi.template topRows<d>();
        const Eigen::Matrix<double, d, kStates> Y = Phi1 * P_;
        StateMatrix result;
        result.template topLeftCorner<d, d>().noalias() = Y * Phi1.transpose();
        result.template topRightCorner<d, c>() = Y.template rightCols<c>();
        result.template bottomLeftCorner<c, d>() = Y.template rightCols<c>().transpose();
        result.template bottomRightCorner<c, c>() = P_.template bottomRightCorner<c, c>();
        return result;
      }
    }
    return Phi * P_ * Phi.transpose();
  }

  // K = P⁻HᵀS⁻¹ from the Cholesky factor S = LLᵀ: Y Lᵀ = P⁻Hᵀ by forward
  // substitution, then K L = Y by back substitution, column by column (each
  // step an operation on a whole column of kStates entries; Eigen's blocked
  // triangular solve of the transposed system takes twice the instructions
  // at these sizes).
  static GainMatrix SolveGain(const Eigen::LLT<MeasMatrix>& llt, const GainMatrix& PHt) {
    const MeasMatrix L = llt.matrixL();
    GainMatrix K = PHt;
    for (int j = 0; j < kMeasurements; ++j) {
      for (int i = 0; i < j; ++i) K.col(j) -= L(j, i) * K.col(i);
      K.col(j) /= L(j, j);
    }
    for (int j = kMeasurements - 1; j >= 0; --j) {
      for (int i = j + 1; i < kMeasurements; ++i) K.col(j) -= L(i, j) * K.col(i);
      K.col(j) /= L(j, j);
    }
    return K;
  }

  // The products of Update with H. When the model declares its measured
  // states M and H is indeed zero outside them (sparse_H), only H(:, M)
  // enters: P Hᵀ = P(:, M) H(:, M)ᵀ, H X = H(:, M) X(M, :), and A = I − KH
  // has A(:, Z) = I(:, Z) for the other states Z, so that A P =
  // A(:, M) P(M, :) + [P's rows Z in rows Z] and likewise for (A P) Aᵀ. For
  // the platform (9 of 18 states) that is ~40% fewer multiply-adds, in
  // products of inner size m, which Eigen's coefficient-based lazyProduct
  // runs in ~25–30% fewer instructions than its blocked kernel. Otherwise,
  // the dense products as written in Update's doc.
  static constexpr bool kHasMeasuredStates = internal::HasMeasuredStates<Model>::value;

  // P Hᵀ (kStates × kMeasurements).
  static GainMatrix TimesHTranspose(const StateMatrix& P, const MeasJacobian& H, bool sparse_H) {
    if constexpr (kHasMeasuredStates) {
      using S = internal::MeasuredStates<Model, kStates>;
      if (sparse_H) {
        const Eigen::Matrix<double, kStates, S::m> P_M = P(Eigen::all, S::kMeasured);
        const Eigen::Matrix<double, kMeasurements, S::m> H_M = H(Eigen::all, S::kMeasured);
        return P_M.lazyProduct(H_M.transpose());
      }
    }
    return P * H.transpose();
  }

  // H X for X (kStates × kMeasurements).
  static MeasMatrix HTimes(const MeasJacobian& H, const GainMatrix& X, bool sparse_H) {
    if constexpr (kHasMeasuredStates) {
      using S = internal::MeasuredStates<Model, kStates>;
      if (sparse_H) {
        const Eigen::Matrix<double, kMeasurements, S::m> H_M = H(Eigen::all, S::kMeasured);
        const Eigen::Matrix<double, S::m, kMeasurements> X_M = X(S::kMeasured, Eigen::all);
        return H_M.lazyProduct(X_M);
      }
    }
    return H * X;
  }

  // (I − KH) P (I − KH)ᵀ + K R Kᵀ with the current P and R.
  StateMatrix JosephForm(const GainMatrix& K, const MeasJacobian& H, bool sparse_H) const {
    if constexpr (kHasMeasuredStates) {
      using S = internal::MeasuredStates<Model, kStates>;
      if (sparse_H) {
        using MeasuredColumns = Eigen::Matrix<double, kStates, S::m>;
        const Eigen::Matrix<double, kMeasurements, S::m> H_M = H(Eigen::all, S::kMeasured);
        MeasuredColumns A_M = -K.lazyProduct(H_M);  // A(:, M) = I(:, M) − K H(:, M)
        for (int k = 0; k < S::m; ++k) A_M(S::kMeasured[k], k) += 1.0;
        const Eigen::Matrix<double, S::m, kStates> P_M = P_(S::kMeasured, Eigen::all);
        StateMatrix AP = A_M.lazyProduct(P_M);
        for (const int z : S::kOthers) AP.row(z) += P_.row(z);
        const MeasuredColumns AP_M = AP(Eigen::all, S::kMeasured);
        StateMatrix result = AP_M.lazyProduct(A_M.transpose());
        for (const int z : S::kOthers) result.col(z) += AP.col(z);
        const GainMatrix KR = K.lazyProduct(R_);
        result.noalias() += KR.lazyProduct(K.transpose());
        return result;
      }
    }
    const StateMatrix I_KH = StateMatrix::Identity() - K * H;
    return I_KH * P_ * I_KH.transpose() + K * R_ * K.transpose();
  }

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
