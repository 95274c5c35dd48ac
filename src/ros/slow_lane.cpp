// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/slow_lane.hpp"

#include <pthread.h>
#include <ros/ros.h>

#include <chrono>

#include "feedback_error_learning/ros/realtime_setup.hpp"

namespace fel {
namespace graph {

void SlowLane::start(std::function<void()> on_kick) {
  on_kick_ = std::move(on_kick);
  thread_ = std::thread(&SlowLane::run, this);
  std::unique_lock<std::mutex> lock(m_);
  cv_.wait(lock, [this] { return ready_; });
}

void SlowLane::kick() {
  {
    std::lock_guard<std::mutex> lock(m_);
    kicked_ = true;
  }
  cv_.notify_all();
}

void SlowLane::stop() {
  if (!thread_.joinable()) return;
  stop_ = true;
  cv_.notify_all();
  thread_.join();
}

void SlowLane::run() {
  pthread_setname_np(pthread_self(), kThreadName);  // how tests and `top -H` tell it from the loop's threads
  exemptThisThreadFromRealtime();  // keeps the CPU affinity it inherited
  {
    std::lock_guard<std::mutex> lock(m_);
    ready_ = true;
  }
  cv_.notify_all();
  while (!stop_ && ros::ok()) {
    bool kicked = false;
    {  // timers land on the queue (at most 20 ms late: diagnostics are 1 Hz); a kick at once
      std::unique_lock<std::mutex> lock(m_);
      cv_.wait_for(lock, std::chrono::milliseconds(20), [this] { return kicked_ || stop_; });
      kicked = kicked_;
      kicked_ = false;
    }
    if (stop_) break;
    if (kicked && on_kick_) on_kick_();
    queue_.callAvailable(ros::WallDuration());
  }
}

}  // namespace graph
}  // namespace fel
