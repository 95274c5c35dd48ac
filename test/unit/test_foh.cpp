// SPDX-License-Identifier: BSD-3-Clause
// The triangle-hold (FOH) discretization: exact for inputs linear between samples; why the
// controllers of the car and carts baselines use it.
#include <gtest/gtest.h>

#include <cmath>

#include "feedback_error_learning/core/controllers/controller.hpp"
#include "feedback_error_learning/core/controllers/parallel_pid.hpp"
#include "feedback_error_learning/core/controllers/lti_controller.hpp"
#include "feedback_error_learning/core/lti/lti_block.hpp"
#include "feedback_error_learning/core/lti/polynomial.hpp"
#include "feedback_error_learning/core/lti/transfer_function.hpp"

using namespace fel;

namespace {
ControllerInput in(double e) {
  ControllerInput c;
  c.e = Vec::Constant(1, e);
  return c;
}
}  // namespace

// 1/(s+1) driven by the ramp u = t: y = t - 1 + e^{-t} exactly at the samples (FOH); the
// double integrator 1/s^2 with u = t gives t^3/6. ZOH of the sampled ramp is off by O(Ts).
TEST(Foh, ExactForRampInputs) {
  const double Ts = 0.01;
  LtiBlock lag(TransferFunction(Polynomial({1.0}), Polynomial({1.0, 1.0})).realize(), Ts, Hold::kFoh);
  LtiBlock dint(TransferFunction(Polynomial({1.0}), Polynomial({1.0, 0.0, 0.0})).realize(), Ts, Hold::kFoh);
  LtiBlock lag_zoh(TransferFunction(Polynomial({1.0}), Polynomial({1.0, 1.0})).realize(), Ts, Hold::kZoh);
  double zoh_err = 0.0;
  for (int k = 0; k <= 300; ++k) {
    const double t = k * Ts;
    const Vec u = Vec::Constant(1, t);
    ASSERT_NEAR(lag.output(u)(0), t - 1.0 + std::exp(-t), 1e-12) << "t=" << t;
    ASSERT_NEAR(dint.output(u)(0), t * t * t / 6.0, 1e-12) << "t=" << t;
    zoh_err = std::max(zoh_err, std::abs(lag_zoh.output(u)(0) - (t - 1.0 + std::exp(-t))));
    lag.step(u);
    dint.step(u);
    lag_zoh.step(u);
  }
  EXPECT_GT(zoh_err, 0.4 * Ts);  // ZOH lags the ramp by ~Ts/2 in steady state
  lag.reset();
  EXPECT_NEAR(lag.output(Vec::Constant(1, 5.0))(0), 0.0, 1e-15);  // starts from x = 0 again
}

// The approximate derivative K_d s/(tau s + 1) with tau = 10 Ts on e = t: continuous response
// K_d (1 - e^{-t/tau}). FOH reproduces it at the samples; ZOH settles at K_d Ts/(tau (1 - a))
// ~ K_d (1 + Ts/(2 tau)) = 1.05 K_d. The PID and the LTI controller agree for either hold.
TEST(Foh, FilteredDerivativeGainIsExact) {
  const double Ts = 1e-3, tau = 0.01, kd = 2.0;
  LtiController::Params lp;
  lp.K = TfMatrix(TransferFunction(Polynomial({kd, 0.0}), Polynomial({tau, 1.0})));
  lp.hold = Hold::kFoh;
  LtiController foh(lp, Ts);
  lp.hold = Hold::kZoh;
  LtiController zoh(lp, Ts);
  ParallelPid::Params pp;
  pp.Kp = Vec::Zero(1);
  pp.Ki = Vec::Zero(1);
  pp.Kd = Vec::Constant(1, kd);
  pp.tau = tau;
  pp.hold = Hold::kFoh;
  ParallelPid pid_foh(pp, Ts);
  double last_zoh = 0.0;
  for (int k = 0; k <= 200; ++k) {
    const double t = k * Ts;
    const ControllerInput c = in(t);
    ASSERT_NEAR(foh.output(c)(0), kd * (1.0 - std::exp(-t / tau)), 1e-11) << "t=" << t;
    ASSERT_NEAR(pid_foh.output(c)(0), foh.output(c)(0), 1e-11) << "t=" << t;
    last_zoh = zoh.output(c)(0);
    foh.step(c);
    zoh.step(c);
    pid_foh.step(c);
  }
  const double a = std::exp(-Ts / tau);
  EXPECT_NEAR(last_zoh, kd * Ts / (tau * (1.0 - a)), 1e-6);
  EXPECT_GT(last_zoh, 1.04 * kd);
}

// A full PID (with integral) under FOH equals LtiController of the same C(s) under FOH.
TEST(Foh, ParallelPidEqualsLtiController) {
  const double kp = 2.0, ki = 3.0, kd = 0.5, tau = 0.02, Ts = 1e-3;
  ParallelPid::Params pp;
  pp.Kp = Vec::Constant(1, kp);
  pp.Ki = Vec::Constant(1, ki);
  pp.Kd = Vec::Constant(1, kd);
  pp.tau = tau;
  pp.hold = Hold::kFoh;
  ParallelPid pid(pp, Ts);
  LtiController::Params lp;
  lp.K = TfMatrix(TransferFunction(Polynomial({kp * tau + kd, kp + ki * tau, ki}), Polynomial({tau, 1.0, 0.0})));
  lp.hold = Hold::kFoh;
  LtiController lti(lp, Ts);
  for (int k = 0; k < 3000; ++k) {
    const ControllerInput c = in(0.2 + std::sin(0.01 * k) + 0.3 * std::cos(0.037 * k));
    ASSERT_NEAR(pid.output(c)(0), lti.output(c)(0), 1e-9) << "k=" << k;
    pid.step(c);
    lti.step(c);
  }
}
