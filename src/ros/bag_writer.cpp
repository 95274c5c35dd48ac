// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/bag_writer.hpp"

#include <cstdio>
#include <utility>

namespace fel {
namespace graph {

BagWriter::BagWriter(std::string path, std::set<std::string> topics, std::string role)
    : path_(std::move(path)), role_(std::move(role)), topics_(std::move(topics)) {
  bag_.open(path_ + ".active", rosbag::bagmode::Write);
  open_ = true;
  for (const auto& t : topics_) counts_[t] = 0;
}

BagWriter::~BagWriter() {
  std::string error;
  if (!close(error)) ROS_ERROR("%s", error.c_str());
}

void BagWriter::writeGeneric(const std::string& topic, const ros::Time& stamp,
                             const ros::MessageEvent<topic_tools::ShapeShifter const>& ev) {
  if (!wants(topic)) return;
  const ros::Time t = std::max(stamp, ros::TIME_MIN);
  bag_.write(topic, t, ev.getMessage(), ev.getConnectionHeaderPtr());
  count(topic, t);
}

void BagWriter::count(const std::string& topic, const ros::Time& t) {
  ++counts_[topic];
  if (messages_++ == 0 || t < first_) first_ = t;
  if (t > last_) last_ = t;
}

bool BagWriter::close(std::string& error) {
  if (!open_) return true;
  open_ = false;
  bag_.close();
  if (std::rename((path_ + ".active").c_str(), path_.c_str()) != 0) {
    error = "cannot rename " + path_ + ".active to " + path_;
    return false;
  }
  return true;
}

nlohmann::json BagWriter::summary() const {
  nlohmann::json j;
  j["path"] = path_;
  j["role"] = role_;
  j["open"] = open_;
  nlohmann::json t = nlohmann::json::object();
  for (const auto& kv : counts_) t[kv.first] = kv.second;
  j["topics"] = t;
  j["messages"] = messages_;
  // Step 0 is stored at 1 ns (TIME_MIN): report it as t = 0.
  auto sec = [](const ros::Time& x) { return x <= ros::TIME_MIN ? 0.0 : x.toSec(); };
  j["t_start"] = messages_ ? nlohmann::json(sec(first_)) : nlohmann::json(nullptr);
  j["t_end"] = messages_ ? nlohmann::json(sec(last_)) : nlohmann::json(nullptr);
  return j;
}

}  // namespace graph
}  // namespace fel
