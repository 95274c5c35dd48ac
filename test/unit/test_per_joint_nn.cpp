// SPDX-License-Identifier: BSD-3-Clause
// The per-joint NN law (core/laws/neural/per_joint_nn.hpp): m copies of Morita's single-channel
// law, copy j fed only channel j's signals, selected by `per_joint: true`.
#include <gtest/gtest.h>

#include <cmath>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/core/laws/neural/per_joint_nn.hpp"

using namespace fel;

namespace {
NnFelLaw::Params params(NnFelLaw::Mode mode, double scale) {
  NnFelLaw::Params p;
  p.mode = mode;
  p.net.hidden = 4;
  p.learn.epsilon = 0.01;
  p.learn.n_epsilon = 3;
  p.input_scale = Vec::Constant(3, scale);
  return p;
}

LawInput input2(double t) {
  LawInput in;
  in.t = t;
  in.r = Vec(2);
  in.r_dot = Vec(2);
  in.r_ddot = Vec(2);
  in.r << std::sin(t), 0.5 * std::cos(2 * t);
  in.r_dot << std::cos(t), -std::sin(2 * t);
  in.r_ddot << -std::sin(t), -2 * std::cos(2 * t);
  return in;
}

LawInput channel(const LawInput& in, int j) {
  LawInput s;
  s.t = in.t;
  s.r = in.r.segment(j, 1);
  s.r_dot = in.r_dot.segment(j, 1);
  s.r_ddot = in.r_ddot.segment(j, 1);
  return s;
}
}  // namespace

// Copy j is exactly the single-channel law run on channel j (output and learning), in every mode.
TEST(PerJointNn, EachJointIsTheSingleChannelLawOnItsChannel) {
  for (auto mode : {NnFelLaw::Mode::kOnline, NnFelLaw::Mode::kIntegrated}) {
    NnFelLaw a(params(mode, 1.0)), b(params(mode, 2.0));
    PerJointNnLaw law({a, b});
    EXPECT_EQ(law.numChannels(), 2);
    EXPECT_EQ(law.id(), a.id());
    for (int k = 0; k < 200; ++k) {
      const LawInput in = input2(k * 1e-2);
      const LawOutput o = law.output(in);
      const LawOutput oa = a.output(channel(in, 0)), ob = b.output(channel(in, 1));
      ASSERT_EQ(o.u_ff.size(), 2);
      EXPECT_EQ(o.u_ff(0), oa.u_ff(0));
      EXPECT_EQ(o.u_ff(1), ob.u_ff(0));
      EXPECT_EQ(o.fb_reference, in.r);
      LawFeedback fb;
      fb.e = Vec(2);
      fb.e << (k % 2 ? 0.02 : 0.001), 0.05;
      fb.u_fb = Vec(2);
      fb.u_fb << 0.1 * std::sin(k * 0.1), -0.2;
      fb.u = fb.u_fb;
      fb.y = Vec::Zero(2);
      law.update(in, o, fb, 1e-3);
      a.update(channel(in, 0), oa, {fb.e.segment(0, 1), fb.u_fb.segment(0, 1), fb.u.segment(0, 1), fb.y.segment(0, 1)}, 1e-3);
      b.update(channel(in, 1), ob, {fb.e.segment(1, 1), fb.u_fb.segment(1, 1), fb.u.segment(1, 1), fb.y.segment(1, 1)}, 1e-3);
    }
    EXPECT_EQ(law.joint(0).network().W(), a.network().W());
    EXPECT_EQ(law.joint(1).network().V(), b.network().V());
    EXPECT_NE(law.joint(0).network().V(), law.joint(1).network().V());  // no shared weights
    EXPECT_EQ(law.status().theta.rows(), 2);
  }
}

// Blocks are prefixed joint<j>.; a set/get round trip is exact; a single network's file loads
// into every joint; an unknown block is refused and changes nothing.
TEST(PerJointNn, BlocksRoundTripAndLoading) {
  NnFelLaw a(params(NnFelLaw::Mode::kOnline, 1.0));
  PerJointNnLaw law({a, a});
  for (int k = 0; k < 20; ++k) {
    const LawInput in = input2(k * 1e-2);
    const LawOutput o = law.output(in);
    law.update(in, o, {Vec::Constant(2, 0.1), Vec::Constant(2, 0.3), Vec::Constant(2, 0.3), Vec::Zero(2)}, 1e-3);
  }
  const auto p = law.parameters();
  ASSERT_TRUE(p.count("joint0.W") && p.count("joint1.V") && p.count("joint1.input_scale"));
  PerJointNnLaw other({a, a});
  other.setParameters(p);
  EXPECT_EQ(other.parameters(), p);
  const auto before = other.parameters();
  std::map<std::string, Mat> bad = p;
  bad["joint2.W"] = p.at("joint0.W");
  EXPECT_THROW(other.setParameters(bad), Error);
  EXPECT_EQ(other.parameters(), before);
  PerJointNnLaw loaded({a, a});
  std::map<std::string, Mat> single = {{"W", p.at("joint1.W")}, {"V", p.at("joint1.V")}};
  loaded.loadTrained(single);
  EXPECT_EQ(loaded.joint(0).network().W(), p.at("joint1.W"));
  EXPECT_EQ(loaded.joint(1).network().V(), p.at("joint1.V"));
  EXPECT_THROW(loaded.loadTrained({{"joint0.W", p.at("joint0.W")}}), Error);  // joint 1 missing
}

TEST(PerJointNn, SelectedFromTheYaml) {
  const char* base = R"(
simulation: {Ts: 0.001, horizon: 0.05}
plant: {type: two_link}
reference:
  channels:
    - {type: sine, amplitude: 0.5, period: 5.0}
    - {type: sine, amplitude: 0.3, period: 2.0}
feedback_controller: {type: pd, Kp: 28, Kd: 1.96}
compensator:
  law: nn_online
  laws:
)";
  auto load = [&](const std::string& laws) {
    return config::loadExperiment(YAML::Load(std::string(base) + laws), "t");
  };
  try {
    load("    nn_online: {}\n");
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("per_joint"), std::string::npos) << e.what();
  }
  const auto ex = load("    nn_online: {per_joint: true, hidden: 4, input_scaling: normalised}\n");
  const auto* law = dynamic_cast<const PerJointNnLaw*>(&ex.compensator.active());
  ASSERT_NE(law, nullptr);
  // normalised: each joint by its own channel's peaks (a, a w, a w^2)
  EXPECT_NEAR(law->joint(0).params().input_scale(1), 0.5 * 2 * M_PI / 5.0, 1e-12);
  EXPECT_NEAR(law->joint(1).params().input_scale(1), 0.3 * 2 * M_PI / 2.0, 1e-12);
  Simulation sim = ex.makeSimulation();
  const auto r = sim.run();
  EXPECT_FALSE(r.diverged);
  EXPECT_THROW(load("    nn_online: {per_joint: true, hiden: 4}\n"), config::ConfigError);
}

// output_scale c: u_ff = c z, and the network learns from u_fb / c, so a law with c = 2 taught
// with 2 u_fb keeps exactly the weights of the c = 1 law taught with u_fb.
TEST(PerJointNn, OutputScaleScalesTheOutputAndTheTeachingError) {
  NnFelLaw::Params p1 = params(NnFelLaw::Mode::kOnline, 1.0), p2 = p1;
  p2.output_scale = 2.0;
  NnFelLaw a(p1), b(p2);
  for (int k = 0; k < 100; ++k) {
    const LawInput in = channel(input2(k * 1e-2), 0);
    const LawOutput oa = a.output(in), ob = b.output(in);
    EXPECT_DOUBLE_EQ(ob.u_ff(0), 2.0 * oa.u_ff(0));
    const Vec u = Vec::Constant(1, 0.3 * std::cos(k * 0.2));
    a.update(in, oa, {Vec::Constant(1, 0.01), u, u, Vec::Zero(1)}, 1e-3);
    b.update(in, ob, {Vec::Constant(1, 0.01), 2.0 * u, 2.0 * u, Vec::Zero(1)}, 1e-3);
  }
  EXPECT_EQ(a.network().W(), b.network().W());
  EXPECT_EQ(a.network().V(), b.network().V());
  p2.output_scale = 0.0;
  EXPECT_THROW(NnFelLaw{p2}, Error);
}
