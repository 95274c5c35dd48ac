// SPDX-License-Identifier: BSD-3-Clause
// The raw roscpp round trip between two processes (not a test): the floor a lockstep graph's two
// hops per step (y_k out, u_k back) cannot go below. `bench_ping_pong pong` echoes
// /bench/ping to /bench/pong; `bench_ping_pong ping [N=20000]` sends a Float64MultiArray of 8
// doubles, waits for its echo, N times after 1000 warm-up rounds, over TCP with TCP_NODELAY
// (as the graph's data topics), and prints the mean, p50, p99 and max round trip in us.
#include <ros/ros.h>
#include <std_msgs/Float64MultiArray.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <numeric>
#include <string>
#include <vector>

namespace {

void pong(ros::NodeHandle& nh) {
  ros::Publisher pub = nh.advertise<std_msgs::Float64MultiArray>("/bench/pong", 1);
  ros::Subscriber sub = nh.subscribe<std_msgs::Float64MultiArray>(
      "/bench/ping", 1, [&pub](const std_msgs::Float64MultiArray::ConstPtr& m) { pub.publish(m); },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::spin();
}

int ping(ros::NodeHandle& nh, int n) {
  std::mutex mu;
  std::condition_variable cv;
  double got = -1;
  ros::Publisher pub = nh.advertise<std_msgs::Float64MultiArray>("/bench/ping", 1);
  ros::Subscriber sub = nh.subscribe<std_msgs::Float64MultiArray>(
      "/bench/pong", 1,
      [&](const std_msgs::Float64MultiArray::ConstPtr& m) {
        std::lock_guard<std::mutex> l(mu);
        got = m->data[0];
        cv.notify_one();
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const auto t_wait = std::chrono::steady_clock::now();
  while (ros::ok() && (pub.getNumSubscribers() == 0 || sub.getNumPublishers() == 0)) {
    if (std::chrono::steady_clock::now() - t_wait > std::chrono::seconds(60)) {
      std::fprintf(stderr, "bench_ping_pong: no pong within 60 s\n");
      return 1;
    }
    ros::WallDuration(0.01).sleep();
  }
  std::vector<double> rtt;
  rtt.reserve(static_cast<size_t>(n));
  std_msgs::Float64MultiArray msg;
  msg.data.assign(8, 0.0);
  for (int i = -1000; i < n && ros::ok(); ++i) {
    msg.data[0] = i;
    std::unique_lock<std::mutex> l(mu);
    const auto t0 = std::chrono::steady_clock::now();
    pub.publish(msg);
    if (!cv.wait_for(l, std::chrono::seconds(5), [&] { return got == i; })) {
      std::fprintf(stderr, "bench_ping_pong: echo %d lost\n", i);
      return 1;
    }
    if (i >= 0) rtt.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(rtt.begin(), rtt.end());
  const auto q = [&rtt](double p) { return rtt[std::min(rtt.size() - 1, static_cast<size_t>(p * rtt.size()))]; };
  std::printf("round_trip_us mean %.1f p50 %.1f p99 %.1f max %.1f n %zu\n",
              std::accumulate(rtt.begin(), rtt.end(), 0.0) / static_cast<double>(rtt.size()), q(0.5), q(0.99),
              rtt.back(), rtt.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string role = argc > 1 ? argv[1] : "";
  if (role != "ping" && role != "pong") {
    std::fprintf(stderr, "usage: bench_ping_pong pong | ping [N]\n");
    return 2;
  }
  ros::init(argc, argv, "bench_" + role, ros::init_options::AnonymousName);
  ros::NodeHandle nh;
  if (role == "pong") {
    pong(nh);
    return 0;
  }
  return ping(nh, argc > 2 ? std::atoi(argv[2]) : 20000);
}
