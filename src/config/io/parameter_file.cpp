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

nlohmann::json parametersToJson(const std::string& law, const std::map<std::string, Mat>& blocks) {
  nlohmann::json j;
  j["format"] = "feedback_error_learning/parameters";
  j["version"] = 2;
  j["law"] = law;
  nlohmann::json b = nlohmann::json::object();
  for (const auto& kv : blocks) b[kv.first] = matrixJson(kv.second);
  j["blocks"] = b;
  j["checksum"] = parameterChecksum(j);
  return j;
}

std::map<std::string, Mat> parametersFromJson(const nlohmann::json& j, std::string* law) {
  auto bad = [](const std::string& field, const std::string& msg) {
    return std::runtime_error("parameter file: " + field + ": " + msg);
  };
  if (!j.is_object()) throw bad("(root)", "expected an object");
  if (j.value("format", "") != "feedback_error_learning/parameters")
    throw bad("format", "expected \"feedback_error_learning/parameters\"");
  if (!j.contains("version") || !j["version"].is_number_integer() ||
      (j["version"].get<int>() != 1 && j["version"].get<int>() != 2))
    throw bad("version", "unsupported version (this build reads versions 1 and 2)");
  if (j["version"].get<int>() == 2) {  // version 2 carries a checksum of its content
    if (!j.contains("checksum") || !j["checksum"].is_string())
      throw bad("checksum", "missing (version 2 files carry one; a hand-made file may say version 1)");
    const std::string want = j["checksum"].get<std::string>(), got = parameterChecksum(j);
    if (want != got)
      throw bad("checksum", "the file says " + want + ", its content gives " + got +
                                ": the file is corrupted or was edited (an edited file may drop checksum and say version 1)");
  }
  if (law) *law = j.value("law", "");
  if (!j.contains("blocks") || !j["blocks"].is_object()) throw bad("blocks", "expected an object");
  std::map<std::string, Mat> out;
  for (auto it = j["blocks"].begin(); it != j["blocks"].end(); ++it) {
    const std::string f = "blocks." + it.key();
    const auto& b = it.value();
    if (!b.is_object() || !b.contains("rows") || !b.contains("cols") || !b.contains("data"))
      throw bad(f, "expected {rows, cols, data}");
    if (!b["rows"].is_number_integer() || !b["cols"].is_number_integer()) throw bad(f, "rows and cols must be integers");
    const long rows = b["rows"].get<long>(), cols = b["cols"].get<long>();
    const auto& d = b["data"];
    if (rows < 0 || cols < 0 || rows > kMaxDimension || cols > kMaxDimension || !d.is_array() ||
        static_cast<long>(d.size()) != rows * cols)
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
    return parametersFromJson(j, law);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace config
}  // namespace fel
