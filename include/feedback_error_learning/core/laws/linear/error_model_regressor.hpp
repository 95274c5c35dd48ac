// SPDX-License-Identifier: BSD-3-Clause
/// @file error_model_regressor.hpp
/// The regressor block of the error-model laws (fel_muramatsu, pit_fel_improved, vfel).
///
/// The error-model laws learn from the linear model (1/ell) u = Theta_0 xi~ with the regressor
/// in its equivalent form (Noguchi 2011, Secs. 2.3, 4.2, 5.2): xi~ is a fixed LTI image of the
/// measured (y, u) (or (y, u~) for VFEL), realised as one controllable-canonical block, exactly
/// discretized; with zero initial states this equals (69)/(128) exactly in continuous time.
///
/// Inputs [y; u]: the measured y by first-order hold (linear between y_{k-1} and y_k, y being a
/// continuous signal; or by ZOH), the held u by ZOH. Why foh: a ZOH of y lags the target
/// (1/ell) u (built from a truly held u) by Ts/2, an O(Ts) bias in Theta. The zoh choice holds
/// y_k like u_k, which makes the learned FF lead by about Ts/2 and so cancel the sample-and-hold
/// delay of the loop (doc/reproduction/random_search.md, the regressor-hold reading).
#pragma once

#include <vector>

#include "feedback_error_learning/core/laws/law_state.hpp"
#include "feedback_error_learning/core/lti/state_space.hpp"
#include "feedback_error_learning/core/lti/transfer_function.hpp"

namespace fel {

class ErrorModelRegressor {
 public:
  ErrorModelRegressor() = default;
  /// Realizes `tf` ([y; u] -> [xi~; (1/ell) u]) per column over its common denominators and
  /// discretizes it over Ts; the first `y_inputs` inputs are y (held by `y_hold`), the rest u
  /// (ZOH).
  ErrorModelRegressor(const TfMatrix& tf, int y_inputs, double Ts, Hold y_hold);

  bool empty() const { return Ad_.size() == 0 && D_.size() == 0; }
  int inputs() const { return static_cast<int>(D_.cols()); }
  /// Zero state, no previous input.
  void reset();
  /// Advances the block from t_{k-1} to t_k and returns its output [xi~_k; (1/ell) u_k] for the
  /// input v_k = [y_k; u_k] (a member buffer: no allocation).
  const Vec& advance(const Vec& v);

  /// Continuous time: the realization [y; u] -> [xi~; (1/ell) u] (states as in state()).
  const StateSpace& continuousModel() const { return ss_; }
  int numStates() const { return static_cast<int>(Ad_.rows()); }
  /// The state at the last advance() (the realization's state at t_k).
  const Vec& state() const { return x_; }
  /// Sets it; the next advance() then starts from x (no previous input).
  void setState(const Vec& x);
  /// The whole dynamic state (x, the previous input and whether there is one) for checkpoints.
  void saveState(const StateWriter& w) const;
  void loadState(const StateReader& r);

 private:
  StateSpace ss_;
  // x_{k} = Ad x_{k-1} + B0 v_{k-1} + B1 (v_k - v_{k-1}), out = C x + D v, stored as
  // Bp = B0 - B1 and B1 (B1 = 0 for zoh).
  Mat Ad_, B1_, Bp_, C_, D_;
  /// The nonzero entries of a matrix row by row, in column order, for the per-step products:
  /// the realization by columns is block diagonal and C, D, Bp are mostly zeros. Leaving out an
  /// exact zero keeps a row sum bit for bit (a sum started at +0 is never -0, and adding +-0 to
  /// it changes nothing) as long as the vector is finite; advance() takes the dense products
  /// otherwise (0 x inf = NaN must come out as before).
  struct SparseRows {
    /// False where the dense product does not sum each row in column order from 0 (one row: a
    /// dot product; 128 columns and more of a large block: column blocks); gemv is kept then.
    bool use = false;
    std::vector<int> start;  ///< row i: entries [start[i], start[i + 1])
    std::vector<int> col;
    std::vector<double> val;
    void build(const Mat& M);
  };
  SparseRows sAd_, sB1_, sBp_, sC_, sD_;
  /// Ad as the dense diagonal blocks it is (one per realized column, the discretized companion
  /// form is dense): each block's product unrolled at its size (<= 4), column by column with its
  /// rows side by side, without the index loads and the varying trip counts of the sparse rows.
  /// Each row is summed in column order from 0 as before; the zeros inside a block add +-0,
  /// which changes nothing for a finite state.
  struct DiagonalBlocks {
    bool use = false;
    std::vector<int> start, size;  ///< block b: states [start[b], start[b] + size[b])
    std::vector<double> val;       ///< the blocks, one after the other, column-major
    /// use = false unless M is block diagonal with square blocks of size <= 4.
    void build(const Mat& M);
  };
  DiagonalBlocks bAd_;
  bool sparse_ = false;  ///< all five can take the sparse products
  bool foh_ = false;
  Vec x_, prev_, tmp_, out_;
  bool has_prev_ = false;
};

}  // namespace fel
