// SPDX-License-Identifier: BSD-3-Clause
// The ROS-free parts of the visualisation: where each plant kind is drawn from its state, the
// 2-link forward kinematics, the draw rate; the rviz plot buffer (window, thinning) and field
// paths; the control panel's requests (a law switch and its refusal, file names).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "feedback_error_learning/core/viz/plant_pose.hpp"
#include "feedback_error_learning/rviz/control_logic.hpp"
#include "feedback_error_learning/rviz/field_path.hpp"
#include "feedback_error_learning/rviz/plot_buffer.hpp"

using namespace fel;
using namespace fel::rviz_plugin;

TEST(VizPose, CarIsAtForwardLateralWithItsHeading) {
  Vec x(3);
  x << 0.3, -0.2, 12.5;  // heading x0, lateral x1, forward x2 (Noguchi Sec. 3.4.1)
  const viz::Pose p = viz::carPose(x);
  EXPECT_EQ(p.x, 12.5);
  EXPECT_EQ(p.y, -0.2);
  EXPECT_EQ(p.yaw, 0.3);
  EXPECT_THROW(viz::carPose(Vec::Zero(2)), Error);
  EXPECT_EQ(viz::sceneKind("model_car"), viz::SceneKind::kCar);
  EXPECT_EQ(viz::sceneKind("two_link"), viz::SceneKind::kUrdf);
  EXPECT_EQ(viz::sceneKind("lti"), viz::SceneKind::kChannels);
}

TEST(VizPose, JointsOfEveryUrdfPlant) {
  Vec c(4);
  c << 0.1, 1.0, -0.2, 2.0;  // [y1, y1', y2, y2']
  auto j = viz::jointPositions("coupled_carts", c);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0].name, "cart1");
  EXPECT_EQ(j[0].position, 0.1);
  EXPECT_EQ(j[1].position, -0.2);
  j = viz::jointPositions("two_inertia", c);
  EXPECT_EQ(j[1].name, "mass2");
  EXPECT_EQ(j[1].position, -0.2);
  Vec s(3);
  s << 1.5, 3.0, 25.0;
  j = viz::jointPositions("dc_servo", s);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0].position, 1.5);
  Vec q(4);
  q << 0.4, 1.1, 0.0, 0.0;  // absolute q1, q2: the serial chain's second joint is q2 - q1
  j = viz::jointPositions("two_link", q);
  EXPECT_EQ(j[0].position, 0.4);
  EXPECT_DOUBLE_EQ(j[1].position, 0.7);
  EXPECT_THROW(viz::jointPositions("lti", q), Error);
  EXPECT_THROW(viz::jointPositions("two_link", s), Error);
}

TEST(VizPose, TwoLinkForwardKinematicsIsTheParallelogram) {
  // q1 = 0, q2 = 90 deg: elbow at (l, 0), end effector at (l, l).
  viz::Point2 e, p;
  viz::twoLinkKinematics(0.0, M_PI / 2, 0.2, e, p);
  EXPECT_NEAR(e.x, 0.2, 1e-15);
  EXPECT_NEAR(e.y, 0.0, 1e-15);
  EXPECT_NEAR(p.x, 0.2, 1e-15);
  EXPECT_NEAR(p.y, 0.2, 1e-15);
  // The serial chain of the URDF (joint1 = q1, joint2 = q2 - q1) reaches the same point.
  const double q1 = 0.7, q2 = -0.4, l = 0.3;
  viz::twoLinkKinematics(q1, q2, l, e, p);
  const double a = q1, b = q1 + (q2 - q1);
  EXPECT_NEAR(p.x, l * std::cos(a) + l * std::cos(b), 1e-15);
  EXPECT_NEAR(p.y, l * std::sin(a) + l * std::sin(b), 1e-15);
}

TEST(VizPose, DrawEveryNthStep) {
  EXPECT_EQ(viz::drawEvery(50.0, 1e-3), 20u);
  EXPECT_EQ(viz::drawEvery(5000.0, 1e-3), 1u);  // faster than the loop: every step
  EXPECT_THROW(viz::drawEvery(0.0, 1e-3), Error);
  const viz::Pose c = viz::channelPose(2, 0.7, 0.5);
  EXPECT_EQ(c.x, 0.7);
  EXPECT_EQ(c.y, -1.0);
}

TEST(PlotBuffer, KeepsTheWindowAndThinsTheSamples) {
  PlotSeries s(1.0, 10);  // 1 s window, a sample every >= 0.1 s
  int kept = 0;
  for (int k = 0; k <= 3000; ++k) kept += s.add(k * 1e-3, static_cast<double>(k));
  // 3 s of a 1 kHz signal: one kept per 0.1 s, and only the last 1 s stays.
  EXPECT_EQ(kept, 31);
  EXPECT_LE(s.points().size(), 11u);
  EXPECT_GE(s.points().front().first, 3.0 - 1.0 - 1e-12);
  EXPECT_DOUBLE_EQ(s.latest(), 3.0);
  double lo, hi;
  ASSERT_TRUE(s.range(lo, hi));
  EXPECT_EQ(hi, 3000.0);
  EXPECT_GE(lo, 2000.0);
  // A narrower window drops what is outside it at once.
  s.setWindow(0.25);
  EXPECT_GE(s.points().front().first, 2.75 - 1e-12);
  // Time going back (a new run on the topic) starts afresh.
  EXPECT_TRUE(s.add(0.0, -1.0));
  EXPECT_EQ(s.points().size(), 1u);
  EXPECT_THROW(PlotSeries(0.0, 10), std::invalid_argument);
  EXPECT_THROW(PlotSeries(1.0, 1), std::invalid_argument);
}

TEST(FieldPaths, ParseTheRostopicNames) {
  const FieldPath f = parseFieldPath("feedback_controller/command/e[0]");
  EXPECT_EQ(f.topic, "feedback_controller/command");
  EXPECT_EQ(f.field, "e");
  EXPECT_EQ(f.index, 0);
  EXPECT_EQ(f.resolvedTopic("/fel"), "/fel/feedback_controller/command");
  EXPECT_EQ(f.resolvedTopic("a"), "/a/feedback_controller/command");
  const FieldPath g = parseFieldPath("/b/compensator/status/epsilon_norm");
  EXPECT_EQ(g.index, -1);
  EXPECT_EQ(g.resolvedTopic("/fel"), "/b/compensator/status");
  EXPECT_EQ(g.text(), "/b/compensator/status/epsilon_norm");
  const auto v = parseFieldPaths("plant/output/y[0], compensator/feedforward/w[0];compensator/status/theta[2]");
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[2].index, 2);
  EXPECT_THROW(parseFieldPath("e[0]"), std::invalid_argument);
  EXPECT_THROW(parseFieldPath("plant/output/y[x]"), std::invalid_argument);
  EXPECT_THROW(parseFieldPath("plant/output/"), std::invalid_argument);
}

TEST(ControlPanel, LawSwitchRequestAndItsRefusal) {
  ControlLogic c;
  c.setLaws({"pit_fel", "fel_gradient"});
  ASSERT_EQ(c.laws().size(), 3u);  // fb_only is always configured
  ServiceRequest r;
  std::string why;
  ASSERT_TRUE(c.switchLaw("fel_gradient", true, r, why));
  EXPECT_EQ(r.service, "compensator/set_learning_law");
  EXPECT_EQ(r.law, "fel_gradient");
  EXPECT_TRUE(r.reset);
  EXPECT_FALSE(c.switchLaw("vfel", false, r, why));
  EXPECT_NE(why.find("not configured"), std::string::npos) << why;
  EXPECT_NE(why.find("fb_only, fel_gradient, pit_fel"), std::string::npos) << why;
  ServiceAnswer a;
  a.called = true;
  a.success = false;
  a.message = "law 'x' is configured with gain type 'fixed'";
  ASSERT_TRUE(c.switchLaw("pit_fel", false, r, why));
  EXPECT_EQ(ControlLogic::describe(r, a), "set_learning_law pit_fel: REFUSED: law 'x' is configured with gain type 'fixed'");
  a.success = true;
  a.message = "law pit_fel from step 1200";
  EXPECT_EQ(ControlLogic::describe(r, a), "set_learning_law pit_fel: OK: law pit_fel from step 1200");
  ServiceAnswer down;
  down.message = "service /fel/compensator/set_learning_law is not advertised";
  EXPECT_EQ(ControlLogic::describe(r, down).find("set_learning_law pit_fel: not sent"), 0u);
}

TEST(ControlPanel, OtherRequests) {
  ControlLogic c;
  EXPECT_EQ(c.setLearning(false).service, "compensator/set_learning_enabled");
  EXPECT_FALSE(c.setLearning(false).enable);
  EXPECT_EQ(c.resetLaw().service, "compensator/reset");
  ServiceRequest r;
  std::string why;
  EXPECT_TRUE(c.save("theta.json", r, why));
  EXPECT_EQ(r.service, "compensator/save_parameters");
  EXPECT_FALSE(c.save("../theta.json", r, why));
  EXPECT_FALSE(c.load("dir/theta.json", r, why));
  EXPECT_FALSE(c.load("", r, why));
  EXPECT_TRUE(c.load("theta.json", r, why));
  EXPECT_EQ(r.kind, ServiceRequest::Kind::kLoad);
}
