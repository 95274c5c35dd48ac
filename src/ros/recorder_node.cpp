// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/recorder_node.hpp"

#include "feedback_error_learning/ros/realtime_setup.hpp"

#include <std_msgs/String.h>

#include <cstdio>
#include <limits>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/io/files.hpp"
#include "feedback_error_learning/config/io/run_size.hpp"
#include "feedback_error_learning/config/parsers.hpp"
#include "feedback_error_learning/ros/conversions.hpp"
#include "feedback_error_learning/ros/graph_options.hpp"
#include "feedback_error_learning/ros/param_bridge.hpp"
#include "feedback_error_learning/ros/publish_gate.hpp"

namespace fel {
namespace graph {

namespace msg = feedback_error_learning;

namespace {
const char* const kDefaultTopics[] = {"reference/output", "plant/output", "compensator/feedforward",
                                      "feedback_controller/command", "compensator/status",
                                      "plant/loop_status"};

std::string baseName(const std::string& ns) {
  const auto p = ns.find_last_of('/');
  const std::string b = p == std::string::npos ? ns : ns.substr(p + 1);
  return b.empty() ? "fel" : b;
}
}  // namespace

RecorderNode::RecorderNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  nh_.setCallbackQueue(&data_queue_);  // the recorder's own thread (data_thread_), see the header
  pnh_.setCallbackQueue(&data_queue_);
  std::vector<std::string> all;
  for (const char* const* s = kSections; *s; ++s) all.emplace_back(*s);
  enterWorkingDirectory(nh_);
  root_ = readExperiment(nh_, pnh_, "recorder", all);
  const config::ConfigNode r(root_, "");
  const config::ConfigNode simn = r["simulation"];
  sim_ = config::makeSimulationParams(simn);
  const GraphOptions graph_opt = GraphOptions::parse(simn, nh_);
  lockstep_ = graph_opt.lockstep();
  peer_timeout_ = graph_opt.peer_timeout;
  applyRealtimeOptions(graph_opt, "recorder", pnh_.getNamespace());  // affinity and lock_memory only
  decimation_ = config::parseDecimation(simn);
  const auto plant = config::makePlant(r["plant"]);
  m_ = plant->numOutputs();
  n_in_ = plant->numInputs();
  nx_ = plant->numStates();

  const config::ConfigNode rc = r.has("recorder") ? r["recorder"] : config::ConfigNode(YAML::Node(YAML::NodeType::Map), "recorder");
  rc.allowKeys({"out_dir", "experiment", "bag", "bag_name", "topics", "trace", "exit_when_done"});
  experiment_ = rc.get("experiment", baseName(nh_.getNamespace()).c_str());
  out_dir_ = config::expandHome(rc.get("out_dir", (config::rosHome() + "/fel/" + experiment_).c_str()));
  bag_name_ = rc.get("bag_name", (experiment_ + ".bag").c_str());
  rc.optional("bag_name").wrap([&] {
    try {
      config::checkPlainName(bag_name_, "bag_name");
    } catch (const std::runtime_error& e) {
      throw Error(e.what());
    }
    return 0;
  });
  if (rc.has("topics")) {
    topics_ = config::parseNameList(rc["topics"]);
  } else {
    for (const char* t : kDefaultTopics) topics_.emplace_back(t);
  }
  trace_ = rc.get("trace", trace_);
  exit_when_done_ = rc.get("exit_when_done", exit_when_done_);
  const bool bag = rc.get("bag", false);

  {  // the trace this node assembles, in memory and in out_dir (run_size.hpp)
    config::RunSize rs;
    rs.steps = sim_.numSteps();
    rs.channels = m_;
    rs.inputs = n_in_;
    rs.states = nx_;
    rs.decimation = decimation_;
    rs.trace = trace_;
    rs.history = false;  // the metrics stream (MetricSet)
    config::checkRunSize(rs, out_dir_);
  }
  // summary.json's metrics, streamed as the rows are assembled (no per-step history).
  metrics_ = MetricSet(sim_.metrics, m_, n_in_, sim_.Ts, sim_.horizon);
  trace_writer_ = std::make_unique<config::TraceWriter>(m_, n_in_, nx_, decimation_);
  config::makeDirs(out_dir_);
  // The rows go to disk as they are assembled (at most 64 KiB held); trace.csv appears at the end.
  if (trace_) trace_writer_->streamTo(out_dir_ + "/trace.csv");
  for (const char* t : kDefaultTopics) typed_[t] = nh_.resolveName(t);
  if (bag) {
    std::lock_guard<std::mutex> lock(bag_m_);
    main_bag_ = openBag(bag_name_, topics_, "main");
  }

  const auto hints = ros::TransportHints().tcpNoDelay();
  // Unbounded queues (0): the recorder is not on the lockstep critical path and must not drop.
  subs_.push_back(nh_.subscribe("reference/output", 0, &RecorderNode::onReference, this, hints));
  subs_.push_back(nh_.subscribe("plant/output", 0, &RecorderNode::onPlant, this, hints));
  subs_.push_back(nh_.subscribe("compensator/feedforward", 0, &RecorderNode::onFeedforward, this, hints));
  subs_.push_back(nh_.subscribe("feedback_controller/command", 0, &RecorderNode::onFeedback, this, hints));
  subs_.push_back(nh_.subscribe("compensator/status", 0, &RecorderNode::onStatus, this, hints));
  subs_.push_back(nh_.subscribe("plant/loop_status", 0, &RecorderNode::onLoop, this, hints));
  for (const char* t : {"compensator/events", "feedback_controller/events", "plant/events"})
    subs_.push_back(nh_.subscribe(t, 0, &RecorderNode::onEvent, this));
  subscribeInputFaults();
  done_pub_ = pnh_.advertise<std_msgs::String>("done", 1, true);
  ros::NodeHandle srv_nh(pnh_);
  srv_nh.setCallbackQueue(&srv_queue_);
  services_.push_back(srv_nh.advertiseService("start", &RecorderNode::onStart, this));
  services_.push_back(srv_nh.advertiseService("stop", &RecorderNode::onStop, this));
  srv_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &srv_queue_);
  srv_spinner_->start();
  diag_ = std::make_unique<diagnostic_updater::Updater>(nh_, pnh_, pnh_.getNamespace());
  diag_->setHardwareID("recorder");
  diag_->add("recording", [this](diagnostic_updater::DiagnosticStatusWrapper& st) {
    std::lock_guard<std::mutex> lock(bag_m_);
    std::string open;
    for (const auto& b : bags_)
      if (b->isOpen()) open += (open.empty() ? "" : ", ") + b->path();
    st.summary(diagnostic_msgs::DiagnosticStatus::OK,
               done_ ? "done" : !open.empty() ? "recording " + open : "not recording a bag");
    st.add("trace rows assembled", next_row_);
    st.add("skipped rows", skipped_rows_);
    for (const auto& b : bags_)
      st.add("bag " + b->path(), std::to_string(b->summary()["messages"].get<unsigned long long>()) + " messages" +
                                     (b->isOpen() ? " (recording)" : ""));
    input_.diagnose(st);
  });
  announceLocal(pnh_.getNamespace());  // all subscriptions exist (see PublishGate)
  timer_ = nh_.createWallTimer(ros::WallDuration(0.1), &RecorderNode::onTimer, this);
  data_thread_ = std::thread([this] {
    exemptThisThreadFromRealtime();
    while (!data_stop_ && nh_.ok()) data_queue_.callAvailable(ros::WallDuration(0.05));
  });
}

RecorderNode::~RecorderNode() {
  if (srv_spinner_) srv_spinner_->stop();
  data_stop_ = true;
  if (data_thread_.joinable()) data_thread_.join();
  std::vector<ros::Subscriber> dropped;
  std::lock_guard<std::mutex> lock(bag_m_);
  for (const auto& b : bags_)  // SIGINT / unload: every bag gets its index and its final name
    for (auto& d : closeBag(b)) dropped.push_back(d);
}

template <typename M>
void RecorderNode::record(const std::string& topic, const M& m, const ros::Time& stamp) {
  std::lock_guard<std::mutex> lock(bag_m_);
  const std::string& rt = typed_.at(topic);
  if (main_bag_) main_bag_->write(rt, stamp, m);
  if (extra_bag_) extra_bag_->write(rt, stamp, m);
}

void RecorderNode::onGeneric(const ros::MessageEvent<topic_tools::ShapeShifter const>& ev, const std::string& topic) {
  std::lock_guard<std::mutex> lock(bag_m_);
  const ros::Time now = ros::Time::now();  // other topics: stored at the time they arrive
  if (main_bag_) main_bag_->writeGeneric(topic, now, ev);
  if (extra_bag_) extra_bag_->writeGeneric(topic, now, ev);
}

// The bag keeps every message as it was published; the trace and the summary only the admitted.
void RecorderNode::onReference(const Event<msg::Reference>& ev) {
  const auto m = ev.getConstMessage();
  record("reference/output", *m, m->header.stamp);
  if (!input_.admit(ev, "reference/output", "reference", check(*m))) return;
  if (m->step >= next_row_) refs_[m->step] = m;  // realtime: a late one is not needed any more
  assemble(false);
}
void RecorderNode::onPlant(const Event<msg::PlantOutput>& ev) {
  const auto m = ev.getConstMessage();
  record("plant/output", *m, m->header.stamp);
  if (!input_.admit(ev, "plant/output", "plant", check(*m))) return;
  if (m->step >= next_row_) ys_[m->step] = m;  // realtime: a late one is not needed any more
  assemble(false);
}
void RecorderNode::onFeedforward(const Event<msg::FeedforwardCommand>& ev) {
  const auto m = ev.getConstMessage();
  record("compensator/feedforward", *m, m->header.stamp);
  if (!input_.admit(ev, "compensator/feedforward", "compensator", check(*m))) return;
  if (m->step >= next_row_) ffs_[m->step] = m;  // realtime: a late one is not needed any more
  assemble(false);
}
void RecorderNode::onFeedback(const Event<msg::FeedbackCommand>& ev) {
  const auto m = ev.getConstMessage();
  record("feedback_controller/command", *m, m->header.stamp);
  if (!input_.admit(ev, "feedback_controller/command", "feedback_controller", check(*m))) return;
  if (m->step >= next_row_) fbs_[m->step] = m;  // realtime: a late one is not needed any more
  assemble(false);
}
void RecorderNode::onStatus(const Event<msg::LearningStatus>& ev) {
  const auto m = ev.getConstMessage();
  record("compensator/status", *m, m->header.stamp);
  if (!input_.admit(ev, "compensator/status", "compensator", check(*m))) return;
  status_ = m;
  if (m->guard_trips > guard_trips_.size())  // the compensator publishes its status at every trip
    guard_trips_.push_back(GuardTrip{m->guard_trip_step, static_cast<double>(m->guard_trip_step) * sim_.Ts,
                                     m->guard_trip_law, m->guard_cause});
}
void RecorderNode::onLoop(const Event<msg::LoopStatus>& ev) {
  const auto m = ev.getConstMessage();
  record("plant/loop_status", *m, m->header.stamp);
  if (!input_.admit(ev, "plant/loop_status", "plant", check(*m))) return;
  if (done_ || (loop_ && loop_->lost_peer == "plant")) return;  // given up already (plantLost)
  loop_ = m;
  last_loop_seen_ = ros::WallTime::now();
  if (m->finished && finished_seen_.isZero()) finished_seen_ = ros::WallTime::now();
  assemble(false);
}

void RecorderNode::onEvent(const msg::LiveEvent::ConstPtr& m) {
  ScheduledEvent e;
  e.t = static_cast<double>(m->step) * sim_.Ts;
  e.name = m->name;
  e.value = m->value;
  e.reset = m->reset;
  e.law = m->law;
  if (m->kind == "law_parameter") e.kind = ScheduledEvent::Kind::kLawParameter;
  else if (m->kind == "controller_parameter") e.kind = ScheduledEvent::Kind::kControllerParameter;
  else if (m->kind == "plant_parameter") e.kind = ScheduledEvent::Kind::kPlantParameter;
  else if (m->kind == "learning_enabled") e.kind = ScheduledEvent::Kind::kLearningEnabled;
  else if (m->kind == "law") {
    e.kind = ScheduledEvent::Kind::kSwitchLaw;
    e.name = m->law;
  } else if (m->kind == "reset_law") {
    e.kind = ScheduledEvent::Kind::kResetLaw;
    e.name = m->law;
  } else {
    not_replayed_.push_back(m->kind + " " + m->name + " (law " + m->law + ") at step " + std::to_string(m->step));
    ROS_WARN("%s: step %llu: %s cannot be replayed by fel_sim (listed in summary.json)", pnh_.getNamespace().c_str(),
             static_cast<unsigned long long>(m->step), m->kind.c_str());
    return;
  }
  YAML::Node sim = root_["simulation"];
  if (!sim["events"] || !sim["events"].IsSequence()) sim["events"] = YAML::Node(YAML::NodeType::Sequence);
  sim["events"].push_back(config::eventYaml(e, m->source));
  ROS_INFO("%s: step %llu: live %s recorded as a simulation.events entry", pnh_.getNamespace().c_str(),
           static_cast<unsigned long long>(m->step), m->kind.c_str());
}

void RecorderNode::assemble(bool give_up) {
  for (;;) {
    const unsigned long long k = next_row_;
    if (loop_ && loop_->finished && k >= loop_->steps) return;
    auto ri = refs_.find(k);
    auto yi = ys_.find(k);
    auto fi = fbs_.find(k);
    const bool have = ri != refs_.end() && yi != ys_.end() && fi != fbs_.end();
    msg::FeedforwardCommand::ConstPtr ff;
    if (have && !fi->second->fb_only_fallback) {
      auto it = ffs_.find(fi->second->ff_step);
      if (it != ffs_.end()) ff = it->second;
    }
    if (!have || (!ff && !fi->second->fb_only_fallback)) {
      // Incomplete. In lockstep nothing is ever lost, so wait; in realtime a step the
      // controller skipped is dropped once later steps are complete or the run ended.
      const bool later = !lockstep_ && !fbs_.empty() && fbs_.rbegin()->first > k + 1000;
      if (!(give_up || later)) return;
      if (refs_.empty() && ys_.empty() && fbs_.empty()) return;
      ++skipped_rows_;
      ++next_row_;
      continue;
    }
    const auto& fb = *fi->second;
    if (fb.fb_only_fallback && !in_fallback_) {  // the controller went on without the compensator
      peer_lost_.push_back({{"node", "compensator"}, {"step", k}, {"t", static_cast<double>(k) * sim_.Ts},
                            {"by", "feedback_controller"}, {"then", "FB only (u_ff = 0, fb_reference = r)"}});
      ROS_WARN("%s: step %llu: the feedback controller runs FB only (compensator silent or lost); recorded as peer_lost",
               pnh_.getNamespace().c_str(), k);
    }
    if (!fb.fb_only_fallback && in_fallback_ && !peer_lost_.empty()) {  // the feedforward is back in the loop
      nlohmann::json& p = peer_lost_.back();
      const unsigned long long from = p["step"].get<unsigned long long>();
      p["rejoined_at"] = k;
      p["fb_only_steps"] = k - from;
      ROS_WARN("%s: step %llu: the feedforward is back in the loop after %llu FB-only steps; recorded as rejoined_at",
               pnh_.getNamespace().c_str(), k, k - from);
    }
    in_fallback_ = fb.fb_only_fallback;
    StepSignals s;
    s.k = k;
    s.t = static_cast<double>(k) * sim_.Ts;
    s.ref.r = toVec(ri->second->r);
    s.e = toVec(fb.e);
    s.u_fb = toVec(fb.u_fb);
    s.u = toVec(fb.u);
    s.y = toVec(yi->second->y);
    s.x = toVec(yi->second->x);
    if (ff) {
      s.w = toVec(ff->w);
      s.fb_reference = toVec(ff->fb_reference);
      s.u_ff = toVec(ff->u_ff);
    } else {  // realtime FB-only fallback
      s.w = s.ref.r;
      s.fb_reference = s.ref.r;
      s.u_ff = Vec::Zero(n_in_);
    }
    if (trace_) trace_writer_->add(s);
    metrics_.push(s);
    refs_.erase(refs_.begin(), std::next(ri));
    ys_.erase(ys_.begin(), std::next(yi));
    fbs_.erase(fbs_.begin(), std::next(fi));
    // Feedforwards older than this step's are not needed any more (realtime may reuse one).
    ffs_.erase(ffs_.begin(), ffs_.lower_bound(fb.ff_step));
    ++next_row_;
  }
}

void RecorderNode::plantLost(const ros::WallTime& now) {
  assemble(false);  // every complete row
  msg::LoopStatusPtr m(new msg::LoopStatus(*loop_));
  m->finished = true;
  m->steps = next_row_;
  m->lost_peer = "plant";
  m->lost_at = static_cast<int64_t>(next_row_);
  char why[256];
  std::snprintf(why, sizeof why,
                "plant lost: no plant/loop_status for twice simulation.lockstep.peer_timeout = %g s (the plant "
                "died or hangs); the trace holds steps 0..%llu",
                2.0 * peer_timeout_, static_cast<unsigned long long>(next_row_) - (next_row_ ? 1ULL : 0ULL));
  m->stop_reason = why;
  ROS_ERROR("%s: %s; writing trace and summary", pnh_.getNamespace().c_str(), why);
  loop_ = m;
  finished_seen_ = now;
  exit_code_ = 3;  // as the plant's own exit when it loses the controller in lockstep
}

void RecorderNode::onTimer(const ros::WallTimerEvent&) {
  const ros::WallTime now = ros::WallTime::now();
  if (!done_ && loop_ && loop_->running && !loop_->finished && !last_loop_seen_.isZero() &&
      (now - last_loop_seen_).toSec() > 2.0 * peer_timeout_)
    plantLost(now);
  if (!done_ && loop_ && loop_->finished) {
    // lockstep: every message arrives, give it time under load; realtime: 2 s for stragglers.
    const double grace = loop_->mode == "realtime" ? 2.0 : 60.0;
    if (next_row_ < loop_->steps && (now - finished_seen_).toSec() > grace) {
      ROS_WARN("%s: %llu rows still incomplete %.0f s after the end; writing what is there",
               pnh_.getNamespace().c_str(), loop_->steps - next_row_, grace);
      assemble(true);
    }
    // The compensator's status of the last step (its final Θ for summary.json) may come after the
    // last row: at the horizon, wait for it a bounded time (a lost compensator never sends it).
    const bool at_horizon = !loop_->diverged && loop_->stop_reason.empty() && loop_->steps >= loop_->num_steps;
    const bool status_final = !status_ || status_->step + 1 >= loop_->steps;
    const bool status_wait_over = (now - finished_seen_).toSec() > (loop_->mode == "realtime" ? 1.0 : 5.0);
    if (next_row_ >= loop_->steps && (status_final || !at_horizon || status_wait_over)) finalize();
  }
  if (wallPeriodDue(last_diag_, 1.0)) diag_->force_update();
}

void RecorderNode::finalize() {
  done_ = true;
  std::vector<ros::Subscriber> dropped;
  std::unique_lock<std::mutex> lock(bag_m_);
  for (const auto& b : bags_)  // the end of the run ends every bag (a service-started one too)
    for (auto& d : closeBag(b)) dropped.push_back(d);
  const std::string bag = main_bag_ ? main_bag_->path() : "";
  std::string trace, summary;
  if (trace_) {
    SimulationResult r;
    r.diverged = loop_->diverged;
    r.diverged_at = loop_->diverged_at;
    r.steps = loop_->steps;
    r.guard_trips = guard_trips_;
    metrics_.report(r.diverged, r.metrics, r.metric_notes);  // as the engine (absent: null + note)
    if (status_) {
      r.final_status.law = status_->law;
      r.final_status.gain_type = status_->gain_type;
      r.final_status.learning_enabled = status_->learning_enabled;
      r.final_status.updates = status_->updates;
      r.final_status.theta = Mat(status_->theta_rows, status_->theta_cols);
      for (uint32_t i = 0; i < status_->theta_rows; ++i)
        for (uint32_t j = 0; j < status_->theta_cols; ++j)
          r.final_status.theta(i, j) = status_->theta[i * status_->theta_cols + j];
    }
    trace = out_dir_ + "/trace.csv";
    summary = out_dir_ + "/summary.json";
    try {
      trace_writer_->commit();
      summary_ = config::summaryJson(experiment_, r, root_, loop_->wall_seconds);
      summary_["mode"] = loop_->mode;
      summary_["skipped_rows"] = skipped_rows_;
      summary_["late_inputs"] = loop_->late_inputs;
      summary_["stale_inputs"] = loop_->stale_inputs;
      if (!lockstep_) {  // the realtime loop's timing (LoopStatus), in seconds
        nlohmann::json t;
        t["late_share"] = loop_->steps ? static_cast<double>(loop_->late_inputs) / static_cast<double>(loop_->steps) : 0.0;
        t["input_delay"] = {{"mean", loop_->mean_input_delay}, {"p50", loop_->p50_input_delay},
                            {"p99", loop_->p99_input_delay}, {"max", loop_->max_input_delay}};
        t["wakeup_latency"] = {{"p50", loop_->p50_wakeup_latency}, {"p99", loop_->p99_wakeup_latency},
                               {"max", loop_->max_wakeup_latency}};
        summary_["realtime"] = t;
      } else {  // the plant's round trip y_k out -> u_k in, per step, in seconds
        summary_["lockstep"] = {{"round_trip", {{"mean", loop_->mean_input_delay}, {"p50", loop_->p50_input_delay},
                                                {"p99", loop_->p99_input_delay}, {"max", loop_->max_input_delay}}}};
      }
      if (!bag.empty()) summary_["bag"] = bag;
      if (!not_replayed_.empty()) summary_["live_events_not_replayed"] = not_replayed_;
      summary_["input_faults"] = inputFaultsJson();
      nlohmann::json lost = peer_lost_;
      if (!loop_->lost_peer.empty())
        lost.push_back({{"node", loop_->lost_peer}, {"step", loop_->lost_at},
                        {"t", static_cast<double>(loop_->lost_at) * sim_.Ts},
                        {"by", loop_->lost_peer == "plant" ? "recorder" : "plant"},
                        {"then", lockstep_ || loop_->lost_peer == "plant"
                                     ? "run stopped"
                                     : "the plant held simulation.realtime.on_command_loss"}});
      if (!lost.empty()) summary_["peer_lost"] = lost;
      if (!loop_->stop_reason.empty()) summary_["stop_reason"] = loop_->stop_reason;
      writeSummary();
    } catch (const std::exception& e) {
      ROS_ERROR("%s: %s", pnh_.getNamespace().c_str(), e.what());
      exit_code_ = 1;
    }
  }
  nlohmann::json d;
  d["experiment"] = experiment_;
  d["steps"] = loop_->steps;
  d["diverged"] = loop_->diverged;
  d["trace"] = trace;
  d["summary"] = summary;
  d["bag"] = bag;
  d["bags"] = nlohmann::json::array();
  for (const auto& b : bags_) d["bags"].push_back(b->path());
  d["exit_code"] = exit_code_;
  lock.unlock();
  dropped.clear();
  std_msgs::StringPtr m(new std_msgs::String);
  m->data = d.dump();
  done_pub_.publish(m);
  ROS_INFO("%s: %s: %llu steps%s. trace: %s  summary: %s  bag: %s", pnh_.getNamespace().c_str(), experiment_.c_str(),
           static_cast<unsigned long long>(loop_->steps), loop_->diverged ? " (DIVERGED)" : "",
           trace.empty() ? "-" : trace.c_str(), summary.empty() ? "-" : summary.c_str(),
           bag.empty() ? "-" : bag.c_str());
  if (exit_when_done_) ros::requestShutdown();
}

void RecorderNode::writeSummary() {
  if (summary_.is_null()) return;
  nlohmann::json j = summary_;
  j["bags"] = bagsJson();
  config::writeFileAtomic(out_dir_ + "/summary.json", j.dump(2) + "\n");
}

}  // namespace graph
}  // namespace fel
