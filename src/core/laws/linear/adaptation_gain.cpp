// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/linear/adaptation_gain.hpp"

#include <cmath>
#include <limits>

namespace fel {

std::string gainTypeName(GainType g) {
  switch (g) {
    case GainType::kFixed: return "fixed";
    case GainType::kVariable: return "variable";
    case GainType::kForgetting: return "forgetting";
  }
  return "fixed";
}

GainType parseGainType(const std::string& s) {
  if (s == "fixed") return GainType::kFixed;
  if (s == "variable") return GainType::kVariable;
  if (s == "forgetting") return GainType::kForgetting;
  throw Error("gain", "unknown gain type '" + s + "' (expected fixed, variable or forgetting)");
}

namespace {
// The ranges of the run-time gains, used by validate() and reported by gains().
constexpr double kInf = std::numeric_limits<double>::infinity();
const GainRange kAlphaRange{0.0, kInf, true, false};
const GainRange kSigmaRange{0.0, kInf, true, false};
const GainRange kLambdaRange{0.0, kInf, false, false};
}  // namespace

void AdaptationGain::Params::validate() const {
  switch (type) {
    case GainType::kFixed:
      requireKey(kAlphaRange.contains(alpha), "alpha", "must be > 0");
      break;
    case GainType::kForgetting:
      requireKey(kLambdaRange.contains(lambda), "lambda", "must be >= 0 [1/s]");
      [[fallthrough]];
    case GainType::kVariable:
      requireKey(kSigmaRange.contains(sigma), "sigma", "must be > 0");
      requireKey(resync_steps >= 1, "resync_steps", "must be >= 1");
      break;
  }
}

std::vector<TunableGain> AdaptationGain::Params::gains() const {
  switch (type) {
    case GainType::kFixed:
      return {{"alpha", alpha, kAlphaRange, "fixed learning rate alpha [1/(signal^2 s)]"}};
    case GainType::kVariable:
      return {{"sigma", sigma, kSigmaRange, "initial gain Z(0) = sigma I (acts from the next reset)"}};
    case GainType::kForgetting:
      return {{"sigma", sigma, kSigmaRange, "initial gain Z(0) = sigma I (acts from the next reset)"},
              {"lambda", lambda, kLambdaRange, "forgetting rate lambda [1/s]"}};
  }
  return {};
}

void AdaptationGain::Params::setGain(const std::string& name, double value) {
  Params p = *this;
  bool known = false;
  for (const auto& g : gains()) known = known || g.name == name;
  if (!known) {
    std::string list;
    for (const auto& g : gains()) list += (list.empty() ? "" : ", ") + g.name;
    throw Error(name, "the " + gainTypeName(type) + " gain has no run-time gain '" + name + "' (gains: " + list + ")");
  }
  if (name == "alpha") p.alpha = value;
  if (name == "sigma") p.sigma = value;
  if (name == "lambda") p.lambda = value;
  p.validate();
  *this = p;
}

void AdaptationGain::setParams(const Params& p) {
  require(p.type == p_.type, "gain: the gain type is not changed at run time (" + gainTypeName(p_.type) +
                                 " -> " + gainTypeName(p.type) + ")");
  p.validate();
  p_ = p;
}

AdaptationGain::AdaptationGain(Params p) : p_(p) { p_.validate(); }

void AdaptationGain::reset(const Mat& theta0) {
  const auto k = theta0.cols();
  if (!hasInformation()) {
    A_.resize(0, 0);
    B_.resize(0, 0);
    return;
  }
  A_ = Mat::Identity(k, k) / p_.sigma;
  B_ = theta0 / p_.sigma;
  P_ = Mat::Identity(k, k) * p_.sigma;
  since_resync_ = 0;
}

void AdaptationGain::resync(Mat& theta) {
  const Eigen::LDLT<Mat> ldlt(A_);
  P_ = ldlt.solve(Mat::Identity(A_.rows(), A_.cols()));
  theta = ldlt.solve(B_.transpose()).transpose();
  since_resync_ = 0;
}

void AdaptationGain::gradientStep(Mat& theta, const Vec& teach, const Vec& xi, double Ts) const {
  theta.noalias() += (p_.alpha * Ts) * teach * xi.transpose();
}

void AdaptationGain::errorModelStep(Mat& theta, const Vec& eps, const Eigen::Ref<const Vec>& target,
                                    const Eigen::Ref<const Vec>& xit, double Ts) {
  if (p_.type == GainType::kFixed) {
    // Exact over the period with xi~ held: along xi~, eps decays as exp(-alpha |xi~|^2 t).
    const double n2 = xit.squaredNorm();
    const double g = n2 > 1e-300 ? -std::expm1(-p_.alpha * n2 * Ts) / n2 : p_.alpha * Ts;
    theta.noalias() += (g * eps) * xit.transpose();
    return;
  }
  double a = 1.0, wgt = Ts;
  if (p_.type == GainType::kForgetting && p_.lambda > 0.0) {
    a = std::exp(-p_.lambda * Ts);
    wgt = -std::expm1(-p_.lambda * Ts) / p_.lambda;
  }
  // Information form (exactly (72)-(73)): A <- a A + w xi~ xi~^T, B <- a B + w t xi~^T.
  if (a != 1.0) {
    A_ *= a;
    B_ *= a;
  }
  A_.noalias() += (wgt * xit) * xit.transpose();
  B_.noalias() += (wgt * target) * xit.transpose();
  if (++since_resync_ >= p_.resync_steps) {
    // Theta = B A^{-1}; A is symmetric positive definite (sigma^-1 I + Gram), so LDLT.
    resync(theta);
    return;
  }
  // Sherman–Morrison: with c = w / a, P_{k+1} = (P - c g g^T / (1 + c xi~^T g)) / a, g = P xi~,
  // and P_{k+1} xi~ = g / (a (1 + c xi~^T g)); Theta_{k+1} = Theta_k + w eps xi~^T P_{k+1}.
  g_.noalias() = P_ * xit;
  const double c = wgt / a;
  const double d = 1.0 + c * xit.dot(g_);
  P_.noalias() -= ((c / d) * g_) * g_.transpose();
  if (a != 1.0) P_ /= a;
  theta.noalias() += ((wgt / (a * d)) * eps) * g_.transpose();
}

void AdaptationGain::setInformation(const Mat& A, const Mat& B, Mat& theta) {
  A_ = A;
  B_ = B;
  resync(theta);
}

void AdaptationGain::followTheta(Mat& theta) {
  if (!hasInformation()) return;
  B_ = theta * A_;  // keep Theta = B A^{-1}
  resync(theta);
}

}  // namespace fel
