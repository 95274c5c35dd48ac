// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/linear/error_model_regressor.hpp"
#include "feedback_error_learning/core/lti/gemv.hpp"

#include <algorithm>
#include <cmath>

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
  sAd_.build(Ad_);
  sB1_.build(B1_);
  sBp_.build(Bp_);
  sC_.build(C_);
  sD_.build(D_);
  sparse_ = sAd_.use && sB1_.use && sBp_.use && sC_.use && sD_.use;
  bAd_.build(Ad_);
  reset();
}

void ErrorModelRegressor::SparseRows::build(const Mat& M) {
  const Eigen::Index rows = M.rows(), cols = M.cols();
  use = rows > 1 && (cols < 128 || rows * cols <= 256);  // see gemv.hpp
  start.assign(1, 0);
  col.clear();
  val.clear();
  for (Eigen::Index i = 0; i < rows; ++i) {
    for (Eigen::Index j = 0; j < cols; ++j)
      if (M(i, j) != 0.0) {
        col.push_back(static_cast<int>(j));
        val.push_back(M(i, j));
      }
    start.push_back(static_cast<int>(col.size()));
  }
}

void ErrorModelRegressor::DiagonalBlocks::build(const Mat& M) {
  use = false;
  start.clear();
  size.clear();
  val.clear();
  const int n = static_cast<int>(M.rows());
  if (n == 0 || M.cols() != n) return;
  int s = 0;
  while (s < n) {
    // Grow [s, e) until no entry links it to a state outside.
    int e = s + 1;
    for (bool grown = true; grown;) {
      grown = false;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          if (M(i, j) == 0.0) continue;
          const bool in_i = i >= s && i < e, in_j = j >= s && j < e;
          if (in_i == in_j) continue;
          if (std::min(i, j) < s) return;  // links back to an earlier block: not block diagonal
          e = std::max(i, j) + 1;
          grown = true;
        }
    }
    if (e - s > 4) return;
    start.push_back(s);
    size.push_back(e - s);
    for (int j = s; j < e; ++j)
      for (int i = s; i < e; ++i) val.push_back(M(i, j));
    s = e;
  }
  use = true;
}

namespace {
/// y_i = 0 + s_i or y_i += s_i, s_i the sum over the nonzero entries of row i in column order
/// of M(i, j) x_j, started at 0 (the dense gemv's row sums; see SparseRows).
template <bool kAdd>
inline void sparseProduct(const std::vector<int>& start, const std::vector<int>& col,
                          const std::vector<double>& val, const double* x, double* y) {
  const size_t rows = start.size() - 1;
  const int* c = col.data();
  const double* v = val.data();
  for (size_t i = 0; i < rows; ++i) {
    double s = 0.0;
    for (int e = start[i]; e < start[i + 1]; ++e) s += v[e] * x[c[e]];
    if (kAdd) y[i] += s;
    else y[i] = 0.0 + s;
  }
}

/// M's product by detail::gemvColumns when it has at most 8 rows, else by its sparse rows S (the same
/// numbers for a finite x).
template <bool kAdd, class Rows>
inline void smallProduct(const Mat& M, const Rows& S, const double* x, double* y) {
  const int cols = static_cast<int>(M.cols());
  const double* a = M.data();
  switch (M.rows()) {
    case 1: detail::gemvColumns<1, kAdd>(a, cols, x, y); return;
    case 2: detail::gemvColumns<2, kAdd>(a, cols, x, y); return;
    case 3: detail::gemvColumns<3, kAdd>(a, cols, x, y); return;
    case 4: detail::gemvColumns<4, kAdd>(a, cols, x, y); return;
    case 5: detail::gemvColumns<5, kAdd>(a, cols, x, y); return;
    case 6: detail::gemvColumns<6, kAdd>(a, cols, x, y); return;
    case 7: detail::gemvColumns<7, kAdd>(a, cols, x, y); return;
    case 8: detail::gemvColumns<8, kAdd>(a, cols, x, y); return;
    default: sparseProduct<kAdd>(S.start, S.col, S.val, x, y); return;
  }
}

/// True when every entry is finite, without a branch per entry: d - d is 0 for a finite d and
/// NaN for an infinite or NaN one, and a NaN stays in the sum.
bool allFinite(const Vec& v) {
  const double* d = v.data();
  double z = 0.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) z += d[i] - d[i];
  return z == 0.0;
}
}  // namespace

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
  if (sparse_ && allFinite(v) && allFinite(x_) && (!has_prev_ || allFinite(prev_))) {
    // The products below over the nonzero entries or dense blocks only (the same numbers, see
    // SparseRows). Should the new state overflow, C's zeros make NaN of it here as in the dense
    // products (the sparse rows skipped them); the divergence test stops the run either way.
    if (has_prev_) {
      tmp_.resize(x_.size());
      if (bAd_.use) {
        const double* a = bAd_.val.data();
        for (size_t b = 0; b < bAd_.start.size(); ++b) {
          const int o = bAd_.start[b], n = bAd_.size[b];
          const double* xb = x_.data() + o;
          double* yb = tmp_.data() + o;
          switch (n) {
            case 1: detail::gemvColumns<1, false>(a, 1, xb, yb); break;
            case 2: detail::gemvColumns<2, false>(a, 2, xb, yb); break;
            case 3: detail::gemvColumns<3, false>(a, 3, xb, yb); break;
            default: detail::gemvColumns<4, false>(a, 4, xb, yb); break;
          }
          a += n * n;
        }
      } else {
        sparseProduct<false>(sAd_.start, sAd_.col, sAd_.val, x_.data(), tmp_.data());
      }
      smallProduct<true>(Bp_, sBp_, prev_.data(), tmp_.data());
      if (foh_) smallProduct<true>(B1_, sB1_, v.data(), tmp_.data());
      x_.swap(tmp_);
    }
    prev_ = v;
    has_prev_ = true;
    out_.resize(C_.rows());
    smallProduct<false>(C_, sC_, x_.data(), out_.data());
    smallProduct<true>(D_, sD_, v.data(), out_.data());
    return out_;
  }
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
