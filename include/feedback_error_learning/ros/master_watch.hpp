// SPDX-License-Identifier: BSD-3-Clause
/// @file master_watch.hpp
/// Registers a process again with a restarted ROS master.
///
/// roscpp registers a publication, subscription or service with the master once, when it is
/// made; a master that is killed and started again knows nothing of the graph, so `rosnode
/// list` is empty, parameters are gone and no new node (a `rostopic echo`, a respawned
/// compensator) can connect. MasterWatch runs one thread per process (off the data path,
/// SCHED_OTHER) that asks the master for its pid every `period`: while the pid stays the same it
/// keeps a snapshot of what the master says this process has registered (its publications and
/// subscriptions with their types, its services) and of the parameters under the process's
/// namespace (and /use_sim_time); when the pid changes it registers all of them again with the
/// new master, hands the subscriptions the publishers the master returns (as roscpp's own
/// publisherUpdate does), sets the parameters again, and logs one WARN line with the counts.
#pragma once

#include <string>

namespace fel {
namespace graph {

class MasterWatch {
 public:
  /// Starts the process's watch once (later calls do nothing); stopped at process exit.
  static void startOnce(double period_s = 1.0);
};

}  // namespace graph
}  // namespace fel
