// SPDX-License-Identifier: BSD-3-Clause
/// @file input_gate.hpp
/// The ROS side of the input checks every node applies (core/sim/input_check.hpp has the rules):
/// the publisher's identity from the connection header, the refusal counts per topic and cause
/// on /diagnostics and on the latched `~input_faults` (InputFaults, published at every refusal;
/// the recorder copies them into summary.json), and a log line at most once per second per
/// topic. A node calls admit() with the fault its own step window gives; a refused message is
/// dropped and the node goes on with the last good value.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <map>
#include <mutex>
#include <string>

#include "feedback_error_learning/core/sim/input_check.hpp"

namespace fel {
namespace graph {

class InputGate {
 public:
  /// `nh`: the experiment namespace; `pnh`: the node's private handle (advertises ~input_faults);
  /// `node`: its name in summary.json.
  void init(ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& node);

  /// True when the message may be used: `fault` is kNone and it comes from the graph node
  /// `publisher` (relative to the namespace, e.g. "plant") or from this process (nodelets share
  /// the manager's name). Otherwise it is counted (the content's fault first, then
  /// foreign_publisher), logged with a rate limit, and false is returned.
  template <class M>
  bool admit(const ros::MessageEvent<M const>& ev, const std::string& topic, const char* publisher,
             InputFault fault) {
    const std::string& from = ev.getPublisherName();
    if (fault == InputFault::kNone && !fromNode(from, publisher)) fault = InputFault::kForeign;
    return admit(topic, fault, from);
  }
  bool admit(const std::string& topic, InputFault fault, const std::string& from);
  /// callerid `from` is <namespace>/<node> or this process.
  bool fromNode(const std::string& from, const char* node) const;

  unsigned long long refused() const;
  InputCounts counts() const;
  /// Adds "refused <topic>: <cause>" = count to a diagnostics status (and the total).
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& st) const;

 private:
  void publishLocked();
  mutable std::mutex m_;
  std::string ns_, node_, self_;
  InputCounts counts_;
  std::map<std::string, ros::WallTime> last_log_;
  ros::Publisher pub_;
};

}  // namespace graph
}  // namespace fel
