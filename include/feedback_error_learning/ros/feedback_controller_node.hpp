// SPDX-License-Identifier: BSD-3-Clause
/// @file controller_node.hpp
/// The `feedback_controller` node: a thin adapter over a core fel::FeedbackController.
///
/// Parameters: the experiment's `feedback_controller` section (private, ~), `simulation`, and
/// `plant` (for the channel count and the input dimension, checked as fel_sim checks them).
/// Subscribes `plant/output` (y_k) and `compensator/feedforward` (fb_reference_k, u_ff_k);
/// realtime also `reference/output` (for the FB-only fallback). Publishes `~command`
/// (FeedbackCommand e_k, u_fb_k, u_k = u_fb_k + u_ff_k, y_k).
///
/// lockstep, step k (engine.hpp step 4): once y_k and the feedforward of step k are both
/// there, e_k = fb_reference_k - y_k (and e'_k = fb_reference'_k - y'_k when both rates are
/// known), u_fb_k = K(e_k), u_k = u_fb_k + u_ff_k; publish; then the controller steps with e_k.
/// realtime: computed when y_k arrives with the latest feedforward held; when none has come
/// for simulation.realtime.compensator_timeout steps the loop goes on FB only (u_ff = 0,
/// fb_reference = r_k) and says so (diagnostics WARN, FeedbackCommand.fb_only_fallback).
/// lockstep: when y_k has waited simulation.lockstep.peer_timeout s (wall) for the feedforward
/// of step k, the compensator is given up: from step k to the end of the run u_ff = 0 and
/// fb_reference = r_k (reference/output is subscribed in both modes), ROS_WARN, diagnostics
/// WARN, FeedbackCommand.fb_only_fallback (the recorder writes `peer_lost` into summary.json).
/// lockstep rejoin: a compensator respawned into the running loop announces itself on
/// `compensator/join_request` (std_msgs/UInt64: the first step of the references it holds);
/// the controller, FB only, answers on `~join` (std_msgs/UInt64, latched) with the join step
/// K = max(next step, that first step), computes FB only up to K - 1, then holds y_K for the
/// feedforward of step K (at most simulation.lockstep.peer_timeout; without it FB only goes on
/// and a later request may try again). From step K the feedforward is back in the loop
/// (fb_only_fallback false); ROS_WARN, /diagnostics "compensator rejoined at step K".
/// Live tuning: a dynamic_reconfigure server `~gains` (ReconfigureServer) with the controller's
/// run-time gains (FeedbackController::gains(): pid Kp, Ki, Kd; parallel_pid per channel;
/// static_gain K; none for tf, pd, pi); an accepted change holds from the next step computed,
/// like a controller_parameter event, and is published on `~events` (LiveEvent, latched) when
/// applied.
/// realtime start: once its publisher is connected and it can answer y_0 (it holds the
/// feedforward of step 0, or r_0 when the graph has no compensator), the controller publishes
/// `~ready` (std_msgs/UInt64 0, latched); the plant starts its wall clock only then, so the
/// first periods are not late because the graph was still starting.
/// Every input message is checked before use (InputGate): lengths against the plant's
/// dimensions, NaN / Inf, its step and its publisher; a refused one is counted and dropped.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <ros/callback_queue.h>

#include <map>
#include <memory>
#include <mutex>

#include <std_msgs/UInt64.h>

#include "feedback_error_learning/FeedbackCommand.h"
#include "feedback_error_learning/FeedforwardCommand.h"
#include "feedback_error_learning/PlantOutput.h"
#include "feedback_error_learning/Reference.h"
#include "feedback_error_learning/core/sim/engine.hpp"
#include "feedback_error_learning/ros/graph_options.hpp"
#include "feedback_error_learning/ros/loop_queue.hpp"
#include "feedback_error_learning/ros/input_gate.hpp"
#include "feedback_error_learning/ros/message_pool.hpp"
#include "feedback_error_learning/ros/publish_gate.hpp"
#include "feedback_error_learning/ros/reconfigure_server.hpp"
#include "feedback_error_learning/ros/slow_lane.hpp"
#include "feedback_error_learning/ros/step_buffer.hpp"
#include "feedback_error_learning/ros/step_times.hpp"

namespace fel {
namespace graph {

class FeedbackControllerNode {
 public:
  /// @throws config::ConfigError naming the parameter on a bad value.
  FeedbackControllerNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~FeedbackControllerNode();
  int exitCode() const { return 0; }

 private:
  void onPlant(const ros::MessageEvent<feedback_error_learning::PlantOutput const>& ev);
  void onFeedforward(const ros::MessageEvent<feedback_error_learning::FeedforwardCommand const>& ev);
  void onReference(const ros::MessageEvent<feedback_error_learning::Reference const>& ev);
  void onJoinRequest(const ros::MessageEvent<std_msgs::UInt64 const>& ev);  // lockstep rejoin
  InputFault checkStepOf(unsigned long long step, bool buffered) const;
  void onTimer(const ros::WallTimerEvent&);
  void announceReady();  // realtime: ~ready once y_0 can be answered; caller holds m_
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& st);
  void process();  // lockstep: computes every step whose inputs are complete
  std::vector<ReconfigureServer::Param> tuningParams() const;  // caller holds m_
  std::pair<std::string, std::vector<ReconfigureServer::Param>> onTune(const std::map<std::string, double>& changes);
  void compute(const feedback_error_learning::PlantOutput& y, const Vec& fb_reference,
               const Vec& fb_reference_dot, const Vec& u_ff, unsigned long long ff_step, bool fallback);

  ros::NodeHandle nh_, pnh_;
  PublishGate gate_;  // before the publishers: their connect callbacks use it
  SimulationParams sim_;
  GraphOptions opt_;
  std::unique_ptr<FeedbackController> controller_;
  int inputs_ = 0, channels_ = 0, states_ = 0;
  unsigned long long n_ = 0;
  InputGate input_;
  size_t next_event_ = 0;
  std::mutex m_;  // the controller and its pending changes: data thread vs tuning (service) thread
  std::vector<std::pair<std::string, double>> pending_;  // accepted gains, applied before the next step
  unsigned long long next_ = 0, computed_ = 0, ff_late_ = 0, fallback_steps_ = 0;
  bool started_ = false, fallback_ = false;  // fallback_: FB only (realtime: while silent; lockstep: once lost)
  unsigned long long lost_at_ = 0;           // lockstep: the first step computed without the compensator
  bool joining_ = false;                     // lockstep: a respawned compensator joins at join_at_
  unsigned long long join_at_ = 0, rejoined_at_ = 0, rejoins_ = 0;
  ros::WallTime last_progress_;              // lockstep: when the last step was computed
  // inputs waiting for their step (rings: no allocation per message)
  StepBuffer<feedback_error_learning::PlantOutput::ConstPtr> ys_;
  StepBuffer<feedback_error_learning::FeedforwardCommand::ConstPtr> ffs_;
  StepBuffer<feedback_error_learning::Reference::ConstPtr> refs_;
  // per-step storage (doc/testing.md "Allocation")
  MessagePool<feedback_error_learning::FeedbackCommand> cmd_pool_;
  ControllerInput ci_;
  Vec y_buf_, y_dot_buf_, u_fb_, u_, fb_ref_, fb_ref_dot_, u_ff_, zero_ff_, empty_;
  feedback_error_learning::FeedforwardCommand::ConstPtr latest_ff_;
  // lockstep timing (doc/testing.md): when y_k and u_ff_k arrived; how long the later one came
  // after the earlier (split by which was later) and the compute time from it to u_k out
  StepTimes y_at_, ff_at_;
  LatencyStats ff_after_y_, y_after_ff_, compute_;
  ros::Publisher pub_, events_pub_, join_pub_, ready_pub_;
  bool ready_sent_ = false;  // realtime: ~ready published
  ros::CallbackQueue srv_queue_;
  std::unique_ptr<ReconfigureServer> tuning_;
  std::unique_ptr<ros::AsyncSpinner> srv_spinner_;
  std::shared_ptr<LoopQueue> loop_;  ///< graph/loop_thread (declared before the subscribers it serves)
  ros::Subscriber plant_sub_, ff_sub_, ref_sub_, join_sub_;
  ros::WallTimer timer_;
  std::unique_ptr<diagnostic_updater::Updater> diag_;
  SlowLane lane_;  // diagnostics off the data thread (1 Hz, and at once when the compensator is lost)
  ros::WallTimer slow_timer_;
};

}  // namespace graph
}  // namespace fel
