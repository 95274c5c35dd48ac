// SPDX-License-Identifier: BSD-3-Clause
/// @file lti_block.hpp
/// A discrete-time LTI block stepping at Ts with its input held over the period (ZOH).
///
/// Per-step order (DESIGN §3): y_k = output(u_k) = C x_k + D u_k (const), then step(u_k)
/// advances x_{k+1} = Ad x_k + Bd u_k.
#pragma once

#include "feedback_error_learning/core/lti/gemv.hpp"
#include "feedback_error_learning/core/lti/state_space.hpp"
#include "feedback_error_learning/core/lti/transfer_function.hpp"

namespace fel {

class LtiBlock {
 public:
  LtiBlock() = default;
  /// @pre Ts > 0; ss consistent.
  LtiBlock(const StateSpace& ss, double Ts);
  LtiBlock(const TfMatrix& tf, double Ts) : LtiBlock(tf.realize(), Ts) {}
  LtiBlock(const TransferFunction& tf, double Ts) : LtiBlock(tf.realize(), Ts) {}
  /// With the chosen input hold (Hold::kFoh: see discretizeFoh; the state is then xi, and the
  /// first step starts from x = 0, i.e. xi_0 = -G2 u_0).
  LtiBlock(const StateSpace& ss, double Ts, Hold hold);

  int numStates() const { return static_cast<int>(d_.Ad.rows()); }
  int numInputs() const { return static_cast<int>(d_.Bd.cols()); }
  int numOutputs() const { return static_cast<int>(d_.C.rows()); }
  double Ts() const { return d_.Ts; }
  const StateSpace& continuous() const { return ss_; }
  const DiscreteStateSpace& discrete() const { return d_; }
  bool hasFeedthrough() const { return d_.D.size() > 0 && d_.D.cwiseAbs().maxCoeff() > 0.0; }
  Hold hold() const { return hold_; }

  /// y_k = C x_k + D u_k. @pre u.size() == numInputs()
  Vec output(const Vec& u) const;
  /// output() into y (no allocation once y has its size). Inline: the common case (input of
  /// the right size, not a FOH block's first output) is two small products.
  void outputInto(const Vec& u, Vec& y) const {
    if (u.size() != numInputs() || (hold_ == Hold::kFoh && fresh_)) {
      outputSlow(u, y);
      return;
    }
    ltiOutput(d_.C, d_.D, x_, u, y);  // = C x + D u, as Eigen's "product + product" assignment
  }
  /// y_k = C x_k (valid for strictly proper ZOH blocks, or when the input is unknown yet).
  Vec stateOutput() const { return d_.C * x_; }
  void stateOutputInto(Vec& y) const { y.noalias() = d_.C * x_; }
  /// x_{k+1} = Ad x_k + Bd u_k. Inline like outputInto().
  void step(const Vec& u) {
    if (u.size() != numInputs() || (hold_ == Hold::kFoh && fresh_)) {
      stepSlow(u);
      return;
    }
    fresh_ = false;
    ltiStep(d_.Ad, d_.Bd, x_, u, tmp_);
  }
  /// step() for a single-input block, without building a vector.
  void stepScalar(double u) {
    const Eigen::Index n = x_.size();
    if (numInputs() != 1 || (hold_ == Hold::kFoh && fresh_) || !detail::hasKernel(n, 1)) {
      stepScalarSlow(u);
      return;
    }
    fresh_ = false;
    detail::kLtiStepScalar[n - 1](d_.Ad.data(), d_.Bd.data(), x_.data(), u);
  }
  const Vec& state() const { return x_; }
  void setState(const Vec& x);
  /// Sets the block to the continuous-time state x of its realization at an instant where the
  /// input is u (FOH: the stored state is xi = x - G2 u; ZOH: x itself).
  void setContinuousState(const Vec& x, const Vec& u);
  void reset() { x_.setZero(numStates()); fresh_ = true; }

 private:
  /// The general forms of outputInto, step and stepScalar: size checks, the FOH start, and
  /// blocks beyond the fixed-shape kernels.
  void outputSlow(const Vec& u, Vec& y) const;
  void stepSlow(const Vec& u);
  void stepScalarSlow(double u);
  StateSpace ss_;
  DiscreteStateSpace d_;
  Vec x_;
  Hold hold_ = Hold::kZoh;
  Mat g2_;            // FOH only
  bool fresh_ = true; // FOH: no step taken yet since construction/reset
  Vec tmp_;  // scratch for the allocation-free step
};

}  // namespace fel
