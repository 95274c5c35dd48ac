// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/reference_node.hpp"

#include <algorithm>

#include "feedback_error_learning/Reference.h"
#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/ros/conversions.hpp"
#include "feedback_error_learning/ros/hot_path.hpp"
#include "feedback_error_learning/ros/param_bridge.hpp"

namespace fel {
namespace graph {

namespace msg = feedback_error_learning;

namespace {
const std::string kPlantTopic = "plant/output";
}  // namespace

ReferenceNode::ReferenceNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  enterWorkingDirectory(nh_);
  const YAML::Node root = readExperiment(nh_, pnh_, "reference", {"simulation", "reference"});
  const config::ConfigNode r(root, "");
  sim_ = config::makeSimulationParams(r["simulation"]);
  opt_ = GraphOptions::parse(r["simulation"], nh_);
  reference_ = config::makeReference(r["reference"]);
  n_ = sim_.numSteps();

  const size_t ch = static_cast<size_t>(reference_.size());
  pool_.warm(static_cast<size_t>(opt_.reference_window) + kWarmMessages, [ch](msg::Reference& m) {
    m.r.reserve(ch);
    m.r_dot.reserve(ch);
    m.r_ddot.reserve(ch);
  });
  pub_ = pnh_.advertise<msg::Reference>(
      "output", 0, gate_.track("reference/output", nh_.getNamespace(), opt_.nodes, opt_.extra_consumers),
      ros::SubscriberStatusCallback());
  input_.init(nh_, pnh_, "reference");
  ros::NodeHandle loop_nh = loopHandle(nh_, opt_.loop_thread, loop_);  // y_k on the loop's thread
  plant_sub_ = loop_nh.subscribe("plant/output", 0, &ReferenceNode::onPlant, this, ros::TransportHints().tcpNoDelay());
  diag_ = std::make_unique<diagnostic_updater::Updater>(nh_, pnh_, pnh_.getNamespace());
  diag_->setHardwareID("reference generator");
  diag_->add("reference", [this](diagnostic_updater::DiagnosticStatusWrapper& st) {
    std::lock_guard<std::mutex> lock(m_);
    if (!started_)
      st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for subscribers: " + gate_.waiting());
    else
      st.summary(diagnostic_msgs::DiagnosticStatus::OK, next_ >= n_ ? "horizon published" : "publishing");
    st.add("channels", reference_.size());
    st.add("published up to step", next_);
    st.add("plant step", plant_step_);
    st.add("window [steps]", opt_.reference_window);
    input_.diagnose(st);
  });
  announceLocal(pnh_.getNamespace());  // all subscriptions exist (see PublishGate)
  applyRealtimeOptions(opt_, "reference", pnh_.getNamespace());  // this thread spins the callbacks
  lane_.start();  // after the realtime setup: keeps its CPUs, runs SCHED_OTHER
  ros::NodeHandle slow_nh(nh_);
  slow_nh.setCallbackQueue(lane_.queue());
  slow_timer_ = slow_nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diag_->force_update(); });
  timer_ = nh_.createWallTimer(ros::WallDuration(0.05), &ReferenceNode::onTimer, this);
}

ReferenceNode::~ReferenceNode() {
  slow_timer_.stop();
  lane_.stop();
}

void ReferenceNode::publishUpTo(unsigned long long end) {
  end = std::min(end, n_);
  for (; next_ < end; ++next_) {
    const double t = static_cast<double>(next_) * sim_.Ts;  // exactly the engine's t_k
    reference_.sampleInto(t, sample_);
    msg::ReferencePtr m = pool_.acquire();  // a reused message: every field is set
    m->header.stamp = stampOf(next_, sim_.Ts);
    m->step = next_;
    copyInto(sample_.r, m->r);
    copyInto(sample_.r_dot, m->r_dot);
    copyInto(sample_.r_ddot, m->r_ddot);
    publishUncounted(pub_, m);
  }
}

void ReferenceNode::onPlant(const ros::MessageEvent<msg::PlantOutput const>& ev) {
  HotPath hot;
  const msg::PlantOutput::ConstPtr m = ev.getConstMessage();
  std::lock_guard<std::mutex> lock(m_);
  // The plant's steps come in order, each once, within the horizon.
  const InputFault f = checkStep(m->step, plant_step_, n_ ? n_ - 1 : 0, have_plant_step_ && m->step == plant_step_);
  if (!input_.admit(ev, kPlantTopic, "plant", f)) return;
  have_plant_step_ = true;
  plant_step_ = m->step;
  if (started_) publishUpTo(m->step + 1 + static_cast<unsigned long long>(opt_.reference_window));
}

void ReferenceNode::onTimer(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(m_);
  if (!started_ && gate_.open()) {
    started_ = true;
    publishUpTo(std::max(plant_step_ + 1, 0ULL) + static_cast<unsigned long long>(opt_.reference_window));
  }
}

}  // namespace graph
}  // namespace fel
