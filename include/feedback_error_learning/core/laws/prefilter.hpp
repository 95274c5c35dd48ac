// SPDX-License-Identifier: BSD-3-Clause
/// @file prefilter.hpp
/// The prefilter W(s) = L(s)^{-1} = diag(1/l_1(s), ..., 1/l_m(s)) (Noguchi eq. (17)).
///
/// Channel i is realised in controllable canonical form of the monic l_i / c_i
/// (c_i = leading coefficient): xi_{w,i} = [W_i^m r, s W_i^m r, ..., s^{rho_i-1} W_i^m r] with
/// W_i^m = 1/l_i^monic, and w_i = (1/c_i) xi_{w,i,1}. The state xi_w is exposed because the FEL
/// laws feed it forward. Exactly discretized with r held over the period.
///
/// Per-step order: output(r_k) gives w_k and its derivatives (the rho_i-th one uses r_k), then
/// step(r_k).
#pragma once

#include <vector>

#include "feedback_error_learning/core/lti/lti_block.hpp"

namespace fel {

class Prefilter {
 public:
  struct Params {
    /// l_i(s) per channel, descending coefficients; a constant 1 means no filtering (W = 1).
    std::vector<Polynomial> L;
    void validate() const;  ///< every l_i Hurwitz and nonzero
  };
  Prefilter() = default;
  Prefilter(Params p, double Ts);

  int size() const { return static_cast<int>(p_.L.size()); }
  /// Total state dimension rho = sum deg l_i.
  int numStates() const { return num_states_; }
  int degree(int channel) const { return p_.L[static_cast<size_t>(channel)].degree(); }
  const Params& params() const { return p_; }

  /// w_k = W r (from the state; the prefilter is strictly proper when every deg l_i >= 1,
  /// for deg l_i = 0 w_i = r_i / l_i).
  Vec output(const Vec& r) const;
  /// Derivatives of w channel-wise: row j of the result holds d^j w / dt^j for
  /// j = 0..max_order; order j <= deg l_i is exact (j = deg l_i uses r_k), higher orders are 0.
  Mat derivatives(const Vec& r, int max_order) const;
  /// In-place forms of output(), derivatives() and state() (no allocation once sized).
  void outputInto(const Vec& r, Vec& w) const;
  void derivativesInto(const Vec& r, int max_order, Mat& d) const;
  void stateInto(Vec& xi) const;
  /// outputInto, derivativesInto and stateInto in one pass over the channels (the engine's
  /// per-step form; the same numbers).
  void inputInto(const Vec& r, int max_order, Vec& w, Mat& d, Vec& xi) const;
  /// The stacked state xi_w (size numStates()).
  Vec state() const;
  /// Inline (every step): each channel's block steps with its r_i.
  void step(const Vec& r) {
    const int m = size();
    if (r.size() != m) badSize();
    const double* ri = r.data();
    for (int i = 0; i < m; ++i) {
      auto& b = ch_[static_cast<size_t>(i)];
      if (b.numStates()) b.stepScalar(ri[i]);
    }
  }
  void reset();

  /// @name Continuous-time form (simulation.integrator: continuous)
  ///@{
  /// The stacked realization xi_w' = A_w xi_w + B_w r (block diagonal over the channels; C = I).
  StateSpace continuousModel() const;
  /// output() and derivatives() at the stacked state xi instead of the blocks' own.
  void outputAt(const Eigen::Ref<const Vec>& xi, const Vec& r, Vec& w) const;
  void derivativesAt(const Eigen::Ref<const Vec>& xi, const Vec& r, int max_order, Mat& d) const;
  /// Sets the blocks' states from the stacked xi (the end of a continuous-time run).
  void setState(const Vec& xi);
  ///@}

 private:
  [[noreturn]] static void badSize();
  /// Rows 0..max_order of channel i of derivatives() from its state x (deg l_i entries).
  void channelDerivatives(int i, const double* x, double r, int max_order, Mat& d) const;
  Params p_;
  std::vector<LtiBlock> ch_;   // state-only realizations of 1/l_i^monic
  std::vector<double> lead_;   // c_i
  std::vector<std::vector<double>> monic_;  // ascending coefficients of l_i^monic (no leading 1)
  int num_states_ = 0;         // sum deg l_i
};

}  // namespace fel
