// SPDX-License-Identifier: BSD-3-Clause
/// @file param_bridge.hpp
/// Experiment parameters from the parameter server as YAML, so that the config factories (and
/// their path-aware errors) are reused verbatim by the nodes: the one parser shared with fel_sim.
///
/// Namespace fel::graph, never fel::ros (inside it ros::NodeHandle would resolve wrongly).
#pragma once

#include <ros/ros.h>
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace fel {
namespace graph {

/// The top-level experiment sections (DESIGN §5); each node reads the ones it needs.
extern const char* const kSections[];

/// XmlRpc -> YAML. Doubles are written with the shortest representation that reads back to the
/// same double (and always look like a double, so `asInt` rejects 1.0 as fel_sim does); strings
/// are tagged as quoted scalars. @throws std::runtime_error for base64 / date-time values.
YAML::Node xmlRpcToYaml(XmlRpc::XmlRpcValue& v);

/// The experiment tree: `own` (the node's role, e.g. "plant") is read from the node's private
/// namespace `pnh`, every other section in `sections` from the experiment namespace `nh`.
/// A section absent from the parameter server is absent from the result (so the factories
/// report "<section>: missing" exactly as fel_sim does).
YAML::Node readExperiment(const ros::NodeHandle& nh, const ros::NodeHandle& pnh,
                          const std::string& own, const std::vector<std::string>& sections);

/// Changes the process's working directory to the launch-level parameter
/// `graph/working_directory`, if set, so that relative paths in the experiment YAML (e.g. a law's
/// weights_file) mean what they mean for fel_sim run from the repository root. Called first by
/// every adapter; in a nodelet manager all nodelets agree on it. @throws std::runtime_error.
void enterWorkingDirectory(const ros::NodeHandle& nh);

}  // namespace graph
}  // namespace fel
