// SPDX-License-Identifier: BSD-3-Clause
// Unit tests of the Morita (2022) learning side: the bipolar network and its gradients
// (Ch. 3.2) and the NN laws (Ch. 5, 7).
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
// The network (Ch. 3.2): forward pass, gradients against finite differences, momentum update
// ---------------------------------------------------------------------------------------------
namespace {
BipolarNetwork randomNet(bool biases, std::uint64_t seed) {
  BipolarNetwork::Params p;
  p.hidden = 5;
  p.outputs = 2;
  p.hidden_bias = biases;
  p.output_bias = biases;
  p.seed = seed;
  BipolarNetwork n(p);
  // Random weights through the blocks interface (W, V != 0 so every gradient is non-trivial).
  UniformRng rng(seed + 100);
  auto b = n.blocks();
  for (auto& kv : b)
    for (int i = 0; i < kv.second.size(); ++i) kv.second.data()[i] = 2.0 * rng.next() - 1.0;
  n.setBlocks(b);
  return n;
}
double cost(const BipolarNetwork& n, const Vec& x, const Vec& t) {
  return 0.5 * (n.output(x) - t).squaredNorm();
}
}  // namespace

TEST(MoritaNetwork, Ch3GradientsMatchFiniteDifferences) {
  for (bool biases : {false, true}) {
    BipolarNetwork n = randomNet(biases, 7);
    Vec x(3);
    x << 0.3, -0.8, 0.5;
    Vec t(2);
    t << 0.4, -0.2;
    const Vec u_fb = t - n.output(x);  // the teaching error of FEL: t - z = u_fb
    Mat gW, gV;
    n.gradient(x, u_fb, gW, gV);
    const double h = 1e-6;
    for (const char* name : {"W", "V"}) {
      const Mat& g = std::string(name) == "W" ? gW : gV;
      auto b = n.blocks();
      for (int i = 0; i < g.rows(); ++i)
        for (int j = 0; j < g.cols(); ++j) {
          auto bp = b, bm = b;
          bp[name](i, j) += h;
          bm[name](i, j) -= h;
          BipolarNetwork np = n, nm = n;
          np.setBlocks(bp);
          nm.setBlocks(bm);
          const double fd = (cost(np, x, t) - cost(nm, x, t)) / (2 * h);
          EXPECT_NEAR(g(i, j), fd, 1e-8) << name << "(" << i << "," << j << ") biases=" << biases;
        }
    }
  }
}

TEST(MoritaNetwork, Ch5MomentumUpdateAndInitialisation) {
  BipolarNetwork::Params p;
  p.hidden = 4;
  p.seed = 3;
  BipolarNetwork n(p);
  // Morita Sec. 5.2, text of Fig. 5.1: W = V = dV = 0, dW random (our 700 U[0, 1), seeded).
  EXPECT_EQ(n.W().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(n.V().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(n.dV().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GE(n.dW().minCoeff(), 0.0);
  EXPECT_LT(n.dW().maxCoeff(), 700.0);
  EXPECT_GT(n.dW().maxCoeff() - n.dW().minCoeff(), 1.0);
  EXPECT_EQ(BipolarNetwork(p).dW(), n.dW());
  p.seed = 4;
  EXPECT_NE(BipolarNetwork(p).dW(), n.dW());
  // First update: V = 0 so dE/dW = 0 and W = alpha dW(0) (follows from (5.1)-(5.4)).
  const Mat dW0 = n.dW();
  Vec x(3);
  x << 0.5, 0.2, -0.1;
  n.step(x, vec1(0.3), 0.004, 0.001);
  EXPECT_TRUE(n.W().isApprox(0.001 * dW0, 1e-12));
  // (5.1)-(5.4) by hand at the next step.
  BipolarNetwork m = n;
  Mat gW, gV;
  m.gradient(x, vec1(0.3), gW, gV);
  const Mat dV = -0.004 * gV + 0.001 * m.dV(), dW = -0.004 * gW + 0.001 * m.dW();
  const Mat V1 = m.V() + dV, W1 = m.W() + dW;
  m.step(x, vec1(0.3), 0.004, 0.001);
  EXPECT_TRUE(m.V().isApprox(V1, 1e-14));
  EXPECT_TRUE(m.W().isApprox(W1, 1e-14));
  // The output moves toward the teaching signal (u_fb > 0 raises u_n).
  EXPECT_GT(m.output(x)(0), n.output(x)(0));
  EXPECT_THROW(n.output(Vec::Zero(2)), Error);
  p.hidden = 0;
  EXPECT_THROW(BipolarNetwork{p}, Error);
  EXPECT_NEAR(BipolarNetwork::f(0.7), 2.0 / (1.0 + std::exp(-0.7)) - 1.0, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Laws
// ---------------------------------------------------------------------------------------------
namespace {
LawInput refInput(double t) {
  LawInput in;
  const double a = kPi / 2, w = 2 * kPi;
  in.t = t;
  in.r = vec1(a * std::sin(w * t));
  in.r_dot = vec1(a * w * std::cos(w * t));
  in.r_ddot = vec1(-a * w * w * std::sin(w * t));
  return in;
}
NnFelLaw::Params lawParams(NnFelLaw::Mode m) {
  NnFelLaw::Params p;
  p.mode = m;
  p.input_scale = Vec(3);
  p.input_scale << kPi / 2, kPi / 2 * 2 * kPi, kPi / 2 * 4 * kPi * kPi;
  return p;
}
}  // namespace

TEST(MoritaLaws, Ch5ModesUpdateAsSpecified) {
  NnFelLaw online(lawParams(NnFelLaw::Mode::kOnline));
  NnFelLaw offline(lawParams(NnFelLaw::Mode::kOffline));
  auto ip = lawParams(NnFelLaw::Mode::kIntegrated);
  ip.learn.n_epsilon = 4;
  ip.learn.epsilon = 0.01;
  NnFelLaw integ(ip);
  EXPECT_EQ(online.id(), "nn_online");
  EXPECT_EQ(offline.id(), "nn_offline");
  EXPECT_EQ(integ.id(), "nn_integrated");
  const auto off0 = offline.parameters();
  for (int k = 0; k < 50; ++k) {
    const LawInput in = refInput(k * 1e-3);
    LawFeedback fb{vec1(k % 2 ? 0.02 : 0.001), vec1(0.1), vec1(0.1), vec1(0.0)};
    for (NnFelLaw* l : {&online, &offline, &integ}) {
      const LawOutput o = l->output(in);
      EXPECT_EQ(o.fb_reference(0), in.r(0));  // fb_reference = r (no prefilter)
      l->update(in, o, fb, 1e-3);
    }
    EXPECT_EQ(online.lastUpdates(), 1);
    EXPECT_EQ(offline.lastUpdates(), 0);
    EXPECT_EQ(integ.lastUpdates(), k % 2 ? 4 : 0);  // |e| = 0.02 > eps: N_eps updates; else none
  }
  for (const auto& kv : offline.parameters()) EXPECT_EQ(kv.second, off0.at(kv.first)) << kv.first;
  EXPECT_NE(online.parameters().at("W"), off0.at("W"));
  // Learning disabled: no updates in any mode.
  online.setLearningEnabled(false);
  const auto on0 = online.parameters();
  online.update(refInput(0.1), online.output(refInput(0.1)), {vec1(1), vec1(1), vec1(1), vec1(0)}, 1e-3);
  EXPECT_EQ(online.parameters().at("V"), on0.at("V"));
}

// The integrated method loads trained w but starts with v = 0 (Sec. 5.2, Fig. 5.3); reset()
// returns to the loaded weights; setParameters is an exact round trip (also through a file).
TEST(MoritaLaws, Ch5TrainedWeightsLoadSaveAndReset) {
  NnFelLaw online(lawParams(NnFelLaw::Mode::kOnline));
  for (int k = 0; k < 200; ++k) {
    const LawInput in = refInput(k * 1e-3);
    online.update(in, online.output(in), {vec1(0.01), vec1(0.05 * std::sin(k * 0.01)), vec1(0), vec1(0)}, 1e-3);
  }
  const auto trained = online.parameters();
  const std::string file = std::string(FEL_BINARY_DIR) + "/test_morita_weights.json";
  config::saveParameters(file, "nn_online", trained);
  const auto loaded = config::loadParameters(file);
  for (const auto& kv : trained) EXPECT_TRUE(loaded.at(kv.first).isApprox(kv.second, 1e-15)) << kv.first;

  NnFelLaw integ(lawParams(NnFelLaw::Mode::kIntegrated));
  integ.loadTrained(loaded);
  EXPECT_EQ(integ.network().V().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(integ.network().W(), trained.at("W"));
  EXPECT_EQ(integ.output(refInput(0.3)).u_ff(0), 0.0);  // u_n = f(0) = 0
  NnFelLaw offline(lawParams(NnFelLaw::Mode::kOffline));
  offline.loadTrained(loaded);  // offline keeps v
  EXPECT_NEAR(offline.output(refInput(0.3)).u_ff(0), online.output(refInput(0.3)).u_ff(0), 1e-15);
  // Exact round trip and reset to the loaded weights.
  integ.setParameters(trained);
  EXPECT_EQ(integ.network().V(), trained.at("V"));
  integ.reset();
  EXPECT_EQ(integ.network().V().cwiseAbs().maxCoeff(), 0.0);
  // Bad blocks: nothing changes.
  auto bad = trained;
  bad["W"] = Mat::Zero(3, 3);
  EXPECT_THROW(integ.setParameters(bad), Error);
  EXPECT_EQ(integ.network().W(), trained.at("W"));
  EXPECT_THROW(integ.setParameters({{"theta", Mat::Zero(1, 1)}}), Error);
  EXPECT_THROW(integ.setParameters({{"input_scale", Mat::Zero(3, 1)}}), Error);
  // Clone is deep.
  auto c = online.clone();
  online.reset();
  EXPECT_EQ(c->parameters().at("W"), trained.at("W"));
  std::remove(file.c_str());
}

TEST(MoritaLaws, CascadeSignsAndBlocks) {
  NnCascadeLaw::Params p;
  p.nn1 = lawParams(NnFelLaw::Mode::kIntegrated);
  p.nn1.learn.epsilon = -1.0;
  p.nn1.learn.n_epsilon = 1;
  NnCascadeLaw neg(p);
  p.plant_sign = 1.0;
  p.error_gain = 0.0;
  NnCascadeLaw pos(p);
  EXPECT_EQ(neg.id(), "nn_cascade");
  for (int k = 0; k < 300; ++k) {
    const LawInput in = refInput(k * 1e-3);
    LawFeedback fb{vec1(1e-3 * std::sin(0.05 * k)), vec1(0.05), vec1(0), vec1(0)};
    for (NnCascadeLaw* l : {&neg, &pos}) l->update(in, l->output(in), fb, 1e-3);
  }
  // u_ff = u_n - u_s (negative) and u_n + u_s (positive): update() recomputes both outputs.
  for (NnCascadeLaw* l : {&neg, &pos}) {
    const LawInput in = refInput(0.301);
    const LawOutput o = l->output(in);
    l->update(in, o, {vec1(1e-4), vec1(0.05), vec1(0), vec1(0)}, 1e-3);
    const double sign = l == &neg ? -1.0 : 1.0;
    EXPECT_NEAR(o.u_ff(0), l->lastUn() + sign * l->lastUs(), 1e-15);
    EXPECT_NE(l->lastUs(), 0.0);
  }
  EXPECT_NE(neg.upper().V().cwiseAbs().maxCoeff(), 0.0);
  const auto b = neg.parameters();
  EXPECT_EQ(b.count("nn1.W") + b.count("nn2.V") + b.count("nn2.error_scale"), 3u);
  NnCascadeLaw copy(p);
  copy.setParameters(b);
  EXPECT_EQ(copy.upper().V(), neg.upper().V());
  EXPECT_THROW(copy.setParameters({{"nn3.W", Mat::Zero(1, 1)}}), Error);
  p.nn1.mode = NnFelLaw::Mode::kOnline;
  EXPECT_THROW(NnCascadeLaw{p}, Error);
}

// Config errors for the laws name the key.
TEST(MoritaLaws, YamlErrors) {
  const char* base = R"(
simulation: {Ts: 0.001, horizon: 0.01}
plant: {type: dc_servo}
reference: {type: sine, amplitude: 1.5707963267948966, frequency: 1.0}
feedback_controller: {type: pid, Kp: 166.2, Ki: 5287, Kd: 0.424}
compensator:
  law: nn_online
  laws:
)";
  auto load = [&](const std::string& laws) {
    return config::loadExperiment(YAML::Load(std::string(base) + laws), "t");
  };
  EXPECT_NO_THROW(load("    nn_online: {hidden: 4, input_scaling: normalised}\n"));
  EXPECT_THROW(load("    nn_online: {hiden: 4}\n"), config::ConfigError);
  EXPECT_THROW(load("    nn_online: {eta: -1}\n"), config::ConfigError);
  EXPECT_THROW(load("    nn_online: {}\n    nn_offline: {}\n"), config::ConfigError);  // needs weights_file
  EXPECT_THROW(load("    nn_online: {}\n    nn_offline: {weights_file: /nonexistent.json}\n"), config::ConfigError);
  EXPECT_THROW(load("    nn_online: {n_epsilon: 3}\n"), config::ConfigError);  // integrated-only key
  EXPECT_THROW(load("    nn_online: {}\n    nn_integrated: {epsilon: 1e-6, epsilon_deg: 1e-4}\n"), config::ConfigError);
  EXPECT_THROW(load("    nn_online: {input_scaling: [1, 2]}\n"), config::ConfigError);
  EXPECT_THROW(load("    nn_online: {}\n    nn_cascade: {form: sideways}\n"), config::ConfigError);
  EXPECT_THROW(load("    nn_online: {}\n    nn_cascade: {nn2: {n_epsilon: 2}}\n"), config::ConfigError);
  try {
    load("    nn_online: {alpha: 1.5}\n");
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("compensator.laws.nn_online"), std::string::npos) << e.what();
  }
}

// The metrics added for Morita's tables: steady-state max after settling and the signed peak.
TEST(MoritaMetrics, SteadyStateMaxAndSignedPeak) {
  SignalHistory h(1, 0.1);
  // 0..9: |e| = 1 (outside 0.5), 10..19: 0.2 then 0.1, 20: -0.7 spike, 21..29: 0.05
  for (int k = 0; k < 30; ++k) {
    double v = k < 10 ? 1.0 : k < 15 ? 0.2 : k < 20 ? 0.1 : k == 20 ? -0.7 : 0.05;
    h.push(vec1(v));
  }
  EXPECT_NEAR(h.settlingTime(0.0, 3.0, 0.5), 2.1, 1e-12);
  EXPECT_NEAR(h.steadyStateMaxAbs(0.0, 3.0, 0.5), 0.05, 1e-12);   // after the last exit (k = 20)
  EXPECT_NEAR(h.steadyStateMaxAbs(0.0, 1.95, 0.5), 0.2, 1e-12);   // settled at 1.0
  EXPECT_NEAR(h.steadyStateMaxAbs(0.0, 0.95, 0.5), 1.0, 1e-12);   // never settled: second half
  EXPECT_NEAR(h.peak(1.5, 3.0, 0), -0.7, 1e-12);
  MetricSpec m{"p", MetricSpec::Kind::kPeak, "e", 0, 1.5, 3.0, 0.0};
  m.scale = 10.0;
  EXPECT_NEAR(h.evaluate(m, 3.0), -7.0, 1e-12);
  EXPECT_EQ(MetricSpec::parseKind("steady_state_max_abs"), MetricSpec::Kind::kSteadyStateMaxAbs);
  MetricSpec bad{"s", MetricSpec::Kind::kSteadyStateMaxAbs, "e", 0, 0.0, -1.0, 0.0};
  EXPECT_THROW(bad.validate(), Error);
}

// ---------------------------------------------------------------------------------------------
// The Ch. 6 update rule: surface fit, Ferrari's method, inversion
// ---------------------------------------------------------------------------------------------
TEST(MoritaUpdateRule, FerrariMatchesKnownRootsAndCompanionMatrix) {
  // (x - 0.5)(x + 2)(x - 3)(x - 0.01) = x^4 - 1.51 x^3 - 5.485 x^2 + 3.0605 x - 0.03
  const Polynomial p = Polynomial::fromRoots({{0.5, 0}, {-2, 0}, {3, 0}, {0.01, 0}});
  const auto& c = p.coeffs();
  for (double s : {1.0, -7.5}) {  // also a non-monic quartic
    const auto r = ferrariQuartic(s * c[0], s * c[1], s * c[2], s * c[3], s * c[4]);
    ASSERT_EQ(r.size(), 4u);
    for (double want : {0.5, -2.0, 3.0, 0.01}) {
      double best = 1e9;
      for (auto z : r) best = std::min(best, std::abs(z - std::complex<double>(want, 0)));
      EXPECT_LT(best, 1e-9) << want;
    }
  }
  // Complex pairs and the biquadratic branch (q = 0): x^4 + 5x^2 + 4 = (x^2+1)(x^2+4).
  for (const auto& q : std::vector<std::vector<double>>{{2, -3, 7, 1, 5}, {1, 0, 5, 0, 4}}) {
    const auto r = ferrariQuartic(q[0], q[1], q[2], q[3], q[4]);
    const auto g = Polynomial(q).roots();
    for (auto z : r) {
      double best = 1e9;
      for (auto w : g) best = std::min(best, std::abs(z - w));
      EXPECT_LT(best, 1e-8);
      EXPECT_LT(std::abs(Polynomial(q)(z)), 1e-8);
    }
  }
  EXPECT_THROW(ferrariQuartic(0, 1, 2, 3, 4), Error);
}

TEST(MoritaUpdateRule, FitRecoversSurfaceAndInversionHitsTargets) {
  const QuadSurface E{10.0, -1e-5, -0.2, 1.5e-4, 1e-3}, T{6500, 3e-4, -220, -0.1, 3.3};
  SweepTable t;
  t.eta = {0.0002, 0.001, 0.003, 0.006, 0.01, 0.015, 0.02};
  t.n = {3, 7, 11, 15};
  t.values.resize(7, 4);
  std::vector<std::array<double, 3>> pts;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 4; ++j) {
      t.values(i, j) = T(t.eta[i], t.n[j]);
      pts.push_back({t.eta[i], t.n[j], T(t.eta[i], t.n[j])});
    }
  const QuadSurface f = fitQuadSurface(pts);
  EXPECT_NEAR(f.a, T.a, 1e-6 * std::abs(T.a));
  EXPECT_NEAR(f.d, T.d, 1e-9);
  EXPECT_NEAR(f.e, T.e, 1e-9);
  // Row minima: T decreases with N in every row here (d < 0 dominates) -> N = 15.
  for (const auto& p : rowMinima(t)) EXPECT_EQ(p[1], 15.0);
  t.values(0, 1) = t.values(0, 3);  // a tie
  EXPECT_EQ(rowMinima(t, TieBreak::kFirst)[0][1], 7.0);
  EXPECT_EQ(rowMinima(t, TieBreak::kLast)[0][1], 15.0);
  EXPECT_THROW(fitQuadSurface({pts.begin(), pts.begin() + 4}), Error);
  // Every accepted candidate satisfies both surface equations.
  const UpdateRuleResult r = invertSurfaces(E, T, 0.002, 1.5);
  ASSERT_TRUE(r.found);
  for (const auto& c : r.candidates) {
    if (!c.accepted) continue;
    EXPECT_NEAR(E(c.eta.real(), c.n.real()), 0.002, 1e-9);
    EXPECT_NEAR(T(c.eta.real(), c.n.real()), 1.5, 1e-6);
  }
  SweepTable bad;
  bad.eta = {1};
  bad.n = {1, 2};
  bad.values = Mat::Zero(1, 1);
  EXPECT_THROW(rowMinima(bad), Error);
}

// The discrete (1 ms) pole-placement PID of issue #5 keeps the servo stable from J_M to 50 J_M
// load; the "textbook" alpha = zeta = 1 design at the same omega_n is unstable at 50 J_M.
TEST(MoritaPid, DiscreteLoopStabilityOverTheLoadRange) {
  auto runPid = [](double alpha, double ratio) {
    std::string y = R"(
simulation: {Ts: 0.001, horizon: 3.0}
reference: {type: sine, amplitude: 1.5707963267948966, frequency: 1.0}
feedback_controller: {type: pole_placement_pid, K_t: 0.0181, R: 12.4, J: 4.5e-7, zeta: 1.0, omega_n: 700.0, alpha: )" +
                    std::to_string(alpha) + "}\nplant: {type: dc_servo, J_L_ratio: " + std::to_string(ratio) +
                    "}\ncompensator: {law: fb_only, laws: {fb_only: {use_prefilter: false}}}\n";
    const config::Experiment ex = config::loadExperiment(YAML::Load(y), "pid");
    Simulation sim = ex.makeSimulation();
    return sim.run();
  };
  for (double ratio : {1.0, 10.0, 30.0, 50.0}) {
    const SimulationResult r = runPid(0.05, ratio);
    EXPECT_FALSE(r.diverged) << ratio << " J_M";
  }
  EXPECT_TRUE(runPid(1.0, 50.0).diverged);
}
