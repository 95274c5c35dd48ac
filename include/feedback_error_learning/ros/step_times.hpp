// SPDX-License-Identifier: BSD-3-Clause
/// @file step_times.hpp
/// Wall-clock times of recent steps' messages (when y_k went out, when u_ff_k came in, ...),
/// kept in a ring of (step, time) slots so that recording one costs no allocation. The nodes
/// use it to measure their share of a step: the plant its round trip y_k out -> u_k in, the
/// controller how long y_k waits for the feedforward and its own compute time, the compensator
/// its time from u_k in to u_ff_{k+1} out (doc/testing.md, "Where a lockstep step goes").
#pragma once

#include <ros/time.h>

#include <string>
#include <utility>
#include <vector>

#include "feedback_error_learning/core/sim/latency_stats.hpp"

namespace fel {
namespace graph {

class StepTimes {
 public:
  /// `slots` must exceed how far ahead of the oldest step still asked for a step can be marked
  /// (the reference window, at most 10 000 steps).
  explicit StepTimes(size_t slots = 16384) : slots_(slots, {~0ULL, ros::WallTime()}) {}
  void mark(unsigned long long step, ros::WallTime t) { slots_[step % slots_.size()] = {step, t}; }
  /// The time marked for `step`, or false if it was not marked (or has been overwritten).
  bool find(unsigned long long step, ros::WallTime& t) const {
    const auto& s = slots_[step % slots_.size()];
    if (s.first != step || s.second.isZero()) return false;
    t = s.second;
    return true;
  }

 private:
  std::vector<std::pair<unsigned long long, ros::WallTime>> slots_;
};

/// "p50 12.6 us, p99 35.5 us, max 210.3 us, mean 14.1 us, n 20000": one latency for a log line.
std::string describeMicros(const LatencyStats& s);

}  // namespace graph
}  // namespace fel
