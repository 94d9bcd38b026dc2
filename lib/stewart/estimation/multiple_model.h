// A bank of filters under a Markov switching prior (doc/model.md "Multiple
// hypotheses"), generic over the hypotheses: each is a filter of its own
// dimension that exports its moments in a common state space, marking the
// states it carries, and can be re-seeded from another's moments
// (augmented with its own prior where the other carries nothing).
//
// Per sample: Predict = interaction (mixing) then each filter's prediction;
// Update = each filter's update, then the hypothesis probabilities from the
// filters' innovation likelihoods N(ν; 0, S), in the log domain.
//
// Two interactions (Mixing):
//  - kImm: the interacting multiple model of Blom & Bar-Shalom (1988)
//    (Bar-Shalom, Li & Kirubarajan, "Estimation with Applications to
//    Tracking and Navigation", 2001, §11.6.6): c̄_j = Σ_i π_ij μ_i, mixing
//    weights μ_{i|j} = π_ij μ_i / c̄_j, each filter restarted from the moment
//    match of the others' (augmented) moments.
//  - kPrune: sequence pruning to one history per hypothesis (Eriksson &
//    Isaksson, "Some aspects of Kalman filtering with abrupt changes", 1996;
//    with two hypotheses, Andersson's adaptive forgetting through multiple
//    models, 1985): each hypothesis j continues from its single most
//    probable predecessor i* = argmax_i π_ij μ_i, re-seeded from i*'s moments
//    when i* ≠ j, and c̄_j = max_i π_ij μ_i is the probability of that
//    surviving history (normalised over the survivors at the update). No
//    moments are ever averaged, so a broad prior never leaks into a
//    hypothesis that keeps its own history.
#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/Dense>

namespace stewart {

/// The largest common state space of a bank (the platform's 18 states).
/// Moments are sized at run time up to it, in storage of that fixed size:
/// the bank passes several of them by value every sample, and heap-allocated
/// 18×18 matrices would cost mh-ekf an allocation, a copy and a free each
/// time.
inline constexpr int kMaxHypothesisStates = 21;  // [q; q̇; f; r] and a bias force

/// Gaussian moments in the common state space of a bank of hypotheses (n ≤
/// kMaxHypothesisStates states).
struct HypothesisMoments {
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxHypothesisStates, 1>;
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxHypothesisStates,
                               kMaxHypothesisStates>;
  using Flags = Eigen::Array<bool, Eigen::Dynamic, 1, 0, kMaxHypothesisStates, 1>;
  Vector x;
  Matrix P;
  /// carried(i): the hypothesis has state i; elsewhere x and P are 0.
  Flags carried;
};

/// What one hypothesis's update tells the bank.
struct HypothesisUpdate {
  bool ok = false;
  /// log N(ν; 0, S) of the measurement the hypotheses are compared on.
  double log_likelihood = -std::numeric_limits<double>::infinity();
};

/// One filter of the bank.
template <class Input, class Measurement>
class Hypothesis {
 public:
  virtual ~Hypothesis() = default;
  virtual bool Predict(const Input& u, double dt) = 0;
  virtual HypothesisUpdate Update(const Measurement& y) = 0;
  /// The current moments in the common space.
  virtual HypothesisMoments Moments() const = 0;
  /// `source` as this hypothesis would start from it: its states this
  /// hypothesis carries but the source does not get this hypothesis's prior
  /// (the augmentation), independent of the rest.
  virtual HypothesisMoments Augment(const HypothesisMoments& source) const = 0;
  /// Restarts from moments in the common space (as Augment returns them).
  virtual void Reset(const HypothesisMoments& moments) = 0;
};

/// log Σ exp(v_i) without overflow or underflow; −∞ when every v_i is −∞.
inline double LogSumExp(const Eigen::VectorXd& v) {
  const double m = v.maxCoeff();
  if (!(m > -std::numeric_limits<double>::infinity())) return m;
  return m + std::log((v.array() - m).exp().sum());
}

enum class Mixing { kImm, kPrune };

/// The interaction of one sample, in the log domain: from log μ (M) and
/// log Π (M×M, row i = from hypothesis i), log c̄ (M) and, per destination j,
/// the mixing weights w(i, j) = μ_{i|j} (kImm) or the one-hot choice of the
/// surviving predecessor (kPrune).
struct Interaction {
  Eigen::VectorXd log_prior;  // log c̄_j
  Eigen::MatrixXd weight;     // w(i, j), columns sum to 1 (or are 0 if c̄_j = 0)
  std::vector<int> source;    // kPrune: i*(j); kImm: −1
};

inline Interaction Interact(const Eigen::VectorXd& log_mu, const Eigen::MatrixXd& log_pi,
                            Mixing mixing) {
  const Eigen::Index M = log_mu.size();
  Interaction out;
  out.log_prior.resize(M);
  out.weight = Eigen::MatrixXd::Zero(M, M);
  out.source.assign(static_cast<std::size_t>(M), -1);
  for (Eigen::Index j = 0; j < M; ++j) {
    const Eigen::VectorXd score = log_mu + log_pi.col(j);
    if (mixing == Mixing::kImm) {
      const double lse = LogSumExp(score);
      out.log_prior(j) = lse;
      if (lse > -std::numeric_limits<double>::infinity()) {
        out.weight.col(j) = (score.array() - lse).exp().matrix();
      }
    } else {
      Eigen::Index best = j;  // ties keep the hypothesis's own history
      for (Eigen::Index i = 0; i < M; ++i) {
        if (score(i) > score(best)) best = i;
      }
      out.log_prior(j) = score(best);
      out.weight(best, j) = 1.0;
      out.source[static_cast<std::size_t>(j)] = static_cast<int>(best);
    }
  }
  return out;
}

/// log μ_j ∝ log c̄_j + log L_j, normalised (Σ μ = 1). A hypothesis with
/// log L = −∞ or NaN gets μ = 0; if every one does, the prior is kept.
inline Eigen::VectorXd PosteriorLogProbabilities(const Eigen::VectorXd& log_prior,
                                                 const Eigen::VectorXd& log_likelihood) {
  // Likelihoods relative to the largest finite one first: at |log L| ~ 1e300
  // a sum with the log prior would round the prior away.
  double l_max = -std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < log_likelihood.size(); ++j) {
    const double l = log_likelihood(j);
    if (std::isfinite(l) && l > l_max) l_max = l;
  }
  Eigen::VectorXd joint = log_prior;
  for (Eigen::Index j = 0; j < joint.size(); ++j) {
    const double l = log_likelihood(j);
    joint(j) = std::isfinite(l) ? joint(j) + (l - l_max) : -std::numeric_limits<double>::infinity();
  }
  double norm = LogSumExp(joint);
  if (!(norm > -std::numeric_limits<double>::infinity())) {
    joint = log_prior;
    norm = LogSumExp(joint);
  }
  return (joint.array() - norm).matrix();
}

/// The moment match Σ_i w_i N(x_i, P_i): x = Σ w_i x_i,
/// P = Σ w_i (P_i + (x_i − x)(x_i − x)ᵀ). Components with w_i = 0 are skipped.
inline HypothesisMoments MatchMoments(const std::vector<HypothesisMoments>& components,
                                      const Eigen::VectorXd& w) {
  HypothesisMoments out = components.front();
  out.x.setZero();
  for (std::size_t i = 0; i < components.size(); ++i) {
    if (w(static_cast<Eigen::Index>(i)) > 0)
      out.x += w(static_cast<Eigen::Index>(i)) * components[i].x;
  }
  out.P.setZero();
  for (std::size_t i = 0; i < components.size(); ++i) {
    const double wi = w(static_cast<Eigen::Index>(i));
    if (!(wi > 0)) continue;
    const HypothesisMoments::Vector d = components[i].x - out.x;
    out.P += wi * (components[i].P + d * d.transpose());
  }
  return out;
}

template <class Input, class Measurement>
class MultipleModelFilter {
 public:
  using HypothesisType = Hypothesis<Input, Measurement>;

  /// `transition`: Π (M×M, row-stochastic: Π(i, j) = P(j at k | i at k−1));
  /// `initial`: μ at sample 0 (M, sums to 1). Throws std::invalid_argument
  /// for mismatched sizes or entries outside [0, 1].
  MultipleModelFilter(std::vector<std::unique_ptr<HypothesisType>> hypotheses,
                      const Eigen::MatrixXd& transition, const Eigen::VectorXd& initial,
                      Mixing mixing)
      : hypotheses_(std::move(hypotheses)), mixing_(mixing) {
    const Eigen::Index M = static_cast<Eigen::Index>(hypotheses_.size());
    if (M < 1 || transition.rows() != M || transition.cols() != M || initial.size() != M) {
      throw std::invalid_argument("MultipleModelFilter: sizes do not match");
    }
    if ((transition.array() < 0).any() || (transition.array() > 1).any() ||
        (initial.array() < 0).any() || !transition.allFinite() || !initial.allFinite()) {
      throw std::invalid_argument("MultipleModelFilter: probabilities must be in [0, 1]");
    }
    log_pi_ = transition.array().log().matrix();
    log_mu_ = (initial.array() / initial.sum()).log().matrix();
    log_likelihood_ = Eigen::VectorXd::Zero(M);
  }

  /// Interaction, then every hypothesis's prediction. A hypothesis whose
  /// prediction fails drops to μ = 0; false if every one failed.
  bool Predict(const Input& u, double dt) {
    last_ = Interact(log_mu_, log_pi_, mixing_);
    const std::size_t M = hypotheses_.size();
    if (mixing_ == Mixing::kPrune) {
      // Reseed from the survivors' moments as they were before any reset.
      std::vector<HypothesisMoments> seeds(M);
      for (std::size_t j = 0; j < M; ++j) {
        const int i = last_.source[j];
        if (i != static_cast<int>(j)) seeds[j] = hypotheses_[j]->Augment(hypotheses_[i]->Moments());
      }
      for (std::size_t j = 0; j < M; ++j) {
        if (last_.source[j] != static_cast<int>(j)) hypotheses_[j]->Reset(seeds[j]);
      }
    } else {
      std::vector<HypothesisMoments> own(M);
      for (std::size_t i = 0; i < M; ++i) own[i] = hypotheses_[i]->Moments();
      std::vector<HypothesisMoments> mixed(M);
      for (std::size_t j = 0; j < M; ++j) {
        std::vector<HypothesisMoments> components(M);
        for (std::size_t i = 0; i < M; ++i) components[i] = hypotheses_[j]->Augment(own[i]);
        mixed[j] = MatchMoments(components, last_.weight.col(static_cast<Eigen::Index>(j)));
      }
      for (std::size_t j = 0; j < M; ++j) {
        if (last_.log_prior(static_cast<Eigen::Index>(j)) > -kInf) hypotheses_[j]->Reset(mixed[j]);
      }
    }
    bool any = false;
    for (std::size_t j = 0; j < M; ++j) {
      if (hypotheses_[j]->Predict(u, dt)) {
        any = true;
      } else {
        last_.log_prior(static_cast<Eigen::Index>(j)) = -kInf;
      }
    }
    predicted_ = true;
    return any;
  }

  /// Every hypothesis's update, then μ. False when every update failed
  /// (μ is then left at its prior).
  bool Update(const Measurement& y) {
    const Eigen::VectorXd log_prior = predicted_ ? last_.log_prior : log_mu_;
    bool any = false;
    for (std::size_t j = 0; j < hypotheses_.size(); ++j) {
      const Eigen::Index jj = static_cast<Eigen::Index>(j);
      if (!(log_prior(jj) > -kInf)) {  // no history left: not updated, μ stays 0
        log_likelihood_(jj) = -kInf;
        continue;
      }
      const HypothesisUpdate up = hypotheses_[j]->Update(y);
      log_likelihood_(jj) = up.ok ? up.log_likelihood : -kInf;
      any = any || up.ok;
    }
    if (any) log_mu_ = PosteriorLogProbabilities(log_prior, log_likelihood_);
    predicted_ = false;
    return any;
  }

  const Eigen::VectorXd& log_probabilities() const { return log_mu_; }
  Eigen::VectorXd probabilities() const { return log_mu_.array().exp().matrix(); }
  /// The index of the largest μ (the lowest index on a tie).
  int most_probable() const {
    Eigen::Index best = 0;
    log_mu_.maxCoeff(&best);
    return static_cast<int>(best);
  }
  /// log N(ν; 0, S) of each hypothesis at the last update (−∞ if not updated).
  const Eigen::VectorXd& log_likelihoods() const { return log_likelihood_; }
  const Interaction& last_interaction() const { return last_; }
  const HypothesisType& hypothesis(int i) const {
    return *hypotheses_[static_cast<std::size_t>(i)];
  }
  HypothesisType& hypothesis(int i) { return *hypotheses_[static_cast<std::size_t>(i)]; }
  int size() const { return static_cast<int>(hypotheses_.size()); }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<std::unique_ptr<HypothesisType>> hypotheses_;
  Mixing mixing_;
  Eigen::MatrixXd log_pi_;
  Eigen::VectorXd log_mu_, log_likelihood_;
  Interaction last_;
  bool predicted_ = false;
};

}  // namespace stewart
