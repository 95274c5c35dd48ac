// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/input_gate.hpp"

#include <cstring>

#include "feedback_error_learning/InputFaults.h"

namespace fel {
namespace graph {

void InputGate::init(ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& node) {
  std::lock_guard<std::mutex> lock(m_);
  ns_ = nh.getNamespace();
  if (ns_.empty() || ns_.back() != '/') ns_ += "/";
  node_ = node;
  self_ = ros::this_node::getName();
  pub_ = pnh.advertise<feedback_error_learning::InputFaults>("input_faults", 1, true);
}

bool InputGate::fromNode(const std::string& from, const char* node) const {
  if (from == self_) return true;  // ns_ + node, compared without building it (per message)
  const size_t n = std::strlen(node);
  return from.size() == ns_.size() + n && from.compare(0, ns_.size(), ns_) == 0 &&
         from.compare(ns_.size(), n, node) == 0;
}

bool InputGate::admit(const std::string& topic, InputFault fault, const std::string& from) {
  std::lock_guard<std::mutex> lock(m_);
  if (fault == InputFault::kNone) {
    counts_.accept(topic);
    return true;
  }
  const unsigned long long n = counts_.refuse(topic, fault);
  const ros::WallTime now = ros::WallTime::now();
  ros::WallTime& last = last_log_[topic];
  if (n == 1 || (now - last).toSec() >= 1.0) {
    last = now;
    ROS_WARN("%s: refused a message on %s from %s: %s (%llu of this cause so far, %llu in all); "
             "going on with the last good value", ns_.c_str(), topic.c_str(), from.c_str(), inputFaultName(fault), n,
             counts_.refusedTotal());
  }
  publishLocked();
  return false;
}

unsigned long long InputGate::refused() const {
  std::lock_guard<std::mutex> lock(m_);
  return counts_.refusedTotal();
}

InputCounts InputGate::counts() const {
  std::lock_guard<std::mutex> lock(m_);
  return counts_;
}

void InputGate::diagnose(diagnostic_updater::DiagnosticStatusWrapper& st) const {
  std::lock_guard<std::mutex> lock(m_);
  st.add("refused input messages", counts_.refusedTotal());
  for (const auto& kv : counts_.refusedTable())
    for (int c = 0; c < kNumInputFaults; ++c)
      if (kv.second[static_cast<size_t>(c)])
        st.add("refused " + kv.first + ": " + inputFaultName(static_cast<InputFault>(c)), kv.second[static_cast<size_t>(c)]);
}

void InputGate::publishLocked() {
  if (!pub_) return;
  feedback_error_learning::InputFaultsPtr m(new feedback_error_learning::InputFaults);
  m->node = node_;
  for (const auto& kv : counts_.refusedTable())
    for (int c = 0; c < kNumInputFaults; ++c)
      if (kv.second[static_cast<size_t>(c)]) {
        m->topic.push_back(kv.first);
        m->cause.push_back(inputFaultName(static_cast<InputFault>(c)));
        m->count.push_back(kv.second[static_cast<size_t>(c)]);
      }
  m->total = counts_.refusedTotal();
  pub_.publish(m);
}

}  // namespace graph
}  // namespace fel
