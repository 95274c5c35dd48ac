// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/compensator_node.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "feedback_error_learning/FeedforwardCommand.h"
#include "feedback_error_learning/LearningStatus.h"
#include "feedback_error_learning/LiveEvent.h"
#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/io/files.hpp"
#include "feedback_error_learning/config/io/parameter_file.hpp"
#include "feedback_error_learning/config/registry.hpp"
#include "feedback_error_learning/ros/conversions.hpp"
#include "feedback_error_learning/ros/hot_path.hpp"
#include "feedback_error_learning/ros/param_bridge.hpp"

namespace fel {
namespace graph {

namespace msg = feedback_error_learning;

namespace {
const std::string kReferenceTopic = "reference/output", kCommandTopic = "feedback_controller/command";
}  // namespace

CompensatorNode::CompensatorNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  // The compensator's laws may need the whole loop (LawContext), so the experiment is loaded as
  // fel_sim loads it; every error names its key the same way.
  enterWorkingDirectory(nh_);
  const YAML::Node root = readExperiment(nh_, pnh_, "compensator",
                                         {"simulation", "plant", "reference", "feedback_controller", "compensator"});
  config::Experiment ex = config::loadExperiment(root, "");
  const config::ConfigNode r(root, "");
  sim_ = ex.sim;
  opt_ = GraphOptions::parse(r["simulation"], nh_);
  comp_ = std::move(ex.compensator);
  reference_ = ex.reference;
  const config::ConfigNode c = r.has("compensator") ? r["compensator"] : config::ConfigNode(YAML::Node(YAML::NodeType::Map), "compensator");
  parameter_dir_ = config::expandHome(c.get("parameter_dir", (config::rosHome() + "/fel_parameters").c_str()));
  status_decimation_ = c.get("status_decimation", status_decimation_);
  if (status_decimation_ < 1) c["status_decimation"].fail("must be >= 1 [steps]");
  parseCheckpoint(c.optional("checkpoint"));
  std::stable_sort(sim_.events.begin(), sim_.events.end(),
                   [](const ScheduledEvent& a, const ScheduledEvent& b) { return a.t < b.t; });
  n_ = sim_.numSteps();
  // references come at most the window ahead (lockstep); room for catching up (realtime) and for
  // the references a respawned compensator holds until it may join (lockstep)
  refs_.reset(2 * static_cast<size_t>(opt_.reference_window) + 16384);
  fbs_.reset(static_cast<size_t>(opt_.reference_window) + 16);

  {
    const size_t ch = static_cast<size_t>(comp_.numChannels()), in = static_cast<size_t>(comp_.numInputs());
    ff_pool_.warm(kWarmMessages, [ch, in](msg::FeedforwardCommand& f) {
      f.fb_reference.reserve(ch);
      f.fb_reference_dot.reserve(ch);
      f.u_ff.reserve(in);
      f.w.reserve(ch);
    });
  }
  ff_pub_ = pnh_.advertise<msg::FeedforwardCommand>(
      "feedforward", 0, gate_.track("compensator/feedforward", nh_.getNamespace(), opt_.nodes, opt_.extra_consumers),
      ros::SubscriberStatusCallback());
  status_pub_ = pnh_.advertise<msg::LearningStatus>("status", 1, true);
  events_pub_ = pnh_.advertise<msg::LiveEvent>("events", 100, true);
  const auto hints = ros::TransportHints().tcpNoDelay();
  input_.init(nh_, pnh_, "compensator");
  ros::NodeHandle loop_nh = loopHandle(nh_, opt_.loop_thread, loop_);  // the loop topics' callbacks
  ref_sub_ = loop_nh.subscribe("reference/output", 0, &CompensatorNode::onReference, this, hints);
  fb_sub_ = loop_nh.subscribe("feedback_controller/command", 0, &CompensatorNode::onFeedback, this, hints);
  if (opt_.lockstep()) {  // the rejoin handshake (a respawned compensator)
    join_pub_ = pnh_.advertise<std_msgs::UInt64>("join_request", 1, true);
    join_sub_ = nh_.subscribe("feedback_controller/join", 1, &CompensatorNode::onJoin, this);
  }

  ros::NodeHandle srv_nh(pnh_);
  srv_nh.setCallbackQueue(&srv_queue_);
  services_.push_back(srv_nh.advertiseService("set_learning_law", &CompensatorNode::onSetLaw, this));
  services_.push_back(srv_nh.advertiseService("set_learning_enabled", &CompensatorNode::onSetEnabled, this));
  services_.push_back(srv_nh.advertiseService("reset", &CompensatorNode::onReset, this));
  services_.push_back(srv_nh.advertiseService("save_parameters", &CompensatorNode::onSave, this));
  services_.push_back(srv_nh.advertiseService("load_parameters", &CompensatorNode::onLoad, this));
  services_.push_back(srv_nh.advertiseService("list_laws", &CompensatorNode::onListLaws, this));
  ros::NodeHandle tune_nh(pnh_, "learning");
  tune_nh.setCallbackQueue(&srv_queue_);
  tuning_ = std::make_unique<ReconfigureServer>(tune_nh, [this](const std::map<std::string, double>& c) { return onTune(c); });
  tuned_law_ = comp_.activeId();
  tuning_->publish(tuningParams(), "law " + tuned_law_);
  srv_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &srv_queue_);
  srv_spinner_->start();

  diag_ = std::make_unique<diagnostic_updater::Updater>(nh_, pnh_, pnh_.getNamespace());
  diag_->setHardwareID("learning compensator");
  diag_->add("learning", [this](diagnostic_updater::DiagnosticStatusWrapper& st) {
    std::lock_guard<std::mutex> lock(m_);
    const LawStatus s = comp_.active().status();
    if (!started_)
      st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for subscribers: " + gate_.waiting());
    else if (joining_)
      st.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                  "respawned into a running lockstep loop: asked the controller to join (references from step %llu)",
                  join_floor_);
    else if (comp_.guardTripped())
      st.summaryf(diagnostic_msgs::DiagnosticStatus::ERROR,
                  "divergence guard tripped at step %llu (%s): learning frozen, parameters rolled back, u_ff "
                  "at the safe value; set_learning_enabled or reset resumes",
                  comp_.guard().trips().back().step, comp_.guard().cause().c_str());
    else if (!allFinite(s.theta))
      st.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "learned parameters are not finite");
    else
      st.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "%s, learning %s", s.law.c_str(),
                  comp_.learningEnabled() ? "on" : "frozen");
    st.add("law", s.law);
    st.add("gain_type", s.gain_type);
    st.add("configured laws", config::joinNames(comp_.lawIds()));
    st.add("next step", next_);
    st.add("updates", s.updates);
    st.add("|theta|", s.theta.size() ? s.theta.norm() : 0.0);
    st.add("held updates (realtime)", held_updates_);
    st.add("guard trips", comp_.guard().trips().size());
    st.add("checkpoints written", checkpoints_written_);
    st.add("checkpoint file", checkpoint_path_);
    if (!resumed_from_.empty()) {
      st.add("rejoined at step", resumed_at_);
      st.add("resumed from", resumed_from_);
    }
    input_.diagnose(st);
  });
  publishStatus();
  announceLocal(pnh_.getNamespace());  // all subscriptions exist (see PublishGate)
  applyRealtimeOptions(opt_, "compensator", pnh_.getNamespace());  // this thread spins the callbacks
  lane_.start([this] { onLaneWork(); });  // after the realtime setup: keeps its CPUs, runs SCHED_OTHER
  ros::NodeHandle slow_nh(nh_);
  slow_nh.setCallbackQueue(lane_.queue());
  slow_timer_ = slow_nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diag_->force_update(); });
  timer_ = nh_.createWallTimer(ros::WallDuration(0.05), &CompensatorNode::onTimer, this);
  ROS_INFO("%s: laws %s, active %s", pnh_.getNamespace().c_str(), config::joinNames(comp_.lawIds()).c_str(),
           comp_.activeId().c_str());
}

CompensatorNode::~CompensatorNode() {
  slow_timer_.stop();
  lane_.stop();
  if (srv_spinner_) srv_spinner_->stop();
  std::lock_guard<std::mutex> lock(m_);
  if (checkpoint_on_shutdown_ && started_) writeCheckpoint("shutdown");
}

void CompensatorNode::applyEventsThrough(long long step) {
  while (next_event_ < sim_.events.size() && std::llround(sim_.events[next_event_].t / sim_.Ts) <= step) {
    const ScheduledEvent& e = sim_.events[next_event_++];
    switch (e.kind) {  // Simulation::applyEvent's semantics
      case ScheduledEvent::Kind::kPlantParameter:
      case ScheduledEvent::Kind::kControllerParameter: continue;
      case ScheduledEvent::Kind::kLawParameter: comp_.law(e.law).setGain(e.name, e.value); break;
      case ScheduledEvent::Kind::kSwitchLaw: comp_.requestLaw(e.name, e.reset); break;
      case ScheduledEvent::Kind::kLearningEnabled: comp_.setLearningEnabled(e.value != 0.0); break;
      case ScheduledEvent::Kind::kResetLaw: comp_.resetLaw(e.name); break;
    }
    ROS_INFO("%s: step %lld: scheduled event (%s)", pnh_.getNamespace().c_str(),
             std::llround(e.t / sim_.Ts), e.name.c_str());
  }
}

bool CompensatorNode::computeStep(bool publish) {
  const auto* ri = refs_.find(next_);
  if (!ri) return false;
  const unsigned long long k = next_;
  // a periodic status still waiting for the lane describes the steps before this one: it is
  // built now when this step changes what it reports (an event, a request)
  if (status_due_ && (!pending_.empty() || (next_event_ < sim_.events.size() &&
                                            std::llround(sim_.events[next_event_].t / sim_.Ts) <= static_cast<long long>(k))))
    publishStatus();
  // engine step 0: the events of step k (the plant applies its own), then service requests.
  applyEventsThrough(static_cast<long long>(k));
  for (auto& f : pending_) f();
  pending_.clear();
  pending_gains_.clear();
  pending_enabled_ = -1;
  ReferenceSample& s = ref_sample_;  // keeps its storage from step to step
  copyInto((*ri)->r, s.r);
  copyInto((*ri)->r_dot, s.r_dot);
  copyInto((*ri)->r_ddot, s.r_ddot);
  const double t = static_cast<double>(k) * sim_.Ts;
  comp_.inputInto(t, s, in_);
  comp_.outputInto(in_, out_);  // applies a queued law switch first
  if (comp_.activeId() != tuned_law_) {  // the tuning server now describes the new law's gains
    tuned_law_ = comp_.activeId();
    tuning_->publish(tuningParams(), "law " + tuned_law_ + " from step " + std::to_string(k));
  }
  reportGuard();
  if (publish) {
    msg::FeedforwardCommandPtr m = ff_pool_.acquire();  // a reused message: every field is set
    m->header.stamp = stampOf(k, sim_.Ts);
    m->step = k;
    m->law = comp_.activeId();
    copyInto(out_.fb_reference, m->fb_reference);
    copyInto(out_.fb_reference_dot, m->fb_reference_dot);
    copyInto(out_.u_ff, m->u_ff);
    copyInto(in_.w, m->w);
    publishUncounted(ff_pub_, m);
  }
  refs_.eraseBelow(k + 1);
  awaiting_ = true;
  await_k_ = k;
  ++next_;
  return true;
}

void CompensatorNode::update(const msg::FeedbackCommand& fb) {
  LawFeedback& f = fb_;  // keeps its storage from step to step
  copyInto(fb.e, f.e);
  copyInto(fb.u_fb, f.u_fb);
  copyInto(fb.u, f.u);
  copyInto(fb.y, f.y);
  comp_.update(in_, out_, f, sim_.Ts);
  awaiting_ = false;
  reportGuard();
  e2_ += f.e.squaredNorm();
  ufb2_ += f.u_fb.squaredNorm();
  ++window_;
  last_update_ = await_k_;
  if (checkpoint_steps_ && (await_k_ + 1) % checkpoint_steps_ == 0 && !checkpoint_due_) {
    checkpoint_due_ = true;  // written by the lane (onLaneWork): file I/O off the data thread
    lane_.kick();
  }
  if (await_k_ + 1 >= n_) {
    publishStatus();  // the last one at once (the recorder's summary)
  } else if (window_ >= static_cast<unsigned long long>(status_decimation_) && !status_due_) {
    status_due_ = true;  // built and published by the lane (onStatusDue): status() allocates
    lane_.kick();
  }
}

void CompensatorNode::onLaneWork() {
  msg::LearningStatusPtr s;
  Checkpoint c;
  bool write = false;
  {
    std::lock_guard<std::mutex> lock(m_);
    if (status_due_) s = makeStatus();  // (not due: built already, a change came first)
    if (checkpoint_due_) write = snapshotCheckpoint(c);
    checkpoint_due_ = false;
  }
  if (s) status_pub_.publish(s);
  if (write && writeCheckpointFile(c, "periodic")) {
    std::lock_guard<std::mutex> lock(m_);
    ++checkpoints_written_;
  }
}

void CompensatorNode::reportGuard() {
  const auto& trips = comp_.guard().trips();
  if (trips.size() == reported_trips_) return;
  reported_trips_ = trips.size();
  const GuardTrip& t = trips.back();
  ROS_ERROR("%s: step %llu: divergence guard tripped (law %s): %s; learning frozen, parameters rolled back to "
            "the last good checkpoint, u_ff at the law's safe value", pnh_.getNamespace().c_str(), t.step,
            t.law.c_str(), t.cause.c_str());
  publishStatus();  // every trip reaches the recorder's summary
}

void CompensatorNode::publishStatus() { status_pub_.publish(makeStatus()); }

msg::LearningStatusPtr CompensatorNode::makeStatus() {
  status_due_ = false;
  const LawStatus s = comp_.active().status();
  msg::LearningStatusPtr m(new msg::LearningStatus);
  m->header.stamp = stampOf(last_update_, sim_.Ts);
  m->step = last_update_;
  m->law = s.law;
  m->gain_type = s.gain_type;
  m->learning_enabled = comp_.learningEnabled();
  m->updates = s.updates;
  m->theta_rows = static_cast<uint32_t>(s.theta.rows());
  m->theta_cols = static_cast<uint32_t>(s.theta.cols());
  for (int i = 0; i < s.theta.rows(); ++i)
    for (int j = 0; j < s.theta.cols(); ++j) m->theta.push_back(s.theta(i, j));
  m->e_rms = window_ ? std::sqrt(e2_ / static_cast<double>(window_)) : 0.0;
  m->u_fb_rms = window_ ? std::sqrt(ufb2_ / static_cast<double>(window_)) : 0.0;
  m->epsilon_norm = s.epsilon_norm;
  m->theta_norm = s.theta.size() ? s.theta.norm() : 0.0;
  for (const auto& g : comp_.active().gains()) {
    m->gain_names.push_back(g.name);
    m->gains.push_back(g.value);
  }
  m->resumed_from_checkpoint = !resumed_from_.empty();
  m->resumed_at = resumed_at_;
  m->resumed_from = resumed_from_;
  m->guard_tripped = comp_.guardTripped();
  m->guard_cause = comp_.guard().cause();
  m->guard_trips = comp_.guard().trips().size();
  if (!comp_.guard().trips().empty()) {
    m->guard_trip_step = comp_.guard().trips().back().step;
    m->guard_trip_law = comp_.guard().trips().back().law;
  }
  e2_ = ufb2_ = 0.0;
  window_ = 0;
  return m;
}

void CompensatorNode::process() {
  if (!started_) return;
  ros::WallTime trigger;  // when the u_k that this pass's update used came in
  bool timed = false;
  for (;;) {
    if (awaiting_) {
      const auto* fi = fbs_.find(await_k_);
      if (!fi) return;
      timed = fb_at_.find(await_k_, trigger);
      update(**fi);
      fbs_.eraseBelow(await_k_ + 1);
      if (next_ >= n_)
        ROS_INFO("%s: timing compensator: u_k in -> u_ff_{k+1} out: %s", pnh_.getNamespace().c_str(),
                 describeMicros(compute_).c_str());
      continue;
    }
    if (next_ >= n_ || !computeStep(true)) return;
    if (timed) compute_.record((ros::WallTime::now() - trigger).toSec());
    timed = false;
  }
}

unsigned long long CompensatorNode::highestStep(unsigned long long lowest) const {
  const unsigned long long last = n_ ? n_ - 1 : 0;
  if (!opt_.lockstep()) return last;
  return std::min(last, lowest + static_cast<unsigned long long>(opt_.reference_window) + 1);
}

bool CompensatorNode::unstarted() const {
  return next_ == 0 && !awaiting_ && comp_.steps() == 0 && !refs_.has(0);
}

InputFault CompensatorNode::checkReference(const msg::Reference& m) const {
  const int ch = comp_.numChannels();
  for (const auto* v : {&m.r, &m.r_dot, &m.r_ddot}) {
    const InputFault f = checkVector(*v, ch);
    if (f != InputFault::kNone) return f;
  }
  // lockstep, respawned into a running loop: every reference from the first one it gets (the
  // reference runs up to reference_window + 1 ahead of the plant, so this is beyond step 0's
  // window) is held until the join step is known.
  if (opt_.lockstep() && unstarted() && (joining_ || m.step > highestStep(0))) {
    if (m.step >= n_) return InputFault::kFuture;
    if (joining_ && m.step < join_floor_) return InputFault::kOld;
    return refs_.has(m.step) ? InputFault::kDuplicate : InputFault::kNone;
  }
  return checkStep(m.step, next_, highestStep(next_), refs_.has(m.step));
}

InputFault CompensatorNode::checkFeedback(const msg::FeedbackCommand& m) const {
  const int ch = comp_.numChannels(), in = comp_.numInputs();
  for (const auto& v : {std::make_pair(&m.e, ch), std::make_pair(&m.u_fb, in), std::make_pair(&m.u, in),
                        std::make_pair(&m.y, ch)}) {
    const InputFault f = checkVector(*v.first, v.second);
    if (f != InputFault::kNone) return f;
  }
  if (!opt_.lockstep()) return checkStep(m.step, 0, highestStep(0), false);  // older ones: see onFeedback
  // lockstep: the feedback of a step already published and not yet learned from
  const unsigned long long done = comp_.steps();
  if (next_ == 0 || m.step >= next_) return m.step < done ? InputFault::kOld : InputFault::kFuture;
  return checkStep(m.step, done, next_ - 1, fbs_.has(m.step) || (done > 0 && m.step == done - 1));
}

void CompensatorNode::onReference(const ros::MessageEvent<msg::Reference const>& ev) {
  HotPath hot;
  const msg::Reference::ConstPtr m = ev.getConstMessage();
  std::lock_guard<std::mutex> lock(m_);
  if (!input_.admit(ev, kReferenceTopic, "reference", checkReference(*m))) return;
  refs_.put(m->step, m);
  if (opt_.lockstep()) {
    if (!joining_ && unstarted() && m->step > highestStep(0)) {
      joining_ = true;
      join_floor_ = m->step;
      ROS_WARN("%s: the lockstep loop runs without this compensator (its first reference is of step %llu): "
               "asking the feedback controller to join", pnh_.getNamespace().c_str(), join_floor_);
    }
    if (joining_) {
      if (started_ && !join_asked_) {
        std_msgs::UInt64 q;
        q.data = join_floor_;
        join_pub_.publish(q);
        join_asked_ = true;
      }
      return;
    }
    process();
    return;
  }
  if (started_ && !awaiting_ && next_ < n_) {
    computeStep(true);
  }
}

void CompensatorNode::onFeedback(const ros::MessageEvent<msg::FeedbackCommand const>& ev) {
  HotPath hot;
  const msg::FeedbackCommand::ConstPtr m = ev.getConstMessage();
  std::lock_guard<std::mutex> lock(m_);
  // lockstep, respawned into a running loop: the FB-only commands before the join step (they
  // may still come after the controller's answer) are not ours to learn from
  if (opt_.lockstep() && (joining_ || (unstarted() && m->step > 0) || (resumed_at_ > 0 && m->step < resumed_at_)))
    return;
  if (!input_.admit(ev, kCommandTopic, "feedback_controller", checkFeedback(*m))) return;
  if (opt_.lockstep()) {
    fb_at_.mark(m->step, ros::WallTime::now());
    fbs_.put(m->step, m);
    process();
    return;
  }
  // realtime: a loop running without us (nothing computed, no reference of step 0 to start
  // from: respawned into it) is joined at the step after this command's.
  // The references it has start where its subscription connected (the reference publishes
  // ahead of the plant), so it joins at the later of the two.
  unsigned long long first_ref = 0;
  if (started_ && next_ == 0 && !awaiting_ && m->step > 0 && refs_.lowest(first_ref) && first_ref > 0) {
    rejoin(std::max<unsigned long long>(m->step + 1, first_ref));
    if (next_ < n_) computeStep(true);
    return;
  }
  // realtime: the teaching signal of step j; catch up missed steps with it held.
  if (!started_ || !awaiting_ || m->step < await_k_) return;
  const unsigned long long j = m->step;
  for (;;) {
    if (await_k_ != j) ++held_updates_;
    const bool caught_up = await_k_ >= j;
    update(*m);
    if (caught_up || next_ >= n_ || !computeStep(false)) break;
  }
  if (next_ < n_) computeStep(true);
}

void CompensatorNode::onJoin(const std_msgs::UInt64::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(m_);
  const unsigned long long k = m->data;
  // a latched answer to an earlier process's request names a step before our references
  if (!joining_ || !join_asked_ || k < join_floor_ || !refs_.has(k)) return;
  joining_ = false;
  refs_.eraseBelow(k);
  ROS_WARN("%s: the feedback controller lets this compensator join the lockstep loop at step %llu",
           pnh_.getNamespace().c_str(), k);
  rejoin(k);
  process();
}

void CompensatorNode::onTimer(const ros::WallTimerEvent&) {
  {
    std::lock_guard<std::mutex> lock(m_);
    if (!started_ && gate_.open()) {
      started_ = true;
      if (opt_.lockstep()) process();
      else if (!awaiting_) computeStep(true);
    }
    if (started_ && joining_ && !join_asked_) {
      std_msgs::UInt64 q;
      q.data = join_floor_;
      join_pub_.publish(q);
      join_asked_ = true;
    }
  }
}

}  // namespace graph
}  // namespace fel
