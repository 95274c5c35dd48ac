// SPDX-License-Identifier: BSD-3-Clause
/// @file slow_lane.hpp
/// A node's second thread for work off the per-step path: the 1 Hz diagnostics, status
/// messages that are not per step, and whatever the data thread hands over with kick(). It
/// spins its own ros::CallbackQueue (timers created on a NodeHandle with queue()), runs
/// SCHED_OTHER always (exemptThisThreadFromRealtime: simulation.realtime.priority never
/// reaches it, while it keeps the node's simulation.realtime.cpu_affinity, inherited from the
/// thread that starts it after applyRealtimeOptions), so diagnostics never delay a step of the
/// loop. The thread is named kThreadName.
#pragma once

#include <ros/callback_queue.h>

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace fel {
namespace graph {

class SlowLane {
 public:
  static constexpr const char* kThreadName = "fel_slow_lane";
  SlowLane() = default;
  ~SlowLane() { stop(); }
  SlowLane(const SlowLane&) = delete;
  SlowLane& operator=(const SlowLane&) = delete;
  ros::CallbackQueue* queue() { return &queue_; }
  /// Starts the thread; returns once it runs SCHED_OTHER and is exempt from the realtime
  /// setup (call it after applyRealtimeOptions). `on_kick` runs on the lane after kick().
  void start(std::function<void()> on_kick = {});
  /// From any thread, allocation-free: wakes the lane to run on_kick once.
  void kick();
  void stop();

 private:
  void run();
  ros::CallbackQueue queue_;
  std::function<void()> on_kick_;
  std::thread thread_;
  std::mutex m_;
  std::condition_variable cv_;
  bool kicked_ = false, ready_ = false;
  std::atomic<bool> stop_{false};
};

}  // namespace graph
}  // namespace fel
