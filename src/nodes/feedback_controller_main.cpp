// SPDX-License-Identifier: BSD-3-Clause
// The feedback_controller node (see include/feedback_error_learning/ros/feedback_controller_node.hpp).
#include "feedback_error_learning/ros/feedback_controller_node.hpp"
#include "feedback_error_learning/ros/node_main.hpp"

int main(int argc, char** argv) {
  return fel::graph::runNode<fel::graph::FeedbackControllerNode>(argc, argv, "feedback_controller");
}
