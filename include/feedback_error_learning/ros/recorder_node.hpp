// SPDX-License-Identifier: BSD-3-Clause
/// @file recorder_node.hpp
/// The `recorder` node: turns the graph's messages back into the offline runner's outputs
/// (trace.csv and summary.json, written by the same TraceWriter / summaryJson as `fel_sim
/// run`, so the two can be compared number by number) and records a bag through the rosbag C++
/// API (BagWriter: written as <name>.active, renamed when closed, so a finished bag always has
/// its index — also after SIGINT, which closes it on shutdown).
///
/// Bags: the main bag (`bag: true`, from the start to the end of the run) and at most one bag at
/// a time started by `~start` beside it, which `~stop` closes; `~stop` never closes the main
/// bag. Every bag still open at the end of the run is closed then; summary.json lists every bag
/// of the run with its topics, message counts and time range (rewritten when a bag started
/// after the end is stopped).
///
/// Parameters: the experiment's `recorder` section (private, ~):
///   out_dir (string, default $ROS_HOME/fel/<experiment>, ~/.ros/fel/... without ROS_HOME) — where trace.csv, summary.json, bags go
///   experiment (string, default: the namespace's base name) — the name in summary.json
///   bag (bool, default false) — record a bag from the start
///   bag_name (string, default <experiment>.bag) — plain file name
///   topics (string list, default: the four loop topics, compensator/status, plant/loop_status)
///   trace (bool, default true) — write trace.csv and summary.json at the end of the run
///   exit_when_done (bool, default true) — shut down once everything is written
/// plus `simulation` (decimation, metrics, horizon) and `plant` (dimensions).
/// Subscribes reference/output, plant/output, compensator/feedforward,
/// feedback_controller/command, compensator/status, plant/loop_status (+ any other recorded
/// topic, generically), and the live changes compensator/events, feedback_controller/events,
/// plant/events (LiveEvent): each is written into summary.json's configuration as a
/// simulation.events entry at its step (config.simulation.events), so that `fel_sim run
/// summary.json` replays the run; a change that cannot be replayed (load_parameters) is listed
/// under `live_events_not_replayed`. Publishes `~done` (std_msgs/String, latched: JSON with
/// the paths).
/// Services `~start` (StartRecording), `~stop` (std_srvs/Trigger: the service-started bag).
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <topic_tools/shape_shifter.h>

#include <map>
#include <memory>
#include <atomic>
#include <mutex>
#include <thread>
#include <set>

#include "feedback_error_learning/FeedbackCommand.h"
#include "feedback_error_learning/FeedforwardCommand.h"
#include "feedback_error_learning/InputFaults.h"
#include "feedback_error_learning/LearningStatus.h"
#include "feedback_error_learning/LiveEvent.h"
#include "feedback_error_learning/LoopStatus.h"
#include "feedback_error_learning/PlantOutput.h"
#include "feedback_error_learning/Reference.h"
#include "feedback_error_learning/StartRecording.h"
#include "feedback_error_learning/config/io/summary.hpp"
#include "feedback_error_learning/config/io/trace_writer.hpp"
#include "feedback_error_learning/core/sim/engine.hpp"
#include "feedback_error_learning/ros/bag_writer.hpp"
#include "feedback_error_learning/ros/input_gate.hpp"

namespace fel {
namespace graph {

class RecorderNode {
 public:
  /// @throws config::ConfigError naming the parameter on a bad value.
  RecorderNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~RecorderNode();
  RecorderNode(const RecorderNode&) = delete;
  RecorderNode& operator=(const RecorderNode&) = delete;
  int exitCode() const { return exit_code_; }

 private:
  /// Stores a loop message in every open bag that records `topic` (a resolved name).
  template <typename M>
  void record(const std::string& topic, const M& m, const ros::Time& stamp);
  template <class M>
  using Event = ros::MessageEvent<M const>;
  void onReference(const Event<feedback_error_learning::Reference>& ev);
  void onPlant(const Event<feedback_error_learning::PlantOutput>& ev);
  void onFeedforward(const Event<feedback_error_learning::FeedforwardCommand>& ev);
  void onFeedback(const Event<feedback_error_learning::FeedbackCommand>& ev);
  void onStatus(const Event<feedback_error_learning::LearningStatus>& ev);
  void onLoop(const Event<feedback_error_learning::LoopStatus>& ev);
  // Input checks (recorder_inputs.cpp): every message is checked (lengths against the plant's
  // dimensions, NaN / Inf in the data, its step, its publisher) before the trace uses it; the
  // statuses are taken only from the graph's own compensator and plant.
  void subscribeInputFaults();
  InputFault check(const feedback_error_learning::Reference& m) const;
  InputFault check(const feedback_error_learning::PlantOutput& m) const;
  InputFault check(const feedback_error_learning::FeedforwardCommand& m) const;
  InputFault check(const feedback_error_learning::FeedbackCommand& m) const;
  InputFault check(const feedback_error_learning::LearningStatus& m) const;
  InputFault check(const feedback_error_learning::LoopStatus& m) const;
  InputFault checkRowStep(unsigned long long step, bool buffered) const;
  nlohmann::json inputFaultsJson() const;
  void onEvent(const feedback_error_learning::LiveEvent::ConstPtr& m);
  void onGeneric(const ros::MessageEvent<topic_tools::ShapeShifter const>& ev, const std::string& topic);
  void onTimer(const ros::WallTimerEvent&);
  bool onStart(feedback_error_learning::StartRecording::Request& req,
               feedback_error_learning::StartRecording::Response& res);
  bool onStop(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  // Bags; the caller holds bag_m_.
  /// Opens <out_dir>/<name> on `topics` (relative or absolute names). @throws std::runtime_error.
  std::shared_ptr<BagWriter> openBag(const std::string& name, const std::vector<std::string>& topics,
                                     const std::string& started_by);
  /// Closes `b` (if open); returns the generic subscriptions no open bag needs any more, to be
  /// destroyed after bag_m_ is released (a running callback may be waiting for it).
  std::vector<ros::Subscriber> closeBag(const std::shared_ptr<BagWriter>& b);
  nlohmann::json bagsJson() const;  // every bag of the run, in start order

  void assemble(bool give_up);  // trace rows in step order
  void finalize();
  /// summary_ plus the bags as they are now to <out_dir>/summary.json; caller holds bag_m_.
  void writeSummary();

  ros::NodeHandle nh_, pnh_;
  SimulationParams sim_;
  YAML::Node root_;
  std::string experiment_, out_dir_, bag_name_;
  std::vector<std::string> topics_;
  bool trace_ = true, exit_when_done_ = true;
  bool lockstep_ = true;  // lockstep: every message comes, rows are never given up before the end
  int m_ = 1, n_in_ = 1, nx_ = 0, decimation_ = 1;
  int exit_code_ = 0;

  // trace assembly (data thread only)
  std::unique_ptr<config::TraceWriter> trace_writer_;
  MetricSet metrics_;  // simulation.metrics, streamed
  std::map<unsigned long long, feedback_error_learning::Reference::ConstPtr> refs_;
  std::map<unsigned long long, feedback_error_learning::PlantOutput::ConstPtr> ys_;
  std::map<unsigned long long, feedback_error_learning::FeedforwardCommand::ConstPtr> ffs_;
  std::map<unsigned long long, feedback_error_learning::FeedbackCommand::ConstPtr> fbs_;
  feedback_error_learning::LearningStatus::ConstPtr status_;
  std::vector<GuardTrip> guard_trips_;  // from the compensator status (one message per trip)
  feedback_error_learning::LoopStatus::ConstPtr loop_;
  unsigned long long next_row_ = 0, skipped_rows_ = 0;
  bool in_fallback_ = false;  // the last row's FeedbackCommand.fb_only_fallback
  nlohmann::json peer_lost_ = nlohmann::json::array();  // summary.json peer_lost: each start of FB only
  std::vector<std::string> not_replayed_;  // live changes that are no simulation.events entry
  bool done_ = false;
  ros::WallTime finished_seen_;
  // The plant publishes plant/loop_status every wall second while it lives; none for
  // twice peer_timeout_ after the loop started means the plant is lost (plantLost()): the plant
  // itself may wait that long for a lost controller, and it keeps publishing while it waits.
  ros::WallTime last_loop_seen_;
  double peer_timeout_ = 10.0;
  void plantLost(const ros::WallTime& now);

  // bags (the data thread writes, the service thread opens and closes; all under bag_m_)
  std::mutex bag_m_;
  std::shared_ptr<BagWriter> main_bag_;   // `bag: true`: the whole run
  std::shared_ptr<BagWriter> extra_bag_;  // recorder/start .. recorder/stop, one at a time
  std::vector<std::shared_ptr<BagWriter>> bags_;  // every bag of the run, in start order
  std::map<std::string, std::string> typed_;  // loop topic -> resolved name (typed callbacks)
  std::map<std::string, ros::Subscriber> generic_subs_;  // any other recorded topic
  nlohmann::json summary_;  // summary.json without "bags", set by finalize (under bag_m_)

  std::vector<ros::Subscriber> subs_;
  InputGate input_;
  std::map<std::string, feedback_error_learning::InputFaults::ConstPtr> node_faults_;  // latest per node
  ros::Publisher done_pub_;
  ros::CallbackQueue srv_queue_;
  std::unique_ptr<ros::AsyncSpinner> srv_spinner_;
  // Every subscription and timer of nh_ runs on the recorder's own thread, SCHED_OTHER and exempt
  // from simulation.realtime.priority: as a nodelet it never takes a worker of the manager from
  // the loop's nodelets, and in a realtime manager it never runs SCHED_FIFO.
  ros::CallbackQueue data_queue_;
  std::thread data_thread_;
  std::atomic<bool> data_stop_{false};
  std::vector<ros::ServiceServer> services_;
  ros::WallTimer timer_;
  std::unique_ptr<diagnostic_updater::Updater> diag_;
  ros::WallTime last_diag_;
};

}  // namespace graph
}  // namespace fel
