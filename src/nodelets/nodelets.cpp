// SPDX-License-Identifier: BSD-3-Clause
// The adapters as nodelets: onInit() builds the same adapter as the node's main(). A bad
// parameter throws from onInit(); the nodelet loader then logs "Failed to initialize nodelet"
// with our message (naming the parameter) and the load fails.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "feedback_error_learning/ros/compensator_node.hpp"
#include "feedback_error_learning/ros/master_watch.hpp"
#include "feedback_error_learning/ros/feedback_controller_node.hpp"
#include "feedback_error_learning/ros/plant_node.hpp"
#include "feedback_error_learning/ros/recorder_node.hpp"
#include "feedback_error_learning/ros/reference_node.hpp"
#include "feedback_error_learning/ros/visualizer_node.hpp"

namespace fel {
namespace graph {

/// Nodelet wrapper of adapter T: the node handles are the nodelet's (namespace, private).
template <typename T>
class AdapterNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      adapter_ = std::make_unique<T>(getNodeHandle(), getPrivateNodeHandle());
      MasterWatch::startOnce();  // one per manager process: registers it again with a restarted master
    } catch (const std::exception& e) {
      NODELET_FATAL("%s: error: %s", getName().c_str(), e.what());
      throw;
    }
  }
  std::unique_ptr<T> adapter_;
};

class PlantNodelet : public AdapterNodelet<PlantNode> {};
class ReferenceNodelet : public AdapterNodelet<ReferenceNode> {};
class FeedbackControllerNodelet : public AdapterNodelet<FeedbackControllerNode> {};
class CompensatorNodelet : public AdapterNodelet<CompensatorNode> {};
class RecorderNodelet : public AdapterNodelet<RecorderNode> {};
class VisualizerNodelet : public AdapterNodelet<VisualizerNode> {};

}  // namespace graph
}  // namespace fel

PLUGINLIB_EXPORT_CLASS(fel::graph::PlantNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(fel::graph::ReferenceNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(fel::graph::FeedbackControllerNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(fel::graph::CompensatorNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(fel::graph::RecorderNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(fel::graph::VisualizerNodelet, nodelet::Nodelet)
