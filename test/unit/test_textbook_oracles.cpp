// SPDX-License-Identifier: BSD-3-Clause
// Closed-form oracles of the control textbook (Ch. 3-4) on the LTI plant and the
// engine: second-order step responses (3.20), (3.23), the dominant-pole example (3.31)-(3.35)
// and the P-control steady-state error k/(k + K_p) of the contact plant (4.7).
#include <gtest/gtest.h>

#include <cmath>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/core/plants/plant.hpp"
#include "feedback_error_learning/core/plants/lti_plant.hpp"

using namespace fel;

namespace {
LtiPlant plantOf(const TransferFunction& g) {
  LtiPlant::Params p;
  p.ss = g.realize();
  return LtiPlant(p);
}
}  // namespace

// Book (3.13)/(3.20): x'' = -2 zeta w0 x' - w0^2 x + b, 0 < zeta < 1, from rest:
// x = (b/w0^2)(1 - e^{-zeta w0 t} sin(wd t + atan(sqrt(1-zeta^2)/zeta)) / sqrt(1-zeta^2)),
// wd = w0 sqrt(1 - zeta^2); (3.23) zeta = 1: x = (b/w0^2)(1 - e^{-w0 t}(1 + w0 t)).
TEST(Textbook_3_1, SecondOrderStepResponses) {
  const double w0 = 3.0, b = 2.0, Ts = 1e-3;
  for (double zeta : {0.3, 0.707, 1.0}) {
    LtiPlant p = plantOf(TransferFunction(Polynomial({1.0}), Polynomial({1.0, 2 * zeta * w0, w0 * w0})));
    const Vec u = Vec::Constant(1, b);
    double peak = 0.0;
    for (int k = 1; k <= 5000; ++k) {
      p.step(u, Ts);
      const double t = k * Ts;
      double x;
      if (zeta < 1.0) {
        const double s = std::sqrt(1 - zeta * zeta);
        x = (b / (w0 * w0)) * (1 - std::exp(-zeta * w0 * t) * std::sin(w0 * s * t + std::atan(s / zeta)) / s);
      } else {
        x = (b / (w0 * w0)) * (1 - std::exp(-w0 * t) * (1 + w0 * t));
      }
      ASSERT_NEAR(p.output()(0), x, 1e-12) << "zeta=" << zeta << " t=" << t;
      peak = std::max(peak, p.output()(0));
    }
    // Overshoot exp(-pi zeta/sqrt(1-zeta^2)) for zeta < 1 (37 % at 0.3, 4.3 % at 0.707), none at 1.
    const double over = peak / (b / (w0 * w0)) - 1.0;
    if (zeta < 1.0)
      EXPECT_NEAR(over, std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta)), 1e-5) << zeta;
    else
      EXPECT_LT(over, 1e-12);
  }
}

// Book (3.31)-(3.35): G = 3000/((s+10)(s+300)), y = 1 - (30/29) e^{-10t} + (1/29) e^{-300t},
// and the pole at -10 dominates: |y - (1 - e^{-10t})| < 0.04 for all t.
TEST(Textbook_2_DominantPole, StepResponse) {
  LtiPlant p = plantOf(TransferFunction(Polynomial({3000.0}), Polynomial({1.0, 310.0, 3000.0})));
  double worst = 0.0;
  for (int k = 1; k <= 1000; ++k) {
    p.step(Vec::Ones(1), 1e-3);
    const double t = k * 1e-3;
    ASSERT_NEAR(p.output()(0), 1 - (30.0 / 29) * std::exp(-10 * t) + std::exp(-300 * t) / 29, 1e-12);
    worst = std::max(worst, std::abs(p.output()(0) - (1 - std::exp(-10 * t))));
  }
  EXPECT_LT(worst, 0.04);
  EXPECT_GT(worst, 0.01);  // but it is an approximation
}

// Book (4.5)-(4.7) with K_c = 0: P control of the contact plant 1/(m s^2 + c s + k) leaves the
// steady-state error fraction k/(k + K_p) -- through the config layer and the engine.
TEST(Textbook_3_1, ProportionalControlSteadyStateError) {
  const double m = 0.5, c = 2.0, k = 30.0, kp = 90.0;
  YAML::Node y = YAML::Load(R"(
simulation: {Ts: 0.001, horizon: 10.0, metrics: [{name: e_final, kind: final_value, signal: e, channel: 0}]}
reference: {type: constant, value: 1.0}
compensator: {law: fb_only}
)");
  y["plant"] = YAML::Load("{type: lti, tf: {num: [1], den: [" + std::to_string(m) + ", " + std::to_string(c) + ", " +
                          std::to_string(k) + "]}}");
  y["feedback_controller"] = YAML::Load("{type: static_gain, K: " + std::to_string(kp) + "}");
  const config::Experiment ex = config::loadExperiment(y, "p_control");
  Simulation sim = ex.makeSimulation();
  const SimulationResult r = sim.run();
  EXPECT_NEAR(r.metrics.at(0).second, k / (k + kp), 1e-6);
}
