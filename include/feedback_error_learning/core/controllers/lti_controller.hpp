// SPDX-License-Identifier: BSD-3-Clause
/// @file lti_controller.hpp
/// Proper LTI feedback controllers (`tf`, `static_gain`, `pd`, `pi`).
#pragma once

#include <memory>
#include <string>

#include "feedback_error_learning/core/controllers/controller.hpp"
#include "feedback_error_learning/core/lti/lti_block.hpp"
#include "feedback_error_learning/core/lti/transfer_function.hpp"

namespace fel {

/// Any proper LTI controller (static gain, PI, PD with approximate derivative, a TF matrix),
/// discretized exactly (ZOH of e), optionally with derivative feedback K_d (e_dot) added
/// (Noguchi Fig. 17: u_fb = K(s) e + K_d (w' - y')).
class LtiController : public FeedbackController {
 public:
  struct Params {
    TfMatrix K;        ///< proper, K.cols() = size of e
    Mat rate_gain;     ///< K_d for derivative feedback (empty = none); rows = K.rows()
    std::string name = "tf";
    /// How e is assumed to vary between samples: held (kZoh, default) or linear (kFoh, the
    /// triangle hold: removes the O(Ts/tau) gain error of fast filters such as an
    /// approximate derivative K_d s/(tau s + 1) with tau = 10 Ts; see Hold).
    Hold hold = Hold::kZoh;
    void validate() const;
  };
  LtiController(Params p, double Ts);
  std::string type() const override { return p_.name; }
  int numInputs() const override { return p_.K.cols(); }
  int numOutputs() const override { return p_.K.rows(); }
  void outputInto(const ControllerInput& in, Vec& u) const override;
  bool usesErrorRate() const override { return p_.rate_gain.size() > 0; }
  bool usesLoopSignals() const override { return false; }
  void step(const ControllerInput& in) override { block_.step(in.e); }
  void reset() override { block_.reset(); }
  Vec state() const override { return block_.state(); }
  std::unique_ptr<FeedbackController> clone() const override {
    return std::make_unique<LtiController>(*this);
  }
  const Params& params() const { return p_; }
  /// static_gain only: K (one channel) or K[i][j]; the others (tf, pd, pi) have none.
  std::vector<TunableGain> gains() const override;
  void setGain(const std::string& name, double value) override;
  bool hasContinuousForm() const override { return true; }
  StateSpace continuousModel() const override { return block_.continuous(); }
  Mat continuousRateGain() const override { return p_.rate_gain; }
  void setContinuousState(const Vec& x, const Vec& e) override { block_.setContinuousState(x, e); }

 private:
  Params p_;
  double Ts_ = 0.0;
  LtiBlock block_;
  mutable Vec rate_;  // K_d e_dot (buffer)
};

}  // namespace fel
