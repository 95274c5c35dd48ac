// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/controllers/pid.hpp"

#include <cmath>

namespace fel {

PidGains polePlacementPid(double A, double B, double alpha, double zeta, double omega_n) {
  require(A != 0.0 && std::isfinite(A), "A: must be non-zero and finite (P = A/(s(Bs+1)))");
  require(B > 0.0 && std::isfinite(B), "B: must be > 0 [s] (P = A/(s(Bs+1)))");
  require(alpha > 0.0 && std::isfinite(alpha), "alpha: must be > 0 (real pole at -alpha omega_n)");
  require(zeta > 0.0 && std::isfinite(zeta), "zeta: must be > 0");
  require(omega_n > 0.0 && std::isfinite(omega_n), "omega_n: must be > 0 [rad/s]");
  PidGains g;
  g.Kp = B * omega_n * omega_n * (2.0 * zeta * alpha + 1.0) / A;  // (2.56)
  g.Ki = B * alpha * omega_n * omega_n * omega_n / A;             // K_p / T_i, (2.57)
  g.Kd = (B * omega_n * (2.0 * zeta + alpha) - 1.0) / A;          // K_p T_d, (2.58)
  return g;
}

Polynomial pidClosedLoopPolynomial(double A, double B, const PidGains& g) {
  return Polynomial({1.0, (1.0 + A * g.Kd) / B, A * g.Kp / B, A * g.Ki / B});
}

void PidController::Params::validate() const {
  require(std::isfinite(gains.Kp) && std::isfinite(gains.Ki) && std::isfinite(gains.Kd),
          "feedback_controller: gains must be finite");
  require(derivative != Derivative::kFiltered || tau > 0.0,
          "feedback_controller.tau: a filtered derivative needs tau > 0 [s]");
}

std::vector<TunableGain> PidController::gains() const {
  const GainRange finite;
  return {{"Kp", p_.gains.Kp, finite, "proportional gain [u/e]"},
          {"Ki", p_.gains.Ki, finite, "integral gain [u/(e s)]"},
          {"Kd", p_.gains.Kd, finite, "derivative gain [u s/e]"}};
}

void PidController::setGain(const std::string& name, double value) {
  Params p = p_;
  if (name == "Kp") p.gains.Kp = value;
  else if (name == "Ki") p.gains.Ki = value;
  else if (name == "Kd") p.gains.Kd = value;
  else throw unknownGain(name);
  requireKey(std::isfinite(value), name, "must be finite");
  p.validate();
  p_ = p;
}

PidController::PidController(Params p, double Ts) : p_(p), Ts_(Ts) {
  p_.validate();
  require(Ts > 0.0, "feedback_controller: Ts must be > 0");
}

double PidController::integral(double e) const {
  switch (p_.integral) {
    case Integral::kForward: return I_;
    case Integral::kBackward: return I_ + Ts_ * e;
    case Integral::kTrapezoidal: return I_ + 0.5 * Ts_ * (e + e_prev_);
  }
  return I_;
}

double PidController::derivative(const ControllerInput& in) const {
  const double e = in.e(0);
  switch (p_.derivative) {
    case Derivative::kBackward: return (e - e_prev_) / Ts_;
    case Derivative::kFiltered: return (p_.tau * D_ + (e - e_prev_)) / (p_.tau + Ts_);
    case Derivative::kRate:
      require(in.e_dot.size() == 1,
              "feedback_controller.derivative: 'rate' needs the loop's e_dot (a law with "
              "fb_reference_dot and a plant with an output rate)");
      return in.e_dot(0);
  }
  return 0.0;
}

void PidController::outputInto(const ControllerInput& in, Vec& u) const {
  require(in.e.size() == 1, "pid: e must have one channel");
  const double e = in.e(0);
  u.resize(1);
  u(0) = p_.gains.Kp * e + p_.gains.Ki * integral(e) + p_.gains.Kd * derivative(in);
}

void PidController::step(const ControllerInput& in) {
  const double e = in.e(0);
  const double I = integral(e);
  if (p_.derivative == Derivative::kFiltered) D_ = derivative(in);
  // The state after step k is the integral up to and including e_k.
  switch (p_.integral) {
    case Integral::kForward:
    case Integral::kBackward: I_ = I_ + Ts_ * e; break;
    case Integral::kTrapezoidal: I_ = I; break;
  }
  e_prev_ = e;
}

void PidController::reset() {
  I_ = 0.0;
  e_prev_ = 0.0;
  D_ = 0.0;
}

Vec PidController::state() const {
  Vec s(3);
  s << I_, e_prev_, D_;
  return s;
}

}  // namespace fel
