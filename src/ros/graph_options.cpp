// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/graph_options.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "feedback_error_learning/ros/publish_gate.hpp"

namespace fel {
namespace graph {

bool GraphOptions::has(const std::string& node) const {
  return std::find(nodes.begin(), nodes.end(), node) != nodes.end();
}

GraphOptions GraphOptions::parse(const config::ConfigNode& sim, const ros::NodeHandle& nh) {
  GraphOptions o;
  // The ROS graph is the sampled-data loop (one message per period): continuous time is an
  // offline mode (fel_sim run / random-search --integrator continuous).
  if (sim.has("integrator") && sim["integrator"].asEnum({"sampled", "continuous"}) == "continuous")
    sim["integrator"].fail("continuous runs offline only (fel_sim); the ROS graph runs sampled");
  o.mode = sim.has("mode") ? sim["mode"].asEnum({"lockstep", "realtime"}) : "lockstep";
  if (sim.has("clock_decimation")) {
    o.clock_decimation = sim["clock_decimation"].asInt();
    if (o.clock_decimation < 1 || o.clock_decimation > 1000000)
      sim["clock_decimation"].fail("must be in [1, 1000000] steps (1: /clock every step)");
  }
  const config::ConfigNode ls = sim.optional("lockstep");
  if (ls.defined()) {
    ls.allowKeys({"reference_window", "startup_timeout", "stall_warning", "max_rate", "peer_timeout"});
    o.reference_window = ls.get("reference_window", o.reference_window);
    if (o.reference_window < 1 || o.reference_window > 10000)
      ls["reference_window"].fail("must be in [1, 10000] steps");
    o.startup_timeout = ls.get("startup_timeout", o.startup_timeout);
    if (!(o.startup_timeout > 0)) ls["startup_timeout"].fail("must be > 0 [s]");
    o.stall_warning = ls.get("stall_warning", o.stall_warning);
    if (!(o.stall_warning > 0)) ls["stall_warning"].fail("must be > 0 [s]");
    o.peer_timeout = ls.get("peer_timeout", o.peer_timeout);
    if (!(o.peer_timeout > 0) || !std::isfinite(o.peer_timeout)) ls["peer_timeout"].fail("must be > 0 [s]");
    o.max_rate = ls.get("max_rate", o.max_rate);
    if (!(o.max_rate >= 0) || !std::isfinite(o.max_rate)) ls["max_rate"].fail("must be >= 0 [steps/s]; 0: no limit");
  }
  const config::ConfigNode rt = sim.optional("realtime");
  if (rt.defined()) {
    rt.allowKeys({"compensator_timeout", "command_timeout", "on_command_loss", "reference_window", "priority",
                  "lock_memory", "cpu_affinity"});
    o.compensator_timeout = rt.get("compensator_timeout", o.compensator_timeout);
    if (o.compensator_timeout < 1) rt["compensator_timeout"].fail("must be >= 1 [steps]");
    o.command_timeout = rt.get("command_timeout", o.command_timeout);
    if (o.command_timeout < 1) rt["command_timeout"].fail("must be >= 1 [steps]");
    if (rt.has("on_command_loss")) o.on_command_loss = rt["on_command_loss"].asEnum({"zero", "last"});
    if (o.mode == "realtime") {
      o.reference_window = rt.get("reference_window", o.reference_window);
      if (o.reference_window < 1 || o.reference_window > 10000)
        rt["reference_window"].fail("must be in [1, 10000] steps");
    }
    o.realtime.priority = rt.get("priority", o.realtime.priority);
    if (o.realtime.priority < 0 || o.realtime.priority > 99)
      rt["priority"].fail("must be in [0, 99] (0: SCHED_OTHER, 1..99: SCHED_FIFO)");
    o.realtime.lock_memory = rt.get("lock_memory", o.realtime.lock_memory);
    const config::ConfigNode aff = rt.optional("cpu_affinity");
    if (aff.defined()) {
      if (!aff.isMap()) aff.fail("must map node names to lists of CPUs, e.g. {plant: [1]}");
      aff.allowKeys({"plant", "reference", "feedback_controller", "compensator", "recorder"});
      const int cpus = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
      for (const auto& node : aff.keys()) {
        const config::ConfigNode list = aff[node];
        if (!list.isSequence() || list.size() == 0) list.fail("must be a non-empty list of CPU numbers");
        std::vector<int> v;
        for (size_t i = 0; i < list.size(); ++i) {
          const int c = list.at(i).asInt();
          if (c < 0 || c >= cpus)
            list.at(i).fail("CPU " + std::to_string(c) + " does not exist (this machine has " + std::to_string(cpus) + ")");
          v.push_back(c);
        }
        o.realtime.cpu_affinity[node] = v;
      }
    }
  }
  if (!nh.getParam("graph/nodes", o.nodes))
    o.nodes = {"plant", "reference", "feedback_controller", "compensator", "recorder"};
  nh.param("graph/loop_thread", o.loop_thread, false);
  XmlRpc::XmlRpcValue extra;
  if (nh.getParam("graph/extra_consumers", extra)) {
    const bool list = extra.getType() == XmlRpc::XmlRpcValue::TypeArray;
    for (int i = 0; list && i < extra.size(); ++i) {
      if (extra[i].getType() != XmlRpc::XmlRpcValue::TypeString || static_cast<std::string>(extra[i]).empty())
        throw config::ConfigError("graph/extra_consumers[" + std::to_string(i) + "]", "expected a node name");
      const std::string name = extra[i];
      o.extra_consumers.push_back(name.front() == '/' ? name : fullName(nh.getNamespace(), name));
    }
    if (!list) throw config::ConfigError("graph/extra_consumers", "expected a list of node names");
  }
  return o;
}

std::string applyRealtimeOptions(const GraphOptions& o, const std::string& role, const std::string& who) {
  if (o.lockstep() || !o.realtime.any()) return "";
  RealtimeSetup s = o.realtime;
  if (role == "recorder") s.priority = 0;
  const std::string problem = applyRealtime(s, role, true);
  if (!problem.empty())
    ROS_WARN("%s: simulation.realtime: %s; running with %s", who.c_str(), problem.c_str(), describeRealtime().c_str());
  else
    ROS_INFO("%s: realtime loop thread: %s", who.c_str(), describeRealtime().c_str());
  return problem;
}

}  // namespace graph
}  // namespace fel
