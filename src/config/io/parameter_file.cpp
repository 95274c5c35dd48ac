// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/io/parameter_file.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "feedback_error_learning/config/io/files.hpp"
#include "feedback_error_learning/config/io/json.hpp"
#include "feedback_error_learning/config/studies/manifest.hpp"

namespace fel {
namespace config {

namespace {
constexpr long kMaxDimension = 1L << 20;
}  // namespace

std::string parameterChecksum(const nlohmann::json& j) {
  nlohmann::json c = j;
  if (c.is_object()) c.erase("checksum");
  return contentHash(c.dump());  // compact, keys sorted: the same text for the same content
}

nlohmann::json parametersToJson(const std::string& law, const std::map<std::string, Mat>& blocks,
                                const std::map<std::string, Mat>* state, long long step) {
  nlohmann::json j;
  j["format"] = "feedback_error_learning/parameters";
  j["version"] = 3;
  j["law"] = law;
  nlohmann::json b = nlohmann::json::object();
  for (const auto& kv : blocks) b[kv.first] = matrixJson(kv.second);
  j["blocks"] = b;
  if (step >= 0) j["step"] = step;
  if (state && !state->empty()) {
    nlohmann::json st = nlohmann::json::object();
    for (const auto& kv : *state) st[kv.first] = matrixJson(kv.second);
    j["state"] = st;
  }
  j["checksum"] = parameterChecksum(j);
  return j;
}

namespace {
std::runtime_error badField(const std::string& field, const std::string& msg) {
  return std::runtime_error("parameter file: " + field + ": " + msg);
}

std::map<std::string, Mat> matrices(const nlohmann::json& j, const std::string& field) {
  if (!j.is_object()) throw badField(field, "expected an object");
  std::map<std::string, Mat> out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string f = field + "." + it.key();
    const auto& b = it.value();
    if (!b.is_object() || !b.contains("rows") || !b.contains("cols") || !b.contains("data"))
      throw badField(f, "expected {rows, cols, data}");
    if (!b["rows"].is_number_integer() || !b["cols"].is_number_integer())
      throw badField(f, "rows and cols must be integers");
    const long rows = b["rows"].get<long>(), cols = b["cols"].get<long>();
    const auto& d = b["data"];
    if (rows < 0 || cols < 0 || rows > kMaxDimension || cols > kMaxDimension || !d.is_array() ||
        static_cast<long>(d.size()) != rows * cols)
      throw badField(f, "data must have rows*cols numbers");
    Mat m(rows, cols);
    for (long i = 0; i < rows; ++i)
      for (long k = 0; k < cols; ++k) {
        const auto& v = d[static_cast<size_t>(i * cols + k)];
        if (!v.is_number()) throw badField(f + ".data", "non-numeric entry");
        m(i, k) = v.get<double>();
      }
    out[it.key()] = m;
  }
  return out;
}
}  // namespace

std::map<std::string, Mat> parametersFromJson(const nlohmann::json& j, std::string* law,
                                              std::map<std::string, Mat>* state, long long* step) {
  auto bad = badField;
  if (!j.is_object()) throw bad("(root)", "expected an object");
  if (j.value("format", "") != "feedback_error_learning/parameters")
    throw bad("format", "expected \"feedback_error_learning/parameters\"");
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() < 1 ||
      j["version"].get<int>() > 3)
    throw bad("version", "unsupported version (this build reads versions 1, 2 and 3)");
  const int version = j["version"].get<int>();
  if (version >= 2) {  // versions 2 and 3 carry a checksum of their content
    if (!j.contains("checksum") || !j["checksum"].is_string())
      throw bad("checksum", "missing (version 2 and 3 files carry one; a hand-made file may say version 1)");
    const std::string want = j["checksum"].get<std::string>(), got = parameterChecksum(j);
    if (want != got)
      throw bad("checksum", "the file says " + want + ", its content gives " + got +
                                ": the file is corrupted or was edited (an edited file may drop checksum and say version 1)");
  }
  if (law) *law = j.value("law", "");
  if (!j.contains("blocks")) throw bad("blocks", "expected an object");
  std::map<std::string, Mat> out = matrices(j["blocks"], "blocks");
  if (state) state->clear();
  if (step) *step = -1;
  if (version >= 3) {  // a checkpoint's step and state
    if (j.contains("step")) {
      if (!j["step"].is_number_integer() || j["step"].get<long long>() < 0)
        throw bad("step", "must be an integer >= 0");
      if (step) *step = j["step"].get<long long>();
    }
    if (j.contains("state")) {
      auto st = matrices(j["state"], "state");
      if (state) *state = std::move(st);
    }
  }
  return out;
}

void saveParameters(const std::string& path, const std::string& law, const std::map<std::string, Mat>& blocks,
                    const std::map<std::string, Mat>* state, long long step) {
  writeFileAtomic(path, parametersToJson(law, blocks, state, step).dump(1) + "\n");
}

std::map<std::string, Mat> loadParameters(const std::string& path, std::string* law, std::map<std::string, Mat>* state,
                                          long long* step) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxParameterFileBytes)
    throw std::runtime_error(path + ": " + std::to_string(size) + " bytes, larger than the " +
                             std::to_string(kMaxParameterFileBytes >> 20) + " MiB a parameter file may have; refused");
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open");
  nlohmann::json j;
  try {
    f >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
  try {
    return parametersFromJson(j, law, state, step);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace config
}  // namespace fel
