// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/loop_queue.hpp"

#include <pthread.h>
#include <ros/ros.h>

#include <mutex>

namespace fel {
namespace graph {

std::shared_ptr<LoopQueue> LoopQueue::acquire() {
  static std::mutex m;
  static std::weak_ptr<LoopQueue> current;
  std::lock_guard<std::mutex> lock(m);
  std::shared_ptr<LoopQueue> q = current.lock();
  if (!q) {
    q.reset(new LoopQueue());
    current = q;
  }
  return q;
}

LoopQueue::LoopQueue() : thread_(&LoopQueue::run, this) {}

LoopQueue::~LoopQueue() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void LoopQueue::run() {
  pthread_setname_np(pthread_self(), kThreadName);
  // callAvailable returns as soon as it has called what is queued, or after the timeout when
  // nothing came: the timeout only bounds how long stop() waits.
  while (!stop_ && ros::ok()) queue_.callAvailable(ros::WallDuration(0.05));
}

ros::NodeHandle loopHandle(const ros::NodeHandle& nh, bool on, std::shared_ptr<LoopQueue>& keep) {
  ros::NodeHandle h(nh);
  if (!on) return h;
  keep = LoopQueue::acquire();
  h.setCallbackQueue(keep->queue());
  return h;
}

}  // namespace graph
}  // namespace fel
