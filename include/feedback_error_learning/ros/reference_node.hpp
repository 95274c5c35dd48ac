// SPDX-License-Identifier: BSD-3-Clause
/// @file reference_node.hpp
/// The `reference` node: a thin adapter over a core fel::Reference.
///
/// Parameters: the experiment's `reference` section (private, ~) and `simulation`.
/// Publishes `~output` (Reference r_k, r'_k, r''_k with step k, stamp k Ts). Subscribes
/// `plant/output` only to pace itself: it publishes ahead of the plant's step by at most
/// simulation.lockstep.reference_window steps (so it is off the critical path, and the queues
/// stay bounded), never beyond the horizon.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <memory>
#include <mutex>

#include "feedback_error_learning/PlantOutput.h"
#include "feedback_error_learning/Reference.h"
#include "feedback_error_learning/core/sim/engine.hpp"
#include "feedback_error_learning/ros/graph_options.hpp"
#include "feedback_error_learning/ros/loop_queue.hpp"
#include "feedback_error_learning/ros/input_gate.hpp"
#include "feedback_error_learning/ros/message_pool.hpp"
#include "feedback_error_learning/ros/publish_gate.hpp"
#include "feedback_error_learning/ros/slow_lane.hpp"

namespace fel {
namespace graph {

class ReferenceNode {
 public:
  /// @throws config::ConfigError naming the parameter on a bad value.
  ReferenceNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~ReferenceNode();
  ReferenceNode(const ReferenceNode&) = delete;
  ReferenceNode& operator=(const ReferenceNode&) = delete;
  int exitCode() const { return 0; }

 private:
  void onPlant(const ros::MessageEvent<feedback_error_learning::PlantOutput const>& ev);
  void onTimer(const ros::WallTimerEvent&);
  void publishUpTo(unsigned long long end);  // publishes steps [next_, end)

  ros::NodeHandle nh_, pnh_;
  std::mutex m_;  // the step counters: data thread vs the lane's diagnostics
  PublishGate gate_;  // before the publishers: their connect callbacks use it
  SimulationParams sim_;
  GraphOptions opt_;
  Reference reference_;
  unsigned long long n_ = 0, next_ = 0, plant_step_ = 0;
  bool started_ = false;
  ros::Publisher pub_;
  std::shared_ptr<LoopQueue> loop_;  ///< graph/loop_thread (declared before the subscriber it serves)
  ros::Subscriber plant_sub_;
  InputGate input_;  // plant/output: only its step is used (and checked), and its publisher
  bool have_plant_step_ = false;
  ros::WallTimer timer_;
  std::unique_ptr<diagnostic_updater::Updater> diag_;
  MessagePool<feedback_error_learning::Reference> pool_;  // per-step storage (doc/testing.md "Allocation")
  ReferenceSample sample_;
  SlowLane lane_;  // diagnostics off the data thread
  ros::WallTimer slow_timer_;
};

}  // namespace graph
}  // namespace fel
