// SPDX-License-Identifier: BSD-3-Clause
/// @file disturbance_observer.hpp
/// The disturbance observer (DOB) wrapper of the control textbook (Secs. 4.6, 5.2-5.4), around
/// any feedback controller (`feedback_controller.disturbance_observer`).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/core/controllers/controller.hpp"
#include "feedback_error_learning/core/lti/lti_block.hpp"
#include "feedback_error_learning/core/lti/transfer_function.hpp"

namespace fel {

/// Disturbance observer around any feedback controller (control textbook Sec. 5.2, the DOB
/// derivation (5.57)-(5.67), and Secs. 6.1-6.3), per channel i with the nominal plant P_n,i
/// (strictly proper, minimum phase) and the low-pass Q(s) = (g/(s+g))^r, r >= the relative
/// degree of P_n,i (so Q/P_n is proper):
///   d^_i = Q P_n,i^{-1} y_i - Q u_i,     u_fb = C(e) - d^.
/// With a plant P = P_n and an input disturbance d (y = P (u + d)), d^ = Q d: inside the band
/// of Q the disturbance is cancelled, and for r = relative degree and a constant d the loop
/// C/(1 - Q) has an integrator, so a step disturbance is rejected without steady-state error
/// (book (6.45)-(6.46)). u is the plant input u_fb + u_ff, so the DOB also sees the learned
/// feedforward. Needs ControllerInput::y and ::u_ff (the engine gives them). Q u is strictly
/// proper, so d^_k uses u up to k-1 only (no algebraic loop). Q is discretized exactly for the
/// held u (ZOH), Q/P_n with the triangle hold for the sampled, smooth y (FOH; see Hold). Square
/// loops only (as many inputs as outputs).
class DisturbanceObserver : public FeedbackController {
 public:
  struct Params {
    std::vector<TransferFunction> nominal;  ///< P_n,i per channel
    double cutoff = 0.0;                    ///< g [rad/s], > 0
    int order = 0;                          ///< r; 0 = the largest relative degree of P_n
    void validate() const;
  };
  DisturbanceObserver(Params p, std::unique_ptr<FeedbackController> inner, double Ts);
  DisturbanceObserver(const DisturbanceObserver& o);
  std::string type() const override { return inner_->type() + "+dob"; }
  int numInputs() const override { return inner_->numInputs(); }
  int numOutputs() const override { return inner_->numOutputs(); }
  void outputInto(const ControllerInput& in, Vec& u) const override;
  bool usesErrorRate() const override { return inner_->usesErrorRate(); }
  void step(const ControllerInput& in) override;
  void reset() override;
  /// [inner state, Q/P_n state, Q state].
  Vec state() const override;
  std::unique_ptr<FeedbackController> clone() const override {
    return std::make_unique<DisturbanceObserver>(*this);
  }
  /// The disturbance estimate d^_k for the step-k input.
  Vec estimate(const ControllerInput& in) const;
  void estimateInto(const ControllerInput& in, Vec& d) const;
  const FeedbackController& inner() const { return *inner_; }
  /// The wrapped controller's gains (the observer's Q and P_n are not tuned at run time).
  std::vector<TunableGain> gains() const override { return inner_->gains(); }
  void setGain(const std::string& name, double value) override { inner_->setGain(name, value); }
  const Params& params() const { return p_; }
  int order() const { return r_; }

 private:
  Params p_;
  int r_ = 0;
  std::unique_ptr<FeedbackController> inner_;
  LtiBlock q_over_pn_, q_;
  mutable Vec est_, qy_, u_;  // per-step buffers
};

}  // namespace fel
