// SPDX-License-Identifier: BSD-3-Clause
// The recorder node (see include/feedback_error_learning/ros/recorder_node.hpp).
#include "feedback_error_learning/ros/recorder_node.hpp"
#include "feedback_error_learning/ros/node_main.hpp"

int main(int argc, char** argv) {
  return fel::graph::runNode<fel::graph::RecorderNode>(argc, argv, "recorder");
}
