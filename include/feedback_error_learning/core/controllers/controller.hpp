// SPDX-License-Identifier: BSD-3-Clause
/// @file controller.hpp
/// Feedback controllers u_fb = K_fb(e), e = fb_reference - y.
///
/// Per-step order (DESIGN §3): u_fb_k = output(in_k) (const; may have direct feedthrough),
/// then step(in_k) advances the controller state.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/core/tunable.hpp"
#include "feedback_error_learning/core/lti/state_space.hpp"
#include "feedback_error_learning/core/types.hpp"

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
  /// u_fb_k into u (no allocation once u has its size: the per-step path).
  virtual void outputInto(const ControllerInput& in, Vec& u) const = 0;
  Vec output(const ControllerInput& in) const {
    Vec u;
    outputInto(in, u);
    return u;
  }
  /// True when output() reads ControllerInput::e_dot (derivative feedback): the engine then
  /// computes it, and only then.
  virtual bool usesErrorRate() const { return false; }
  /// True when output() or step() read ControllerInput::y or ::u_ff (the disturbance
  /// observer): the engine fills them only then. The default says yes.
  virtual bool usesLoopSignals() const { return true; }
  virtual void step(const ControllerInput& in) = 0;
  virtual void reset() = 0;
  virtual Vec state() const { return Vec(); }
  virtual std::unique_ptr<FeedbackController> clone() const = 0;

  /// @name Continuous-time form (simulation.integrator: continuous; doc/design.md §3)
  /// An LTI controller's realization x' = A x + B e, u_fb = C x + D e, plus the derivative
  /// feedback K_d e_dot where it has one. The default has none (the continuous integrator
  /// refuses it); the defaults of the other two functions throw.
  ///@{
  virtual bool hasContinuousForm() const { return false; }
  virtual StateSpace continuousModel() const {
    throw Error("feedback_controller '" + type() + "' has no continuous-time form");
  }
  /// K_d (empty: no derivative feedback).
  virtual Mat continuousRateGain() const { return Mat(); }
  /// Puts the controller at the continuous-time state x with the error e at that instant (the
  /// end of a continuous-time run), in its own sampled coordinates.
  virtual void setContinuousState(const Vec& /*x*/, const Vec& /*e*/) {
    throw Error("feedback_controller '" + type() + "' has no continuous-time form");
  }
  ///@}

  /// The gains that may change while the controller runs (pid: Kp, Ki, Kd; parallel_pid: Kp,
  /// Ki, Kd per channel; static_gain: K), with the ranges its validation accepts. The
  /// controllers with a dynamic realization of their gains (tf, pd, pi) have none: a new gain
  /// would change the meaning of their state.
  virtual std::vector<TunableGain> gains() const { return {}; }
  /// Sets one of gains() from the next output() on; the controller's state is kept.
  /// @throws Error(name, why) when the name is unknown or the value is refused; then nothing
  /// is changed.
  virtual void setGain(const std::string& name, double /*value*/) { throw unknownGain(name); }

 protected:
  Error unknownGain(const std::string& name) const {
    std::string known;
    for (const auto& g : gains()) known += (known.empty() ? "" : ", ") + g.name;
    return Error(name, "controller '" + type() + "' has no run-time gain '" + name + "' (" +
                           (known.empty() ? std::string("it has none") : "gains: " + known) + ")");
  }
};

}  // namespace fel
