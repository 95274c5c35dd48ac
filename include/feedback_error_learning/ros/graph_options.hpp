// SPDX-License-Identifier: BSD-3-Clause
/// @file graph_options.hpp
/// Options of the node graph (DESIGN §4): the timing mode and its keys simulation.lockstep.* /
/// simulation.realtime.*, and the launch-level `graph/nodes`, `graph/extra_consumers` and
/// `graph/loop_thread` parameters.
#pragma once

#include <ros/ros.h>

#include <string>
#include <vector>

#include "feedback_error_learning/config/config_node.hpp"
#include "feedback_error_learning/ros/realtime_setup.hpp"

namespace fel {
namespace graph {

/// Options of the node graph, from simulation.mode, simulation.lockstep, simulation.realtime
/// and the launch-level `graph/nodes` parameter.
struct GraphOptions {
  std::string mode = "lockstep";   ///< lockstep | realtime
  int reference_window = 100;      ///< lockstep & realtime: the reference runs this many steps ahead of the plant
  double startup_timeout = 120.0;  ///< [s wall] waiting for the graph's connections before failing
  double stall_warning = 5.0;      ///< [s wall] lockstep: a step waiting longer is reported (WARN)
  /// [steps per wall s] lockstep: at most this fast (0: as fast as the graph goes), so that a
  /// subscriber with a bounded queue (rosbag record: 100 messages) keeps up on a loaded machine.
  double max_rate = 0.0;
  /// simulation.clock_decimation: the plant publishes /clock every this many steps (both modes).
  /// The loop's messages carry their own stamps; /clock only drives ros::Time::now() of the
  /// nodes (the recorder's arrival stamps of non-loop topics, tf lookups), so 1 ms of sim time per
  /// /clock is not needed and each one is a message to every node.
  int clock_decimation = 10;
  /// [s wall] lockstep: a node waiting this long for a peer's message of the current step
  /// gives the peer up: the controller goes on FB only without the compensator's feedforward;
  /// the plant stops (exit 3) without the controller's command after twice this time (the
  /// controller may itself be waiting this long for the compensator).
  double peer_timeout = 10.0;
  int compensator_timeout = 20;    ///< [steps] realtime: no fresh u_ff for this long -> FB only
  int command_timeout = 500;       ///< [steps] realtime: no command for this long -> the plant applies on_command_loss
  std::string on_command_loss = "zero";  ///< realtime: zero | last: the input the plant holds once the command is lost
  RealtimeSetup realtime;          ///< realtime: priority, lock_memory, cpu_affinity (applied in realtime mode only)
  std::vector<std::string> nodes;  ///< graph/nodes: the nodes taking part (for the start-up gate)
  /// graph/extra_consumers: full names of nodes outside the graph (e.g. a `rosbag record`) that
  /// subscribe to all four loop topics; the start-up gate waits for them as for the recorder.
  std::vector<std::string> extra_consumers;
  /// graph/loop_thread: the plant, reference, controller and compensator call their loop-topic callbacks
  /// on the process's one loop thread (loop_queue.hpp; for nodelets in one manager).
  bool loop_thread = false;
  /// @throws config::ConfigError naming simulation.lockstep.<key> / simulation.realtime.<key>,
  ///         or graph/extra_consumers.
  static GraphOptions parse(const config::ConfigNode& simulation, const ros::NodeHandle& nh);
  bool lockstep() const { return mode == "lockstep"; }
  bool has(const std::string& node) const;
};

/// In realtime mode, applies simulation.realtime.{priority, lock_memory, cpu_affinity} for node
/// `role` to the calling thread (the one that will spin the node's callbacks; threads created
/// later inherit it) and logs what it runs with. The recorder gets affinity and lock_memory but
/// never a realtime priority (it is slow work off the loop). Nothing in lockstep mode. A refusal
/// of the OS (not root) is a warning, not an error. Returns the warning text (empty if none).
std::string applyRealtimeOptions(const GraphOptions& o, const std::string& role, const std::string& who);

}  // namespace graph
}  // namespace fel
