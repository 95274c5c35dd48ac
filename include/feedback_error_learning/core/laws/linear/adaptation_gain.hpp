// SPDX-License-Identifier: BSD-3-Clause
/// @file adaptation_gain.hpp
/// The adaptation gain of the linear FEL laws (Noguchi 2011, Ch. 3-4): how Theta moves given the
/// learning signal and the regressor, in sampled and in continuous time.
///
/// The definitions are the continuous-time ODEs of the thesis:
///  - gradient laws (fixed gain only): Theta' = alpha u_fb xi^T ((4), (35));
///  - fixed gain of the error-model laws: Theta' = alpha eps xi~^T, eps = (1/ell) u - Theta xi~
///    ((71), (130));
///  - variable gain, in information form: A' = xi~ xi~^T, B' = (1/ell u) xi~^T,
///    A(0) = sigma^-1 I, B(0) = sigma^-1 Theta(0), Theta = B A^{-1} (exactly (72)-(73), (82)-(83));
///  - forgetting: A' = -lambda A + xi~ xi~^T, B' = -lambda B + (1/ell u) xi~^T (eq. (74)).
/// continuousDerivative() gives them for simulation.integrator: continuous. The sampled steps
/// are their solutions over one period with the regressor held: exact for the error-model laws
/// (along xi~, eps decays as exp(-alpha |xi~|^2 t), so a large alpha cannot make the
/// discretization itself unstable; A and B gain Ts xi~ xi~^T, Ts t xi~^T, or their forgetting
/// integrals), forward Euler for the gradient laws (their instability is real and must be
/// reproduced, not damped). Between resyncs P = A^{-1} and Theta follow the Sherman-Morrison
/// rank-one update; every resync_steps updates both are recomputed from A and B (LDLT), so
/// round-off cannot accumulate.
///
/// Structure. By default every entry of Theta is learned (A, B as above: A is shared by the m
/// rows, Z = A^{-1} of (72)). A ThetaStructure ties entries to common parameters (Noguchi Ch. 4:
/// G = I_m ⊗ Ḡ, Sec. 4.2, (61)-(62)); the gain then learns the parameter vector theta_s with
/// vec(Theta) = S theta_s, eps = (1/ell) u - Phi^T theta_s, Phi = S^T (xi~ ⊗ I_m) — the same laws
/// with the regressor Phi: fixed theta_s' = alpha Phi eps, variable A' = Phi Phi^T,
/// b' = Phi (1/ell) u, theta_s = A^{-1} b (A is p x p, "B" the row b^T).
///
/// The law owns Theta; the gain owns the information matrices and updates Theta in place.
#pragma once

#include "feedback_error_learning/core/laws/law_state.hpp"

#include <string>
#include <vector>

#include "feedback_error_learning/core/tunable.hpp"
#include "feedback_error_learning/core/types.hpp"

namespace fel {

enum class GainType { kFixed, kVariable, kForgetting };
std::string gainTypeName(GainType g);
/// @throws Error for anything but "fixed", "variable", "forgetting".
GainType parseGainType(const std::string& s);

/// Which entries of an m x k Theta are learned, and which share a parameter: entry (i, j) is
/// parameter index[j m + i] (column-major), or a structural zero when that is -1.
struct ThetaStructure {
  int rows = 0, cols = 0, params = 0;
  std::vector<int> index;
  /// Every entry its own parameter (the default: no structure).
  bool isFull() const { return params == rows * cols; }
  static ThetaStructure full(int m, int k);
  /// Columns [c0, c0 + m nu) hold G = I_m ⊗ Ḡ (Ḡ: 1 x nu, shared by the m rows, zero off the
  /// diagonal blocks); every other entry is free.
  static ThetaStructure kroneckerTied(int m, int k, int c0, int nu);
  /// theta_s of a Theta in the structure. @throws Error (key "theta0") if Theta is not in it.
  Vec toParams(const Mat& theta) const;
  /// Theta of theta_s.
  void toTheta(const Eigen::Ref<const Vec>& ps, Mat& theta) const;
};

class AdaptationGain {
 public:
  /// YAML: compensator.laws.<id>.{gain, alpha, sigma, lambda, resync_steps}.
  struct Params {
    GainType type = GainType::kFixed;
    double alpha = 1.0;     ///< fixed learning rate alpha > 0 [1/(signal^2 s)]
    double sigma = 1e4;     ///< variable / forgetting: Z(0) = sigma I, sigma > 0
    double lambda = 0.0;    ///< forgetting rate [1/s] >= 0
    int resync_steps = 1000;  ///< LDLT resync period of the rank-one update; 1 = solve every step
    /// @throws Error naming the key ("alpha", "sigma", "lambda", "resync_steps").
    void validate() const;
    /// The run-time gains of this type with their ranges (those validate() checks): fixed:
    /// alpha; variable: sigma; forgetting: sigma, lambda.
    std::vector<TunableGain> gains() const;
    /// Sets one of gains(). @throws Error(name, why) (unknown, or refused by validate()).
    void setGain(const std::string& name, double value);
  };

  AdaptationGain() = default;
  /// @throws Error (see Params::validate).
  explicit AdaptationGain(Params p);

  const Params& params() const { return p_; }
  /// Changes alpha / sigma / lambda from the next update on (sigma: Z(0) = sigma I, so it
  /// acts from the next reset). @throws Error (and changes nothing) when p is invalid or of
  /// another gain type.
  void setParams(const Params& p);
  GainType type() const { return p_.type; }
  /// True for the variable and forgetting gains (they keep A and B).
  bool hasInformation() const { return p_.type != GainType::kFixed; }
  /// Ties entries of Theta (before reset()). A full structure is the default.
  void setStructure(ThetaStructure s);
  /// True when a structure other than the full one is set.
  bool structured() const { return structured_; }
  const ThetaStructure& structure() const { return s_; }

  /// Restarts at Theta(0) = theta0: A = I / sigma, B = theta0 / sigma, P = sigma I.
  /// @throws Error (key "theta0") when theta0 is not in the structure.
  void reset(const Mat& theta0);
  /// Gradient law: Theta += alpha Ts teach xi^T (fixed gain; no structure).
  void gradientStep(Mat& theta, const Vec& teach, const Vec& xi, double Ts) const;
  /// Error-model law with the learning error eps = target - Theta xi~ (computed by the caller).
  void errorModelStep(Mat& theta, const Vec& eps, const Eigen::Ref<const Vec>& target,
                      const Eigen::Ref<const Vec>& xit, double Ts);

  /// The information matrices (empty for the fixed gain): k x k and m x k, or with a structure
  /// p x p and 1 x p.
  const Mat& information() const { return A_; }
  const Mat& informationTarget() const { return B_; }
  /// Replaces A and B (the caller checked sizes and that A is symmetric positive definite) and
  /// sets Theta = B A^{-1}.
  void setInformation(const Mat& A, const Mat& B, Mat& theta);
  /// After Theta was set from outside: B = Theta A, so that Theta = B A^{-1} stays true.
  /// @throws Error (key "theta") when Theta is not in the structure.
  void followTheta(Mat& theta);
  /// The internal state for checkpoints: A, B, P, theta_s and the resync counter, as they are
  /// (a restored gain goes on bit for bit; setInformation() would recompute P).
  void saveState(const StateWriter& w) const;
  void loadState(const StateReader& r);

  /// @name Continuous time (simulation.integrator: continuous)
  /// The gain's ODE state q: Theta itself (fixed gain: vec(Theta), or theta_s), or the scaled
  /// information matrices sigma A (upper triangle, column by column) and sigma B (column-major),
  /// which start at I and sigma^-1 Theta(0) sigma = Theta(0), so that the solver's tolerances
  /// see O(1) numbers from the start. Theta = B A^{-1} either way.
  ///@{
  /// Size of q for an m x k Theta.
  int continuousSize(int m, int k) const;
  /// q at the current Theta (and A, B).
  void packContinuous(const Mat& theta, Eigen::Ref<Vec> q) const;
  /// Theta at the state q (variable / forgetting: B A^{-1} by Cholesky).
  void thetaAt(const Eigen::Ref<const Vec>& q, Mat& theta) const;
  /// Takes q back: A, B, P and Theta (the end of a continuous-time run or an event).
  void unpackContinuous(const Eigen::Ref<const Vec>& q, Mat& theta);
  /// Gradient law: q' = vec(alpha teach xi^T).
  void gradientDerivative(const Vec& teach, const Vec& xi, Eigen::Ref<Vec> dq) const;
  /// Error-model law at the state q with eps = target - Theta xi~: q' of the gain's ODE.
  void errorModelDerivative(const Eigen::Ref<const Vec>& q, const Vec& eps,
                            const Eigen::Ref<const Vec>& target, const Eigen::Ref<const Vec>& xit,
                            Eigen::Ref<Vec> dq) const;
  ///@}

 private:
  /// P = A^{-1} and Theta = B A^{-1} from the information matrices.
  void resync(Mat& theta);
  /// Phi (p x m) of the structure at xi~.
  void structuredRegressor(const Eigen::Ref<const Vec>& xit) const;
  int m() const { return s_.rows; }
  int k() const { return s_.cols; }

  Params p_;
  ThetaStructure s_;
  bool structured_ = false;
  Mat A_, B_;  ///< information matrix and its target (variable / forgetting)
  Mat P_;      ///< A^{-1}
  Vec g_;      ///< P xi~ (buffer)
  Vec ps_;     ///< theta_s (structured)
  int since_resync_ = 0;
  /// resync()'s decomposition of A, kept (sized at reset()): the periodic resync allocates
  /// nothing (issue #12).
  Eigen::LDLT<Mat> ldlt_;
  mutable Mat phi_, ahat_, bhat_;  // buffers (structured regressor; thetaAt's factor, solutions)
};

}  // namespace fel
