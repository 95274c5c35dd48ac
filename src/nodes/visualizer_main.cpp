// SPDX-License-Identifier: BSD-3-Clause
// The visualizer node (see include/feedback_error_learning/ros/visualizer_node.hpp).
#include "feedback_error_learning/ros/node_main.hpp"
#include "feedback_error_learning/ros/visualizer_node.hpp"

int main(int argc, char** argv) {
  return fel::graph::runNode<fel::graph::VisualizerNode>(argc, argv, "visualizer");
}
