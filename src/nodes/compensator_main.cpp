// SPDX-License-Identifier: BSD-3-Clause
// The compensator node (see include/feedback_error_learning/ros/compensator_node.hpp).
#include "feedback_error_learning/ros/compensator_node.hpp"
#include "feedback_error_learning/ros/node_main.hpp"

int main(int argc, char** argv) {
  return fel::graph::runNode<fel::graph::CompensatorNode>(argc, argv, "compensator");
}
