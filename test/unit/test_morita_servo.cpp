// SPDX-License-Identifier: BSD-3-Clause
// Unit tests of the Morita (2022) plant and feedback controller: the DC servo (Ch. 4, 7.4.2,
// 7.4.3) and the pole-placement PID (Ch. 2.3). The thesis's exact claims about them (they are
// arithmetic / open-loop facts) are here.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/io/parameter_file.hpp"
#include "feedback_error_learning/core/plants/dc_servo.hpp"
#include "feedback_error_learning/core/controllers/pid.hpp"
#include "feedback_error_learning/core/studies/update_rule.hpp"
#include "feedback_error_learning/core/laws/neural/network.hpp"
#include "feedback_error_learning/core/laws/neural/nn_cascade.hpp"
#include "feedback_error_learning/core/laws/neural/nn_fel.hpp"

using namespace fel;

namespace {
constexpr double kPi = 3.14159265358979323846;
const double kJM = 2.25e-7;

Vec vec1(double v) {
  Vec x(1);
  x << v;
  return x;
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// Plant
// ---------------------------------------------------------------------------------------------

// Morita Ch. 4, eq. (4.3) with the constants of Table 4.1 (the numbers are our arithmetic; the
// thesis prints none): theta/V = 55.249/(s(0.017032 s + 1)) at J_L = J_M and
// 55.249/(s(0.093677 s + 1)) at J_L = 10 J_M.
TEST(MoritaDcServo, Ch4TransferFunctionCoefficients) {
  DcServoPlant::Params p;
  DcServoPlant plant(p);
  double A, B;
  plant.transferFunction(25.0, A, B);
  EXPECT_NEAR(A, 55.249, 5e-4);
  EXPECT_NEAR(B, 0.017032, 5e-7);
  plant.setParameter("J_L", 10 * kJM);
  plant.transferFunction(25.0, A, B);
  EXPECT_NEAR(A, 55.249, 5e-4);
  // Exactly 2.475e-6 * 12.4 / 0.0181^2 = 0.0936785; the 5-digit 0.093677 above is 1.5e-6 low.
  EXPECT_NEAR(B, 0.093677, 2e-6);
  EXPECT_NEAR(B, 2.475e-6 * 12.4 / (0.0181 * 0.0181), 1e-15);
}

// The simulated plant follows its transfer function: under a constant V the speed is
// A V (1 - exp(-t/B)) (Ch. 4, (4.3) integrated by RK4 at 1 ms).
TEST(MoritaDcServo, Ch4Rk4StepResponseMatchesTransferFunction) {
  for (double ratio : {1.0, 10.0, 50.0}) {
    DcServoPlant::Params p;
    p.J_L = ratio * kJM;
    DcServoPlant plant(p);
    double A, B;
    plant.transferFunction(25.0, A, B);
    const double V = 0.3;
    for (int k = 0; k < 100; ++k) plant.step(vec1(V), 1e-3);
    const double t = 0.1;
    const double w = A * V * (1.0 - std::exp(-t / B));
    const double th = A * V * (t - B * (1.0 - std::exp(-t / B)));
    EXPECT_NEAR(plant.state()(1), w, 1e-6 * std::abs(w)) << "J_L = " << ratio << " J_M";
    EXPECT_NEAR(plant.output()(0), th, 1e-6 * std::abs(th));
    EXPECT_NEAR(plant.outputRate()(0), plant.state()(1), 0.0);
  }
}

// Morita Sec. 7.4.2, (7.1'): R(30 degC) = 12.642 Ohm, R(60 degC) = 14.093 Ohm; the winding
// reaches 63.2 % of T_e - T_b at t = tau_h = 1.69 s (heating (7.2')) and decays by (7.3').
TEST(MoritaDcServo, Ch7WindingResistanceAndThermalTimeConstant) {
  DcServoPlant::Params p;
  p.target_temperature = 60.0;
  DcServoPlant plant(p);
  EXPECT_NEAR(plant.resistance(30.0), 12.642, 5e-4);
  EXPECT_NEAR(plant.resistance(60.0), 14.0926, 5e-4);
  const int n = static_cast<int>(std::lround(1.69 / 1e-3));
  for (int k = 0; k < n; ++k) plant.step(vec1(0.0), 1e-3);
  const double frac = (plant.windingTemperature() - 25.0) / (60.0 - 25.0);
  EXPECT_NEAR(frac, 1.0 - std::exp(-1.0), 1e-9);
  EXPECT_NEAR(frac, 0.632, 5e-4);
  // Cooling: T_e back to T_b; after another tau_h the excess is 36.8 % of what it was.
  const double excess = plant.windingTemperature() - 25.0;
  plant.setParameter("target_temperature", 25.0);
  for (int k = 0; k < n; ++k) plant.step(vec1(0.0), 1e-3);
  EXPECT_NEAR((plant.windingTemperature() - 25.0) / excess, std::exp(-1.0), 1e-9);
  // The resistance at the winding temperature enters (4.3): B grows with R.
  double A, B30, B25;
  plant.transferFunction(30.0, A, B30);
  plant.transferFunction(25.0, A, B25);
  EXPECT_NEAR(B30 / B25, 12.642 / 12.4, 1e-4);
}

// Morita Sec. 7.4.3: D(t) = 0.01 sin(150.8 t) is a 24.0 Hz input disturbance: the
// open-loop speed response to it has the amplitude |A/(j w B + 1)| 0.01 of the plant's TF.
TEST(MoritaDcServo, Ch7DisturbanceIs24HzAtThePlantInput) {
  EXPECT_NEAR(150.8 / (2 * kPi), 24.0, 0.001);
  YAML::Node y = YAML::Load("{type: dc_servo, J_L_ratio: 10, disturbance: {amplitude: 0.01, omega: 150.8}}");
  auto plant = config::makePlant(config::ConfigNode(y, "plant"));
  double A = 1 / 0.0181, B = 11 * kJM * 12.4 / (0.0181 * 0.0181);
  double peak = 0.0;
  for (int k = 0; k < 3000; ++k) {
    plant->step(vec1(0.0), 1e-3);
    if (k >= 2000) peak = std::max(peak, std::abs(plant->state()(1)));
  }
  const double w = 150.8;
  const double expected = 0.01 * A / std::sqrt(1.0 + w * w * B * B);
  EXPECT_NEAR(peak, expected, 0.01 * expected);
}

TEST(MoritaDcServo, PreconditionsAndParameters) {
  DcServoPlant::Params p;
  p.K_t = 0.0;
  EXPECT_THROW(DcServoPlant{p}, Error);
  p = DcServoPlant::Params();
  p.tau_h = -1.0;
  EXPECT_THROW(DcServoPlant{p}, Error);
  p = DcServoPlant::Params();
  p.substeps = 0;
  EXPECT_THROW(DcServoPlant{p}, Error);
  DcServoPlant plant{DcServoPlant::Params()};
  EXPECT_THROW(plant.setParameter("J_L", -1.0), Error);
  EXPECT_THROW(plant.setParameter("friction", 1.0), Error);
  EXPECT_THROW(plant.parameter("friction"), Error);
  EXPECT_THROW(plant.setParameter("winding_temperature", -300.0), Error);
  plant.setParameter("J_L", 3e-6);
  EXPECT_DOUBLE_EQ(plant.parameter("J_L"), 3e-6);
  plant.setParameter("winding_temperature", 40.0);
  EXPECT_DOUBLE_EQ(plant.parameter("winding_temperature"), 40.0);
  plant.reset();
  EXPECT_DOUBLE_EQ(plant.parameter("winding_temperature"), 25.0);
  EXPECT_THROW(plant.step(Vec::Zero(2), 1e-3), Error);
  // YAML errors name the key.
  auto bad = [](const char* s) { return config::makePlant(config::ConfigNode(YAML::Load(s), "plant")); };
  EXPECT_THROW(bad("{type: dc_servo, J_L: 1e-6, J_L_ratio: 2}"), config::ConfigError);
  EXPECT_THROW(bad("{type: dc_servo, inductance: 1e-3}"), config::ConfigError);
  EXPECT_THROW(bad("{type: dc_servo, disturbance: {amplitude: 0.01}}"), config::ConfigError);
  try {
    bad("{type: dc_servo, tau_h: 0}");
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tau_h"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Pole-placement PID (Ch. 2.3)
// ---------------------------------------------------------------------------------------------

// (2.56)-(2.58) at J = 2 J_M with alpha = 0.05, zeta = 1, omega_n = 700: K_p = 166.2,
// K_i = 5287, K_d = 0.424; the continuous closed loop has its poles at -alpha w_n, -w_n, -w_n.
TEST(MoritaPid, Ch2PolePlacementGainsAndClosedLoopPoles) {
  const double A = 1 / 0.0181, B = 2 * kJM * 12.4 / (0.0181 * 0.0181);
  const PidGains g = polePlacementPid(A, B, 0.05, 1.0, 700.0);
  EXPECT_NEAR(g.Kp, 166.2, 0.05);
  EXPECT_NEAR(g.Ki, 5287.0, 1.0);
  EXPECT_NEAR(g.Kd, 0.424, 0.0005);
  // Independent check: the loop's state matrix (theta, omega, int theta) with r = 0,
  // u = -Kp theta - Ki int theta - Kd omega, V = u, theta'' = (1/B)(A u - omega).
  Mat M(3, 3);
  M << 0, 1, 0,
      -A * g.Kp / B, -(1 + A * g.Kd) / B, -A * g.Ki / B,
      1, 0, 0;
  Eigen::EigenSolver<Mat> es(M);
  std::vector<double> re;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(es.eigenvalues()(i).imag(), 0.0, 2.0);  // double root: tiny split
    re.push_back(es.eigenvalues()(i).real());
  }
  std::sort(re.begin(), re.end());
  EXPECT_NEAR(re[0], -700.0, 2.0);
  EXPECT_NEAR(re[1], -700.0, 2.0);
  EXPECT_NEAR(re[2], -35.0, 1e-6);
  // And the characteristic polynomial (2.51) equals the target (2.52).
  const Polynomial target = Polynomial::fromRoots({{-35, 0}, {-700, 0}, {-700, 0}});
  EXPECT_TRUE(Polynomial::near(pidClosedLoopPolynomial(A, B, g), target, 1e-9));
  // A complex pair: zeta = 0.7.
  const PidGains g2 = polePlacementPid(A, B, 1.0, 0.7, 300.0);
  int found = 0;
  for (auto r : pidClosedLoopPolynomial(A, B, g2).roots())
    found += std::abs(r - std::complex<double>(-210.0, 300.0 * std::sqrt(1 - 0.49))) < 1e-6;
  EXPECT_EQ(found, 1);
  EXPECT_THROW(polePlacementPid(A, 0.0, 0.05, 1, 700), Error);
  EXPECT_THROW(polePlacementPid(A, B, -1, 1, 700), Error);
  EXPECT_THROW(polePlacementPid(A, B, 0.05, 1, 0), Error);
}

TEST(MoritaPid, DiscretePidTermsAndOptions) {
  PidController::Params p;
  p.gains = {2.0, 10.0, 0.5};
  PidController c(p, 0.01);
  ControllerInput in;
  in.e = vec1(1.0);
  // k = 0: forward-Euler integral is 0, backward difference (1 - 0)/Ts.
  EXPECT_NEAR(c.output(in)(0), 2.0 + 0.0 + 0.5 * 100.0, 1e-12);
  c.step(in);
  EXPECT_NEAR(c.output(in)(0), 2.0 + 10.0 * 0.01 + 0.0, 1e-12);
  p.derivative = PidController::Derivative::kRate;
  PidController r(p, 0.01);
  EXPECT_THROW(r.output(in), Error);
  in.e_dot = vec1(3.0);
  EXPECT_NEAR(r.output(in)(0), 2.0 + 1.5, 1e-12);
  p.derivative = PidController::Derivative::kFiltered;
  p.tau = 0.0;
  EXPECT_THROW(PidController(p, 0.01), Error);
  auto make = [](const char* s) {
    return config::makeController(config::ConfigNode(YAML::Load(s), "feedback_controller"), 1e-3, 1);
  };
  EXPECT_THROW(make("{type: pole_placement_pid, A: 55, B: 0.017, K_t: 0.0181, alpha: 0.05, zeta: 1, omega_n: 700}"),
               config::ConfigError);
  EXPECT_THROW(make("{type: pole_placement_pid, K_t: 0.0181, R: 12.4, J: 4.5e-7, zeta: 1, omega_n: 700}"),
               config::ConfigError);
  EXPECT_THROW(make("{type: pole_placement_pid, A: 55, B: 0.017, alpha: 0.05, zeta: 1, omega_n: 700, derivative: magic}"),
               config::ConfigError);
  auto ok = make("{type: pole_placement_pid, K_t: 0.0181, R: 12.4, J: 4.5e-7, alpha: 0.05, zeta: 1, omega_n: 700}");
  EXPECT_NEAR(dynamic_cast<PidController&>(*ok).params().gains.Kp, 166.2, 0.05);
}
