// SPDX-License-Identifier: BSD-3-Clause
/// @file compensator_node.hpp
/// The `compensator` node: a thin adapter over a core fel::Compensator (prefilter + every
/// configured learning law, one active), generic over the LearningLaw interface: a law that
/// registers itself with the config layer is available here with no change.
///
/// Parameters: the experiment's `compensator` section (private, ~) plus `simulation`, `plant`,
/// `reference` and `feedback_controller` (the LawContext a law factory may need), parsed by
/// loadExperiment exactly as fel_sim parses them. Own keys: `compensator.parameter_dir`
/// (string, default $ROS_HOME/fel_parameters; ROS_HOME defaults to ~/.ros) and
/// `compensator.status_decimation` (int, steps, default 100).
/// Subscribes `reference/output`, `feedback_controller/command`. Publishes `~feedforward`
/// (FeedforwardCommand), `~status` (LearningStatus, latched). Services `~set_learning_law`,
/// `~set_learning_enabled` (std_srvs/SetBool), `~reset` (std_srvs/Trigger),
/// `~save_parameters`, `~load_parameters`, `~list_laws` (every law, its gains(), the active one).
/// Live tuning: a dynamic_reconfigure server `~learning` (ReconfigureServer) with the active
/// law's run-time gains (LearningLaw::gains(): alpha; sigma, lambda; eta, alpha, epsilon,
/// n_epsilon) and `learning_enabled`; its parameter set follows the active law. Every change
/// made at run time (the services above and the tuning) is applied at the start of a step, like
/// a scheduled event, and published when applied on `~events` (LiveEvent, latched), from which
/// the recorder writes it into summary.json as a simulation.events entry.
///
/// lockstep, step k (engine.hpp steps 0, 2, 3, 6): the scheduled events of step k (law switch,
/// learning_enabled, reset_law), then the queued service requests, are applied; with r_k:
/// in_k = input(t_k, r_k), out_k = output(in_k) (a queued law switch takes effect here);
/// publish; then, once FeedbackCommand k has come, update(in_k, out_k, fb_k, Ts).
/// realtime: step k+1 is computed as soon as FeedbackCommand k has come; when commands are
/// missing the missed steps are caught up with the latest teaching signal held. A compensator
/// that receives FeedbackCommand j > 0 before it has computed anything, with no reference of
/// step 0 (respawned into a running loop), rejoins at step j + 1 with the parameters of its
/// checkpoint file (rejoin()). lockstep: a compensator respawned into a running loop (nothing
/// computed, references of steps beyond the window of step 0 come in) holds every reference
/// from the first it gets and asks to join on `~join_request` (std_msgs/UInt64, latched: that
/// first step); the controller, FB only since it lost the compensator, answers on
/// `feedback_controller/join` with the join step K; the compensator then rejoins at K (events
/// before K, the checkpoint's parameters and state, its prefilter advanced over the steps it
/// missed with the reference it computes itself) and the loop goes on in lockstep from K.
/// The commands of the FB-only steps before K are ignored.
/// Service requests are validated in the service thread and applied between two steps.
/// Every input message is checked before use (InputGate): lengths against the configured
/// dimensions, NaN / Inf, its step (lockstep: within the window the graph can produce), and its
/// publisher; a refused one is counted on ~input_faults and /diagnostics and dropped.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_srvs/SetBool.h>
#include <std_msgs/UInt64.h>
#include <std_srvs/Trigger.h>

#include <functional>
#include <map>
#include <memory>
#include <mutex>

#include "feedback_error_learning/FeedbackCommand.h"
#include "feedback_error_learning/FeedforwardCommand.h"
#include "feedback_error_learning/LearningStatus.h"
#include "feedback_error_learning/ListLaws.h"
#include "feedback_error_learning/LoadParameters.h"
#include "feedback_error_learning/Reference.h"
#include "feedback_error_learning/SaveParameters.h"
#include "feedback_error_learning/SetLearningLaw.h"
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

class CompensatorNode {
 public:
  /// @throws config::ConfigError naming the parameter on a bad value.
  CompensatorNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~CompensatorNode();
  CompensatorNode(const CompensatorNode&) = delete;
  CompensatorNode& operator=(const CompensatorNode&) = delete;
  int exitCode() const { return 0; }

 private:
  void onReference(const ros::MessageEvent<feedback_error_learning::Reference const>& ev);
  void onFeedback(const ros::MessageEvent<feedback_error_learning::FeedbackCommand const>& ev);
  // Input checks (input_gate.hpp): lengths, NaN / Inf, the step window.
  InputFault checkReference(const feedback_error_learning::Reference& m) const;
  InputFault checkFeedback(const feedback_error_learning::FeedbackCommand& m) const;
  unsigned long long highestStep(unsigned long long lowest) const;
  void onTimer(const ros::WallTimerEvent&);
  void process();                                    // lockstep: every step whose inputs are there
  bool computeStep(bool publish);                    // output of step next_; false without r_k
  void applyEventsThrough(long long step);           // the compensator's scheduled events up to `step`
  void update(const feedback_error_learning::FeedbackCommand& fb);  // update of step await_k_
  /// Builds and publishes the LearningStatus now (caller holds m_): the last step's, a guard
  /// trip's, a rejoin's, and a periodic one that is still due when a change is applied.
  void publishStatus();
  feedback_error_learning::LearningStatusPtr makeStatus();  // caller holds m_; restarts the window
  /// The lane: the periodic LearningStatus (every status_decimation updates) and the periodic
  /// checkpoint (compensator.checkpoint.period), which allocate and write a file.
  void onLaneWork();
  /// The tuning server's parameters: the active law's gains with the accepted changes that
  /// wait for their step, and learning_enabled. Caller holds m_.
  std::vector<ReconfigureServer::Param> tuningParams() const;
  std::pair<std::string, std::vector<ReconfigureServer::Param>> onTune(const std::map<std::string, double>& changes);
  /// Publishes a LiveEvent for step next_ (called while the step's requests are applied).
  void publishEvent(const std::string& kind, const std::string& law, const std::string& name, double value,
                    bool reset, const std::string& source);
  void reportGuard();  // logs and publishes a new divergence-guard trip
  // Checkpoints (compensator_checkpoint.cpp): compensator.checkpoint.*
  void parseCheckpoint(const config::ConfigNode& n);
  void writeCheckpoint(const char* why);  // caller holds m_
  /// What a checkpoint file holds, copied under m_ and written without it (the lane's periodic ones).
  struct Checkpoint {
    std::map<std::string, Mat> blocks;
    std::string law;
    StateBlocks state;
    long long step = 0;
  };
  /// The active law's parameters and the compensator's state (false: none to write). Caller holds m_.
  bool snapshotCheckpoint(Checkpoint& c) const;
  /// Writes `c` to checkpoint_path_ (no lock needed).
  bool writeCheckpointFile(const Checkpoint& c, const char* why) const;
  /// realtime: joins a loop already at step k (a respawned compensator): the events before k,
  /// then the checkpoint file if present and valid; learning resumes from it. Caller holds m_.
  void rejoin(unsigned long long k);
  /// lockstep: the controller's answer to ~join_request: the step to join at.
  void onJoin(const std_msgs::UInt64::ConstPtr& m);
  /// lockstep: nothing computed yet and no reference of step 0 (a fresh or respawned process).
  bool unstarted() const;

  bool onSetLaw(feedback_error_learning::SetLearningLaw::Request& req,
                feedback_error_learning::SetLearningLaw::Response& res);
  bool onSetEnabled(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  bool onReset(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onSave(feedback_error_learning::SaveParameters::Request& req,
              feedback_error_learning::SaveParameters::Response& res);
  bool onLoad(feedback_error_learning::LoadParameters::Request& req,
              feedback_error_learning::LoadParameters::Response& res);
  bool onListLaws(feedback_error_learning::ListLaws::Request& req,
                  feedback_error_learning::ListLaws::Response& res);

  ros::NodeHandle nh_, pnh_;
  PublishGate gate_;  // before the publishers: their connect callbacks use it
  SimulationParams sim_;
  GraphOptions opt_;
  std::string parameter_dir_;
  int status_decimation_ = 100;
  unsigned long long checkpoint_steps_ = 0;  // 0: no periodic checkpoint
  bool checkpoint_on_shutdown_ = true;
  std::string checkpoint_path_;
  unsigned long long checkpoints_written_ = 0;
  unsigned long long resumed_at_ = 0;    // the step this process rejoined the loop at
  std::string resumed_from_;             // the checkpoint it loaded then
  unsigned long long resumed_state_at_ = 0;  // the step of the checkpoint's state (0: none restored)
  bool joining_ = false;                 // lockstep: respawned into a running loop, join asked for
  bool join_asked_ = false;
  unsigned long long join_floor_ = 0;    // the first reference held (the earliest step it can join at)
  Reference reference_;                  // r_k for the steps a rejoining compensator missed
  unsigned long long n_ = 0;
  size_t next_event_ = 0;

  std::mutex m_;  // guards the compensator and the step state (data thread vs service thread)
  Compensator comp_;
  std::vector<std::function<void()>> pending_;  // service requests, applied before step next_
  struct PendingGain {
    std::string law, name;
    double value;
  };
  std::vector<PendingGain> pending_gains_;      // tuning accepted for step next_ (for tuningParams)
  int pending_enabled_ = -1;                    // learning_enabled accepted for step next_ (-1: none)
  std::string tuned_law_;                       // the law the tuning server describes
  unsigned long long next_ = 0;                 // the next step to compute
  bool awaiting_ = false;                       // out of step await_k_ waits for its feedback
  unsigned long long await_k_ = 0;
  LawInput in_;
  LawOutput out_;
  bool started_ = false;
  unsigned long long held_updates_ = 0, last_update_ = 0;
  size_t reported_trips_ = 0;
  double e2_ = 0.0, ufb2_ = 0.0;  // sums of |e|^2, |u_fb|^2 since the last status
  unsigned long long window_ = 0;
  bool status_due_ = false;        // a periodic LearningStatus waits for the lane
  bool checkpoint_due_ = false;    // a periodic checkpoint waits for the lane
  // inputs waiting for their step (rings: no allocation per message)
  StepBuffer<feedback_error_learning::Reference::ConstPtr> refs_;
  StepBuffer<feedback_error_learning::FeedbackCommand::ConstPtr> fbs_;
  // per-step storage (doc/testing.md "Allocation")
  MessagePool<feedback_error_learning::FeedforwardCommand> ff_pool_;
  ReferenceSample ref_sample_;
  LawFeedback fb_;
  StepTimes fb_at_;        // lockstep timing: when u_k came in
  LatencyStats compute_;   // lockstep: u_k in -> u_ff_{k+1} out (the update with step k, then the output)

  InputGate input_;
  ros::Publisher ff_pub_, status_pub_, events_pub_, join_pub_;
  std::shared_ptr<LoopQueue> loop_;  ///< graph/loop_thread (declared before the subscribers it serves)
  ros::Subscriber ref_sub_, fb_sub_, join_sub_;
  ros::CallbackQueue srv_queue_;
  std::unique_ptr<ros::AsyncSpinner> srv_spinner_;
  std::vector<ros::ServiceServer> services_;
  std::unique_ptr<ReconfigureServer> tuning_;  // after srv_queue_: its service goes first
  ros::WallTimer timer_;
  std::unique_ptr<diagnostic_updater::Updater> diag_;
  SlowLane lane_;  // diagnostics and the periodic LearningStatus off the data thread
  ros::WallTimer slow_timer_;
};

}  // namespace graph
}  // namespace fel
