// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/plant_node.hpp"

#include <rosgraph_msgs/Clock.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "feedback_error_learning/LiveEvent.h"
#include "feedback_error_learning/LoopStatus.h"
#include "feedback_error_learning/PlantDescription.h"
#include "feedback_error_learning/PlantOutput.h"
#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/ros/conversions.hpp"
#include "feedback_error_learning/ros/hot_path.hpp"
#include "feedback_error_learning/ros/param_bridge.hpp"

namespace fel {
namespace graph {

namespace msg = feedback_error_learning;

namespace {
const std::string kCommandTopic = "feedback_controller/command";
}  // namespace

PlantNode::PlantNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  // 1. Parameters: everything is validated before anything is advertised.
  enterWorkingDirectory(nh_);
  const YAML::Node root = readExperiment(nh_, pnh_, "plant", {"simulation", "plant"});
  const config::ConfigNode r(root, "");
  const config::ConfigNode simn = r["simulation"];
  sim_ = config::makeSimulationParams(simn);
  opt_ = GraphOptions::parse(simn, nh_);
  plant_ = config::makePlant(r["plant"]);
  config::checkEvents(simn, sim_, *plant_);  // as loadExperiment (laws: the compensator's check)
  std::stable_sort(sim_.events.begin(), sim_.events.end(),
                   [](const ScheduledEvent& a, const ScheduledEvent& b) { return a.t < b.t; });
  n_ = sim_.numSteps();
  u_held_ = Vec::Zero(plant_->numInputs());

  const size_t ny = static_cast<size_t>(plant_->numOutputs()), nx = static_cast<size_t>(plant_->numStates());
  out_pool_.warm(kWarmMessages, [ny, nx](msg::PlantOutput& o) {
    o.y.reserve(ny);
    o.y_dot.reserve(ny);
    o.x.reserve(nx);
  });
  clock_pool_.warm(kWarmMessages, [](rosgraph_msgs::Clock&) {});

  // 2. Topics, services, diagnostics.
  out_pub_ = pnh_.advertise<msg::PlantOutput>(
      "output", 0, gate_.track("plant/output", nh_.getNamespace(), opt_.nodes, opt_.extra_consumers),
      ros::SubscriberStatusCallback());
  clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
  status_pub_ = pnh_.advertise<msg::LoopStatus>("loop_status", 1, true);
  events_pub_ = pnh_.advertise<msg::LiveEvent>("events", 100, true);
  description_pub_ = pnh_.advertise<msg::PlantDescription>("description", 1, true);
  input_.init(nh_, pnh_, "plant");
  ros::NodeHandle loop_nh = loopHandle(nh_, opt_.loop_thread, loop_);  // the loop topic's callbacks
  cmd_sub_ = loop_nh.subscribe("feedback_controller/command", 0, &PlantNode::onCommand, this,
                           ros::TransportHints().tcpNoDelay());
  // realtime: the wall clock starts once the controller can answer y_0 (its ~ready, latched)
  controller_ready_ = opt_.lockstep() || !opt_.has("feedback_controller");
  if (!controller_ready_) ready_sub_ = nh_.subscribe("feedback_controller/ready", 1, &PlantNode::onReady, this);
  ros::NodeHandle srv_nh(pnh_);
  srv_nh.setCallbackQueue(&srv_queue_);
  set_param_srv_ = srv_nh.advertiseService("set_parameter", &PlantNode::onSetParameter, this);
  srv_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &srv_queue_);
  srv_spinner_->start();
  diag_ = std::make_unique<diagnostic_updater::Updater>(nh_, pnh_, pnh_.getNamespace());
  diag_->setHardwareID("simulated " + plant_->type() + " plant");
  diag_->add("loop", this, &PlantNode::diagnose);
  t_begin_ = ros::WallTime::now();
  status_pub_.publish(makeStatus());
  publishDescription();
  announceLocal(pnh_.getNamespace());  // all subscriptions exist (see PublishGate)
  rt_problem_ = applyRealtimeOptions(opt_, "plant", pnh_.getNamespace());  // this thread spins the callbacks
  rt_described_ = describeRealtime();  // the realtime loop thread inherits this thread's setup
  lane_.start();  // after the realtime setup: keeps its CPUs, runs SCHED_OTHER
  ros::NodeHandle slow_nh(nh_);
  slow_nh.setCallbackQueue(lane_.queue());
  slow_timer_ = slow_nh.createWallTimer(ros::WallDuration(1.0), &PlantNode::onSlowTimer, this);
  timer_ = nh_.createWallTimer(ros::WallDuration(0.05), &PlantNode::onTimer, this);
  ROS_INFO("%s: %s plant, %llu steps of %g s (%s); waiting for the graph", pnh_.getNamespace().c_str(),
           plant_->type().c_str(), n_, sim_.Ts, opt_.mode.c_str());
}

PlantNode::~PlantNode() {
  stop_ = true;
  if (rt_thread_.joinable()) rt_thread_.join();
  slow_timer_.stop();
  lane_.stop();
  if (srv_spinner_) srv_spinner_->stop();
}

void PlantNode::beginStep() {
  const long long k = static_cast<long long>(k_);
  bool changed = !pending_.empty();
  while (next_event_ < sim_.events.size() && std::llround(sim_.events[next_event_].t / sim_.Ts) <= k) {
    const auto& e = sim_.events[next_event_++];
    if (e.kind != ScheduledEvent::Kind::kPlantParameter) continue;  // the compensator's
    plant_->setParameter(e.name, e.value);
    changed = true;
    ROS_INFO("%s: step %lld: event %s = %g", pnh_.getNamespace().c_str(), k, e.name.c_str(), e.value);
  }
  for (const auto& p : pending_) {
    plant_->setParameter(p.first, p.second);
    ROS_INFO("%s: step %lld: set_parameter %s = %g", pnh_.getNamespace().c_str(), k, p.first.c_str(), p.second);
    msg::LiveEventPtr ev(new msg::LiveEvent);
    ev->header.stamp = stampOf(k_, sim_.Ts);
    ev->step = k_;
    ev->kind = "plant_parameter";
    ev->name = p.first;
    ev->value = p.second;
    ev->source = "set_parameter";
    events_pub_.publish(ev);
  }
  pending_.clear();
  if (changed) publishDescription();
  const ros::Time stamp = stampOf(k_, sim_.Ts);
  msg::PlantOutputPtr o = out_pool_.acquire();  // a reused message: every field is set
  o->header.stamp = stamp;
  o->step = k_;
  plant_->outputInto(y_buf_);
  copyInto(y_buf_, o->y);
  plant_->outputRateInto(y_dot_buf_);
  copyInto(y_dot_buf_, o->y_dot);
  copyInto(plant_->state(), o->x);
  t_step_ = ros::WallTime::now();
  published_.mark(k_, t_step_);
  out_.output = std::move(o);  // published once m_ is released (publishOut)
  // /clock after y_k: y_k is on the critical path, /clock (every node's sim time) is not; and
  // only every simulation.clock_decimation steps (each /clock is one more message per node).
  if (k_ % static_cast<unsigned long long>(opt_.clock_decimation) == 0) {
    rosgraph_msgs::ClockPtr c = clock_pool_.acquire();
    c->clock = stamp;
    out_.clock = std::move(c);
  }
}

PlantNode::Outgoing PlantNode::takeOut() {
  Outgoing o = std::move(out_);
  out_ = Outgoing();
  return o;
}

void PlantNode::publishOut(const Outgoing& o) {
  if (o.output) publishUncounted(out_pub_, o.output);
  if (o.clock) publishUncounted(clock_pub_, o.clock);
  if (o.status) publishUncounted(status_pub_, o.status);
}

bool PlantNode::endStep(const Vec& e, const Vec& u, const Vec& y) {
  if (sim_.diverged(e, u, y)) {  // engine: the step is recorded, nothing stepped
    diverged_ = true;
    diverged_at_ = static_cast<double>(k_) * sim_.Ts;
    ++k_;
    finish(true);
    return false;
  }
  plant_->step(u, sim_.Ts);
  ++k_;
  if (k_ >= n_) {
    finish(false);
    return false;
  }
  if (opt_.lockstep() && opt_.max_rate > 0) {  // paced lockstep: step k not before t_start + k / max_rate
    const std::chrono::duration<double> due(static_cast<double>(k_) / opt_.max_rate);
    std::this_thread::sleep_until(t_paced_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(due));
  }
  beginStep();
  return true;
}

void PlantNode::finish(bool div) {
  finished_ = true;
  out_.status = makeStatus();  // published with the step's messages, after m_ is released
  ROS_INFO("%s: %s after %llu steps (%.2f s wall)", pnh_.getNamespace().c_str(),
           div ? "DIVERGED" : stop_reason_.empty() ? "reached the horizon" : "STOPPED", k_,
           (ros::WallTime::now() - t_begin_).toSec());
  ROS_INFO("%s: timing plant: round trip y_k out -> u_k in: %s", pnh_.getNamespace().c_str(),
           describeMicros(delay_).c_str());
  if (!opt_.lockstep()) {
    std::string first;
    for (std::size_t i = 0; i < first_late_.size() && i < late_; ++i) first += " " + std::to_string(first_late_[i]);
    ROS_INFO("%s: timing plant_late: %llu late inputs of %llu steps, %llu after a wake-up more than Ts/2 late "
             "in the period that sent y_k; %llu whose command came later, %llu whose command never came, %llu of "
             "them before the first command; round trip of the late commands: %s; first late steps:%s",
             pnh_.getNamespace().c_str(), late_, k_, late_after_wake_, stale_, late_ > stale_ ? late_ - stale_ : 0ULL,
             late_at_start_, describeMicros(late_delay_).c_str(), first.c_str());
  }
}

void PlantNode::onCommand(const ros::MessageEvent<msg::FeedbackCommand const>& ev) {
  HotPath hot;
  Outgoing o;
  {
    std::lock_guard<std::mutex> lock(m_);
    handleCommand(ev);
    o = takeOut();  // lockstep: y_{k+1} when the command stepped the plant
  }
  publishOut(o);
}

void PlantNode::handleCommand(const ros::MessageEvent<msg::FeedbackCommand const>& ev) {
  const msg::FeedbackCommand::ConstPtr m = ev.getConstMessage();
  if (!started_ || finished_) return;
  {  // input checks (InputGate): lengths, NaN / Inf, the step, the publisher
    const int ch = plant_->numOutputs(), in = plant_->numInputs();
    InputFault f = checkVector(m->u, in);
    if (f == InputFault::kNone) f = checkVector(m->u_fb, in);
    if (f == InputFault::kNone) f = checkVector(m->e, ch);
    if (f == InputFault::kNone) f = checkVector(m->y, ch);
    // lockstep: only the command of step k; realtime: older ones are late, not faults (stale_)
    const unsigned long long low = opt_.lockstep() ? k_ : 0;
    const bool dup = (opt_.lockstep() && k_ > 0 && m->step == k_ - 1) ||
                     (!opt_.lockstep() && latest_ && latest_->step == m->step);
    if (f == InputFault::kNone) f = checkStep(m->step, low, k_, dup);
    if (!input_.admit(ev, kCommandTopic, "feedback_controller", f)) return;
  }
  ros::WallTime sent;  // delay from y_k out to u_k in, on time or not (lockstep: the step's round trip)
  double delay = -1.0;
  if (published_.find(m->step, sent)) {
    delay = (ros::WallTime::now() - sent).toSec();
    delay_.record(delay);
    ++received_;
  }
  if (!opt_.lockstep()) {  // realtime: keep the latest; the wall-clock thread decides
    if (m->step == k_) {
      latest_ = m;
    } else if (m->step < k_) {
      ++stale_;
      if (delay >= 0.0) late_delay_.record(delay);
    }
    return;
  }
  if (m->step != k_) return;  // not the step we wait for (cannot happen in a lossless graph)
  if (static_cast<int>(m->u.size()) != plant_->numInputs()) {
    ROS_ERROR_THROTTLE(1.0, "%s: command of step %llu has %zu inputs, the plant has %d; ignored",
                       pnh_.getNamespace().c_str(), static_cast<unsigned long long>(m->step), m->u.size(),
                       plant_->numInputs());
    return;
  }
  copyInto(m->e, e_in_);
  copyInto(m->u, u_in_);
  copyInto(m->y, y_in_);
  endStep(e_in_, u_in_, y_in_);
}

void PlantNode::realtimeLoop() {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const auto period = std::chrono::duration<double>(sim_.Ts);
  Vec y_held(plant_->numOutputs());
  const Vec no_e;  // a held step has no e (empty, never resized: e_in_ keeps its storage)
  double sent_woke = 0.0;  // how late the loop woke in the period that sent the y_k now waited for
  for (unsigned long long i = 1; !stop_; ++i) {
    const auto deadline = t0 + std::chrono::duration_cast<clock::duration>(period * static_cast<double>(i));
    std::this_thread::sleep_until(deadline);
    HotPath hot;
    const double woke = std::chrono::duration<double>(clock::now() - deadline).count();
    Outgoing o;
    bool running = true;
    {
      std::lock_guard<std::mutex> lock(m_);
      wake_.record(woke);
      if (finished_ || stop_ || !ros::ok()) return;
      if (latest_ && latest_->step == k_) {
        if (command_lost_)
          ROS_WARN("%s: feedback_controller/command back at step %llu after %llu steps without it",
                   pnh_.getNamespace().c_str(), k_, missing_);
        command_lost_ = false;
        missing_ = 0;
        copyInto(latest_->u, u_held_);
        copyInto(latest_->e, e_in_);
        copyInto(latest_->y, y_in_);
        running = endStep(e_in_, u_held_, y_in_);
      } else {
        ++late_;  // hold the previous input over this period
        if (sent_woke > 0.5 * sim_.Ts) ++late_after_wake_;
        if (received_ == 0) ++late_at_start_;
        if (late_ <= first_late_.size()) first_late_[late_ - 1] = k_;
        if (++missing_ >= static_cast<unsigned long long>(opt_.command_timeout) && !command_lost_ && received_ > 0) {
          command_lost_ = true;  // the controller is silent: hold the safe input until it is back
          if (opt_.on_command_loss == "zero") u_held_.setZero();
          lost_at_ = static_cast<long long>(k_ + 1 - missing_);  // the latest loss
          lost_peer_ = "feedback_controller";
          ROS_WARN("%s: no feedback_controller/command for %llu steps (simulation.realtime.command_timeout) at step "
                   "%llu: holding the %s input (simulation.realtime.on_command_loss) until it is back",
                   pnh_.getNamespace().c_str(), missing_, k_, opt_.on_command_loss.c_str());
        }
        plant_->outputInto(y_held);
        running = endStep(no_e, u_held_, y_held);
      }
      o = takeOut();  // y_{k+1} and /clock, or the final LoopStatus
      sent_woke = woke;
    }
    publishOut(o);  // after m_ is released: the data thread's commands are never held up by it
    if (!running) return;
  }
}

void PlantNode::onReady(const ros::MessageEvent<std_msgs::UInt64 const>& ev) {
  std::lock_guard<std::mutex> lock(m_);
  if (!input_.admit(ev, "feedback_controller/ready", "feedback_controller", InputFault::kNone)) return;
  controller_ready_ = true;
}

void PlantNode::onTimer(const ros::WallTimerEvent&) {
  const ros::WallTime now = ros::WallTime::now();
  Outgoing o;
  {
    std::lock_guard<std::mutex> lock(m_);
    if (!started_) {
      if (gate_.open() && controller_ready_) {
        started_ = true;
        t_begin_ = now;
        t_paced_ = std::chrono::steady_clock::now();
        ROS_INFO("%s: graph connected, starting (%s)", pnh_.getNamespace().c_str(), opt_.mode.c_str());
        beginStep();
        o = takeOut();
        if (!opt_.lockstep()) rt_thread_ = std::thread(&PlantNode::realtimeLoop, this);
      } else if ((now - t_begin_).toSec() > opt_.startup_timeout && exit_code_ == 0) {
        const std::string waiting = gate_.open() ? "feedback_controller/ready: the controller has neither the "
                                                   "feedforward of step 0 nor r_0"
                                                 : gate_.waiting();
        ROS_FATAL("%s: error: the graph did not connect within simulation.lockstep.startup_timeout = %g s "
                  "(%s); check graph/nodes", pnh_.getNamespace().c_str(), opt_.startup_timeout, waiting.c_str());
        exit_code_ = 1;
        ros::requestShutdown();
      }
    }
  }
  {  // lockstep: the controller lost (its command of step k_ missing for 2 x peer_timeout)
    std::lock_guard<std::mutex> lock(m_);
    if (opt_.lockstep() && started_ && !finished_ && (now - t_step_).toSec() > 2.0 * opt_.peer_timeout) {
      lost_peer_ = "feedback_controller";
      lost_at_ = static_cast<long long>(k_);
      char why[256];
      std::snprintf(why, sizeof why,
                    "no feedback_controller/command of step %llu for %.1f s (2 x simulation.lockstep.peer_timeout): "
                    "the feedback controller is lost; run stopped at step %llu of %llu",
                    k_, (now - t_step_).toSec(), k_, n_);
      stop_reason_ = why;
      ROS_ERROR("%s: error: %s (exit code 3)", pnh_.getNamespace().c_str(), why);
      exit_code_ = 3;
      shutdown_at_ = now + ros::WallDuration(5.0);  // time for the recorder to write what it has
      finish(false);
      Outgoing f = takeOut();
      if (f.status) o.status = f.status;
    }
    if (!shutdown_at_.isZero() && now > shutdown_at_) {
      shutdown_at_ = ros::WallTime();
      ros::requestShutdown();
    }
  }
  publishOut(o);
}

void PlantNode::onSlowTimer(const ros::WallTimerEvent&) {
  diag_->force_update();
  msg::LoopStatusPtr s;
  {
    std::lock_guard<std::mutex> lock(m_);
    if (!finished_) s = makeStatus();
  }
  if (s) status_pub_.publish(s);
}

void PlantNode::publishDescription() {
  msg::PlantDescriptionPtr d(new msg::PlantDescription);
  d->header.stamp = stampOf(k_, sim_.Ts);
  d->step = k_;
  d->type = plant_->type();
  d->Ts = sim_.Ts;
  auto fill = [](const std::vector<Channel>& c, std::vector<std::string>& names, std::vector<std::string>& units) {
    for (const auto& ch : c) {
      names.push_back(ch.name);
      units.push_back(ch.unit);
    }
  };
  fill(plant_->outputChannels(), d->output_names, d->output_units);
  fill(plant_->outputChannels(), d->reference_names, d->reference_units);
  fill(plant_->inputChannels(), d->input_names, d->input_units);
  fill(plant_->stateChannels(), d->state_names, d->state_units);
  for (const auto& p : plant_->parameterNames()) {
    d->parameter_names.push_back(p);
    d->parameter_values.push_back(plant_->parameter(p));
  }
  description_pub_.publish(d);
}

msg::LoopStatusPtr PlantNode::makeStatus() const {
  msg::LoopStatusPtr s(new msg::LoopStatus);
  s->header.stamp = stampOf(k_, sim_.Ts);
  s->step = k_;
  s->num_steps = n_;
  s->mode = opt_.mode;
  s->running = started_ && !finished_;
  s->finished = finished_;
  s->diverged = diverged_;
  s->diverged_at = diverged_at_;
  s->steps = k_;
  s->wall_seconds = started_ ? (ros::WallTime::now() - t_begin_).toSec() : 0.0;
  s->late_inputs = late_;
  s->stale_inputs = stale_;
  s->max_input_delay = delay_.max();
  s->mean_input_delay = delay_.mean();
  s->p50_input_delay = delay_.quantile(0.5);
  s->p99_input_delay = delay_.quantile(0.99);
  s->p50_wakeup_latency = wake_.quantile(0.5);
  s->p99_wakeup_latency = wake_.quantile(0.99);
  s->max_wakeup_latency = wake_.max();
  s->lost_peer = lost_peer_;
  s->lost_at = lost_at_;
  s->command_lost = command_lost_;
  s->stop_reason = stop_reason_;
  return s;
}

bool PlantNode::onSetParameter(msg::SetParameter::Request& req, msg::SetParameter::Response& res) {
  std::lock_guard<std::mutex> lock(m_);
  res.value = req.value;
  if (finished_) {
    res.success = false;
    res.message = "the run has finished at step " + std::to_string(k_);
    return true;
  }
  try {  // validate on a copy: an unknown name or a bad value changes nothing
    auto probe = plant_->clone();
    for (const auto& p : pending_) probe->setParameter(p.first, p.second);
    probe->setParameter(req.name, req.value);
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
    try {
      res.value = plant_->parameter(req.name);
    } catch (const std::exception&) {
      res.value = std::nan("");
    }
    return true;
  }
  pending_.emplace_back(req.name, req.value);
  res.effective_step = started_ ? k_ + 1 : k_;
  res.success = true;
  res.message = "plant parameter " + req.name + " = " + numberText(req.value) + " from step " +
                std::to_string(res.effective_step);
  return true;
}

void PlantNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& st) {
  std::lock_guard<std::mutex> lock(m_);
  const double waited = (ros::WallTime::now() - t_step_).toSec();
  if (!started_)
    st.summary(diagnostic_msgs::DiagnosticStatus::WARN,
               "waiting for the graph: " + (gate_.open() ? std::string("feedback_controller/ready") : gate_.waiting()));
  else if (finished_ && !stop_reason_.empty())
    st.summary(diagnostic_msgs::DiagnosticStatus::ERROR, stop_reason_);
  else if (finished_)
    st.summary(diverged_ ? diagnostic_msgs::DiagnosticStatus::ERROR : diagnostic_msgs::DiagnosticStatus::OK,
               diverged_ ? "diverged" : "finished");
  else if (command_lost_)
    st.summaryf(diagnostic_msgs::DiagnosticStatus::ERROR,
                "feedback_controller/command lost since step %lld: holding the %s input "
                "(simulation.realtime.on_command_loss)", lost_at_, opt_.on_command_loss.c_str());
  else if (opt_.lockstep() && waited > opt_.stall_warning)
    st.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "waiting %.1f s for feedback_controller/command of step %llu",
                waited, k_);
  else if (!opt_.lockstep() && late_ > 0)
    st.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "running, %llu late inputs (%.2f %%)", late_,
                100.0 * static_cast<double>(late_) / static_cast<double>(std::max<unsigned long long>(k_, 1)));
  else
    st.summary(diagnostic_msgs::DiagnosticStatus::OK, "running");
  st.add("mode", opt_.mode);
  st.add("step", k_);
  st.add("num_steps", n_);
  st.add("late_inputs", late_);
  st.add("stale_inputs", stale_);
  st.add("late_inputs_after_a_late_wakeup", late_after_wake_);
  if (!lost_peer_.empty()) st.add("lost " + lost_peer_ + " at step", lost_at_);
  st.add("max_input_delay [s]", delay_.max());
  st.add("p99_input_delay [s]", delay_.quantile(0.99));
  st.add("p99_wakeup_latency [s]", wake_.quantile(0.99));
  st.add("max_wakeup_latency [s]", wake_.max());
  if (!opt_.lockstep()) st.add("realtime setup", rt_problem_.empty() ? rt_described_ : rt_problem_);
  input_.diagnose(st);
}

}  // namespace graph
}  // namespace fel
