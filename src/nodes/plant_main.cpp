// SPDX-License-Identifier: BSD-3-Clause
// The plant node (see include/feedback_error_learning/ros/plant_node.hpp).
#include "feedback_error_learning/ros/plant_node.hpp"
#include "feedback_error_learning/ros/node_main.hpp"

int main(int argc, char** argv) {
  return fel::graph::runNode<fel::graph::PlantNode>(argc, argv, "plant");
}
