// SPDX-License-Identifier: BSD-3-Clause
/// @file parameter_file.hpp
/// Versioned files of learned parameters (save_parameters / load_parameters, weights_file).
#pragma once

#include <nlohmann/json.hpp>

#include <map>
#include <string>

#include "feedback_error_learning/core/types.hpp"

namespace fel {
namespace config {

/// Versioned parameter file: {"format": "feedback_error_learning/parameters", "version": 3,
/// "law": id, "blocks": {name: {"rows", "cols", "data" (row-major)}}, "checksum":
/// "fnv1a64:<16 hex>"} -- the checksum is contentHash (64-bit FNV-1a, studies/manifest.hpp) of
/// the compact JSON of everything else. A checkpoint adds "step" (the next step its state is
/// for) and "state": {name: matrix} (Compensator::state(): the prefilter's and the law's
/// dynamic state), both optional.
/// Version 2 files (no step, no state) and version 1 files (no checksum either) are still read.
constexpr unsigned long long kMaxParameterFileBytes = 256ULL << 20;  ///< larger files are refused
/// The checksum of a parameter file's JSON (its "checksum" member left out).
std::string parameterChecksum(const nlohmann::json& j);
/// `state` (may be null or empty: none written) and `step` (< 0: none) are a checkpoint's.
nlohmann::json parametersToJson(const std::string& law, const std::map<std::string, Mat>& blocks,
                                const std::map<std::string, Mat>* state = nullptr, long long step = -1);
/// @throws std::runtime_error naming the field on a bad file (wrong format, version or sizes).
/// `state` and `step` receive the checkpoint's (empty and -1 when the file has none).
std::map<std::string, Mat> parametersFromJson(const nlohmann::json& j, std::string* law = nullptr,
                                              std::map<std::string, Mat>* state = nullptr, long long* step = nullptr);
/// Written atomically. @throws std::runtime_error naming the path.
void saveParameters(const std::string& path, const std::string& law, const std::map<std::string, Mat>& blocks,
                    const std::map<std::string, Mat>* state = nullptr, long long step = -1);
/// @throws std::runtime_error naming the path and what is wrong (cannot open, larger than
/// kMaxParameterFileBytes, not JSON / truncated, wrong format or version, checksum mismatch,
/// bad block sizes).
std::map<std::string, Mat> loadParameters(const std::string& path, std::string* law = nullptr,
                                          std::map<std::string, Mat>* state = nullptr, long long* step = nullptr);

}  // namespace config
}  // namespace fel
