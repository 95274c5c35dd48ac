// SPDX-License-Identifier: BSD-3-Clause
/// @file plant_node.hpp
/// The `plant` node: a thin adapter over a core fel::Plant, and the time master of the graph.
///
/// Parameters: the experiment's `plant` section (private, ~) and `simulation` (Ts, horizon,
/// mode, events, lockstep/realtime options), parsed by the same factories as fel_sim.
/// Publishes `~output` (PlantOutput y_k, y'_k, x_k), `/clock` (t_k = k Ts; remappable),
/// `~loop_status` (LoopStatus, latched), `~description` (PlantDescription, latched: channel
/// names and units of y, u, r, x, the run-time parameters; again after every parameter change).
/// Subscribes `feedback_controller/command`.
/// Service `~set_parameter` (SetParameter); each request is published on `~events` (LiveEvent,
/// latched) at the step it takes effect, for the recorder's summary.json. Diagnostics on
/// /diagnostics.
///
/// lockstep, step k (the engine's order, engine.hpp): plant-parameter events of step k, then
/// pending set_parameter requests, are applied; /clock = t_k and y_k are published; the plant
/// waits for FeedbackCommand k, checks divergence like the engine, steps with u_k and moves to
/// k+1 (not before t_start + k / simulation.lockstep.max_rate when that is set). At the horizon
/// it publishes a final LoopStatus (finished) and idles.
/// realtime: the wall clock starts once the graph is connected and the controller has said on
/// `feedback_controller/ready` that it can answer y_0 (both within
/// simulation.lockstep.startup_timeout); then the same loop runs on a wall-clock thread at Ts:
/// u_k not there at t_k + Ts -> the previous u is held and the step is counted late; after simulation.realtime.command_timeout
/// periods without a command the plant holds simulation.realtime.on_command_loss (zero | last)
/// until a command comes again (diagnostics ERROR, LoopStatus.command_lost, lost_at).
/// lockstep: a command of step k missing for 2 x simulation.lockstep.peer_timeout s (wall)
/// stops the run (LoopStatus finished with stop_reason, lost_peer, lost_at; the recorder
/// writes what it has) and the node exits with code 3 five seconds later.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <array>
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <rosgraph_msgs/Clock.h>
#include <std_msgs/UInt64.h>

#include "feedback_error_learning/FeedbackCommand.h"
#include "feedback_error_learning/LoopStatus.h"
#include "feedback_error_learning/PlantOutput.h"
#include "feedback_error_learning/SetParameter.h"
#include "feedback_error_learning/core/sim/engine.hpp"
#include "feedback_error_learning/core/sim/latency_stats.hpp"
#include "feedback_error_learning/ros/graph_options.hpp"
#include "feedback_error_learning/ros/loop_queue.hpp"
#include "feedback_error_learning/ros/input_gate.hpp"
#include "feedback_error_learning/ros/message_pool.hpp"
#include "feedback_error_learning/ros/publish_gate.hpp"
#include "feedback_error_learning/ros/slow_lane.hpp"
#include "feedback_error_learning/ros/step_times.hpp"

namespace fel {
namespace graph {

class PlantNode {
 public:
  /// Parses and validates the parameters, then sets up topics and services.
  /// @throws config::ConfigError naming the parameter on a bad value.
  PlantNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~PlantNode();
  PlantNode(const PlantNode&) = delete;
  PlantNode& operator=(const PlantNode&) = delete;
  int exitCode() const { return exit_code_; }

 private:
  /// What a step publishes, filled under m_ and published after it is released (publishOut()),
  /// so that neither thread that steps the plant publishes while holding the lock.
  struct Outgoing {
    feedback_error_learning::PlantOutputPtr output;
    rosgraph_msgs::ClockPtr clock;
    feedback_error_learning::LoopStatusPtr status;
  };
  void onCommand(const ros::MessageEvent<feedback_error_learning::FeedbackCommand const>& ev);
  void handleCommand(const ros::MessageEvent<feedback_error_learning::FeedbackCommand const>& ev);  // holds m_
  void onTimer(const ros::WallTimerEvent&);
  void onReady(const ros::MessageEvent<std_msgs::UInt64 const>& ev);  // realtime start handshake
  void onSlowTimer(const ros::WallTimerEvent&);  // the slow lane: 1 Hz diagnostics and LoopStatus
  Outgoing takeOut();                            // caller holds m_
  void publishOut(const Outgoing& o);            // caller does not hold m_
  bool onSetParameter(feedback_error_learning::SetParameter::Request& req,
                      feedback_error_learning::SetParameter::Response& res);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& st);
  /// Applies the events and requests of step k_, publishes /clock and y_k. Caller holds m_.
  void beginStep();
  /// Steps the plant with u_k (after the divergence test); returns false when the run ended.
  bool endStep(const Vec& e, const Vec& u, const Vec& y);
  void finish(bool diverged);
  feedback_error_learning::LoopStatusPtr makeStatus() const;  // caller holds m_
  void publishDescription();
  void realtimeLoop();

  ros::NodeHandle nh_, pnh_;
  PublishGate gate_;  // before the publishers: their connect callbacks use it
  SimulationParams sim_;
  GraphOptions opt_;
  std::unique_ptr<Plant> plant_;
  unsigned long long n_ = 0;  // number of steps
  size_t next_event_ = 0;

  std::mutex m_;  // guards everything below (data thread, service thread, realtime thread)
  unsigned long long k_ = 0;
  bool started_ = false, finished_ = false, diverged_ = false;
  bool controller_ready_ = false;  // realtime: feedback_controller/ready came (or no controller in graph/nodes)
  double diverged_at_ = -1.0;
  std::vector<std::pair<std::string, double>> pending_;
  ros::WallTime t_begin_, t_step_;  // start of the run, publication of y_k
  std::chrono::steady_clock::time_point t_paced_;  // lockstep max_rate: the run's start
  StepTimes published_;  // when y_k went out (both modes; the round trip y_k out -> u_k in)
  // realtime statistics
  feedback_error_learning::FeedbackCommand::ConstPtr latest_;
  Vec u_held_;
  unsigned long long late_ = 0, stale_ = 0, received_ = 0;
  // realtime: where late inputs come from. late_after_wake_: late steps whose y_k went out after
  // the loop thread woke more than Ts/2 late (the plant's own thread was held up, so the round
  // trip had less than half a period); late_delay_: the round trip of the commands that came too late.
  unsigned long long late_after_wake_ = 0;
  unsigned long long late_at_start_ = 0;  // late steps before the first command came (the graph starting)
  std::array<unsigned long long, 8> first_late_{};  // the first late steps, for the log
  LatencyStats late_delay_;
  LatencyStats delay_;  // y_k out -> u_k in [s], every command received (lockstep: the step's round trip)
  LatencyStats wake_;   // the loop thread's wake-up after its deadline t0 + i Ts [s]
  std::string rt_problem_;  // what the OS refused of simulation.realtime (empty: all applied)
  int exit_code_ = 0;  // 1: the graph did not connect; 3: the controller was lost (lockstep)
  // faults of the graph: the controller's command missing (LoopStatus lost_peer, lost_at, ...)
  unsigned long long missing_ = 0;  // realtime: consecutive periods without the command
  bool command_lost_ = false;       // realtime: holding simulation.realtime.on_command_loss now
  long long lost_at_ = -1;
  std::string lost_peer_, stop_reason_;
  ros::WallTime shutdown_at_;       // lockstep, controller lost: shut down then

  ros::Publisher out_pub_, clock_pub_, status_pub_, events_pub_, description_pub_;
  std::shared_ptr<LoopQueue> loop_;  ///< graph/loop_thread (declared before the subscribers it serves)
  ros::Subscriber cmd_sub_, ready_sub_;
  InputGate input_;
  ros::CallbackQueue srv_queue_;
  std::unique_ptr<ros::AsyncSpinner> srv_spinner_;
  ros::ServiceServer set_param_srv_;
  ros::WallTimer timer_;
  std::unique_ptr<diagnostic_updater::Updater> diag_;
  std::string rt_described_;  // describeRealtime() of the loop's threads, read at start-up
  // per-step storage (no allocation in steady state, doc/testing.md "Allocation")
  MessagePool<feedback_error_learning::PlantOutput> out_pool_;
  MessagePool<rosgraph_msgs::Clock> clock_pool_;
  Outgoing out_;
  Vec e_in_, u_in_, y_in_, y_buf_, y_dot_buf_;
  SlowLane lane_;  // diagnostics and LoopStatus off the data and loop threads
  ros::WallTimer slow_timer_;
  std::thread rt_thread_;
  std::atomic<bool> stop_{false};
};

}  // namespace graph
}  // namespace fel
