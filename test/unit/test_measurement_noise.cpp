// SPDX-License-Identifier: BSD-3-Clause
// plant.measurement_noise (core/plants/measurement_noise.hpp): white Gaussian sensor noise on
// y, a function of (seed, step, channel) only, so that a run repeats exactly and the ROS graph
// and fel_sim, which read the same plant object, see the same noisy y.
#include <gtest/gtest.h>

#include <cmath>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/core/plants/measurement_noise.hpp"

using namespace fel;
using namespace fel::config;

namespace {
const char* kBase = R"(
simulation: {Ts: 0.001, horizon: 2.0}
plant: {type: coupled_carts}
reference:
  channels:
    - {type: sine, amplitude: 1.0, period: 5.0}
    - {type: sine, amplitude: 0.8, period: 4.0}
feedback_controller: {type: pd, Kp: 2.0, Kd: 2.25, tau: 0.01}
compensator: {prefilter: [[0.0625, 0.5, 1], [0.0625, 0.5, 1]], law: fb_only}
)";

YAML::Node base() { return YAML::Load(kBase); }

void expectConfigError(const YAML::Node& y, const std::string& path, const std::string& fragment) {
  try {
    loadExperiment(y, "t");
    ADD_FAILURE() << "expected a ConfigError at " << path;
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_EQ(w.rfind(path, 0), 0u) << w;
    EXPECT_NE(w.find(fragment), std::string::npos) << w;
  }
}
}  // namespace

// The samples are standard normal (moments over 2e5 draws), independent across steps and
// channels (lag-1 and cross correlations), and a function of their arguments only.
TEST(MeasurementNoise, SamplesAreStandardNormalAndRepeatable) {
  const int n = 200000;
  double s = 0, s2 = 0, s4 = 0, lag = 0, cross = 0, prev = 0;
  int beyond2 = 0;
  for (int k = 0; k < n; ++k) {
    const double a = measurementNoiseSample(7, static_cast<std::uint64_t>(k), 0);
    const double b = measurementNoiseSample(7, static_cast<std::uint64_t>(k), 1);
    s += a;
    s2 += a * a;
    s4 += a * a * a * a;
    lag += a * prev;
    cross += a * b;
    prev = a;
    beyond2 += std::abs(a) > 2.0;
  }
  EXPECT_NEAR(s / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(s2 / n, 1.0, 0.01);
  EXPECT_NEAR(s4 / n, 3.0, 0.1);                     // Gaussian kurtosis
  EXPECT_NEAR(beyond2 / double(n), 0.0455, 0.002);   // P(|N| > 2)
  EXPECT_NEAR(lag / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(cross / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_EQ(measurementNoiseSample(7, 123, 1), measurementNoiseSample(7, 123, 1));
  EXPECT_NE(measurementNoiseSample(7, 123, 1), measurementNoiseSample(8, 123, 1));
}

// In a closed loop: y_k = the true output (the state's positions) + std_j n(seed, k, j), the
// state is not noisy, the run repeats exactly, and std = 0 is the noise-free run.
TEST(MeasurementNoise, ClosedLoopOutputIsTrueOutputPlusTheSeededSample) {
  YAML::Node y = base();
  y["plant"]["measurement_noise"] = YAML::Load("{std: [0.01, 0.002], seed: 5}");
  const Experiment ex = loadExperiment(y, "t");
  ASSERT_EQ(ex.plant->type(), "coupled_carts");  // the plant keeps its type and channels
  std::vector<StepSignals> a, b;
  Simulation s1 = ex.makeSimulation();
  s1.run([&](const StepSignals& s) { a.push_back(s); });
  Simulation s2 = ex.makeSimulation();
  s2.run([&](const StepSignals& s) { b.push_back(s); });
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 1000u);
  double mean_sq[2] = {0, 0};
  for (size_t i = 0; i < a.size(); ++i) {
    const StepSignals& s = a[i];
    ASSERT_EQ(s.y, b[i].y);  // deterministic
    const double n0 = s.y(0) - s.x(0), n1 = s.y(1) - s.x(2);  // x = [y1, y1', y2, y2']
    EXPECT_NEAR(n0, 0.01 * measurementNoiseSample(5, s.k, 0), 1e-15);
    EXPECT_NEAR(n1, 0.002 * measurementNoiseSample(5, s.k, 1), 1e-15);
    mean_sq[0] += n0 * n0;
    mean_sq[1] += n1 * n1;
  }
  EXPECT_NEAR(std::sqrt(mean_sq[0] / a.size()), 0.01, 0.001);
  EXPECT_NEAR(std::sqrt(mean_sq[1] / a.size()), 0.002, 0.0002);

  YAML::Node z = base();
  z["plant"]["measurement_noise"] = YAML::Load("{std: 0}");
  const Experiment ez = loadExperiment(z, "t"), e0 = loadExperiment(base(), "t");
  Simulation sz = ez.makeSimulation(), s0 = e0.makeSimulation();
  std::vector<Vec> yz, y0;
  sz.run([&](const StepSignals& s) { yz.push_back(s.y); });
  s0.run([&](const StepSignals& s) { y0.push_back(s.y); });
  EXPECT_EQ(yz, y0);
}

// output() within a step, clone() and reset() give the same noise; the wrapper forwards the
// plant's run-time parameters.
TEST(MeasurementNoise, PlantWrapperRepeatsWithinAStepAndAfterReset) {
  YAML::Node y = base();
  y["plant"]["measurement_noise"] = YAML::Load("{std: 0.1}");
  const Experiment ex = loadExperiment(y, "t");
  auto p = ex.plant->clone();
  const Vec u = Vec::Constant(2, 0.3);
  std::vector<Vec> first;
  for (int k = 0; k < 5; ++k) {
    const Vec y1 = p->output();
    EXPECT_EQ(y1, p->output());
    first.push_back(y1);
    p->step(u, 1e-3);
  }
  auto q = p->clone();
  EXPECT_EQ(q->output(), p->output());
  p->reset();
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(p->output(), first[static_cast<size_t>(k)]);
    p->step(u, 1e-3);
  }
  p->setParameter("k", 1.0);
  EXPECT_EQ(p->parameter("k"), 1.0);
  EXPECT_FALSE(p->hasContinuousForm());
}

TEST(MeasurementNoise, BadKeysNameTheirPath) {
  auto with = [](const char* noise) {
    YAML::Node y = base();
    y["plant"]["measurement_noise"] = YAML::Load(noise);
    return y;
  };
  expectConfigError(with("{std: -0.1}"), "plant.measurement_noise.std", ">= 0");
  expectConfigError(with("{std: [0.1, 0.1, 0.1]}"), "plant.measurement_noise.std", "2 outputs");
  expectConfigError(with("{seed: 3}"), "plant.measurement_noise", "needs 'std'");
  expectConfigError(with("{std: 0.1, seed: -1}"), "plant.measurement_noise.seed", ">= 0");
  expectConfigError(with("{std: 0.1, sigma: 2}"), "plant.measurement_noise", "sigma");
}
