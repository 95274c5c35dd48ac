// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/compensator_node.hpp"

#include <algorithm>
#include <cmath>

#include "feedback_error_learning/FeedforwardCommand.h"
#include "feedback_error_learning/LearningStatus.h"
#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/io/files.hpp"
#include "feedback_error_learning/config/io/parameter_file.hpp"
#include "feedback_error_learning/ros/conversions.hpp"
#include "feedback_error_learning/ros/param_bridge.hpp"

namespace fel {
namespace graph {

namespace msg = feedback_error_learning;

namespace {
std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}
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
  const config::ConfigNode c = r.has("compensator") ? r["compensator"] : config::ConfigNode(YAML::Node(YAML::NodeType::Map), "compensator");
  parameter_dir_ = config::expandHome(c.get("parameter_dir", "~/.ros/fel_parameters"));
  status_decimation_ = c.get("status_decimation", status_decimation_);
  if (status_decimation_ < 1) c["status_decimation"].fail("must be >= 1 [steps]");
  std::stable_sort(sim_.events.begin(), sim_.events.end(),
                   [](const ScheduledEvent& a, const ScheduledEvent& b) { return a.t < b.t; });
  n_ = sim_.numSteps();

  ff_pub_ = pnh_.advertise<msg::FeedforwardCommand>(
      "feedforward", 0, gate_.track("compensator/feedforward", nh_.getNamespace(), opt_.nodes),
      ros::SubscriberStatusCallback());
  status_pub_ = pnh_.advertise<msg::LearningStatus>("status", 1, true);
  const auto hints = ros::TransportHints().tcpNoDelay();
  ref_sub_ = nh_.subscribe("reference/output", 0, &CompensatorNode::onReference, this, hints);
  fb_sub_ = nh_.subscribe("feedback_controller/command", 0, &CompensatorNode::onFeedback, this, hints);

  ros::NodeHandle srv_nh(pnh_);
  srv_nh.setCallbackQueue(&srv_queue_);
  services_.push_back(srv_nh.advertiseService("set_learning_law", &CompensatorNode::onSetLaw, this));
  services_.push_back(srv_nh.advertiseService("set_learning_enabled", &CompensatorNode::onSetEnabled, this));
  services_.push_back(srv_nh.advertiseService("reset", &CompensatorNode::onReset, this));
  services_.push_back(srv_nh.advertiseService("save_parameters", &CompensatorNode::onSave, this));
  services_.push_back(srv_nh.advertiseService("load_parameters", &CompensatorNode::onLoad, this));
  srv_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &srv_queue_);
  srv_spinner_->start();

  diag_ = std::make_unique<diagnostic_updater::Updater>(nh_, pnh_, pnh_.getNamespace());
  diag_->setHardwareID("learning compensator");
  diag_->add("learning", [this](diagnostic_updater::DiagnosticStatusWrapper& st) {
    std::lock_guard<std::mutex> lock(m_);
    const LawStatus s = comp_.active().status();
    if (!started_)
      st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for subscribers: " + gate_.waiting());
    else if (!allFinite(s.theta))
      st.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "learned parameters are not finite");
    else
      st.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "%s, learning %s", s.law.c_str(),
                  comp_.learningEnabled() ? "on" : "frozen");
    st.add("law", s.law);
    st.add("gain_type", s.gain_type);
    st.add("configured laws", join(comp_.lawIds()));
    st.add("next step", next_);
    st.add("updates", s.updates);
    st.add("|theta|", s.theta.size() ? s.theta.norm() : 0.0);
    st.add("held updates (realtime)", held_updates_);
  });
  publishStatus();
  announceLocal(pnh_.getNamespace());  // all subscriptions exist (see PublishGate)
  applyRealtimeOptions(opt_, "compensator", pnh_.getNamespace());  // this thread spins the callbacks
  timer_ = nh_.createWallTimer(ros::WallDuration(0.05), &CompensatorNode::onTimer, this);
  ROS_INFO("%s: laws %s, active %s", pnh_.getNamespace().c_str(), join(comp_.lawIds()).c_str(),
           comp_.activeId().c_str());
}

CompensatorNode::~CompensatorNode() {
  if (srv_spinner_) srv_spinner_->stop();
}

bool CompensatorNode::computeStep(bool publish) {
  auto ri = refs_.find(next_);
  if (ri == refs_.end()) return false;
  const unsigned long long k = next_;
  // engine step 0: the events of step k (the plant applies its own), then service requests.
  while (next_event_ < sim_.events.size() &&
         std::llround(sim_.events[next_event_].t / sim_.Ts) <= static_cast<long long>(k)) {
    const ScheduledEvent& e = sim_.events[next_event_++];
    switch (e.kind) {  // Simulation::applyEvent's semantics
      case ScheduledEvent::Kind::kPlantParameter: continue;
      case ScheduledEvent::Kind::kSwitchLaw: comp_.requestLaw(e.name, e.reset); break;
      case ScheduledEvent::Kind::kLearningEnabled: comp_.setLearningEnabled(e.value != 0.0); break;
      case ScheduledEvent::Kind::kResetLaw: comp_.law(e.name).reset(); break;
    }
    ROS_INFO("%s: step %llu: scheduled event (%s)", pnh_.getNamespace().c_str(), k, e.name.c_str());
  }
  for (auto& f : pending_) f();
  pending_.clear();
  ReferenceSample s;
  s.r = toVec(ri->second->r);
  s.r_dot = toVec(ri->second->r_dot);
  s.r_ddot = toVec(ri->second->r_ddot);
  const double t = static_cast<double>(k) * sim_.Ts;
  in_ = comp_.input(t, s);
  out_ = comp_.output(in_);  // applies a queued law switch first
  if (publish) {
    msg::FeedforwardCommandPtr m(new msg::FeedforwardCommand);
    m->header.stamp = stampOf(k, sim_.Ts);
    m->step = k;
    m->law = comp_.activeId();
    m->fb_reference = toStd(out_.fb_reference);
    m->fb_reference_dot = toStd(out_.fb_reference_dot);
    m->u_ff = toStd(out_.u_ff);
    m->w = toStd(in_.w);
    ff_pub_.publish(m);
  }
  refs_.erase(refs_.begin(), std::next(ri));
  awaiting_ = true;
  await_k_ = k;
  ++next_;
  return true;
}

void CompensatorNode::update(const msg::FeedbackCommand& fb) {
  const LawFeedback f{toVec(fb.e), toVec(fb.u_fb), toVec(fb.u), toVec(fb.y)};
  comp_.update(in_, out_, f, sim_.Ts);
  awaiting_ = false;
  e2_ += f.e.squaredNorm();
  ufb2_ += f.u_fb.squaredNorm();
  ++window_;
  last_update_ = await_k_;
  if (window_ >= static_cast<unsigned long long>(status_decimation_) || await_k_ + 1 >= n_) publishStatus();
}

void CompensatorNode::publishStatus() {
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
  status_pub_.publish(m);
  e2_ = ufb2_ = 0.0;
  window_ = 0;
}

void CompensatorNode::process() {
  if (!started_) return;
  for (;;) {
    if (awaiting_) {
      auto fi = fbs_.find(await_k_);
      if (fi == fbs_.end()) return;
      update(*fi->second);
      fbs_.erase(fbs_.begin(), std::next(fi));
      continue;
    }
    if (next_ >= n_ || !computeStep(true)) return;
  }
}

void CompensatorNode::onReference(const msg::Reference::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(m_);
  refs_[m->step] = m;
  if (opt_.lockstep()) {
    process();
  } else if (started_ && !awaiting_ && next_ < n_) {
    computeStep(true);
  }
}

void CompensatorNode::onFeedback(const msg::FeedbackCommand::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(m_);
  if (opt_.lockstep()) {
    fbs_[m->step] = m;
    process();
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

void CompensatorNode::onTimer(const ros::WallTimerEvent&) {
  {
    std::lock_guard<std::mutex> lock(m_);
    if (!started_ && gate_.open()) {
      started_ = true;
      if (opt_.lockstep()) process();
      else if (!awaiting_) computeStep(true);
    }
  }
  if (wallPeriodDue(last_diag_, 1.0)) diag_->force_update();
}

// ---------------------------------------------------------------------------------------------
// Services: validated here (service thread, under the lock), applied before the next step.
// ---------------------------------------------------------------------------------------------
bool CompensatorNode::onSetLaw(msg::SetLearningLaw::Request& req, msg::SetLearningLaw::Response& res) {
  std::lock_guard<std::mutex> lock(m_);
  res.active_law = comp_.activeId();
  res.effective_step = next_;
  res.success = false;
  if (!comp_.hasLaw(req.law)) {
    const auto known = config::lawIds();
    if (std::find(known.begin(), known.end(), req.law) == known.end())
      res.message = "unknown law '" + req.law + "' (known: " + join(known) + ")";
    else
      res.message = "law '" + req.law + "' is not configured under compensator.laws (configured: " +
                    join(comp_.lawIds()) + ")";
    return true;
  }
  const std::string gain = comp_.law(req.law).status().gain_type;
  if (!req.gain_type.empty() && req.gain_type != gain) {
    res.message = "law '" + req.law + "' is configured with gain type '" + gain + "'; '" + req.gain_type +
                  "' would need compensator.laws." + req.law + " configured with it (gain types are "
                  "not switched at run time)";
    return true;
  }
  comp_.requestLaw(req.law, req.reset);  // applied by the next output(): between two steps
  res.success = true;
  res.active_law = req.law;
  res.message = "law " + req.law + (req.reset ? " (reset)" : "") + " from step " + std::to_string(next_);
  ROS_INFO("%s: set_learning_law: %s", pnh_.getNamespace().c_str(), res.message.c_str());
  return true;
}

bool CompensatorNode::onSetEnabled(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  std::lock_guard<std::mutex> lock(m_);
  const bool on = req.data;
  pending_.push_back([this, on] { comp_.setLearningEnabled(on); });
  res.success = true;
  res.message = std::string("learning ") + (on ? "enabled" : "frozen") + " from step " + std::to_string(next_);
  return true;
}

bool CompensatorNode::onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(m_);
  const std::string id = comp_.activeId();
  pending_.push_back([this, id] { comp_.law(id).reset(); });
  res.success = true;
  res.message = "law " + id + " reset to its initial parameters at step " + std::to_string(next_);
  return true;
}

bool CompensatorNode::onSave(msg::SaveParameters::Request& req, msg::SaveParameters::Response& res) {
  res.success = false;
  std::string law;
  std::map<std::string, Mat> blocks;
  try {
    config::checkPlainName(req.name, "save_parameters: name");
    {
      std::lock_guard<std::mutex> lock(m_);  // a snapshot between two steps
      law = comp_.activeId();
      blocks = comp_.active().parameters();
    }
    if (blocks.empty()) {
      res.message = "the active law '" + law + "' has no learned parameters to save";
      return true;
    }
    config::makeDirs(parameter_dir_);
    res.path = parameter_dir_ + "/" + req.name;
    config::saveParameters(res.path, law, blocks);  // atomic: temporary file + rename
  } catch (const std::exception& e) {
    res.message = e.what();
    return true;
  }
  res.success = true;
  res.message = "saved " + std::to_string(blocks.size()) + " parameter block(s) of law " + law;
  return true;
}

bool CompensatorNode::onLoad(msg::LoadParameters::Request& req, msg::LoadParameters::Response& res) {
  res.success = false;
  try {
    config::checkPlainName(req.name, "load_parameters: name");
    res.path = parameter_dir_ + "/" + req.name;
    std::string law;
    const auto blocks = config::loadParameters(res.path, &law);
    std::lock_guard<std::mutex> lock(m_);
    if (!comp_.hasLaw(law)) {
      res.message = res.path + ": law '" + law + "' is not configured (configured: " + join(comp_.lawIds()) + ")";
      return true;
    }
    comp_.law(law).clone()->setParameters(blocks);  // validate on a copy: sizes, names
    pending_.push_back([this, law, blocks] { comp_.law(law).setParameters(blocks); });
    res.message = "loaded " + std::to_string(blocks.size()) + " block(s) into law " + law + " from step " +
                  std::to_string(next_);
  } catch (const std::exception& e) {
    res.message = e.what();
    return true;
  }
  res.success = true;
  return true;
}

}  // namespace graph
}  // namespace fel
