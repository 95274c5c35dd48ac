// SPDX-License-Identifier: BSD-3-Clause
/// @file plant_pose.hpp
/// Where each plant kind is drawn, from its state (the visualizer node turns these into tf2
/// frames and sensor_msgs/JointState; ROS-free so that it is unit-tested):
///  - model_car: the car's pose in the experiment's frame from x = [x0 heading, x1 lateral,
///    x2 forward] (Noguchi Sec. 3.4.1): position (x2, x1), yaw x0;
///  - coupled_carts, dc_servo, two_inertia, two_link: the joint positions of their URDF
///    (urdf/<type>.urdf), which robot_state_publisher turns into frames;
///  - lti (and any other plant): one frame per output channel, moved along x by y_i, and a
///    ghost frame moved by the prefiltered reference w_i.
#pragma once

#include <string>
#include <vector>

#include "feedback_error_learning/core/types.hpp"

namespace fel {
namespace viz {

/// How a plant kind is drawn.
enum class SceneKind { kCar, kUrdf, kChannels };
SceneKind sceneKind(const std::string& plant_type);

/// A planar pose (x, y, heading yaw) at height z [m, rad].
struct Pose {
  double x = 0.0, y = 0.0, z = 0.0, yaw = 0.0;
};

/// The model car: x = x2 (forward), y = x1 (lateral), yaw = x0. @throws Error unless x has 3 entries.
Pose carPose(const Vec& x);

/// Channel i of a channel scene: the output frame at (y_i, -i spacing, 0) (or the ghost at
/// (w_i, ...)); channels are laid side by side along -y.
Pose channelPose(int channel, double value, double spacing = 0.5);

/// One joint of a plant's URDF.
struct JointValue {
  std::string name;
  double position = 0.0;  ///< [rad] or [m]
};
/// The URDF joints of a kUrdf plant from its state:
///   coupled_carts [y1, y1', y2, y2']  -> cart1 = y1, cart2 = y2 (prismatic, m)
///   dc_servo      [theta, omega, T_w] -> rotor = theta (continuous, rad)
///   two_inertia   [x1, x1', x2, x2']  -> mass1 = x1, mass2 = x2 (prismatic, m)
///   two_link      [q1, q2, q1', q2']  -> joint1 = q1, joint2 = q2 - q1 (the parallel
///                 manipulator's absolute motor angles as a serial chain of two revolute joints)
/// @throws Error for another plant type or a state of the wrong size.
std::vector<JointValue> jointPositions(const std::string& plant_type, const Vec& x);

/// A point in the plane [m].
struct Point2 {
  double x = 0.0, y = 0.0;
};
/// Forward kinematics of the 2-link parallel manipulator (control textbook Sec. 6.4.1): with
/// absolute angles q1, q2 and equal links l, the elbow p1 = l (cos q1, sin q1) and the end
/// effector p3 = p1 + l (cos q2, sin q2).
void twoLinkKinematics(double q1, double q2, double l, Point2& elbow, Point2& end_effector);

/// Every how many steps a frame is drawn for a rate in Hz of sim time (>= 1).
/// @throws Error unless rate_hz > 0 and Ts > 0.
unsigned long long drawEvery(double rate_hz, double Ts);

}  // namespace viz
}  // namespace fel
