// SPDX-License-Identifier: BSD-3-Clause
/// @file adaptation_gain.hpp
/// The adaptation gain of the linear FEL laws (Noguchi 2011, Ch. 3-4): how Theta moves given the
/// learning signal and the regressor.
///
///  - fixed: Theta' = alpha eps xi~^T for the error-model laws, integrated exactly over a period
///    with xi~ held (eps decays along xi~ as exp(-alpha |xi~|^2 t)), so a large alpha cannot make
///    the discretization itself unstable; the gradient laws' Theta' = alpha u_fb xi^T by forward
///    Euler (their instability is real and must be reproduced, not damped);
///  - variable: the information form A = sigma^-1 I + ∫ xi~ xi~^T, B = sigma^-1 Theta(0) +
///    ∫ (1/ell u) xi~^T, Theta = B A^{-1} (exactly eqs. (72)-(73), never Euler on Z);
///  - forgetting: A' = -lambda A + xi~ xi~^T, B' = -lambda B + (1/ell u) xi~^T (eq. (74)).
/// Between resyncs P = A^{-1} and Theta follow the Sherman-Morrison rank-one update; every
/// resync_steps updates both are recomputed from A and B (LDLT), so round-off cannot accumulate.
///
/// The law owns Theta; the gain owns the information matrices and updates Theta in place.
#pragma once

#include <string>
#include <vector>

#include "feedback_error_learning/core/tunable.hpp"
#include "feedback_error_learning/core/types.hpp"

namespace fel {

enum class GainType { kFixed, kVariable, kForgetting };
std::string gainTypeName(GainType g);
/// @throws Error for anything but "fixed", "variable", "forgetting".
GainType parseGainType(const std::string& s);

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

  /// Restarts at Theta(0) = theta0: A = I / sigma, B = theta0 / sigma, P = sigma I.
  void reset(const Mat& theta0);
  /// Gradient law: Theta += alpha Ts teach xi^T (fixed gain).
  void gradientStep(Mat& theta, const Vec& teach, const Vec& xi, double Ts) const;
  /// Error-model law with the learning error eps = target - Theta xi~ (computed by the caller).
  void errorModelStep(Mat& theta, const Vec& eps, const Eigen::Ref<const Vec>& target,
                      const Eigen::Ref<const Vec>& xit, double Ts);

  /// The information matrices (empty for the fixed gain).
  const Mat& information() const { return A_; }
  const Mat& informationTarget() const { return B_; }
  /// Replaces A and B (the caller checked sizes and that A is symmetric positive definite) and
  /// sets Theta = B A^{-1}.
  void setInformation(const Mat& A, const Mat& B, Mat& theta);
  /// After Theta was set from outside: B = Theta A, so that Theta = B A^{-1} stays true.
  void followTheta(Mat& theta);

 private:
  /// P = A^{-1} and Theta = B A^{-1} from the information matrices.
  void resync(Mat& theta);

  Params p_;
  Mat A_, B_;  ///< information matrix and its target (variable / forgetting)
  Mat P_;      ///< A^{-1}
  Vec g_;      ///< P xi~ (buffer)
  int since_resync_ = 0;
};

}  // namespace fel
