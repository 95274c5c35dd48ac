// SPDX-License-Identifier: BSD-3-Clause
// Unit tests of the parallel PID (limits, anti-windup) and the disturbance observer (control
// textbook Sec. 5.2 and Secs. 6.1-6.3).
#include <gtest/gtest.h>

#include <cmath>

#include "feedback_error_learning/core/controllers/parallel_pid.hpp"
#include "feedback_error_learning/core/plants/plant.hpp"
#include "feedback_error_learning/core/controllers/disturbance_observer.hpp"
#include "feedback_error_learning/core/controllers/lti_controller.hpp"
#include "feedback_error_learning/core/lti/polynomial.hpp"
#include "feedback_error_learning/core/lti/transfer_function.hpp"
#include "feedback_error_learning/core/plants/lti_plant.hpp"

using namespace fel;

namespace {

ParallelPid::Params gains(double kp, double ki, double kd, double tau = 0.01) {
  ParallelPid::Params p;
  p.Kp = Vec::Constant(1, kp);
  p.Ki = Vec::Constant(1, ki);
  p.Kd = Vec::Constant(1, kd);
  p.tau = tau;
  return p;
}

ControllerInput in(double e) {
  ControllerInput c;
  c.e = Vec::Constant(1, e);
  return c;
}

LtiPlant plantOf(const TransferFunction& g) {
  LtiPlant::Params p;
  p.ss = g.realize();
  return LtiPlant(p);
}

// Closed loop of `c` with the plant 1/s from y = 0 towards r; returns the peak y.
double peakOfIntegratorLoop(FeedbackController& c, double r, double T, double Ts, double* final_y = nullptr) {
  LtiPlant plant = plantOf(TransferFunction(Polynomial({1.0}), Polynomial({1.0, 0.0})));
  double peak = 0.0;
  for (int k = 0; k < static_cast<int>(T / Ts); ++k) {
    const ControllerInput ci = in(r - plant.output()(0));
    const Vec u = c.output(ci);
    c.step(ci);
    plant.step(u, Ts);
    peak = std::max(peak, plant.output()(0));
  }
  if (final_y) *final_y = plant.output()(0);
  return peak;
}

}  // namespace

// Unsaturated, the PID equals the exact ZOH of K_p + K_i/s + K_d s/(tau s + 1) (LtiController).
TEST(ParallelPid, UnsaturatedEqualsExactZohOfTransferFunction) {
  const double kp = 2.0, ki = 3.0, kd = 0.5, tau = 0.02, Ts = 1e-3;
  ParallelPid pid(gains(kp, ki, kd, tau), Ts);
  // K(s) = ((kp tau + kd) s^2 + (kp + ki tau) s + ki) / (s (tau s + 1)).
  LtiController::Params lp;
  lp.K = TfMatrix(TransferFunction(Polynomial({kp * tau + kd, kp + ki * tau, ki}), Polynomial({tau, 1.0, 0.0})));
  LtiController lti(lp, Ts);
  for (int k = 0; k < 3000; ++k) {
    const ControllerInput c = in(std::sin(0.01 * k) + 0.3 * std::cos(0.037 * k));
    ASSERT_NEAR(pid.output(c)(0), lti.output(c)(0), 1e-10) << "k=" << k;
    pid.step(c);
    lti.step(c);
  }
  pid.reset();
  EXPECT_EQ(pid.state().norm(), 0.0);
  EXPECT_EQ(pid.type(), "parallel_pid");
}

TEST(ParallelPid, OutputLimits) {
  auto p = gains(10.0, 0.0, 0.0);
  p.u_min = Vec::Constant(1, -1.0);
  p.u_max = Vec::Constant(1, 2.0);
  const ParallelPid pid(p, 1e-3);
  EXPECT_DOUBLE_EQ(pid.output(in(1.0))(0), 2.0);
  EXPECT_DOUBLE_EQ(pid.output(in(-1.0))(0), -1.0);
  EXPECT_DOUBLE_EQ(pid.output(in(0.05))(0), 0.5);
  EXPECT_DOUBLE_EQ(pid.unsaturated(Vec::Constant(1, 1.0))(0), 10.0);
}

// Integrator windup: PI on 1/s with |u| <= 1 and a large step. Without anti-windup the integral
// winds up during saturation and y overshoots strongly; back-calculation and clamping keep the
// overshoot small and settle at r.
TEST(ParallelPid, AntiWindupReducesOvershoot) {
  const double Ts = 1e-3, r = 5.0;
  auto p = gains(2.0, 4.0, 0.0);
  p.u_min = Vec::Constant(1, -1.0);
  p.u_max = Vec::Constant(1, 1.0);
  ParallelPid none(p, Ts);
  p.anti_windup = ParallelPid::AntiWindup::kBackCalculation;  // K_b = K_i/K_p = 2 1/s
  ParallelPid back(p, Ts);
  p.anti_windup = ParallelPid::AntiWindup::kClamping;
  ParallelPid clamp(p, Ts);
  double y_none, y_back, y_clamp;
  const double over_none = peakOfIntegratorLoop(none, r, 30.0, Ts, &y_none) - r;
  const double over_back = peakOfIntegratorLoop(back, r, 30.0, Ts, &y_back) - r;
  const double over_clamp = peakOfIntegratorLoop(clamp, r, 30.0, Ts, &y_clamp) - r;
  EXPECT_GT(over_none, 1.0);  // strong windup overshoot
  EXPECT_LT(over_back, 0.25 * over_none);
  EXPECT_LT(over_clamp, 0.25 * over_none);
  (void)y_none;  // the wound-up loop is still oscillating back after 30 s
  EXPECT_NEAR(y_back, r, 1e-3);
  EXPECT_NEAR(y_clamp, r, 1e-3);
}

TEST(ParallelPid, Preconditions) {
  const double Ts = 1e-3;
  EXPECT_THROW(ParallelPid(gains(1, 0, 1, 0.0), Ts), Error);  // K_d needs tau > 0
  EXPECT_NO_THROW(ParallelPid(gains(1, 0, 0, 0.0), Ts));      // no derivative: tau unused
  auto p = gains(1, 1, 0);
  p.Ki = Vec::Zero(2);
  EXPECT_THROW(ParallelPid(p, Ts), Error);  // channel count mismatch
  p = gains(1, 1, 0);
  p.u_min = Vec::Constant(1, 1.0);
  p.u_max = Vec::Constant(1, 1.0);
  EXPECT_THROW(ParallelPid(p, Ts), Error);  // u_min < u_max
  p = gains(1, 1, 0);
  p.anti_windup = ParallelPid::AntiWindup::kBackCalculation;
  p.Kb = 2000.0;  // K_b Ts = 2 > 1
  EXPECT_THROW(ParallelPid(p, Ts), Error);
  p = gains(0, 1, 0);
  p.anti_windup = ParallelPid::AntiWindup::kBackCalculation;  // default K_i/K_p needs K_p > 0
  EXPECT_THROW(ParallelPid(p, Ts), Error);
  EXPECT_THROW(ParallelPid(gains(1, 1, 0), 0.0), Error);
  const ParallelPid ok(gains(1, 1, 0), Ts);
  EXPECT_THROW(ok.output(ControllerInput{Vec::Zero(2), Vec()}), Error);
}

// Textbook Sec. 5.2 / Sec. 6.3: a 0th-order-in-disturbance DOB (Q = (g/(s+g))^2 for the rigid
// body 1/(J s^2)) around a PD rejects a step input disturbance without steady-state error, even
// with a 30 % nominal-inertia error; the PD alone keeps the error d/K_p.
TEST(DisturbanceObserver_Textbook_4_6, RejectsStepInputDisturbanceOnRigidBody) {
  const double J = 2.0, Ts = 1e-3, d = 0.5, kp = 20.0, kd = 8.0;
  auto simulate = [&](bool with_dob, double J_nominal, double* d_hat_end) {
    LtiPlant plant = plantOf(TransferFunction(Polynomial({1.0}), Polynomial({J, 0.0, 0.0})));
    plant.setInputDisturbance([d](double t) { return Vec::Constant(1, t >= 1.0 ? d : 0.0); });
    std::unique_ptr<FeedbackController> c(new ParallelPid(gains(kp, 0.0, kd, 0.01), Ts));
    if (with_dob) {
      DisturbanceObserver::Params dp;
      dp.nominal = {TransferFunction(Polynomial({1.0}), Polynomial({J_nominal, 0.0, 0.0}))};
      dp.cutoff = 40.0;
      c.reset(new DisturbanceObserver(dp, std::move(c), Ts));
    }
    const double r = 0.1;
    double e = 0.0;
    for (int k = 0; k < 8000; ++k) {
      ControllerInput ci;
      ci.y = plant.output();
      ci.e = Vec::Constant(1, r) - ci.y;
      ci.u_ff = Vec::Zero(1);
      const Vec u = c->output(ci);
      if (with_dob && d_hat_end) *d_hat_end = static_cast<DisturbanceObserver&>(*c).estimate(ci)(0);
      c->step(ci);
      plant.step(u, Ts);
      e = ci.e(0);
    }
    return e;
  };
  double d_hat = 0.0;
  const double e_pd = simulate(false, J, nullptr);
  const double e_dob = simulate(true, J, &d_hat);
  const double e_dob_mismatch = simulate(true, 0.7 * J, nullptr);
  EXPECT_NEAR(e_pd, -d / kp, 1e-4);       // PD alone: steady-state error -d/K_p = -0.025
  EXPECT_LT(std::abs(e_dob), 1e-5);         // DOB: rejected
  EXPECT_LT(std::abs(e_dob_mismatch), 1e-5);
  EXPECT_NEAR(d_hat, d, 1e-3);              // and the estimate is the disturbance
}

TEST(DisturbanceObserver_Textbook_4_6, Preconditions) {
  const double Ts = 1e-3;
  auto inner = [&] { return std::unique_ptr<FeedbackController>(new ParallelPid(gains(1, 0, 0), Ts)); };
  DisturbanceObserver::Params dp;
  dp.nominal = {TransferFunction(Polynomial({1.0}), Polynomial({1.0, 0.0, 0.0}))};
  dp.cutoff = 0.0;
  EXPECT_THROW(DisturbanceObserver(dp, inner(), Ts), Error);  // cutoff > 0
  dp.cutoff = 50.0;
  dp.order = 1;
  EXPECT_THROW(DisturbanceObserver(dp, inner(), Ts), Error);  // order >= relative degree 2
  dp.order = 0;
  dp.nominal = {TransferFunction(Polynomial({-1.0, 1.0}), Polynomial({1.0, 3.0, 2.0}))};
  EXPECT_THROW(DisturbanceObserver(dp, inner(), Ts), Error);  // non-minimum phase
  dp.nominal = {TransferFunction(Polynomial({1.0, 1.0}), Polynomial({1.0, 1.0}))};
  EXPECT_THROW(DisturbanceObserver(dp, inner(), Ts), Error);  // not strictly proper
  dp.nominal = {TransferFunction(Polynomial({1.0}), Polynomial({1.0, 0.0, 0.0}))};
  dp.nominal.push_back(dp.nominal[0]);
  EXPECT_THROW(DisturbanceObserver(dp, inner(), Ts), Error);  // 2 channels for a SISO loop
  dp.nominal.pop_back();
  const DisturbanceObserver dob(dp, inner(), Ts);
  EXPECT_EQ(dob.order(), 2);
  EXPECT_THROW(dob.output(in(1.0)), Error);  // needs y and u_ff
}
