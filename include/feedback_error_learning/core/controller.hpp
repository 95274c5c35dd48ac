// SPDX-License-Identifier: BSD-3-Clause
/// @file controller.hpp
/// Feedback controllers u_fb = K_fb(e), e = fb_reference - y.
///
/// Per-step order (DESIGN §3): u_fb_k = output(in_k) (const; may have direct feedthrough),
/// then step(in_k) advances the controller state.
#pragma once

#include <memory>
#include <string>

#include "feedback_error_learning/core/lti_block.hpp"

namespace fel {

/// What the controller sees at step k.
struct ControllerInput {
  Vec e;      ///< fb_reference_k - y_k
  Vec e_dot;  ///< d/dt of e (fb_reference rate - output rate) when both are known; else empty
  /// Optional loop signals for controllers that need more than e (e.g. the disturbance
  /// observer): the plant output y_k and the feedforward u_ff_k that will be added to u_fb_k.
  /// Empty when the caller does not provide them.
  Vec y;
  Vec u_ff;
};

class FeedbackController {
 public:
  virtual ~FeedbackController() = default;
  virtual std::string type() const = 0;
  virtual int numInputs() const = 0;   ///< size of e
  virtual int numOutputs() const = 0;  ///< size of u_fb
  virtual Vec output(const ControllerInput& in) const = 0;
  virtual void step(const ControllerInput& in) = 0;
  virtual void reset() = 0;
  virtual Vec state() const { return Vec(); }
  virtual std::unique_ptr<FeedbackController> clone() const = 0;
};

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
  Vec output(const ControllerInput& in) const override;
  void step(const ControllerInput& in) override { block_.step(in.e); }
  void reset() override { block_.reset(); }
  Vec state() const override { return block_.state(); }
  std::unique_ptr<FeedbackController> clone() const override {
    return std::make_unique<LtiController>(*this);
  }
  const Params& params() const { return p_; }

 private:
  Params p_;
  LtiBlock block_;
};

}  // namespace fel
