// SPDX-License-Identifier: BSD-3-Clause
/// @file node_main.hpp
/// main() of every node: build the adapter, spin, exit with the adapter's exit code.
#pragma once

#include <ros/ros.h>

#include <exception>

#include "feedback_error_learning/ros/master_watch.hpp"

namespace fel {
namespace graph {

/// main() of a node: builds the adapter T(nh, pnh) and spins. A bad parameter (or any error
/// while starting) prints "<node>: error: <message>" and exits with 2, like fel_sim; after a
/// normal shutdown the process exits with the adapter's exitCode() (e.g. 1 when the plant's
/// start-up gate timed out, or the recorder could not write its outputs).
template <typename T>
int runNode(int argc, char** argv, const char* name) {
  ros::init(argc, argv, name);
  ros::NodeHandle nh, pnh("~");
  try {
    T node(nh, pnh);
    MasterWatch::startOnce();  // registers the node again with a restarted master
    ros::spin();
    return node.exitCode();
  } catch (const std::exception& e) {
    // rosconsole prints FATAL to stderr; the message names the parameter (see readExperiment).
    ROS_FATAL("%s: error: %s", ros::this_node::getName().c_str(), e.what());
    return 2;
  }
}

}  // namespace graph
}  // namespace fel
