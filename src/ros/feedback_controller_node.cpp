// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/feedback_controller_node.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "feedback_error_learning/FeedbackCommand.h"
#include "feedback_error_learning/LiveEvent.h"
#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/ros/conversions.hpp"
#include "feedback_error_learning/ros/hot_path.hpp"
#include "feedback_error_learning/ros/param_bridge.hpp"

namespace fel {
namespace graph {

namespace msg = feedback_error_learning;

namespace {
const std::string kPlantTopic = "plant/output", kFeedforwardTopic = "compensator/feedforward",
                  kReferenceTopic = "reference/output";
}  // namespace

FeedbackControllerNode::FeedbackControllerNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  enterWorkingDirectory(nh_);
  const YAML::Node root =
      readExperiment(nh_, pnh_, "feedback_controller", {"simulation", "plant", "feedback_controller"});
  const config::ConfigNode r(root, "");
  sim_ = config::makeSimulationParams(r["simulation"]);
  opt_ = GraphOptions::parse(r["simulation"], nh_);
  const auto plant = config::makePlant(r["plant"]);
  inputs_ = plant->numInputs();
  channels_ = plant->numOutputs();
  states_ = plant->numStates();
  n_ = sim_.numSteps();
  controller_ = config::makeControllerFor(r["feedback_controller"], sim_.Ts, *plant);
  config::checkEvents(r["simulation"], sim_, *plant, nullptr, controller_.get());
  std::stable_sort(sim_.events.begin(), sim_.events.end(),
                   [](const ScheduledEvent& a, const ScheduledEvent& b) { return a.t < b.t; });

  pub_ = pnh_.advertise<msg::FeedbackCommand>(
      "command", 0, gate_.track("feedback_controller/command", nh_.getNamespace(), opt_.nodes, opt_.extra_consumers),
      ros::SubscriberStatusCallback());
  const auto hints = ros::TransportHints().tcpNoDelay();
  input_.init(nh_, pnh_, "feedback_controller");
  ros::NodeHandle loop_nh = loopHandle(nh_, opt_.loop_thread, loop_);  // the loop topics' callbacks
  plant_sub_ = loop_nh.subscribe("plant/output", 0, &FeedbackControllerNode::onPlant, this, hints);
  ff_sub_ = loop_nh.subscribe("compensator/feedforward", 0, &FeedbackControllerNode::onFeedforward, this, hints);
  // r_k: realtime for the FB-only fallback; lockstep for FB only once the compensator is lost
  ref_sub_ = loop_nh.subscribe("reference/output", 0, &FeedbackControllerNode::onReference, this, hints);
  if (!opt_.lockstep()) ready_pub_ = pnh_.advertise<std_msgs::UInt64>("ready", 1, true);  // the start handshake
  if (opt_.lockstep()) {  // the rejoin handshake of a respawned compensator
    join_pub_ = pnh_.advertise<std_msgs::UInt64>("join", 1, true);
    join_sub_ = nh_.subscribe("compensator/join_request", 1, &FeedbackControllerNode::onJoinRequest, this);
  }
  diag_ = std::make_unique<diagnostic_updater::Updater>(nh_, pnh_, pnh_.getNamespace());
  diag_->setHardwareID("feedback controller " + controller_->type());
  diag_->add("feedback", this, &FeedbackControllerNode::diagnose);
  // the buffers hold at most the reference window ahead of the step computed (checkStepOf)
  const size_t window = static_cast<size_t>(opt_.reference_window) + 16;
  ys_.reset(window);
  ffs_.reset(window);
  refs_.reset(window);
  zero_ff_ = Vec::Zero(inputs_);
  const size_t ch = static_cast<size_t>(channels_), in = static_cast<size_t>(inputs_);
  cmd_pool_.warm(kWarmMessages, [ch, in](msg::FeedbackCommand& c) {
    c.e.reserve(ch);
    c.u_fb.reserve(in);
    c.u.reserve(in);
    c.y.reserve(ch);
  });
  events_pub_ = pnh_.advertise<msg::LiveEvent>("events", 100, true);
  ros::NodeHandle tune_nh(pnh_, "gains");
  tune_nh.setCallbackQueue(&srv_queue_);
  tuning_ = std::make_unique<ReconfigureServer>(tune_nh, [this](const std::map<std::string, double>& c) { return onTune(c); });
  tuning_->publish(tuningParams(), controller_->gains().empty()
                                       ? "controller " + controller_->type() + " has no run-time gains"
                                       : "controller " + controller_->type());
  srv_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &srv_queue_);
  srv_spinner_->start();
  announceLocal(pnh_.getNamespace());  // all subscriptions exist (see PublishGate)
  applyRealtimeOptions(opt_, "feedback_controller", pnh_.getNamespace());  // this thread spins the callbacks
  lane_.start([this] { diag_->force_update(); });  // after the realtime setup: keeps its CPUs, runs SCHED_OTHER
  ros::NodeHandle slow_nh(nh_);
  slow_nh.setCallbackQueue(lane_.queue());
  slow_timer_ = slow_nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diag_->force_update(); });
  timer_ = nh_.createWallTimer(ros::WallDuration(0.05), &FeedbackControllerNode::onTimer, this);
}

void FeedbackControllerNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& st) {
  std::lock_guard<std::mutex> lock(m_);  // the lane's thread: the counters are the data thread's
  if (!started_)
    st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for subscribers: " + gate_.waiting());
  else if (fallback_ && opt_.lockstep() && joining_)
    st.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                "compensator lost at step %llu, rejoining at step %llu: FB only (u_ff = 0, fb_reference = r) "
                "until then, %llu steps so far", lost_at_, join_at_, fallback_steps_);
  else if (fallback_ && opt_.lockstep())
    st.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                "compensator lost at step %llu (no feedforward for simulation.lockstep.peer_timeout = %g s): "
                "FB only (u_ff = 0, fb_reference = r) for %llu steps",
                lost_at_, opt_.peer_timeout, fallback_steps_);
  else if (fallback_)
    st.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                "compensator silent: FB only (u_ff = 0, fb_reference = r) for %llu steps", fallback_steps_);
  else if (rejoins_ && opt_.lockstep())
    st.summaryf(diagnostic_msgs::DiagnosticStatus::OK,
                "running; compensator rejoined at step %llu after FB only from step %llu (%llu FB-only steps)",
                rejoined_at_, lost_at_, fallback_steps_);
  else
    st.summary(diagnostic_msgs::DiagnosticStatus::OK, "running");
  st.add("mode", opt_.mode);
  st.add("steps computed", computed_);
  st.add("late feedforward (realtime)", ff_late_);
  st.add("FB-only steps", fallback_steps_);
  if (opt_.lockstep() && (fallback_ || rejoins_)) st.add("compensator lost at step", lost_at_);
  if (opt_.lockstep() && joining_) st.add("compensator joins at step", join_at_);
  if (opt_.lockstep() && rejoins_) {
    st.add("compensator rejoined at step", rejoined_at_);
    st.add("compensator rejoins", rejoins_);
  }
  input_.diagnose(st);
}

FeedbackControllerNode::~FeedbackControllerNode() {
  slow_timer_.stop();
  lane_.stop();
  if (srv_spinner_) srv_spinner_->stop();
}

std::vector<ReconfigureServer::Param> FeedbackControllerNode::tuningParams() const {
  std::vector<ReconfigureServer::Param> ps;
  for (const auto& g : controller_->gains()) {
    ReconfigureServer::Param p = ReconfigureServer::Param::gain(g);
    for (const auto& pg : pending_)
      if (pg.first == g.name) p.value = pg.second;
    ps.push_back(p);
  }
  return ps;
}

std::pair<std::string, std::vector<ReconfigureServer::Param>> FeedbackControllerNode::onTune(
    const std::map<std::string, double>& changes) {
  std::lock_guard<std::mutex> lock(m_);
  std::string status;
  auto say = [&status](const std::string& s) { status += (status.empty() ? "" : "; ") + s; };
  auto probe = controller_->clone();
  for (const auto& pg : pending_) probe->setGain(pg.first, pg.second);
  for (const auto& kv : changes) {
    if (kv.first == "status") continue;
    double current = std::nan("");
    for (const auto& g : probe->gains())
      if (g.name == kv.first) current = g.value;
    if (current == kv.second) continue;
    try {
      probe->setGain(kv.first, kv.second);
    } catch (const std::exception& e) {
      say("refused " + kv.first + " = " + numberText(kv.second) + ": " + e.what());
      ROS_WARN("%s: gains: refused %s = %g: %s", pnh_.getNamespace().c_str(), kv.first.c_str(), kv.second, e.what());
      continue;
    }
    pending_.emplace_back(kv.first, kv.second);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", kv.second);
    say(kv.first + " = " + buf + " from step " + std::to_string(next_));
  }
  if (status.empty()) status = "no change";
  ROS_INFO("%s: gains: %s", pnh_.getNamespace().c_str(), status.c_str());
  return {status, tuningParams()};
}

void FeedbackControllerNode::compute(const msg::PlantOutput& ym, const Vec& fb_reference, const Vec& fb_reference_dot,
                             const Vec& u_ff, unsigned long long ff_step, bool fallback) {
  // engine step 0: the controller_parameter events of this step (the others are the plant's
  // and the compensator's).
  while (next_event_ < sim_.events.size() &&
         std::llround(sim_.events[next_event_].t / sim_.Ts) <= static_cast<long long>(ym.step)) {
    const ScheduledEvent& e = sim_.events[next_event_++];
    if (e.kind != ScheduledEvent::Kind::kControllerParameter) continue;
    controller_->setGain(e.name, e.value);
    ROS_INFO("%s: step %llu: event %s = %g", pnh_.getNamespace().c_str(),
             static_cast<unsigned long long>(ym.step), e.name.c_str(), e.value);
  }
  if (!pending_.empty()) {  // live tuning, after the scheduled events (as a service request)
    for (const auto& pg : pending_) {
      controller_->setGain(pg.first, pg.second);
      msg::LiveEventPtr ev(new msg::LiveEvent);
      ev->header.stamp = stampOf(ym.step, sim_.Ts);
      ev->step = ym.step;
      ev->kind = "controller_parameter";
      ev->name = pg.first;
      ev->value = pg.second;
      ev->source = "dynamic_reconfigure";
      events_pub_.publish(ev);
    }
    pending_.clear();
    tuning_->publish(tuningParams(), "in force from step " + std::to_string(ym.step));
  }
  copyInto(ym.y, y_buf_);
  copyInto(ym.y_dot, y_dot_buf_);
  ControllerInput& ci = ci_;  // keeps its storage from step to step
  ci.e = fb_reference - y_buf_;
  if (fb_reference_dot.size() == ci.e.size() && y_dot_buf_.size() == ci.e.size()) ci.e_dot = fb_reference_dot - y_dot_buf_;
  else ci.e_dot.resize(0);
  ci.y = y_buf_;   // for controllers that need more than e (disturbance observer), as the engine
  ci.u_ff = u_ff;
  controller_->outputInto(ci, u_fb_);
  u_ = u_fb_ + u_ff;
  msg::FeedbackCommandPtr c = cmd_pool_.acquire();  // a reused message: every field is set
  c->header.stamp = stampOf(ym.step, sim_.Ts);
  c->step = ym.step;
  copyInto(ci.e, c->e);
  copyInto(u_fb_, c->u_fb);
  copyInto(u_, c->u);
  c->y = ym.y;
  c->ff_step = ff_step;
  c->fb_only_fallback = fallback;
  publishUncounted(pub_, c);
  controller_->step(ci);
  ++computed_;
}

void FeedbackControllerNode::process() {
  if (!started_) return;
  for (;;) {
    // lockstep without the compensator: y_k and r_k suffice (up to the step a rejoining one joins at)
    if (fallback_ && opt_.lockstep() && !(joining_ && next_ >= join_at_)) {
      const auto* yi = ys_.find(next_);
      const auto* ri = refs_.find(next_);
      if (!yi || !ri) return;
      copyInto((*ri)->r, fb_ref_);
      empty_.resize(0);
      compute(**yi, fb_ref_, empty_, zero_ff_, next_, true);
      ++fallback_steps_;
      ys_.erase(next_);
      refs_.eraseBelow(next_ + 1);
      ffs_.eraseBelow(next_ + 1);  // a rejoining compensator's come from join_at_
      ++next_;
      last_progress_ = ros::WallTime::now();
      continue;
    }
    const auto* yi = ys_.find(next_);
    const auto* fi = ffs_.find(next_);
    if (!yi || !fi) return;
    const auto& ff = **fi;
    if (fallback_) {  // lockstep: the feedforward of the join step came, the compensator is back
      fallback_ = joining_ = false;
      rejoined_at_ = next_;
      ++rejoins_;
      ROS_WARN("%s: compensator rejoined at step %llu: feedforward back in the loop after FB only from step %llu "
               "(%llu FB-only steps)", pnh_.getNamespace().c_str(), next_, lost_at_, next_ - lost_at_);
      lane_.kick();  // diagnostics at once, on the lane (diagnose() takes m_, held here)
    }
    ros::WallTime ty, tf;
    const bool timed = y_at_.find(next_, ty) && ff_at_.find(next_, tf);
    copyInto(ff.fb_reference, fb_ref_);
    copyInto(ff.fb_reference_dot, fb_ref_dot_);
    copyInto(ff.u_ff, u_ff_);
    compute(**yi, fb_ref_, fb_ref_dot_, u_ff_, ff.step, false);
    if (timed) {  // u_k is out: the step's wait and compute, from the later of its two inputs
      (tf > ty ? ff_after_y_ : y_after_ff_).record(std::abs((tf - ty).toSec()));
      compute_.record((ros::WallTime::now() - std::max(ty, tf)).toSec());
    }
    ys_.erase(next_);
    ffs_.erase(next_);
    refs_.eraseBelow(next_ + 1);  // r_k is needed only without the compensator
    ++next_;
    last_progress_ = ros::WallTime::now();
    if (next_ == n_)
      ROS_INFO("%s: timing feedback_controller: u_ff_k after y_k: %s; y_k after u_ff_k: %s; compute (later input "
               "in -> u_k out): %s", pnh_.getNamespace().c_str(), describeMicros(ff_after_y_).c_str(),
               describeMicros(y_after_ff_).c_str(), describeMicros(compute_).c_str());
  }
}

InputFault FeedbackControllerNode::checkStepOf(unsigned long long step, bool buffered) const {
  const unsigned long long last = n_ ? n_ - 1 : 0;
  if (!opt_.lockstep()) return checkStep(step, 0, last, false);
  // lockstep: y_k and the feedforward of step k come at most the reference window ahead
  return checkStep(step, next_, std::min(last, next_ + static_cast<unsigned long long>(opt_.reference_window)),
                   buffered || (next_ > 0 && step == next_ - 1));
}

void FeedbackControllerNode::onPlant(const ros::MessageEvent<msg::PlantOutput const>& ev) {
  HotPath hot;
  const msg::PlantOutput::ConstPtr m = ev.getConstMessage();
  std::lock_guard<std::mutex> lock(m_);
  InputFault f = checkVector(m->y, channels_);
  if (f == InputFault::kNone) f = checkVector(m->y_dot, channels_, true);
  if (f == InputFault::kNone) f = checkVector(m->x, states_, true);
  if (f == InputFault::kNone) f = checkStepOf(m->step, ys_.has(m->step));
  if (!input_.admit(ev, kPlantTopic, "plant", f)) return;
  if (opt_.lockstep()) {
    y_at_.mark(m->step, ros::WallTime::now());
    ys_.put(m->step, m);
    process();
    return;
  }
  if (!started_) {  // realtime: the first y_k may come before the timer (every 50 ms) saw the gate open;
    if (!gate_.open()) return;  // each one dropped is a late step of the plant at the start
    started_ = true;
    last_progress_ = ros::WallTime::now();
  }
  // realtime: the latest feedforward held; FB only when the compensator fell silent.
  // fresh: not older than compensator_timeout steps, and not of a later step (a compensator
  // rejoining a running loop starts where its references start, ahead of the plant)
  const bool fresh = latest_ff_ && latest_ff_->step <= m->step &&
                     m->step <= latest_ff_->step + static_cast<unsigned long long>(opt_.compensator_timeout);
  if (fresh) {
    if (latest_ff_->step != m->step) ++ff_late_;
    if (fallback_) ROS_WARN("%s: compensator back at step %llu", pnh_.getNamespace().c_str(),
                            static_cast<unsigned long long>(m->step));
    fallback_ = false;
    copyInto(latest_ff_->fb_reference, fb_ref_);
    copyInto(latest_ff_->fb_reference_dot, fb_ref_dot_);
    copyInto(latest_ff_->u_ff, u_ff_);
    compute(*m, fb_ref_, fb_ref_dot_, u_ff_, latest_ff_->step, false);
  } else {
    unsigned long long rk = 0;
    if (!refs_.atOrBefore(m->step, rk)) return;  // no reference yet: nothing sensible to track
    if (!fallback_) ROS_WARN("%s: compensator silent for %d steps at step %llu: FB only (u_ff = 0, fb_reference = r)",
                             pnh_.getNamespace().c_str(), opt_.compensator_timeout,
                             static_cast<unsigned long long>(m->step));
    fallback_ = true;
    ++fallback_steps_;
    copyInto((*refs_.find(rk))->r, fb_ref_);
    empty_.resize(0);
    compute(*m, fb_ref_, empty_, zero_ff_, latest_ff_ ? latest_ff_->step : 0, true);
  }
  refs_.eraseBelow(m->step);
}

void FeedbackControllerNode::onFeedforward(const ros::MessageEvent<msg::FeedforwardCommand const>& ev) {
  HotPath hot;
  const msg::FeedforwardCommand::ConstPtr m = ev.getConstMessage();
  std::lock_guard<std::mutex> lock(m_);
  InputFault f = checkVector(m->fb_reference, channels_);
  if (f == InputFault::kNone) f = checkVector(m->fb_reference_dot, channels_, true);
  if (f == InputFault::kNone) f = checkVector(m->u_ff, inputs_);
  if (f == InputFault::kNone) f = checkVector(m->w, channels_, true);
  if (f == InputFault::kNone) {  // the join step's may come before the FB-only steps up to it are done
    const bool join_step = opt_.lockstep() && joining_ && m->step == join_at_ && m->step >= next_;
    f = join_step ? (ffs_.has(m->step) ? InputFault::kDuplicate : InputFault::kNone)
                  : checkStepOf(m->step, ffs_.has(m->step));
  }
  if (!input_.admit(ev, kFeedforwardTopic, "compensator", f)) return;
  if (opt_.lockstep()) {
    ff_at_.mark(m->step, ros::WallTime::now());
    ffs_.put(m->step, m);
    process();
  } else if (!latest_ff_ || m->step > latest_ff_->step) {
    latest_ff_ = m;
    announceReady();
  }
}

void FeedbackControllerNode::announceReady() {
  if (ready_sent_ || opt_.lockstep() || !gate_.open()) return;
  // y_0 is answered with the feedforward of step 0 or, without a compensator in the graph, r_0
  // (onPlant); a feedforward of a later step means a loop already running (a restart).
  unsigned long long rk = 0;
  const bool can = opt_.has("compensator") ? latest_ff_ != nullptr : refs_.atOrBefore(0, rk);
  if (!can) return;
  std_msgs::UInt64 r;
  r.data = 0;
  ready_pub_.publish(r);  // latched, once
  ready_sent_ = true;
  ROS_INFO("%s: ready: y_0 can be answered (the plant's realtime clock may start)", pnh_.getNamespace().c_str());
}

void FeedbackControllerNode::onReference(const ros::MessageEvent<msg::Reference const>& ev) {
  HotPath hot;
  const msg::Reference::ConstPtr m = ev.getConstMessage();
  std::lock_guard<std::mutex> lock(m_);  // refs_ is read by onPlant (nodelets: another worker thread)
  if (opt_.lockstep()) {  // the same checks as the compensator's: the step within the window
    InputFault f = checkVector(m->r, channels_);
    if (f == InputFault::kNone) f = checkStepOf(m->step, refs_.has(m->step));
    if (!input_.admit(ev, kReferenceTopic, "reference", f)) return;
    refs_.put(m->step, m);
    if (fallback_) process();
    return;
  }
  InputFault f = checkVector(m->r, channels_);
  if (f == InputFault::kNone) f = checkStep(m->step, 0, n_ ? n_ - 1 : 0, refs_.has(m->step));
  if (!input_.admit(ev, kReferenceTopic, "reference", f)) return;
  refs_.put(m->step, m);
  announceReady();
}

void FeedbackControllerNode::onJoinRequest(const ros::MessageEvent<std_msgs::UInt64 const>& ev) {
  // A compensator respawned into this lockstep loop: it holds the references from step
  // `first` on. It joins at the next step the controller has not computed, or at `first` when
  // that is later; the steps before it stay FB only.
  const unsigned long long first = ev.getConstMessage()->data;
  std::lock_guard<std::mutex> lock(m_);
  if (!input_.admit(ev, "compensator/join_request", "compensator",
                    first >= n_ ? InputFault::kFuture : InputFault::kNone))
    return;
  const unsigned long long k = std::max(next_, first);
  if (k >= n_) return;
  if (!fallback_) {  // a new compensator process: the old one is gone (ROS shut it down, or it died)
    fallback_ = true;
    lost_at_ = next_;
    ROS_WARN("%s: a new compensator process announced itself at step %llu before peer_timeout ran out: the old "
             "one is lost, FB only (u_ff = 0, fb_reference = r) from step %llu", pnh_.getNamespace().c_str(), next_,
             next_);
  }
  joining_ = true;
  join_at_ = k;
  ffs_.eraseFrom(k);  // the old process's: only the new one's from step k
  std_msgs::UInt64 a;
  a.data = k;
  join_pub_.publish(a);
  ROS_WARN("%s: a respawned compensator asks to rejoin (its references from step %llu); the controller is at step "
           "%llu: it joins at step %llu (FB only until then, then y_%llu waits at most peer_timeout = %g s for its "
           "feedforward)", pnh_.getNamespace().c_str(), first, next_, k, k, opt_.peer_timeout);
  process();  // the FB-only steps up to k that are ready
  lane_.kick();  // diagnostics at once, on the lane (diagnose() takes m_, held here)
}

void FeedbackControllerNode::onTimer(const ros::WallTimerEvent&) {
  if (!started_ && gate_.open()) {
    std::lock_guard<std::mutex> lock(m_);
    started_ = true;
    last_progress_ = ros::WallTime::now();
    process();
  }
  if (!opt_.lockstep()) {  // the inputs may all have come before the gate opened
    std::lock_guard<std::mutex> lock(m_);
    announceReady();
  }
  if (started_ && opt_.lockstep() && !fallback_) {  // the compensator lost: y_k waits for a feedforward that never comes
    std::lock_guard<std::mutex> lock(m_);
    const double waited = (ros::WallTime::now() - last_progress_).toSec();
    if (ys_.has(next_) && !ffs_.has(next_) && waited > opt_.peer_timeout) {
      fallback_ = true;
      lost_at_ = next_;
      ROS_WARN("%s: no feedforward of step %llu from the compensator for %.1f s "
               "(simulation.lockstep.peer_timeout = %g s): compensator lost, FB only (u_ff = 0, fb_reference = r) "
               "from step %llu to the end of the run",
               pnh_.getNamespace().c_str(), next_, waited, opt_.peer_timeout, next_);
      process();
      lane_.kick();  // diagnostics at once, on the lane
    }
  }
  if (started_ && opt_.lockstep() && fallback_ && joining_) {  // the join step waits a bounded time
    std::lock_guard<std::mutex> lock(m_);
    const double waited = (ros::WallTime::now() - last_progress_).toSec();
    if (next_ == join_at_ && ys_.has(next_) && !ffs_.has(next_) && waited > opt_.peer_timeout) {
      joining_ = false;
      ROS_WARN("%s: no feedforward of the join step %llu from the rejoining compensator for %.1f s "
               "(simulation.lockstep.peer_timeout = %g s): FB only goes on", pnh_.getNamespace().c_str(), next_,
               waited, opt_.peer_timeout);
      process();
      lane_.kick();  // diagnostics at once, on the lane
    }
  }
}

}  // namespace graph
}  // namespace fel
