// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/publish_gate.hpp"

#include <algorithm>
#include <map>

namespace fel {
namespace graph {

namespace {
std::mutex& localMutex() {
  static std::mutex m;
  return m;
}
std::set<std::string>& localNodes() {
  static std::set<std::string> s;
  return s;
}
}  // namespace

void announceLocal(const std::string& full_name) {
  std::lock_guard<std::mutex> lock(localMutex());
  localNodes().insert(full_name);
}

bool isLocal(const std::string& full_name) {
  std::lock_guard<std::mutex> lock(localMutex());
  return localNodes().count(full_name) > 0;
}

std::string fullName(const std::string& ns, const std::string& name) {
  return (ns.empty() || ns.back() != '/') ? ns + "/" + name : ns + name;
}

ros::SubscriberStatusCallback PublishGate::track(const std::string& topic, const std::string& ns,
                                                 const std::vector<std::string>& nodes,
                                                 const std::vector<std::string>& extra) {
  static const std::map<std::string, std::vector<std::string>> kConsumers = {
      {"plant/output", {"feedback_controller", "reference", "recorder"}},
      {"reference/output", {"compensator", "recorder"}},
      {"compensator/feedforward", {"feedback_controller", "recorder"}},
      {"feedback_controller/command", {"plant", "compensator", "recorder"}},
  };
  auto p = std::make_shared<Pub>();
  p->topic = topic;
  for (const auto& c : kConsumers.at(topic))
    if (std::find(nodes.begin(), nodes.end(), c) != nodes.end()) p->consumers.push_back(fullName(ns, c));
  for (const auto& c : extra) p->consumers.push_back(c);
  {
    std::lock_guard<std::mutex> lock(m_);
    pubs_.push_back(p);
  }
  return [this, p](const ros::SingleSubscriberPublisher& s) {
    std::lock_guard<std::mutex> lock(m_);
    p->connected.insert(s.getSubscriberName());
  };
}

bool PublishGate::open() {
  std::lock_guard<std::mutex> lock(m_);
  if (open_) return true;
  const std::string self = ros::this_node::getName();
  for (const auto& p : pubs_)
    for (const auto& c : p->consumers)
      if (!(p->connected.count(c) || (isLocal(c) && p->connected.count(self)))) return false;
  open_ = true;
  return true;
}

std::string PublishGate::waiting() {
  std::lock_guard<std::mutex> lock(m_);
  const std::string self = ros::this_node::getName();
  std::string s;
  for (const auto& p : pubs_)
    for (const auto& c : p->consumers)
      if (!(p->connected.count(c) || (isLocal(c) && p->connected.count(self))))
        s += (s.empty() ? "" : "; ") + p->topic + ": waiting for " + c;
  return s.empty() ? "none" : s;
}

}  // namespace graph
}  // namespace fel
