// SPDX-License-Identifier: BSD-3-Clause
/// @file pid.hpp
/// PID by pole placement for P(s) = A / (s (B s + 1)) (Morita 2022, Ch. 2.3, eqs. (2.48)-(2.58))
/// and a discrete parallel PID controller u = K_p e + K_i int(e) + K_d de/dt.
///
/// Design (2.51)-(2.58): the closed loop of C(s) = K_p + K_i/s + K_d s with P(s) has the
/// characteristic polynomial
///   s^3 + ((1 + A K_d)/B) s^2 + (A K_p / B) s + A K_i / B,
/// matched to (s + alpha w_n)(s^2 + 2 zeta w_n s + w_n^2):
///   K_p = B w_n^2 (2 zeta alpha + 1) / A,  K_i = B alpha w_n^3 / A,
///   K_d = (B w_n (2 zeta + alpha) - 1) / A.
#pragma once

#include <memory>
#include <string>

#include "feedback_error_learning/core/controllers/controller.hpp"
#include "feedback_error_learning/core/lti/polynomial.hpp"

namespace fel {

/// Gains of a parallel PID [units of u per unit of e, per e*s, per e/s].
struct PidGains {
  double Kp = 0.0, Ki = 0.0, Kd = 0.0;
};

/// Morita (2.56)-(2.58). @pre A != 0, B > 0, alpha > 0, zeta > 0, omega_n > 0.
/// @throws Error naming the parameter otherwise.
PidGains polePlacementPid(double A, double B, double alpha, double zeta, double omega_n);

/// The continuous closed-loop characteristic polynomial of C(s) = K_p + K_i/s + K_d s with
/// A/(s(Bs+1)), monic: s^3 + ((1 + A K_d)/B) s^2 + (A K_p/B) s + A K_i/B (2.51).
Polynomial pidClosedLoopPolynomial(double A, double B, const PidGains& g);

/// A discrete parallel PID at period Ts. Per step: u_k = output(e_k) (direct feedthrough of
/// K_p e_k), then step(e_k) advances the integral and derivative states.
///
/// Integral (choice, the thesis is silent): forward Euler I_k = Ts sum_{j<k} e_j (Simulink's
/// default discrete integrator), backward Euler (adds Ts e_k) or trapezoidal.
/// Derivative: backward difference (e_k - e_{k-1})/Ts; filtered K_d s/(tau s + 1) by backward
/// Euler; or the loop's e_dot (r' - y', exact for the servo: a continuous PID sampled at t_k).
class PidController : public FeedbackController {
 public:
  enum class Integral { kForward, kBackward, kTrapezoidal };
  enum class Derivative { kBackward, kFiltered, kRate };
  struct Params {
    PidGains gains;
    Integral integral = Integral::kForward;
    Derivative derivative = Derivative::kBackward;
    double tau = 0.0;  ///< derivative filter time constant [s] (kFiltered only, > 0)
    void validate() const;
  };
  PidController(Params p, double Ts);
  std::string type() const override { return "pid"; }
  int numInputs() const override { return 1; }
  int numOutputs() const override { return 1; }
  /// @throws Error when derivative = rate and the loop gives no e_dot.
  void outputInto(const ControllerInput& in, Vec& u) const override;
  bool usesErrorRate() const override { return p_.derivative == Derivative::kRate; }
  bool usesLoopSignals() const override { return false; }
  void step(const ControllerInput& in) override;
  void reset() override;
  Vec state() const override;
  std::unique_ptr<FeedbackController> clone() const override {
    return std::make_unique<PidController>(*this);
  }
  const Params& params() const { return p_; }
  /// Kp, Ki, Kd (finite; pole_placement_pid: the designed gains, retuned directly).
  std::vector<TunableGain> gains() const override;
  void setGain(const std::string& name, double value) override;

 private:
  double integral(double e) const;
  double derivative(const ControllerInput& in) const;
  Params p_;
  double Ts_;
  double I_ = 0.0, e_prev_ = 0.0, D_ = 0.0;
};

}  // namespace fel
