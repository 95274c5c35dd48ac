// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/io/parameter_file.hpp"

#include <fstream>
#include <stdexcept>

#include "feedback_error_learning/config/io/files.hpp"
#include "feedback_error_learning/config/io/json.hpp"

namespace fel {
namespace config {

nlohmann::json parametersToJson(const std::string& law, const std::map<std::string, Mat>& blocks) {
  nlohmann::json j;
  j["format"] = "feedback_error_learning/parameters";
  j["version"] = 1;
  j["law"] = law;
  nlohmann::json b = nlohmann::json::object();
  for (const auto& kv : blocks) b[kv.first] = matrixJson(kv.second);
  j["blocks"] = b;
  return j;
}

std::map<std::string, Mat> parametersFromJson(const nlohmann::json& j, std::string* law) {
  auto bad = [](const std::string& field, const std::string& msg) {
    return std::runtime_error("parameter file: " + field + ": " + msg);
  };
  if (!j.is_object()) throw bad("(root)", "expected an object");
  if (j.value("format", "") != "feedback_error_learning/parameters")
    throw bad("format", "expected \"feedback_error_learning/parameters\"");
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() != 1)
    throw bad("version", "unsupported version (this build reads version 1)");
  if (law) *law = j.value("law", "");
  if (!j.contains("blocks") || !j["blocks"].is_object()) throw bad("blocks", "expected an object");
  std::map<std::string, Mat> out;
  for (auto it = j["blocks"].begin(); it != j["blocks"].end(); ++it) {
    const std::string f = "blocks." + it.key();
    const auto& b = it.value();
    if (!b.is_object() || !b.contains("rows") || !b.contains("cols") || !b.contains("data"))
      throw bad(f, "expected {rows, cols, data}");
    const long rows = b["rows"].get<long>(), cols = b["cols"].get<long>();
    const auto& d = b["data"];
    if (rows < 0 || cols < 0 || !d.is_array() || static_cast<long>(d.size()) != rows * cols)
      throw bad(f, "data must have rows*cols numbers");
    Mat m(rows, cols);
    for (long i = 0; i < rows; ++i)
      for (long k = 0; k < cols; ++k) {
        const auto& v = d[static_cast<size_t>(i * cols + k)];
        if (!v.is_number()) throw bad(f + ".data", "non-numeric entry");
        m(i, k) = v.get<double>();
      }
    out[it.key()] = m;
  }
  return out;
}

void saveParameters(const std::string& path, const std::string& law, const std::map<std::string, Mat>& blocks) {
  writeFileAtomic(path, parametersToJson(law, blocks).dump(1) + "\n");
}

std::map<std::string, Mat> loadParameters(const std::string& path, std::string* law) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open");
  nlohmann::json j;
  try {
    f >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
  try {
    return parametersFromJson(j, law);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace config
}  // namespace fel
