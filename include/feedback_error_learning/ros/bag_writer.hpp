// SPDX-License-Identifier: BSD-3-Clause
/// @file bag_writer.hpp
/// One bag the recorder writes (rosbag C++ API): written as <path>.active and renamed to <path>
/// when closed, so a bag under its final name always has its index; it keeps what the
/// summary lists about it (who started it, messages per topic, the time range stored).
///
/// Not thread-safe: the recorder serialises every call under its bag mutex.
#pragma once

#include <nlohmann/json.hpp>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <topic_tools/shape_shifter.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>

namespace fel {
namespace graph {

class BagWriter {
 public:
  /// Opens <path>.active. `topics` are resolved names; `role` is "main" (the recorder's
  /// `bag` parameter: the whole run) or "service" (recorder/start .. recorder/stop). @throws rosbag::BagException.
  BagWriter(std::string path, std::set<std::string> topics, std::string role);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  const std::string& path() const { return path_; }
  const std::string& role() const { return role_; }
  const std::set<std::string>& topics() const { return topics_; }
  bool isOpen() const { return open_; }
  /// True while open and `topic` (resolved) is one of its topics.
  bool wants(const std::string& topic) const { return open_ && topics_.count(topic) > 0; }

  /// Stores a message at `stamp` (rosbag refuses times below TIME_MIN: t_0 = 0 is stored at
  /// 1 ns). No-op unless wants(topic).
  template <typename M>
  void write(const std::string& topic, const ros::Time& stamp, const M& m) {
    if (!wants(topic)) return;
    const ros::Time t = std::max(stamp, ros::TIME_MIN);
    bag_.write(topic, t, m);
    count(topic, t);
  }
  /// A message of any type (as rosbag's own recorder stores it), at `stamp`.
  void writeGeneric(const std::string& topic, const ros::Time& stamp,
                    const ros::MessageEvent<topic_tools::ShapeShifter const>& ev);

  /// Closes the bag and renames it to its final name; idempotent. Returns false with the
  /// reason in `error` when the rename failed (the data stays in <path>.active).
  bool close(std::string& error);

  /// {path, role, open, topics: {topic: messages}, messages, t_start, t_end}: the time
  /// range [s] of the stamps stored (null while nothing is stored).
  nlohmann::json summary() const;

 private:
  void count(const std::string& topic, const ros::Time& t);

  std::string path_, role_;
  std::set<std::string> topics_;
  std::map<std::string, unsigned long long> counts_;
  unsigned long long messages_ = 0;
  ros::Time first_, last_;
  rosbag::Bag bag_;
  bool open_ = false;
};

}  // namespace graph
}  // namespace fel
