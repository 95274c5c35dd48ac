// SPDX-License-Identifier: BSD-3-Clause
/// @file publish_gate.hpp
/// The start-up gate that keeps lockstep lossless (DESIGN §4).
#pragma once

#include <ros/ros.h>

#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace fel {
namespace graph {

/// Makes lockstep lossless however the nodes start up: a data topic is published only once
/// each of its consumers (plant/output -> feedback_controller, reference, recorder;
/// reference/output -> compensator, recorder; compensator/feedforward -> feedback_controller,
/// recorder; feedback_controller/command -> plant, compensator, recorder), among the nodes of
/// graph/nodes, can receive it. A message is lost only when sent before a subscriber is there.
/// A consumer in another process counts once its subscriber link is connected (roscpp's
/// subscriber-status callback names it); a consumer in this process (a nodelet in the same
/// manager, whose subscriptions roscpp merges into one link) counts once it has announced
/// itself with announceLocal() and the process has a link. Extra subscribers (rostopic echo, a
/// test) never open the gate early, because consumers are identified by name; a node outside
/// the graph that must not miss a message (an external `rosbag record`) is named in
/// graph/extra_consumers and then counts as a consumer of every loop topic.
class PublishGate {
 public:
  /// The connect callback to pass to advertise() for the publisher of `topic` (a key above)
  /// in namespace `ns`; `extra`: full names of further consumers (GraphOptions::extra_consumers).
  ros::SubscriberStatusCallback track(const std::string& topic, const std::string& ns,
                                      const std::vector<std::string>& nodes,
                                      const std::vector<std::string>& extra);
  /// True once every tracked publisher can reach all its consumers (latches: stays true).
  bool open();
  /// "plant/output: waiting for /fel/recorder" for what is still missing.
  std::string waiting();

 private:
  struct Pub {
    std::string topic;
    std::vector<std::string> consumers;  // full node names
    std::set<std::string> connected;     // subscriber node names seen by the connect callback
  };
  std::mutex m_;
  std::vector<std::shared_ptr<Pub>> pubs_;
  bool open_ = false;
};

/// Records that node `full_name` (e.g. "/fel/recorder") lives in this process and has created
/// all its subscriptions (called at the end of each adapter's constructor).
void announceLocal(const std::string& full_name);
bool isLocal(const std::string& full_name);
/// ns + "/" + name, for ns "/" too.
std::string fullName(const std::string& ns, const std::string& name);

}  // namespace graph
}  // namespace fel
