// SPDX-License-Identifier: BSD-3-Clause
/// @file parallel_pid.hpp
/// Parallel PID with a filtered derivative, output limits and anti-windup.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/core/controllers/controller.hpp"
#include "feedback_error_learning/core/lti/state_space.hpp"

namespace fel {

/// Per channel i (e_i -> u_i, a diagonal controller):
///   C_i(s) = K_p + K_i / s + K_d s / (tau s + 1),
/// realised with two states, the integral x_I (= K_i int e) and the derivative filter
/// x_f (tau x_f' = e - x_f), so u = K_p e + x_I + (K_d / tau)(e - x_f). Both are advanced
/// exactly for e held over the period (ZOH, default): x_I += Ts K_i e, x_f <- a x_f + (1 - a) e
/// with a = exp(-Ts/tau); or exactly for e linear between samples (`hold = kFoh`, the triangle
/// hold of discretizeFoh: trapezoidal integral, and no O(Ts/tau) derivative-gain error).
/// Unsaturated, the controller equals LtiController of C_i(s) with the same hold.
///
/// Output limits u_min <= u_fb <= u_max (per channel; +/-inf = none) apply to the controller's
/// own output u_fb; a compensator's u_ff is added after them. Anti-windup when saturated:
///  - none:             the integral runs on;
///  - back_calculation: x_I' = K_i e + K_b (sat(u) - u), the correction held over the period
///                      (discrete back-calculation); K_b [1/s] defaults to K_i / K_p = 1/T_i
///                      (Astrom-Hagglund's T_t = T_i); 0 < K_b Ts <= 1 is required so that the
///                      discrete correction does not overshoot;
///  - clamping:         conditional integration: the integral is frozen for the period while
///                      the output is saturated and K_i e would drive it further into the limit.
/// Per-step order: u_k = output(in_k) (const, direct feedthrough K_p e_k), then step(in_k).
class ParallelPid : public FeedbackController {
 public:
  enum class AntiWindup { kNone, kBackCalculation, kClamping };
  struct Params {
    Vec Kp, Ki, Kd;         ///< per channel (same size m >= 1)
    double tau = 0.01;      ///< derivative filter time constant [s], > 0 when any K_d != 0
    Vec u_min, u_max;       ///< per channel, u_min < u_max; empty = unlimited
    AntiWindup anti_windup = AntiWindup::kNone;
    double Kb = -1.0;       ///< back-calculation gain [1/s]; < 0 = default K_i/K_p per channel
    Hold hold = Hold::kZoh; ///< how e varies between samples (see Hold)
    void validate(double Ts) const;
  };
  ParallelPid(Params p, double Ts);
  std::string type() const override { return "parallel_pid"; }
  int numInputs() const override { return static_cast<int>(p_.Kp.size()); }
  int numOutputs() const override { return static_cast<int>(p_.Kp.size()); }
  void outputInto(const ControllerInput& in, Vec& u) const override;
  void step(const ControllerInput& in) override;
  bool usesLoopSignals() const override { return false; }
  void reset() override;
  /// [x_I (m entries), x_f (m entries)] (FOH: the shifted states xi = x - G2 e).
  Vec state() const override;
  std::unique_ptr<FeedbackController> clone() const override { return std::make_unique<ParallelPid>(*this); }
  const Params& params() const { return p_; }
  /// Kp, Ki, Kd (one channel) or Kp[i], Ki[i], Kd[i] per channel i; the states x_I, x_f are
  /// kept, the derived gains (FOH integral shift, default back-calculation K_i/K_p) follow.
  std::vector<TunableGain> gains() const override;
  void setGain(const std::string& name, double value) override;
  /// The unsaturated output K_p e + x_I + (K_d/tau)(e - x_f).
  Vec unsaturated(const Vec& e) const;

 private:
  void derive();  // the gains that follow from p_ (a_, g2f_, bf_, g2i_, kb_)
  Params p_;
  double Ts_;
  double a_ = 0.0;  // exp(-Ts/tau)
  double g2f_ = 0.0, bf_ = 0.0;  // filter: x_f = xi_f + g2f e; xi_f <- a xi_f + bf e
  Vec g2i_;         // integral: x_I = xi_I + g2i e (K_i Ts/2 for FOH, 0 for ZOH)
  Vec kb_;          // effective back-calculation gains
  Vec xi_, xf_;
  bool fresh_ = true;  // FOH: before the first step the continuous states are 0
  void unsaturatedInto(const Vec& e, Vec& u) const;
  mutable Vec xI_, xF_, u_, us_;  // per-step buffers
};

}  // namespace fel
