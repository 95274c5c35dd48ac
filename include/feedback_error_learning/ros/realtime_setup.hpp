// SPDX-License-Identifier: BSD-3-Clause
/// @file realtime_setup.hpp
/// What realtime users set on a control process (simulation.realtime.priority, lock_memory,
/// cpu_affinity): SCHED_FIFO for the thread that runs the loop, mlockall for the process, and
/// the CPUs a node's threads may run on. Applied to the calling thread; threads created after it
/// inherit policy, priority and affinity (Linux), so a node applies it before it starts its
/// loop thread and after it started its service spinner (services stay on SCHED_OTHER).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace fel {
namespace graph {

struct RealtimeSetup {
  int priority = 0;                ///< SCHED_FIFO priority 1..99 for the loop threads; 0: SCHED_OTHER
  bool lock_memory = false;        ///< mlockall(MCL_CURRENT | MCL_FUTURE) in each node's process
  std::map<std::string, std::vector<int>> cpu_affinity;  ///< node name -> CPUs; a node not named: any CPU
  bool any() const { return priority > 0 || lock_memory || !cpu_affinity.empty(); }
};

/// Applies `s` for node `node` to the calling thread or, process_wide, to every thread of the
/// process (and mlockall, which is always process-wide). priority 0 leaves the scheduling as it
/// is (so a recorder nodelet does not undo the loop's SCHED_FIFO in a shared manager). Never
/// throws: what the OS refuses (not root, no such CPU) comes back as a sentence for the log and
/// diagnostics, e.g. "SCHED_FIFO 50 refused: Operation not permitted". Empty when all took effect.
std::string applyRealtime(const RealtimeSetup& s, const std::string& node, bool process_wide);

/// Marks the calling thread as slow work that must never run SCHED_FIFO (the recorder's data
/// thread): it is switched to SCHED_OTHER now, and applyRealtime(process_wide) leaves it alone
/// later, so a recorder nodelet in a realtime manager never competes with the loop's threads.
void exemptThisThreadFromRealtime();

/// A one-line description of what the calling thread runs with now ("SCHED_FIFO 50, CPUs 1,
/// memory locked"), read back from the OS.
std::string describeRealtime();

}  // namespace graph
}  // namespace fel
