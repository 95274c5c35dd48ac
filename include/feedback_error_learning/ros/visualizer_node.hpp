// SPDX-License-Identifier: BSD-3-Clause
/// @file visualizer_node.hpp
/// The `visualizer` node: draws the experiment's plant for rviz — tf2 frames, joint states for
/// robot_state_publisher, and markers. It only listens: it is not in `graph/nodes`, so the
/// start-up gate never waits for it, and it takes no part in the lockstep handshake (a slow or
/// absent visualizer changes no step; messages it cannot keep up with are dropped from its own
/// queues).
///
/// Parameters: `simulation`, `plant`, `reference` of the experiment (as the other nodes read
/// them), and its own (private, ~):
///   rate (double, Hz of sim time, default 50) — frames and joint states at every
///     round(1/(rate Ts))-th step, stamped with the step's sim time t_k
///   origin (list of 3 doubles [m], default [0, 0, 0]) — the experiment's frame <prefix>/world
///     in `world` (two experiments side by side: give them different origins)
///   frame_prefix (string, default: the namespace, e.g. "fel") — frames are <prefix>/car, ...
///   rms_window (double [s], default reference.period, else 1) — the text shows the RMS of the
///     tracking error w - y over the last complete window
///   trail_window (double [s], default 120) — the travelled path keeps this much sim time
///   lane_ahead, lane_behind (double [s], default 10, 60) — the car's lane is drawn from
///     t - lane_behind to t + lane_ahead
///   mark_period (double [s], default 0.25) — a mark on the travelled path every mark_period
///   marker_rate (double, Hz wall, default 5) — markers are re-published at most this often
///
/// Subscribes plant/output (x_k, y_k), compensator/feedforward (w_k, active law),
/// feedback_controller/command (e_k), compensator/status (gain type). Publishes
///   tf (tf2_ros::TransformBroadcaster): <prefix>/world -> <prefix>/car (model_car: position
///     (x2, x1), yaw x0), or <prefix>/world -> <prefix>/output_i and <prefix>/reference_i
///     (other plants without a URDF: channel i moved along x by y_i, its ghost by w_i);
///   tf_static: world -> <prefix>/world (origin);
///   joint_states (sensor_msgs/JointState, in the namespace) for the URDF plants (coupled_carts,
///     dc_servo, two_inertia, two_link), whose frames robot_state_publisher publishes;
///   ~markers (visualization_msgs/MarkerArray, latched): the body (car), the reference path
///     (the car's lane r(x2 = v t) and the path it tracks, w = W r; the arm's end-effector
///     target; ghosts of r), the travelled path with a mark every mark_period, and a text with
///     law, step, t and the RMS of w - y.
#pragma once

#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/FeedbackCommand.h"
#include "feedback_error_learning/FeedforwardCommand.h"
#include "feedback_error_learning/LearningStatus.h"
#include "feedback_error_learning/PlantOutput.h"
#include "feedback_error_learning/core/references/reference.hpp"
#include "feedback_error_learning/core/sim/engine.hpp"
#include "feedback_error_learning/core/viz/plant_pose.hpp"

namespace fel {
namespace graph {

class VisualizerNode {
 public:
  /// @throws config::ConfigError naming the parameter on a bad value.
  VisualizerNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  int exitCode() const { return 0; }

 private:
  struct Point {
    double t, x, y;
  };
  void onPlant(const feedback_error_learning::PlantOutput::ConstPtr& m);
  void onFeedforward(const feedback_error_learning::FeedforwardCommand::ConstPtr& m);
  void onFeedback(const feedback_error_learning::FeedbackCommand::ConstPtr& m);
  void onStatus(const feedback_error_learning::LearningStatus::ConstPtr& m);
  void onTimer(const ros::WallTimerEvent&);
  void sendFrame(const std::string& child, const viz::Pose& p, const ros::Time& stamp);
  void addTrail(double t, double x, double y);
  void publishMarkers();
  visualization_msgs::Marker marker(const std::string& ns, int id, int type, const std::string& frame) const;
  void addBody(visualization_msgs::MarkerArray& a) const;
  void addReferencePath(visualization_msgs::MarkerArray& a) const;
  void addTrailMarkers(visualization_msgs::MarkerArray& a) const;
  void addText(visualization_msgs::MarkerArray& a) const;
  std::string frame(const std::string& name) const { return prefix_ + "/" + name; }

  ros::NodeHandle nh_, pnh_;
  SimulationParams sim_;
  std::string plant_type_;
  viz::SceneKind kind_ = viz::SceneKind::kChannels;
  Reference reference_;
  int outputs_ = 1;
  double car_v_ = 1.5, link_l_ = 0.2;
  bool load_side_ = false;  // two_inertia: the output is x2
  std::string prefix_;
  std::vector<double> origin_{0.0, 0.0, 0.0};
  unsigned long long every_ = 20;
  double rms_window_ = 1.0, trail_window_ = 120.0, lane_ahead_ = 10.0, lane_behind_ = 60.0;
  double mark_period_ = 0.25, marker_period_ = 0.2;

  // Latest state (data thread only: the node spins one thread).
  double t_ = 0.0;
  unsigned long long step_ = 0;
  bool have_state_ = false;
  Vec x_, y_, r_, w_;
  std::string law_, gain_type_;
  double e2_sum_ = 0.0, rms_e_ = -1.0;
  unsigned long long e_count_ = 0;
  long long rms_block_ = 0;
  std::deque<Point> trail_, marks_, wpath_;
  std::vector<double> ff_w_;
  unsigned long long ff_step_ = ~0ULL;
  long long last_mark_ = -1;
  bool dirty_ = false;
  ros::WallTime last_markers_;

  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster tf_static_;
  ros::Publisher joints_pub_, markers_pub_;
  std::vector<ros::Subscriber> subs_;
  ros::WallTimer timer_;
};

}  // namespace graph
}  // namespace fel
