// SPDX-License-Identifier: BSD-3-Clause
/// @file loop_queue.hpp
/// One callback queue and one thread for the loop's data callbacks of every node in a process
/// (launch parameter graph/loop_thread, launch argument loop_thread:=true). Meant for nodelets:
/// with it, the plant's, the reference's, the controller's and the compensator's subscriptions
/// to the loop topics are all called on this one thread, so a message published by one of them
/// is taken off the queue by the thread that published it, after its callback returns, with no
/// wake-up of another thread. In a nodelet manager's own queues every hand-off between two
/// nodelets is two wake-ups (the manager's dispatch thread, then a worker), which is most of a
/// lockstep step's time. The recorder and every timer, service and diagnostics callback stay on
/// their own queues.
///
/// The thread is named kThreadName. It is started by the first node that asks for the queue
/// and stopped when the last one lets its handle go; a node keeps its handle until its
/// subscriptions are gone (declare it before them). It inherits what the process's realtime
/// setup gives the loop's threads (applyRealtime(process_wide) reaches threads that exist).
#pragma once

#include <ros/callback_queue.h>
#include <ros/node_handle.h>

#include <atomic>
#include <memory>
#include <thread>

namespace fel {
namespace graph {

class LoopQueue {
 public:
  static constexpr const char* kThreadName = "fel_loop";
  /// The process's loop queue, started on first use.
  static std::shared_ptr<LoopQueue> acquire();
  ~LoopQueue();
  LoopQueue(const LoopQueue&) = delete;
  LoopQueue& operator=(const LoopQueue&) = delete;
  ros::CallbackQueue* queue() { return &queue_; }

 private:
  LoopQueue();
  void run();
  ros::CallbackQueue queue_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// `nh`, with its callbacks on the process's loop queue if `on` (graph/loop_thread); `keep`
/// then holds the queue for the caller (reset: the caller's own queue, as `nh`).
ros::NodeHandle loopHandle(const ros::NodeHandle& nh, bool on, std::shared_ptr<LoopQueue>& keep);

}  // namespace graph
}  // namespace fel
