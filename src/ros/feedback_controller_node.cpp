// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/feedback_controller_node.hpp"

#include "feedback_error_learning/FeedbackCommand.h"
#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/ros/conversions.hpp"
#include "feedback_error_learning/ros/param_bridge.hpp"

namespace fel {
namespace graph {

namespace msg = feedback_error_learning;

FeedbackControllerNode::FeedbackControllerNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  enterWorkingDirectory(nh_);
  const YAML::Node root =
      readExperiment(nh_, pnh_, "feedback_controller", {"simulation", "plant", "feedback_controller"});
  const config::ConfigNode r(root, "");
  sim_ = config::makeSimulationParams(r["simulation"]);
  opt_ = GraphOptions::parse(r["simulation"], nh_);
  const auto plant = config::makePlant(r["plant"]);
  inputs_ = plant->numInputs();
  controller_ = config::makeControllerFor(r["feedback_controller"], sim_.Ts, *plant);

  pub_ = pnh_.advertise<msg::FeedbackCommand>(
      "command", 0, gate_.track("feedback_controller/command", nh_.getNamespace(), opt_.nodes),
      ros::SubscriberStatusCallback());
  const auto hints = ros::TransportHints().tcpNoDelay();
  plant_sub_ = nh_.subscribe("plant/output", 0, &FeedbackControllerNode::onPlant, this, hints);
  ff_sub_ = nh_.subscribe("compensator/feedforward", 0, &FeedbackControllerNode::onFeedforward, this, hints);
  if (!opt_.lockstep())
    ref_sub_ = nh_.subscribe("reference/output", 0, &FeedbackControllerNode::onReference, this, hints);
  diag_ = std::make_unique<diagnostic_updater::Updater>(nh_, pnh_, pnh_.getNamespace());
  diag_->setHardwareID("feedback controller " + controller_->type());
  diag_->add("feedback", [this](diagnostic_updater::DiagnosticStatusWrapper& st) {
    if (!started_)
      st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for subscribers: " + gate_.waiting());
    else if (fallback_)
      st.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                  "compensator silent: FB only (u_ff = 0, fb_reference = r) for %llu steps", fallback_steps_);
    else
      st.summary(diagnostic_msgs::DiagnosticStatus::OK, "running");
    st.add("mode", opt_.mode);
    st.add("steps computed", computed_);
    st.add("late feedforward (realtime)", ff_late_);
    st.add("FB-only steps (realtime)", fallback_steps_);
  });
  announceLocal(pnh_.getNamespace());  // all subscriptions exist (see PublishGate)
  applyRealtimeOptions(opt_, "feedback_controller", pnh_.getNamespace());  // this thread spins the callbacks
  timer_ = nh_.createWallTimer(ros::WallDuration(0.05), &FeedbackControllerNode::onTimer, this);
}

void FeedbackControllerNode::compute(const msg::PlantOutput& ym, const Vec& fb_reference, const Vec& fb_reference_dot,
                             const Vec& u_ff, unsigned long long ff_step, bool fallback) {
  const Vec y = toVec(ym.y), y_dot = toVec(ym.y_dot);
  ControllerInput ci;
  ci.e = fb_reference - y;
  if (fb_reference_dot.size() == ci.e.size() && y_dot.size() == ci.e.size()) ci.e_dot = fb_reference_dot - y_dot;
  ci.y = y;        // for controllers that need more than e (disturbance observer), as the engine
  ci.u_ff = u_ff;
  const Vec u_fb = controller_->output(ci);
  const Vec u = u_fb + u_ff;
  msg::FeedbackCommandPtr c(new msg::FeedbackCommand);
  c->header.stamp = stampOf(ym.step, sim_.Ts);
  c->step = ym.step;
  c->e = toStd(ci.e);
  c->u_fb = toStd(u_fb);
  c->u = toStd(u);
  c->y = ym.y;
  c->ff_step = ff_step;
  c->fb_only_fallback = fallback;
  pub_.publish(c);
  controller_->step(ci);
  ++computed_;
}

void FeedbackControllerNode::process() {
  if (!started_) return;
  for (;;) {
    auto yi = ys_.find(next_);
    auto fi = ffs_.find(next_);
    if (yi == ys_.end() || fi == ffs_.end()) return;
    const auto& ff = *fi->second;
    compute(*yi->second, toVec(ff.fb_reference), toVec(ff.fb_reference_dot), toVec(ff.u_ff), ff.step, false);
    ys_.erase(yi);
    ffs_.erase(fi);
    ++next_;
  }
}

void FeedbackControllerNode::onPlant(const msg::PlantOutput::ConstPtr& m) {
  if (opt_.lockstep()) {
    ys_[m->step] = m;
    process();
    return;
  }
  if (!started_) return;
  // realtime: the latest feedforward held; FB only when the compensator fell silent.
  const bool fresh = latest_ff_ && m->step <= latest_ff_->step + static_cast<unsigned long long>(opt_.compensator_timeout);
  if (fresh) {
    if (latest_ff_->step != m->step) ++ff_late_;
    if (fallback_) ROS_WARN("%s: compensator back at step %llu", pnh_.getNamespace().c_str(),
                            static_cast<unsigned long long>(m->step));
    fallback_ = false;
    compute(*m, toVec(latest_ff_->fb_reference), toVec(latest_ff_->fb_reference_dot), toVec(latest_ff_->u_ff),
            latest_ff_->step, false);
  } else {
    auto ri = refs_.upper_bound(m->step);
    if (ri == refs_.begin()) return;  // no reference yet: nothing sensible to track
    --ri;
    if (!fallback_) ROS_WARN("%s: compensator silent for %d steps at step %llu: FB only (u_ff = 0, fb_reference = r)",
                             pnh_.getNamespace().c_str(), opt_.compensator_timeout,
                             static_cast<unsigned long long>(m->step));
    fallback_ = true;
    ++fallback_steps_;
    compute(*m, toVec(ri->second->r), Vec(), Vec::Zero(inputs_), latest_ff_ ? latest_ff_->step : 0, true);
  }
  refs_.erase(refs_.begin(), refs_.lower_bound(m->step));
}

void FeedbackControllerNode::onFeedforward(const msg::FeedforwardCommand::ConstPtr& m) {
  if (opt_.lockstep()) {
    ffs_[m->step] = m;
    process();
  } else if (!latest_ff_ || m->step > latest_ff_->step) {
    latest_ff_ = m;
  }
}

void FeedbackControllerNode::onReference(const msg::Reference::ConstPtr& m) { refs_[m->step] = m; }

void FeedbackControllerNode::onTimer(const ros::WallTimerEvent&) {
  if (!started_ && gate_.open()) {
    started_ = true;
    process();
  }
  if (wallPeriodDue(last_diag_, 1.0)) diag_->force_update();
}

}  // namespace graph
}  // namespace fel
