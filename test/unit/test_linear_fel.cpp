// SPDX-License-Identifier: BSD-3-Clause
// Unit tests of the linear FEL laws (Noguchi 2011 Ch. 2–5): structure, preconditions, parameter
// blocks, clone / reset / start, the variable-gain information form, the YAML layer.
#include <gtest/gtest.h>

#include <cmath>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/true_values.hpp"
#include "feedback_error_learning/core/laws/linear/fel_gradient.hpp"
#include "feedback_error_learning/core/laws/linear/fel_muramatsu.hpp"
#include "feedback_error_learning/core/laws/linear/pit_fel.hpp"
#include "feedback_error_learning/core/laws/linear/pit_fel_improved.hpp"
#include "feedback_error_learning/core/laws/linear/vfel.hpp"
#include "feedback_error_learning/core/references/multisine.hpp"
#include "feedback_error_learning/core/references/square.hpp"

using namespace fel;

namespace {

Prefilter::Params pre1(std::vector<double> l) {
  Prefilter::Params p;
  p.L = {Polynomial(l)};
  return p;
}

LawInput inputFor(const Prefilter& pf, const Vec& r) {
  LawInput in;
  in.r = r;
  in.w = pf.output(r);
  in.w_derivs = pf.derivatives(r, 2);
  in.xi_w = pf.state();
  return in;
}

LinearFelParams params(std::vector<double> f, GainType g = GainType::kFixed) {
  LinearFelParams p;
  p.f = Polynomial(f);
  p.gain.type = g;
  p.gain.alpha = 2.0;
  p.gain.sigma = 100.0;
  return p;
}

}  // namespace

TEST(LinearFel, ParameterCountsFollowTheStructure) {
  // Sec. 3.3: proposed 3 (H, J in R^{1x2}), conventional 5 (f = s^2+20s+20).
  EXPECT_EQ(PitFelLaw(params({1}), pre1({1, 4, 4}), 1, 1e-3).numParameters(), 3);
  EXPECT_EQ(FelGradientLaw(params({1, 20, 20}), pre1({1, 4, 4}), 1, 1e-3).numParameters(), 5);
  // Sec. 5.5.1 VFEL: f = (s+1.5)^2, rho_bar = 2: F 2, G 2, H, J1, J2 = 7.
  EXPECT_EQ(VfelLaw(params({1, 3, 2.25}), pre1({0.04, 0.4, 1}), 1, 1e-3).numParameters(), 7);
  // Sec. 5.5.1 Ch. 4: F (nu + rho = 3), G 1, H 1 = 5.
  EXPECT_EQ(PitFelImprovedLaw(params({1, 1.5}), pre1({0.04, 0.4, 1}), 1, 1e-3).numParameters(), 5);
}

TEST(LinearFel, PreconditionsThrow) {
  EXPECT_THROW(PitFelLaw(params({2, 1}), pre1({1, 4, 4}), 1, 1e-3), Error);       // f not monic
  EXPECT_THROW(PitFelLaw(params({1, -1}), pre1({1, 4, 4}), 1, 1e-3), Error);      // f not Hurwitz
  EXPECT_THROW(PitFelLaw(params({1}, GainType::kVariable), pre1({1, 4, 4}), 1, 1e-3), Error);
  EXPECT_THROW(FelGradientLaw(params({1}, GainType::kVariable), pre1({1, 4, 4}), 1, 1e-3), Error);
  EXPECT_THROW(PitFelLaw(params({1}), pre1({1, 4, 4}), 2, 1e-3), Error);          // not square
  EXPECT_THROW(PitFelLaw(params({1}), pre1({1, 4, 4}), 1, 0.0), Error);           // Ts
  auto bad_alpha = params({1});
  bad_alpha.gain.alpha = 0.0;
  EXPECT_THROW(PitFelLaw(bad_alpha, pre1({1, 4, 4}), 1, 1e-3), Error);
  auto bad_sigma = params({1}, GainType::kVariable);
  bad_sigma.gain.sigma = -1.0;
  EXPECT_THROW(PitFelImprovedLaw(bad_sigma, pre1({1, 4, 4}), 1, 1e-3), Error);
  auto bad_lambda = params({1}, GainType::kForgetting);
  bad_lambda.gain.lambda = -1.0;
  EXPECT_THROW(PitFelImprovedLaw(bad_lambda, pre1({1, 4, 4}), 1, 1e-3), Error);
  // Improper filters: ell of too low a degree, VFEL rho_bar above the prefilter degree.
  auto low_ell = params({1});
  low_ell.ell = Polynomial({1, 1});
  EXPECT_THROW(PitFelImprovedLaw(low_ell, pre1({1, 4, 4}), 1, 1e-3), Error);
  EXPECT_THROW(VfelLaw(low_ell, pre1({1, 4, 4}), 1, 1e-3), Error);
  auto hi_rho = params({1});
  hi_rho.rho_bar = 3;
  EXPECT_THROW(VfelLaw(hi_rho, pre1({1, 4, 4}), 1, 1e-3), Error);
  // Muramatsu is SISO.
  Prefilter::Params two;
  two.L = {Polynomial({1, 4}), Polynomial({1, 4})};
  EXPECT_THROW(FelMuramatsuLaw(params({1, 3}), two, 2, 1e-3), Error);
  // theta0 of the wrong size.
  auto th = params({1});
  th.theta0 = Mat::Zero(1, 7);
  EXPECT_THROW(PitFelLaw(th, pre1({1, 4, 4}), 1, 1e-3), Error);
  // Block B without plant / controller, or without a G loop.
  auto bb = params({1, 1.5});
  bb.block_b = true;
  EXPECT_THROW(PitFelImprovedLaw(bb, pre1({1, 4, 4}), 1, 1e-3), Error);
}

TEST(LinearFel, ParameterBlocksRoundTripAndValidate) {
  PitFelImprovedLaw law(params({1}, GainType::kVariable), pre1({1, 4, 4}), 1, 1e-3);
  auto p = law.parameters();
  ASSERT_EQ(p.count("theta"), 1u);
  ASSERT_EQ(p.count("A"), 1u);
  ASSERT_EQ(p.count("B"), 1u);
  EXPECT_NEAR(p["A"](0, 0), 1.0 / 100.0, 1e-15);
  Mat th(1, 3);
  th << 1, 2, 3;
  law.setParameters({{"theta", th}});
  EXPECT_TRUE(law.theta().isApprox(th));
  // Theta = B A^{-1} stays consistent.
  p = law.parameters();
  EXPECT_TRUE((p["B"] * p["A"].inverse()).isApprox(th));
  EXPECT_THROW(law.setParameters({{"theta", Mat::Zero(1, 4)}}), Error);
  EXPECT_THROW(law.setParameters({{"W1", Mat::Zero(1, 3)}}), Error);
  EXPECT_THROW(law.setParameters({{"A", Mat::Identity(3, 3)}}), Error);  // A without B
  EXPECT_THROW(law.setParameters({{"A", -Mat::Identity(3, 3)}, {"B", Mat::Zero(1, 3)}}), Error);
  EXPECT_TRUE(law.theta().isApprox(th));  // nothing changed by the failed calls
  PitFelLaw fixed(params({1}), pre1({1, 4, 4}), 1, 1e-3);
  EXPECT_THROW(fixed.setParameters({{"A", Mat::Identity(3, 3)}, {"B", Mat::Zero(1, 3)}}), Error);
  EXPECT_EQ(fixed.parameters().size(), 1u);
}

TEST(LinearFel, VariableGainEqualsBatchLeastSquares) {
  // The information form must equal Theta = (sigma^-1 Theta0 + sum target xi~^T Ts)
  // (sigma^-1 I + sum xi~ xi~^T Ts)^-1 — checked through a run on a known linear model.
  PitFelImprovedLaw law(params({1}, GainType::kVariable), pre1({1, 4, 4}), 1, 1e-3);
  Prefilter pf(pre1({1, 4, 4}), 1e-3);
  LawOutput out;
  for (int k = 0; k < 3000; ++k) {
    Vec r(1);
    r << std::sin(0.003 * k) + std::sin(0.0071 * k);
    const LawInput in = inputFor(pf, r);
    out = law.output(in);
    LawFeedback fb;
    fb.y = Vec::Constant(1, 0.3 * std::cos(0.002 * k));
    fb.u = Vec::Constant(1, std::sin(0.005 * k));
    fb.u_fb = fb.u - out.u_ff;
    fb.e = in.w - fb.y;
    law.update(in, out, fb, 1e-3);
    pf.step(r);
  }
  const auto p = law.parameters();
  const Mat A = p.at("A"), B = p.at("B");
  EXPECT_TRUE((B * A.inverse()).isApprox(law.theta(), 1e-9));
  EXPECT_GT(A(0, 0), 1.0 / 100.0);  // information accumulated
  EXPECT_EQ(law.status().gain_type, "variable");
}

// The rank-one (Sherman–Morrison) update between resyncs equals the LDLT solve of every step
// (resync_steps = 1), for the variable and the forgetting gain, also between resync points.
TEST(LinearFel, RankOneUpdateEqualsTheSolveOfEveryStep) {
  for (GainType g : {GainType::kVariable, GainType::kForgetting}) {
    LinearFelParams pa = params({1, 10, 25}, g), pb = pa;
    pa.gain.lambda = pb.gain.lambda = 0.05;
    pa.gain.resync_steps = 1;
    pb.gain.resync_steps = 1000;
    VfelLaw a(pa, pre1({0.04, 0.4, 1}), 1, 1e-3), b(pb, pre1({0.04, 0.4, 1}), 1, 1e-3);
    Prefilter pf(pre1({0.04, 0.4, 1}), 1e-3);
    const Mat th0 = b.theta();
    double worst = 0.0;
    for (int k = 0; k < 2500; ++k) {
      Vec r(1);
      r << std::sin(2.0 * M_PI * 0.2e-3 * k) + 0.3 * std::sin(0.0071 * k);
      const LawInput in = inputFor(pf, r);
      const LawOutput oa = a.output(in), ob = b.output(in);
      LawFeedback fb;
      fb.y = Vec::Constant(1, 0.8 * std::sin(2.0 * M_PI * 0.2e-3 * k - 0.3));
      fb.u = fb.u_fb = fb.e = Vec::Zero(1);
      a.update(in, oa, fb, 1e-3);
      b.update(in, ob, fb, 1e-3);
      worst = std::max(worst, (a.theta() - b.theta()).norm() / (1.0 + a.theta().norm()));
      pf.step(r);
    }
    EXPECT_LT(worst, 1e-9) << gainTypeName(g);
    const auto p = b.parameters();  // step 2500: 500 rank-one updates after the last resync
    EXPECT_TRUE((p.at("B") * p.at("A").inverse()).isApprox(b.theta(), 1e-9)) << gainTypeName(g);
    EXPECT_GT((b.theta() - th0).norm(), 1e-3) << "nothing was learned";
  }
}

TEST(LinearFel, CloneResetStartAndFreeze) {
  auto p = params({1, 1.5});
  VfelLaw law(p, pre1({0.04, 0.4, 1}), 1, 1e-3);
  Prefilter pf(pre1({0.04, 0.4, 1}), 1e-3);
  for (int k = 0; k < 500; ++k) {
    Vec r = Vec::Constant(1, 1.0);
    const LawInput in = inputFor(pf, r);
    const LawOutput out = law.output(in);
    LawFeedback fb;
    fb.y = 0.5 * in.w;
    fb.u = Vec::Zero(1);
    fb.u_fb = fb.u;
    fb.e = out.fb_reference - fb.y;
    law.update(in, out, fb, 1e-3);
    pf.step(r);
  }
  const Mat learned = law.theta();
  EXPECT_GT((learned - law.parameters().at("theta")).norm() + (learned.norm()), 0.0);
  auto c = law.clone();
  EXPECT_TRUE(c->parameters().at("theta").isApprox(learned));
  law.start();  // filters only
  EXPECT_TRUE(law.theta().isApprox(learned));
  law.reset();  // back to Theta(0): H = 1
  Mat th0 = Mat::Zero(1, 5);
  th0(0, 2) = 1.0;
  EXPECT_TRUE(law.theta().isApprox(th0));
  EXPECT_TRUE(c->parameters().at("theta").isApprox(learned));  // clone is independent
  // Frozen learning keeps Theta.
  law.setLearningEnabled(false);
  const LawInput in = inputFor(pf, Vec::Constant(1, 1.0));
  LawFeedback fb{Vec::Zero(1), Vec::Zero(1), Vec::Zero(1), Vec::Constant(1, 0.2)};
  law.update(in, law.output(in), fb, 1e-3);
  EXPECT_TRUE(law.theta().isApprox(th0));
}

TEST(LinearFel, VfelOutputsIntoTheReferenceNotThePlantInput) {
  VfelLaw law(params({1, 5}), pre1({0.04, 0.4, 1}), 1, 1e-3);
  Prefilter pf(pre1({0.04, 0.4, 1}), 1e-3);
  for (int k = 0; k < 100; ++k) pf.step(Vec::Constant(1, 1.0));
  const LawInput in = inputFor(pf, Vec::Constant(1, 1.0));
  const LawOutput o = law.output(in);
  EXPECT_NEAR(o.fb_reference(0), in.w(0), 1e-12);  // H(0) = 1: u~ = w
  EXPECT_EQ(o.u_ff.size(), 1);
  EXPECT_EQ(o.u_ff(0), 0.0);
}

TEST(LinearFel, IdentityCheckDetectsAWrongTheta) {
  // Sec. 3.3: H_0 = 1, J_0 = (8, 3) satisfies Q = P^{-1} W; a perturbed Theta does not.
  PitFelLaw law(params({1}), pre1({1, 4, 4}), 1, 1e-3);
  const TfMatrix P(TransferFunction(Polynomial({1}), Polynomial({1, 7, 12})));
  const InverseModel inv = plantInverseModel(P);
  Mat th(1, 3);
  th << 1, 8, 3;
  EXPECT_LT(law.identityError(th, inv), 1e-12);
  th(0, 1) = 8.1;
  EXPECT_GT(law.identityError(th, inv), 1e-3);
}

TEST(LinearFel, SsToTfAndClosedLoop) {
  StateSpace ss;
  ss.A = (Mat(2, 2) << 0, 0, 1.5, 0).finished();
  ss.B = (Mat(2, 1) << 6, 0).finished();
  ss.C = (Mat(1, 2) << 0, 1).finished();
  ss.D = Mat::Zero(1, 1);
  const TfMatrix g = ssToTf(ss);
  EXPECT_NEAR(std::abs(g(std::complex<double>(0, 2))(0, 0) - 9.0 / -4.0), 0.0, 1e-12);
  EXPECT_EQ(g(0, 0).relativeDegree(), 2);
  StateSpace k = StateSpace::gain(Mat::Constant(1, 1, 2.0));
  const StateSpace cl = closedLoop(ss, k);
  // P~ = 18/(s^2 + 18)
  const std::complex<double> s(0.3, 1.0);
  const Eigen::MatrixXcd v = ssToTf(cl)(s);
  EXPECT_NEAR(std::abs(v(0, 0) - 18.0 / (s * s + 18.0)), 0.0, 1e-12);
  EXPECT_THROW(closedLoop(ss, StateSpace::gain(Mat::Identity(2, 2))), Error);
}

TEST(LinearFel, References) {
  MultisineReference::Params mp;
  mp.components = {{1.0, 1.0 / 3.0, 0.0}, {1.0, 0.25, 0.0}};
  MultisineReference ms(mp);
  double r, rd, rdd;
  ms.sample(0.7, r, rd, rdd);
  EXPECT_NEAR(r, std::sin(2 * M_PI * 0.7 / 3) + std::sin(2 * M_PI * 0.7 / 4), 1e-12);
  EXPECT_NEAR(rd, 2 * M_PI / 3 * std::cos(2 * M_PI * 0.7 / 3) + 2 * M_PI / 4 * std::cos(2 * M_PI * 0.7 / 4), 1e-12);
  EXPECT_THROW(MultisineReference(MultisineReference::Params{}), Error);
  SquareReference sq({1.0, 5.0, 0.5, 0.0, 0.0});
  sq.sample(1.0, r, rd, rdd);
  EXPECT_EQ(r, 1.0);
  sq.sample(3.0, r, rd, rdd);
  EXPECT_EQ(r, -1.0);
  sq.sample(5.0, r, rd, rdd);
  EXPECT_EQ(r, 1.0);
  EXPECT_THROW(SquareReference({1.0, 0.0, 0.5, 0.0, 0.0}), Error);
  EXPECT_THROW(SquareReference({1.0, 1.0, 1.0, 0.0, 0.0}), Error);
}

namespace {
config::Experiment load(const std::string& yaml) {
  return config::loadExperiment(YAML::Load(yaml), "t");
}
const char* kBase = R"(
simulation: {Ts: 0.001, horizon: 1.0}
plant: {type: lti, tf: {num: [1], den: [1, 7, 12]}}
reference: {type: sine, period: 5.0}
feedback_controller: {type: static_gain, K: 20}
compensator:
  prefilter: [1, 4, 4]
  law: LAW
  laws:
    LAW: {BODY}
)";
std::string cfg(const std::string& law, const std::string& body) {
  std::string s = kBase;
  for (size_t p; (p = s.find("LAW")) != std::string::npos;) s.replace(p, 3, law);
  s.replace(s.find("BODY"), 4, body);
  return s;
}
void expectConfigError(const std::string& yaml, const std::string& needle) {
  try {
    load(yaml);
    ADD_FAILURE() << "no error for " << needle;
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(LinearFelConfig, KeysAreCheckedAndNamed) {
  EXPECT_NO_THROW(load(cfg("pit_fel", "alpha: 0.5, f: [1]")));
  EXPECT_NO_THROW(load(cfg("pit_fel_improved", "gain: variable, sigma: 1.0e4, f: [1]")));
  EXPECT_NO_THROW(load(cfg("vfel", "gain: variable, sigma: 1.0e4, f: [1, 5]")));
  expectConfigError(cfg("pit_fel", "alpha: 0.5"), "compensator.laws.pit_fel.f");
  expectConfigError(cfg("pit_fel", "alpha: 0.5, f: [1], sigma: 3"), "sigma");
  expectConfigError(cfg("pit_fel", "f: [1]"), "alpha");
  expectConfigError(cfg("pit_fel", "alpha: 0.5, f: [1, 5], nu: 2"), "compensator.laws.pit_fel.nu");
  expectConfigError(cfg("pit_fel_improved", "gain: variable, f: [1]"), "sigma");
  expectConfigError(cfg("pit_fel_improved", "gain: forgetting, sigma: 10, f: [1]"), "lambda");
  expectConfigError(cfg("pit_fel_improved", "gain: fast, sigma: 10, f: [1]"), "compensator.laws.pit_fel_improved.gain");
  expectConfigError(cfg("pit_fel_improved", "gain: variable, sigma: 10, f: [1], ell: [1, 1]"),
                    "compensator.laws.pit_fel_improved.ell");
  expectConfigError(cfg("vfel", "gain: variable, sigma: 10, f: [1], rho_bar: 3"), "rho_bar");
  expectConfigError(cfg("vfel", "gain: variable, sigma: 10, f: [1], theta0: [[1, 2]]"), "theta0");
  expectConfigError(cfg("fel_muramatsu", "alpha: 1, f: [1, 10, 25], gain: variable, sigma: 3"), "gain");
  expectConfigError(cfg("pit_fel_improved", "gain: fixed, alpha: 1, f: [1, 2], block_b: true, zz: 1"), "zz");
  EXPECT_NO_THROW(load(cfg("vfel", "gain: variable, sigma: 10, f: [1, 5], regressor_hold: zoh, resync_steps: 1")));
  expectConfigError(cfg("vfel", "gain: variable, sigma: 10, f: [1, 5], regressor_hold: cubic"),
                    "compensator.laws.vfel.regressor_hold");
  expectConfigError(cfg("pit_fel_improved", "gain: variable, sigma: 10, f: [1], resync_steps: 0"),
                    "compensator.laws.pit_fel_improved.resync_steps");
  expectConfigError(cfg("pit_fel", "alpha: 0.5, f: [1], regressor_hold: zoh"), "regressor_hold");
}

TEST(LinearFelConfig, TrueValuesOfAnExperiment) {
  const auto ex = load(cfg("pit_fel", "alpha: 0.5, f: [1]"));
  const auto rep = config::trueValuesFor(ex, "pit_fel");
  ASSERT_EQ(rep.size(), 1u);
  EXPECT_EQ(rep[0].values.nullity, 0);
  EXPECT_NEAR(rep[0].values.theta(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(rep[0].values.theta(0, 1), 8.0, 1e-12);
  EXPECT_NEAR(rep[0].values.theta(0, 2), 3.0, 1e-12);
  EXPECT_LT(rep[0].identity_error, 1e-10);
  EXPECT_THROW(config::trueValuesFor(ex, "vfel"), config::ConfigError);
}
