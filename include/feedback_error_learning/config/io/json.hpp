// SPDX-License-Identifier: BSD-3-Clause
/// @file json.hpp
/// YAML <-> JSON and the JSON forms of numbers and matrices shared by the result files.
#pragma once

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "feedback_error_learning/core/types.hpp"

namespace fel {
namespace config {

/// YAML -> JSON (numbers stay numbers, booleans booleans).
nlohmann::json yamlToJson(const YAML::Node& n);
/// JSON -> YAML.
YAML::Node jsonToYaml(const nlohmann::json& j);
/// A finite number, or "nan" / "inf" / "-inf" (JSON has no non-finite numbers).
nlohmann::json numberJson(double v);
/// {"rows", "cols", "data" (row-major)}.
nlohmann::json matrixJson(const Mat& m);

}  // namespace config
}  // namespace fel
