// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/viz/plant_pose.hpp"

#include <cmath>

namespace fel {
namespace viz {

SceneKind sceneKind(const std::string& t) {
  if (t == "model_car") return SceneKind::kCar;
  if (t == "coupled_carts" || t == "dc_servo" || t == "two_inertia" || t == "two_link") return SceneKind::kUrdf;
  return SceneKind::kChannels;
}

Pose carPose(const Vec& x) {
  require(x.size() == 3, "model_car: the state has 3 entries (x0 heading, x1 lateral, x2 forward), got " +
                             std::to_string(x.size()));
  Pose p;
  p.x = x(2);
  p.y = x(1);
  p.yaw = x(0);
  return p;
}

Pose channelPose(int channel, double value, double spacing) {
  Pose p;
  p.x = value;
  p.y = -static_cast<double>(channel) * spacing;
  return p;
}

std::vector<JointValue> jointPositions(const std::string& t, const Vec& x) {
  auto need = [&](int n) {
    require(x.size() == n, t + ": the state has " + std::to_string(n) + " entries, got " + std::to_string(x.size()));
  };
  if (t == "coupled_carts") {
    need(4);
    return {{"cart1", x(0)}, {"cart2", x(2)}};
  }
  if (t == "dc_servo") {
    need(3);
    return {{"rotor", x(0)}};
  }
  if (t == "two_inertia") {
    need(4);
    return {{"mass1", x(0)}, {"mass2", x(2)}};
  }
  if (t == "two_link") {
    need(4);
    return {{"joint1", x(0)}, {"joint2", x(1) - x(0)}};
  }
  throw Error("plant type '" + t + "' has no URDF (drawn as " +
              (t == "model_car" ? std::string("a car frame") : std::string("channel frames")) + ")");
}

void twoLinkKinematics(double q1, double q2, double l, Point2& elbow, Point2& end_effector) {
  elbow.x = l * std::cos(q1);
  elbow.y = l * std::sin(q1);
  end_effector.x = elbow.x + l * std::cos(q2);
  end_effector.y = elbow.y + l * std::sin(q2);
}

unsigned long long drawEvery(double rate_hz, double Ts) {
  requireKey(rate_hz > 0.0 && std::isfinite(rate_hz), "rate", "must be > 0 [Hz of sim time]");
  requireKey(Ts > 0.0, "Ts", "must be > 0 [s]");
  const double n = std::round(1.0 / (rate_hz * Ts));
  return n < 1.0 ? 1ULL : static_cast<unsigned long long>(n);
}

}  // namespace viz
}  // namespace fel
