// SPDX-License-Identifier: BSD-3-Clause
/// @file outputs.hpp
/// Result files: trace CSV, summary JSON, versioned parameter files; all written atomically
/// (to a temporary file in the same directory, then renamed), so a failed run never leaves a
/// half-written file behind.
#pragma once

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "feedback_error_learning/core/engine.hpp"

namespace fel {
namespace config {

/// YAML -> JSON (numbers stay numbers, booleans booleans).
nlohmann::json yamlToJson(const YAML::Node& n);
/// JSON -> YAML.
YAML::Node jsonToYaml(const nlohmann::json& j);

/// Writes `content` to `path` atomically. @throws std::runtime_error naming the path.
void writeFileAtomic(const std::string& path, const std::string& content);

/// Accumulates a decimated trace in memory and writes it as CSV. Columns:
/// t, r_i, w_i, fb_reference_i, y_i, e_i, u_fb_j, u_ff_j, u_j, x_k, theta_l (theta when asked).
class TraceWriter {
 public:
  TraceWriter(int channels, int inputs, int states, int decimation, int theta_size = 0);
  /// Record step k if k is a multiple of the decimation.
  void add(const StepSignals& s, const Vec* theta = nullptr);
  std::string header() const;
  std::string csv() const;
  size_t rows() const { return rows_; }

 private:
  int m_, n_, nx_, dec_, nth_;
  size_t rows_ = 0;
  std::string body_;
};

/// Summary of one run as JSON: experiment name, metrics, divergence, steps, final law status,
/// and the resolved configuration.
nlohmann::json summaryJson(const std::string& experiment, const SimulationResult& r,
                           const YAML::Node& config, double wall_seconds);

/// Versioned parameter file: {"format": "feedback_error_learning/parameters", "version": 1,
/// "law": id, "blocks": {name: {"rows", "cols", "data" (row-major)}}}.
nlohmann::json parametersToJson(const std::string& law, const std::map<std::string, Mat>& blocks);
/// @throws std::runtime_error naming the field on a bad file (wrong format, version or sizes).
std::map<std::string, Mat> parametersFromJson(const nlohmann::json& j, std::string* law = nullptr);
void saveParameters(const std::string& path, const std::string& law, const std::map<std::string, Mat>& blocks);
std::map<std::string, Mat> loadParameters(const std::string& path, std::string* law = nullptr);

}  // namespace config
}  // namespace fel
