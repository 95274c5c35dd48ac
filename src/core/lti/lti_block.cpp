// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/lti/lti_block.hpp"
#include "feedback_error_learning/core/lti/gemv.hpp"

namespace fel {

LtiBlock::LtiBlock(const StateSpace& ss, double Ts) : ss_(ss), d_(discretizeZoh(ss, Ts)) {
  x_ = Vec::Zero(ss.numStates());
  tmp_ = Vec::Zero(ss.numStates());
}

LtiBlock::LtiBlock(const StateSpace& ss, double Ts, Hold hold) : ss_(ss), hold_(hold) {
  if (hold == Hold::kFoh) {
    FohDiscretization f = discretizeFoh(ss, Ts);
    d_ = std::move(f.d);
    g2_ = std::move(f.G2);
  } else {
    d_ = discretizeZoh(ss, Ts);
  }
  x_ = Vec::Zero(ss.numStates());
  tmp_ = Vec::Zero(ss.numStates());
}

namespace {
// The size checks run every step: build the message only when one fails (a require() with a
// concatenated message allocates on every call).
[[noreturn]] void badInputSize(Eigen::Index got, int expected) {
  throw Error("LTI block: input has size " + std::to_string(got) + ", expected " +
              std::to_string(expected));
}
}  // namespace

Vec LtiBlock::output(const Vec& u) const {
  Vec y;
  outputInto(u, y);
  return y;
}

void LtiBlock::outputSlow(const Vec& u, Vec& y) const {
  if (u.size() != numInputs()) badInputSize(u.size(), numInputs());
  // FOH before the first step: xi_0 = -G2 u_0, so that the continuous state starts at x = 0.
  if (hold_ == Hold::kFoh && fresh_) {
    y.noalias() = d_.C * Vec(-g2_ * u) + d_.D * u;
    return;
  }
  gemv(d_.C, x_, y);  // = C x + D u, as Eigen's "product + product" assignment
  gemvAdd(d_.D, u, y);
}

void LtiBlock::stepSlow(const Vec& u) {
  if (u.size() != numInputs()) badInputSize(u.size(), numInputs());
  if (hold_ == Hold::kFoh && fresh_) x_ = -g2_ * u;
  fresh_ = false;
  ltiStep(d_.Ad, d_.Bd, x_, u, tmp_);
}

void LtiBlock::stepScalarSlow(double u) {
  require(numInputs() == 1, "LTI block: stepScalar needs a single-input block");
  if (hold_ == Hold::kFoh && fresh_) x_ = -g2_.col(0) * u;
  fresh_ = false;
  const Eigen::Index n = x_.size();
  if (detail::hasKernel(n, 1)) {
    detail::kLtiStepScalar[n - 1](d_.Ad.data(), d_.Bd.data(), x_.data(), u);
    return;
  }
  gemv(d_.Ad, x_, tmp_);
  const double* b = d_.Bd.data();  // tmp_ += Bd.col(0) * u, entry by entry
  double* t = tmp_.data();
  for (Eigen::Index i = 0; i < tmp_.size(); ++i) t[i] += b[i] * u;
  x_.swap(tmp_);
}

void LtiBlock::setState(const Vec& x) {
  require(x.size() == numStates(), "LTI block: state has size " + std::to_string(x.size()) +
                                       ", expected " + std::to_string(numStates()));
  x_ = x;
  fresh_ = false;
}

void LtiBlock::setContinuousState(const Vec& x, const Vec& u) {
  if (hold_ == Hold::kFoh) {
    if (u.size() != numInputs()) badInputSize(u.size(), numInputs());
    setState(x - g2_ * u);
  } else {
    setState(x);
  }
}

}  // namespace fel
