// SPDX-License-Identifier: BSD-3-Clause
/// @file summary.hpp
/// The summary JSON of a run.
#pragma once

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <string>

#include "feedback_error_learning/core/sim/engine.hpp"

namespace fel {
namespace config {

/// Summary of one run as JSON: experiment name, metrics, divergence, steps, final law status,
/// and the resolved configuration.
nlohmann::json summaryJson(const std::string& experiment, const SimulationResult& r,
                           const YAML::Node& config, double wall_seconds);

}  // namespace config
}  // namespace fel
