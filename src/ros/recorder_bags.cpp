// SPDX-License-Identifier: BSD-3-Clause
// The recorder node's bags (recorder_node.hpp): opening and closing them, their summary, and the
// recorder/start and recorder/stop services.
#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/io/files.hpp"
#include "feedback_error_learning/ros/conversions.hpp"
#include "feedback_error_learning/ros/recorder_node.hpp"

namespace fel {
namespace graph {

namespace msg = feedback_error_learning;

std::shared_ptr<BagWriter> RecorderNode::openBag(const std::string& name, const std::vector<std::string>& topics,
                                                 const std::string& role) {
  config::checkPlainName(name, "bag_name");
  const std::string path = out_dir_ + "/" + name;
  for (const auto& b : bags_)
    if (b->path() == path)
      throw std::runtime_error(path + " is already a bag of this run (the " + b->role() +
                               " bag); choose another bag_name");
  std::set<std::string> resolved;
  for (const auto& t : topics) resolved.insert(nh_.resolveName(t));
  auto bag = std::make_shared<BagWriter>(path, resolved, role);
  bags_.push_back(bag);
  std::set<std::string> typed;
  for (const auto& kv : typed_) typed.insert(kv.second);
  for (const auto& rt : resolved) {
    if (typed.count(rt) || generic_subs_.count(rt)) continue;
    ros::SubscribeOptions ops;  // any message type, as rosbag's recorder subscribes
    ops.topic = rt;
    ops.queue_size = 0;
    ops.md5sum = ros::message_traits::md5sum<topic_tools::ShapeShifter>();
    ops.datatype = ros::message_traits::datatype<topic_tools::ShapeShifter>();
    ops.helper = boost::make_shared<
        ros::SubscriptionCallbackHelperT<const ros::MessageEvent<topic_tools::ShapeShifter const>&>>(
        [this, rt](const ros::MessageEvent<topic_tools::ShapeShifter const>& ev) { onGeneric(ev, rt); });
    generic_subs_[rt] = nh_.subscribe(ops);
  }
  ROS_INFO("%s: recording %zu topics to %s (%s bag)", pnh_.getNamespace().c_str(), resolved.size(), path.c_str(),
           role.c_str());
  return bag;
}

std::vector<ros::Subscriber> RecorderNode::closeBag(const std::shared_ptr<BagWriter>& b) {
  std::vector<ros::Subscriber> dropped;
  if (!b || !b->isOpen()) return dropped;
  std::string error;
  if (!b->close(error)) {
    ROS_ERROR("%s: %s", pnh_.getNamespace().c_str(), error.c_str());
    exit_code_ = 1;
  }
  for (auto it = generic_subs_.begin(); it != generic_subs_.end();) {
    bool needed = false;
    for (const auto& o : bags_) needed = needed || o->wants(it->first);
    if (needed) {
      ++it;
    } else {
      dropped.push_back(it->second);
      it = generic_subs_.erase(it);
    }
  }
  return dropped;
}

nlohmann::json RecorderNode::bagsJson() const {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& b : bags_) j.push_back(b->summary());
  return j;
}

bool RecorderNode::onStart(msg::StartRecording::Request& req, msg::StartRecording::Response& res) {
  std::lock_guard<std::mutex> lock(bag_m_);
  res.success = false;
  try {
    if (extra_bag_ && extra_bag_->isOpen())
      throw std::runtime_error("already recording " + extra_bag_->path() +
                               " (started by recorder/start); call recorder/stop first");
    std::string name = req.bag_name;
    if (name.empty()) {  // recorder.bag_name, or <stem>_2.bag, ... when this run used it already
      name = bag_name_;
      const auto dot = bag_name_.rfind(".bag");
      const std::string stem = dot == std::string::npos ? bag_name_ : bag_name_.substr(0, dot);
      auto used = [&](const std::string& n) {
        for (const auto& b : bags_)
          if (b->path() == out_dir_ + "/" + n) return true;
        return false;
      };
      for (int i = 2; used(name); ++i) name = stem + "_" + std::to_string(i) + ".bag";
    }
    extra_bag_ = openBag(name, req.topics.empty() ? topics_ : req.topics, "service");
    res.path = extra_bag_->path();
    res.success = true;
    res.message = "recording " + std::to_string(extra_bag_->topics().size()) + " topics to " + res.path +
                  (main_bag_ && main_bag_->isOpen() ? " beside the main bag " + main_bag_->path() : "");
  } catch (const std::exception& e) {
    res.message = e.what();
  }
  return true;
}

bool RecorderNode::onStop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::vector<ros::Subscriber> dropped;
  std::lock_guard<std::mutex> lock(bag_m_);
  if (!extra_bag_ || !extra_bag_->isOpen()) {
    res.success = false;
    res.message = "not recording a bag started by recorder/start";
    if (main_bag_ && main_bag_->isOpen())
      res.message += " (the main bag " + main_bag_->path() + " records to the end of the run; recorder/stop never ends it)";
    return true;
  }
  dropped = closeBag(extra_bag_);
  const nlohmann::json j = extra_bag_->summary();
  res.success = true;
  res.message = "wrote " + extra_bag_->path() + " (" + std::to_string(j["messages"].get<unsigned long long>()) +
                " messages" +
                (j["t_start"].is_null() ? "" : ", t = " + numberText(j["t_start"].get<double>()) + " to " +
                                                   numberText(j["t_end"].get<double>()) + " s") + ")";
  try {
    writeSummary();  // after the end of the run: summary.json lists this bag too
  } catch (const std::exception& e) {
    ROS_ERROR("%s: %s", pnh_.getNamespace().c_str(), e.what());
  }
  return true;
}

}  // namespace graph
}  // namespace fel
