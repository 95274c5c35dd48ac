// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/linear/error_model_regressor.hpp"
#include "feedback_error_learning/core/lti/gemv.hpp"

namespace fel {

ErrorModelRegressor::ErrorModelRegressor(const TfMatrix& tf, int y_inputs, double Ts, Hold y_hold) {
  // Inputs [y (first-order hold); u (ZOH)]: exp([[A, B, 0], [0, 0, I], [0, 0, 0]] Ts) gives
  // Phi, Gamma1 = int_0^Ts e^{A s} ds B and Gamma2 = int_0^Ts e^{A s} (Ts - s) ds B.
  ss_ = tf.realizeByColumn();
  const StateSpace& ss = ss_;
  const int n = ss.numStates(), p = ss.numInputs();
  Mat M = Mat::Zero(n + 2 * p, n + 2 * p);
  M.topLeftCorner(n, n) = ss.A;
  M.block(0, n, n, p) = ss.B;
  M.block(n, n + p, p, p) = Mat::Identity(p, p);
  const Mat E = expm(M * Ts);
  Ad_ = E.topLeftCorner(n, n);
  const Mat B0 = E.block(0, n, n, p);
  B1_ = E.block(0, n + p, n, p) / Ts;
  B1_.rightCols(p - y_inputs).setZero();  // u / u~ columns: held exactly (ZOH)
  if (y_hold == Hold::kZoh) B1_.setZero();  // y held too
  foh_ = y_hold == Hold::kFoh && B1_.size() > 0;
  Bp_ = B0 - B1_;
  C_ = ss.C;
  D_ = ss.D;
  reset();
}

void ErrorModelRegressor::reset() {
  x_.setZero(Ad_.rows());
  has_prev_ = false;
}

void ErrorModelRegressor::setState(const Vec& x) {
  require(x.size() == numStates(), "regressor: state has the wrong size");
  x_ = x;
  has_prev_ = false;
}

void ErrorModelRegressor::saveState(const StateWriter& w) const {
  StateWriter o = w;
  o.vec("x", x_);
  o.vec("prev", has_prev_ ? prev_ : Vec::Zero(inputs()));
  o.scalar("has_prev", has_prev_ ? 1.0 : 0.0);
}

void ErrorModelRegressor::loadState(const StateReader& r) {
  x_ = r.vec("x", numStates());
  const Vec p = r.vec("prev", inputs());
  has_prev_ = r.scalar("has_prev") != 0.0;
  if (has_prev_) prev_ = p;
}

const Vec& ErrorModelRegressor::advance(const Vec& v) {
  require(v.size() == inputs(), "regressor: input has the wrong size");
  if (has_prev_) {
    // x_k = Ad x_{k-1} + B0 v_{k-1} + B1 (v_k - v_{k-1}) = Ad x + (B0 - B1) v_{k-1} + B1 v_k
    gemv(Ad_, x_, tmp_);
    gemvAdd(Bp_, prev_, tmp_);
    if (foh_) gemvAdd(B1_, v, tmp_);
    x_.swap(tmp_);
  }
  prev_ = v;
  has_prev_ = true;
  gemv(C_, x_, out_);
  gemvAdd(D_, v, out_);
  return out_;
}

}  // namespace fel
