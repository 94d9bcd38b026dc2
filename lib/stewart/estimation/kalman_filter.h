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

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include <Eigen/Dense>

#include "stewart/common/small_cholesky.h"
#include "stewart/common/small_products.h"
#include "stewart/common/status.h"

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
  /// P⁻ exactly symmetric (both the reduced product of kConstantStates and
  /// the dense one form a lower triangle and mirror it, and Q is symmetric:
  /// rounding cannot break the symmetry and accumulate). Returns
  /// false, leaving the state and covariance unchanged, when x⁻, Φ or P⁻ is
  /// non-finite (e.g. a diverged estimate). The model may throw for an
  /// invalid dt.
  bool Predict(const Input& u, double dt) {
    StateMatrix Phi;
    const StateVector x_pred = model_.Predict(x_, u, dt, &Phi);
    if (!x_pred.allFinite() || !Phi.allFinite()) return false;
    const bool reduced = HasConstantStateRows(Phi);
    const StateMatrix P_pred = PropagateCovariance(Phi, reduced) + Q_;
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
  /// then P⁺ is symmetrised (the reduced products of kMeasuredStates compute
  /// one triangle and mirror it: symmetric by construction). See
  /// UpdateResult for the failure outcome; no exception is thrown for bad
  /// data.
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
    MeasMatrix L = result.innovation_covariance;  // S = LLᵀ
    if (!FactorCholeskyInPlace(&L)) return failed();
    const GainMatrix K = SolveGain(L, PHt);
    const double nis = InverseQuadraticForm(L, result.innovation);  // νᵀS⁻¹ν
    const StateVector x_new = x_ + K * result.innovation;
    StateMatrix P_new = JosephForm(K, H, sparse_H);
    if (!sparse_H) Symmetrise(&P_new);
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
  void set_process_noise(const StateMatrix& Q) {
    Q_ = CheckedCovariance(Q, "process noise", false);
  }
  /// Replaces R. Throws std::invalid_argument unless finite, symmetric and
  /// positive definite (S must be invertible even when P⁻ is singular).
  void set_measurement_noise(const MeasMatrix& R) {
    R_ = CheckedCovariance(R, "measurement noise", true);
    r_diagonal_ = R_ == MeasMatrix(R_.diagonal().asDiagonal());
  }
  /// Whether R is exactly diagonal (then the Joseph form's K R Kᵀ is
  /// Σ_j r_j k_j k_jᵀ, without the product K R).
  bool measurement_noise_is_diagonal() const { return r_diagonal_; }

 private:
  // ΦPΦᵀ. When the model declares its last c states constant and Φ's last c
  // rows are indeed [0 I], Φ = [Φ₁; 0 I] with Φ₁ its top n − c rows, and
  //   ΦPΦᵀ = [Y Φ₁ᵀ, Y₂; Y₂ᵀ, P₂₂],  Y = Φ₁P, Y₂ = Y's last c columns
  // (P symmetric): the products of Φ₁ alone, about 45% fewer multiply-adds
  // for 6 constant states of 18. Y Φ₁ᵀ is symmetric: its lower blocks are
  // computed and mirrored, so the result is exactly symmetric (common/small_products.h
  // for the products). Otherwise (reduced false), the dense product.
  StateMatrix PropagateCovariance(const StateMatrix& Phi, bool reduced) const {
    if constexpr (kConstantStates > 0) {
      constexpr int c = kConstantStates;
      constexpr int d = kStates - c;
      if (reduced) {
        using TopRows = Eigen::Matrix<double, d, kStates>;
        const TopRows Phi1 = Phi.template topRows<d>();
        const TopRows Y = internal::ProductByColumns(Phi1, P_);
        Eigen::Matrix<double, d, d> top_left = Eigen::Matrix<double, d, d>::Zero();  // Y Φ₁ᵀ
        internal::AddLowerProduct(Y, Phi1, &top_left);
        internal::MirrorLower(&top_left);
        StateMatrix result;
        result.template topLeftCorner<d, d>() = top_left;
        result.template topRightCorner<d, c>() = Y.template rightCols<c>();
        result.template bottomLeftCorner<c, d>() = Y.template rightCols<c>().transpose();
        result.template bottomRightCorner<c, c>() = P_.template bottomRightCorner<c, c>();
        return result;
      }
    }
    // Dense: (ΦP)Φᵀ by columns and its lower triangle mirrored, exactly
    // symmetric (common/small_products.h; Eigen's Φ * P * Φᵀ takes its
    // blocked GEMM from 12×12 on, which costs more at these sizes).
    const StateMatrix PhiP = internal::ProductByColumns(Phi, P_);
    StateMatrix result = StateMatrix::Zero();
    internal::AddLowerProduct(PhiP, Phi, &result);
    internal::MirrorLower(&result);
    return result;
  }

  // K = P⁻HᵀS⁻¹ from the lower Cholesky factor L of S = LLᵀ (its lower
  // triangle read only): Y Lᵀ = P⁻Hᵀ by forward substitution, then K L = Y
  // by back substitution, column by column (each step an operation on a
  // whole column of kStates entries; Eigen's blocked triangular solve of the
  // transposed system costs about twice as much at these sizes).
  static GainMatrix SolveGain(const MeasMatrix& L, const GainMatrix& PHt) {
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
  // products of inner size m, written column by column (common/small_products.h).
  // Otherwise, the dense products as written in Update's doc.
  static constexpr bool kHasMeasuredStates = internal::HasMeasuredStates<Model>::value;

  // P Hᵀ (kStates × kMeasurements).
  static GainMatrix TimesHTranspose(const StateMatrix& P, const MeasJacobian& H, bool sparse_H) {
    if constexpr (kHasMeasuredStates) {
      using S = internal::MeasuredStates<Model, kStates>;
      if (sparse_H) {
        const Eigen::Matrix<double, kStates, S::m> P_M = P(Eigen::all, S::kMeasured);
        const Eigen::Matrix<double, kMeasurements, S::m> H_M = H(Eigen::all, S::kMeasured);
        return internal::ProductByColumns(P_M, H_M.transpose());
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
        return internal::ProductByColumns(H_M, X_M);
      }
    }
    return H * X;
  }

  // (I − KH) P (I − KH)ᵀ + K R Kᵀ with the current P and R. With sparse_H,
  // A = I − KH = [A_M on the columns M, I on the columns Z], so
  //   A P Aᵀ = A_M P_MM A_Mᵀ + W I_Zᵀ + I_Z Wᵀ + I_Z P_ZZ I_Zᵀ,  W = A_M P_MZ,
  // (I_Z: the unit columns of Z) and K R Kᵀ = (K R) Kᵀ, K R = K diag(r) when
  // R is diagonal; only the lower triangle of the sum is formed, then
  // mirrored (exactly symmetric: no symmetrisation needed).
  StateMatrix JosephForm(const GainMatrix& K, const MeasJacobian& H, bool sparse_H) const {
    if constexpr (kHasMeasuredStates) {
      using S = internal::MeasuredStates<Model, kStates>;
      constexpr int z_count = kStates - S::m;
      if (sparse_H) {
        using MeasuredColumns = Eigen::Matrix<double, kStates, S::m>;
        const Eigen::Matrix<double, kMeasurements, S::m> H_M = H(Eigen::all, S::kMeasured);
        MeasuredColumns A_M = -internal::ProductByColumns(K, H_M);  // I(:, M) − K H(:, M)
        for (int k = 0; k < S::m; ++k) A_M(S::kMeasured[k], k) += 1.0;
        const Eigen::Matrix<double, S::m, S::m> P_MM = P_(S::kMeasured, S::kMeasured);
        const Eigen::Matrix<double, S::m, z_count> P_MZ = P_(S::kMeasured, S::kOthers);
        const MeasuredColumns AP_M = internal::ProductByColumns(A_M, P_MM);
        const Eigen::Matrix<double, kStates, z_count> W = internal::ProductByColumns(A_M, P_MZ);
        const GainMatrix KR = r_diagonal_ ? GainMatrix(K * R_.diagonal().asDiagonal())
                                          : internal::ProductByColumns(K, R_);
        StateMatrix result = StateMatrix::Zero();
        internal::AddLowerProduct(AP_M, A_M, &result);
        internal::AddLowerProduct(K, KR, &result);
        for (int b = 0; b < z_count; ++b) {
          const int z = S::kOthers[b];
          for (int i = z; i < kStates; ++i) result(i, z) += W(i, b);  // W I_Zᵀ
          for (int j = 0; j <= z; ++j) result(z, j) += W(j, b);       // I_Z Wᵀ
          for (int a = b; a < z_count; ++a) result(S::kOthers[a], z) += P_(S::kOthers[a], z);
        }
        internal::MirrorLower(&result);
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
    // The message is built on failure only: a covariance may be replaced
    // every sample.
    const auto invalid = [what](const char* why) {
      return std::invalid_argument(std::string("ExtendedKalmanFilter: ") + what + why);
    };
    if (!M.allFinite()) throw invalid(" is not finite");
    // One pass over the pairs (i ≥ j) for the largest entry, the largest
    // asymmetry and S = (M + Mᵀ)/2: the same values as the three whole-matrix
    // expressions (max |M|, max |M − Mᵀ|, Symmetrise), in one pass instead
    // of three.
    Matrix S;
    double scale = 0.0;
    double asymmetry = 0.0;
    for (Eigen::Index j = 0; j < M.cols(); ++j) {
      for (Eigen::Index i = j; i < M.rows(); ++i) {
        const double a = M(i, j);
        const double b = M(j, i);
        scale = std::max({scale, std::abs(a), std::abs(b)});
        asymmetry = std::max(asymmetry, std::abs(a - b));
        S(i, j) = S(j, i) = 0.5 * (a + b);
      }
    }
    if (asymmetry > kSymmetryTol * scale) throw invalid(" is not symmetric");
    // The loop Cholesky (common/small_cholesky.h; Eigen::LLT's verdict)
    // decides definiteness, and its success also proves semi-definiteness;
    // only a matrix it rejects goes to the pivoting LDLT, which admits
    // singular ones (and costs several times as much).
    Matrix L = S;
    if (FactorCholeskyInPlace(&L)) return S;
    if (definite) throw invalid(" is not positive definite");
    if (scale > 0 && !Eigen::LDLT<Matrix>(S).isPositive()) {
      throw invalid(" is not positive semi-definite");
    }
    return S;
  }

 protected:
  // The model, the estimate and its covariance, for a derived filter that
  // replaces them under a contract of its own (mh-ekf's hypotheses,
  // estimation/mh_ekf_filters.h: re-seeded without the definiteness check).
  Model model_;
  StateVector x_;
  StateMatrix P_;

 private:
  StateMatrix Q_;
  MeasMatrix R_;
  bool r_diagonal_ = false;
};

}  // namespace stewart
