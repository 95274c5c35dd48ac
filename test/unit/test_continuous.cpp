// SPDX-License-Identifier: BSD-3-Clause
// simulation.integrator: continuous (doc/design.md §3): the whole loop as one ODE, against
// closed forms; the adaptation gain's continuous-time derivative and the tied G structure;
// the configuration keys and the refusals.
#include <gtest/gtest.h>

#include <cmath>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/true_values.hpp"
#include "feedback_error_learning/core/laws/linear/adaptation_gain.hpp"
#include "feedback_error_learning/core/lti/state_space.hpp"
#include "feedback_error_learning/core/references/m_sequence.hpp"
#include "feedback_error_learning/core/references/square.hpp"
#include "feedback_error_learning/core/references/step.hpp"
#include "feedback_error_learning/core/sim/metrics.hpp"

using namespace fel;

namespace {

config::Experiment fromYaml(const std::string& text, const std::vector<std::string>& sets = {}) {
  YAML::Node root = YAML::Load(text);
  for (const auto& s : sets) config::applyOverride(root, s);
  return config::loadExperiment(root, "test");
}

config::Experiment fromFile(const std::string& name, const std::vector<std::string>& sets = {}) {
  YAML::Node root = config::loadYamlFile(std::string(FEL_SOURCE_DIR) + "/config/experiments/" + name);
  for (const auto& s : sets) config::applyOverride(root, s);
  return config::loadExperiment(root, name);
}

// The FB-only loop of the closed-form tests: P = 1/(s^2 + 3 s + 2), K_fb = (2.1 s + 2)/(0.05 s + 1),
// W = 1/(0.25 s + 1); fbOnlyLoop() writes it as one LTI system by hand (independently of
// ContinuousLoop).
const char* kFbOnly = R"(
simulation: {Ts: 0.001, horizon: 20.0, integrator: continuous,
             continuous: {stepper: dopri5, rel_tol: 1.0e-11, abs_tol: 1.0e-13}}
plant: {type: lti, tf: {num: [1], den: [1, 3, 2]}}
reference: {type: sine, amplitude: 1.0, period: 3.0}
feedback_controller: {type: tf, K: {num: [2.1, 2], den: [0.05, 1]}}
compensator: {prefilter: [0.25, 1], law: fb_only}
)";

struct ClosedLoop {
  Mat A;   ///< [x_p (2); x_k (1); x_w (1)]
  Mat Br;  ///< input r
  Mat Ce;  ///< e = Ce x
};

ClosedLoop fbOnlyLoop() {
  // Plant (controllable canonical): x1' = x2, x2' = -2 x1 - 3 x2 + u, y = x1.
  // Controller (2.1 s + 2)/(0.05 s + 1) = 42 - 40/(0.05 s + 1) = 42 - 800/(s + 20):
  //   x_k' = -20 x_k + e, u = 42 e - 800 x_k.
  // Prefilter 4/(s + 4): x_w' = -4 x_w + r, w = 4 x_w; e = w - y.
  ClosedLoop c;
  c.Ce = Mat::Zero(1, 4);
  c.Ce << -1, 0, 0, 4;
  Mat A = Mat::Zero(4, 4);
  A(0, 1) = 1;
  A.row(1) << -2, -3, 0, 0;
  A.row(1) += 42.0 * c.Ce;  // + 42 e
  A(1, 2) += -800.0;         // - 800 x_k
  A.row(2) = c.Ce;           // x_k' = e - 20 x_k
  A(2, 2) += -20.0;
  A(3, 3) = -4.0;
  c.A = A;
  c.Br = Mat::Zero(4, 1);
  c.Br(3, 0) = 1.0;
  return c;
}

/// e(t) of the closed loop from rest for r = sin(w t): the exact solution through the matrix
/// exponential of the loop augmented with the sine's generator (s' = w c, c' = -w s).
double exactSineError(const ClosedLoop& c, double w, double t) {
  Mat M = Mat::Zero(6, 6);
  M.topLeftCorner(4, 4) = c.A;
  M.block(0, 4, 4, 1) = c.Br;  // r = the first generator state
  M(4, 5) = w;
  M(5, 4) = -w;
  Vec z0 = Vec::Zero(6);
  z0(5) = 1.0;  // sin(0) = 0, cos(0) = 1
  const Vec z = expm(M * t) * z0;
  return (c.Ce * z.head(4))(0);
}

}  // namespace

// An FB-only loop in continuous time equals the closed-form solution (matrix exponential of the
// loop with the sine's generator) at every sample, to 1e-8.
TEST(Continuous, FbOnlySineEqualsClosedForm) {
  const auto ex = fromYaml(kFbOnly);
  Simulation sim = ex.makeSimulation();
  const ClosedLoop c = fbOnlyLoop();
  const double w = 2.0 * M_PI / 3.0;
  double worst = 0.0;
  size_t n = 0;
  const auto r = sim.run([&](const StepSignals& s) {
    if (s.k % 97 == 0 || s.k == 20000) worst = std::max(worst, std::abs(s.e(0) - exactSineError(c, w, s.t)));
    ++n;
  });
  std::printf("  [measured] max |e - e_exact| (sine) %.3g, %zu samples, %llu solver steps (%s)\n", worst, n,
              r.solver.steps, r.solver.stepper.c_str());
  EXPECT_FALSE(r.diverged);
  EXPECT_EQ(n, 20001u);  // t = 0, 1 ms, ..., 20 s: the end point included
  EXPECT_EQ(r.solver.stepper, "dopri5");
  EXPECT_LT(worst, 1e-8);
}

// A step of r at t = 0.7 s (between two samples): the solver restarts at the jump, and e equals
// the closed form before and after it.
TEST(Continuous, FbOnlyStepEqualsClosedFormAcrossTheJump) {
  const auto ex = fromYaml(kFbOnly, {"reference={type: step, amplitude: 1.0, time: 0.7005}",
                                     "simulation.continuous.stepper=rosenbrock4"});
  Simulation sim = ex.makeSimulation();
  const ClosedLoop c = fbOnlyLoop();
  // After the jump: x(t) = e^{A (t - t0)} x0 + A^{-1} (e^{A (t - t0)} - I) Br (from rest).
  Mat M = Mat::Zero(5, 5);
  M.topLeftCorner(4, 4) = c.A;
  M.block(0, 4, 4, 1) = c.Br;
  double worst = 0.0, before = 0.0;
  const auto r = sim.run([&](const StepSignals& s) {
    if (s.t < 0.7005) {
      before = std::max(before, std::abs(s.e(0)));
      return;
    }
    if (s.k % 37 && s.k != 20000) return;
    Vec z0 = Vec::Zero(5);
    z0(4) = 1.0;
    const Vec z = expm(M * (s.t - 0.7005)) * z0;
    worst = std::max(worst, std::abs(s.e(0) - (c.Ce * z.head(4))(0)));
  });
  std::printf("  [measured] step: max |e - e_exact| %.3g, %llu segments, stepper %s\n", worst,
              r.solver.segments, r.solver.stepper.c_str());
  EXPECT_EQ(before, 0.0);
  EXPECT_EQ(r.solver.segments, 2u);
  EXPECT_EQ(r.solver.stepper, "rosenbrock4");
  EXPECT_LT(worst, 1e-8);
}

namespace {
/// Runs `file` in continuous time with `law` active and its Theta(0) at the true values.
double maxErrorAtTrueValues(const std::string& file, const std::string& law,
                            const std::vector<std::string>& extra = {}) {
  const auto plain = fromFile(file, {"compensator.law=" + law});
  const auto tv = config::trueValuesFor(plain, law).at(0);
  EXPECT_LT(tv.identity_error, 1e-9) << file;
  std::string rows;
  for (int i = 0; i < tv.values.theta.rows(); ++i) {
    std::string row;
    for (int j = 0; j < tv.values.theta.cols(); ++j) {
      char b[40];
      std::snprintf(b, sizeof b, "%.17g", tv.values.theta(i, j));
      row += (j ? ", " : "") + std::string(b);
    }
    rows += (i ? ", [" : "[") + row + "]";
  }
  std::vector<std::string> sets{"compensator.law=" + law, "compensator.laws." + law + ".theta0=[" + rows + "]",
                                "simulation.integrator=continuous", "simulation.horizon=30",
                                "simulation.continuous.rel_tol=1e-11", "simulation.continuous.abs_tol=1e-13"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  const auto ex = fromFile(file, sets);
  Simulation sim = ex.makeSimulation();
  double worst = 0.0;
  // e~ = w - y: the tracking error (= e for the 2-DOF laws; VFEL's virtual error).
  const auto r = sim.run([&](const StepSignals& s) { worst = std::max(worst, (s.w - s.y).cwiseAbs().maxCoeff()); });
  EXPECT_FALSE(r.diverged) << file;
  const Mat th = sim.compensator().active().status().theta;
  std::printf("  [measured] %s %s: max |w - y| %.3g, |Theta - Theta_0| %.3g (%s, %llu steps)\n", file.c_str(),
              law.c_str(), worst, (th - tv.values.theta).cwiseAbs().maxCoeff(), r.solver.stepper.c_str(),
              r.solver.steps);
  EXPECT_LT((th - tv.values.theta).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, tv.values.theta.cwiseAbs().maxCoeff()));
  return worst;
}
}  // namespace

// A law started at its true values (Noguchi's Theta_0) keeps the tracking error w - y at 0:
// every block starts at rest, so u_ff = P^-1 W r (VFEL: u~ = P~^-1 W r) exactly and y = w; the
// learning ODEs then leave Theta where it is.
TEST(Continuous, LawAtTrueValuesKeepsErrorAtZero) {
  EXPECT_LT(maxErrorAtTrueValues("noguchi_3_3_alpha3.yaml", "pit_fel"), 1e-9);            // gradient
  EXPECT_LT(maxErrorAtTrueValues("noguchi_4_4_1.yaml", "pit_fel_improved"), 1e-9);        // variable
  EXPECT_LT(maxErrorAtTrueValues("noguchi_4_4_1.yaml", "pit_fel_improved",
                                 {"compensator.laws.pit_fel_improved.gain=fixed"}), 1e-9);  // fixed
  EXPECT_LT(maxErrorAtTrueValues("noguchi_4_4_2.yaml", "pit_fel_improved"), 1e-9);        // MIMO
  EXPECT_LT(maxErrorAtTrueValues("noguchi_5_5_1.yaml", "vfel"), 1e-9);                    // square wave
}

// The keys of simulation.integrator and simulation.continuous, and the refusals: every error
// names its key.
TEST(Continuous, ConfigKeysAndRefusals) {
  auto expectError = [](const std::string& text, const std::vector<std::string>& sets, const std::string& what) {
    try {
      fromYaml(text, sets);
      ADD_FAILURE() << "no error for " << what;
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expectError(kFbOnly, {"simulation.integrator=exact"}, "simulation.integrator");
  expectError(kFbOnly, {"simulation.continuous.stepper=euler"}, "simulation.continuous.stepper");
  expectError(kFbOnly, {"simulation.continuous.rel_tol=0"}, "simulation.continuous.rel_tol");
  expectError(kFbOnly, {"simulation.continuous.abs_tol=-1"}, "simulation.continuous.abs_tol");
  expectError(kFbOnly, {"simulation.continuous.bogus=1"}, "bogus");
  // Blocks without a continuous-time form refuse it, naming the key and the block: Morita's
  // servo plant, an NN law (active, or switched to by an event).
  expectError(kFbOnly, {"feedback_controller={type: parallel_pid, Kp: 1, Ki: 1, Kd: 0}"}, "simulation.integrator");
  try {
    fromFile("morita_5_1_online.yaml", {"simulation.integrator=continuous"});
    ADD_FAILURE() << "Morita's servo ran in continuous time";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("simulation.integrator"), std::string::npos) << e.what();
  }
  for (const std::string& how : {"compensator.law=nn_online", "simulation.events=[{t: 1.0, law: nn_online}]"}) {
    try {
      fromYaml(kFbOnly, {"compensator.laws.nn_online={hidden: 4, eta: 0.01}", how});
      ADD_FAILURE() << "an NN law ran in continuous time (" << how << ")";
    } catch (const config::ConfigError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("simulation.integrator"), std::string::npos) << m;
      EXPECT_NE(m.find("nn_online"), std::string::npos) << m;
    }
  }
  // The core refuses too (the Simulation constructor).
  const auto ex = fromFile("morita_5_1_online.yaml");
  SimulationParams p = ex.sim;
  p.integrator = SimulationParams::Integrator::kContinuous;
  EXPECT_THROW(Simulation(p, ex.plant->clone(), ex.reference, ex.controller->clone(), ex.compensator), Error);
}

// The samples of a continuous run are point values: the L2 norm is the trapezoidal rule over
// [from, to] (exact for a linear |v|^2, within O(Ts^2) otherwise); the sampled histories keep
// their held-sample sums.
TEST(Continuous, PointSamplesIntegrateByTheTrapezoidalRule) {
  const double Ts = 0.01;
  SignalHistory h(1, Ts, 0, SignalHistory::Samples::kPoints);
  for (int k = 0; k <= 100; ++k) h.push(Vec::Constant(1, std::sqrt(static_cast<double>(k) * Ts)));  // |v|^2 = t
  EXPECT_NEAR(h.l2(0.0, 1.0), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(h.l2(0.5, 1.0), std::sqrt(0.375), 1e-12);
  EXPECT_NEAR(h.rms(0.5, 1.0), std::sqrt(0.375 / 0.5), 1e-12);
  SignalHistory s(1, Ts, 0, SignalHistory::Samples::kPoints);
  for (int k = 0; k <= 1000; ++k) s.push(Vec::Constant(1, std::sin(2 * M_PI * k * Ts)));
  EXPECT_NEAR(s.l2(0.0, 10.0), std::sqrt(5.0), 1e-6);
  SignalHistory held(1, Ts);
  for (int k = 0; k < 100; ++k) held.push(Vec::Constant(1, std::sqrt(static_cast<double>(k) * Ts)));
  EXPECT_NEAR(held.l2(0.0, 1.0), std::sqrt(0.495), 1e-12);  // sum k Ts * Ts, k < 100
}

// Reference jumps: the next edge after t, and sample() at an edge gives the value after it.
TEST(Continuous, ReferenceBreaks) {
  SquareReference::Params sp;
  sp.period = 5.0;
  const SquareReference sq(sp);
  EXPECT_DOUBLE_EQ(sq.nextBreak(0.0), 2.5);
  EXPECT_DOUBLE_EQ(sq.nextBreak(2.5), 5.0);
  EXPECT_DOUBLE_EQ(sq.nextBreak(4.9), 5.0);
  double r, rd, rdd;
  sq.sample(2.5, r, rd, rdd);
  EXPECT_EQ(r, -1.0);
  StepReference::Params st;
  st.time = 1.5;
  const StepReference step(st);
  EXPECT_DOUBLE_EQ(step.nextBreak(0.0), 1.5);
  EXPECT_TRUE(std::isinf(step.nextBreak(1.5)));
  MSequenceReference::Params mp;
  mp.hold = 0.1;
  const MSequenceReference ms(mp);
  EXPECT_NEAR(ms.nextBreak(0.0), 0.1, 1e-15);
  EXPECT_NEAR(ms.nextBreak(0.1), 0.2, 1e-15);
}

// The gain's continuous-time derivative is the sampled step's limit: q(t + h) = q + h q' + O(h^2)
// for every gain type; pack / unpack round-trips Theta, A and B.
TEST(Continuous, AdaptationGainDerivativeIsTheStepsLimit) {
  for (GainType g : {GainType::kFixed, GainType::kVariable, GainType::kForgetting}) {
    AdaptationGain::Params p;
    p.type = g;
    p.alpha = 3.0;
    p.sigma = 50.0;
    p.lambda = 0.2;
    AdaptationGain gain(p);
    Mat theta(2, 3);
    theta << 0.1, -0.2, 0.3, 0.0, 0.5, -0.4;
    gain.reset(theta);
    const int n = gain.continuousSize(2, 3);
    Vec q(n), dq(n);
    gain.packContinuous(theta, q);
    Mat th;
    gain.thetaAt(q, th);
    EXPECT_LT((th - theta).cwiseAbs().maxCoeff(), 1e-14);
    Vec xit(3), target(2);
    xit << 0.7, -1.1, 0.4;
    target << 0.3, -0.8;
    const Vec eps = target - theta * xit;
    gain.errorModelDerivative(q, eps, target, xit, dq);
    const double h = 1e-6;
    Mat stepped = theta;
    gain.errorModelStep(stepped, eps, target, xit, h);
    Mat predicted;
    gain.thetaAt(q + h * dq, predicted);
    EXPECT_LT((stepped - predicted).cwiseAbs().maxCoeff(), 1e-9) << gainTypeName(g);
    // Round trip of the stepped state.
    Vec q2(n);
    gain.packContinuous(stepped, q2);
    AdaptationGain back = gain;
    Mat th2;
    back.unpackContinuous(q2, th2);
    EXPECT_LT((th2 - stepped).cwiseAbs().maxCoeff(), 1e-12) << gainTypeName(g);
  }
}

// G = I_m ⊗ Ḡ (Noguchi Sec. 4.2): the tied structure's layout; Theta(0) outside it is refused;
// the fixed and variable steps keep Theta in it; the tied variable gain is least squares in the
// free parameters (what the full structure is in all of them).
TEST(Continuous, TiedGStructure) {
  const ThetaStructure s = ThetaStructure::kroneckerTied(2, 6, 2, 1);  // F (2) | G (2 x 2) | H (2)
  EXPECT_EQ(s.params, 2 * 2 + 1 + 2 * 2);
  Mat th = Mat::Zero(2, 6);
  th(0, 2) = th(1, 3) = 0.5;
  th(0, 0) = 1.0;
  EXPECT_NO_THROW(s.toParams(th));
  Mat bad = th;
  bad(0, 3) = 0.1;  // off the diagonal block
  EXPECT_THROW(s.toParams(bad), Error);
  bad = th;
  bad(1, 3) = 0.4;  // not equal to Ḡ of the other channel
  EXPECT_THROW(s.toParams(bad), Error);
  for (GainType g : {GainType::kFixed, GainType::kVariable}) {
    AdaptationGain::Params p;
    p.type = g;
    p.alpha = 5.0;
    p.sigma = 1e6;
    AdaptationGain gain(p);
    gain.setStructure(s);
    Mat theta = Mat::Zero(2, 6);
    gain.reset(theta);
    // A tied "true" Theta_0 and data generated by it.
    Mat th0(2, 6);
    th0 << 1, 2, 0.5, 0, 3, -1, -1, 0.5, 0, 0.5, 0.2, 4;
    for (int k = 0; k < 400; ++k) {
      Vec xit(6);
      for (int j = 0; j < 6; ++j) xit(j) = std::sin(0.37 * k * (j + 1) + j);
      const Vec target = th0 * xit;
      const Vec eps = target - theta * xit;
      gain.errorModelStep(theta, eps, target, xit, 1e-2);
      ASSERT_NO_THROW(s.toParams(theta)) << "step " << k;
    }
    EXPECT_LT((theta - th0).cwiseAbs().maxCoeff(), g == GainType::kVariable ? 1e-5 : 0.05) << gainTypeName(g);
  }
}
