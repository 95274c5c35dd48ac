// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/outputs.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace fel {
namespace config {

nlohmann::json yamlToJson(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return nullptr;
  if (n.IsSequence()) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& c : n) a.push_back(yamlToJson(c));
    return a;
  }
  if (n.IsMap()) {
    nlohmann::json o = nlohmann::json::object();
    for (const auto& kv : n) o[kv.first.as<std::string>()] = yamlToJson(kv.second);
    return o;
  }
  const std::string s = n.Scalar();
  if (n.Tag() == "!") return s;  // quoted string
  bool b;
  if (YAML::convert<bool>::decode(n, b) && (s == "true" || s == "false" || s == "True" || s == "False")) return b;
  try {
    size_t pos = 0;
    const long long i = std::stoll(s, &pos);
    if (pos == s.size()) return i;
  } catch (...) {
  }
  try {
    size_t pos = 0;
    const double d = std::stod(s, &pos);
    if (pos == s.size()) return d;
  } catch (...) {
  }
  return s;
}

YAML::Node jsonToYaml(const nlohmann::json& j) {
  YAML::Node n;
  if (j.is_object()) {
    n = YAML::Node(YAML::NodeType::Map);
    for (auto it = j.begin(); it != j.end(); ++it) n[it.key()] = jsonToYaml(it.value());
  } else if (j.is_array()) {
    n = YAML::Node(YAML::NodeType::Sequence);
    for (const auto& c : j) n.push_back(jsonToYaml(c));
  } else if (j.is_boolean()) {
    n = j.get<bool>();
  } else if (j.is_number_integer()) {
    n = j.get<long long>();
  } else if (j.is_number()) {
    n = j.get<double>();
  } else if (j.is_string()) {
    n = j.get<std::string>();
  }
  return n;
}

void writeFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
    std::filesystem::create_directories(parent, ec);
    if (ec) throw std::runtime_error(path + ": cannot create the directory " + parent.string() + ": " + ec.message());
  }
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error(path + ": cannot open for writing");
    f << content;
    f.flush();
    if (!f) throw std::runtime_error(path + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the temporary file into place");
  }
}

TraceWriter::TraceWriter(int channels, int inputs, int states, int decimation, int theta_size)
    : m_(channels), n_(inputs), nx_(states), dec_(std::max(1, decimation)), nth_(theta_size) {}

std::string TraceWriter::header() const {
  std::ostringstream h;
  h << "t";
  auto cols = [&h](const char* name, int n) {
    for (int i = 0; i < n; ++i) h << ',' << name << '_' << i;
  };
  cols("r", m_);
  cols("w", m_);
  cols("fb_reference", m_);
  cols("y", m_);
  cols("e", m_);
  cols("u_fb", n_);
  cols("u_ff", n_);
  cols("u", n_);
  cols("x", nx_);
  cols("theta", nth_);
  h << '\n';
  return h.str();
}

void TraceWriter::add(const StepSignals& s, const Vec* theta) {
  if (s.k % static_cast<unsigned long long>(dec_) != 0) return;
  char buf[32];
  std::string line;
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, ",%.17g", v);
    line += buf;
  };
  std::snprintf(buf, sizeof buf, "%.9g", s.t);
  line += buf;
  auto vec = [&](const Vec& v, int n) {
    for (int i = 0; i < n; ++i) num(i < v.size() ? v(i) : 0.0);
  };
  vec(s.ref.r, m_);
  vec(s.w, m_);
  vec(s.fb_reference, m_);
  vec(s.y, m_);
  vec(s.e, m_);
  vec(s.u_fb, n_);
  vec(s.u_ff, n_);
  vec(s.u, n_);
  vec(s.x, nx_);
  if (nth_) vec(theta ? *theta : Vec(), nth_);
  line += '\n';
  body_ += line;
  ++rows_;
}

std::string TraceWriter::csv() const { return header() + body_; }

namespace {
nlohmann::json number(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}
nlohmann::json matrixJson(const Mat& m) {
  nlohmann::json j;
  j["rows"] = m.rows();
  j["cols"] = m.cols();
  nlohmann::json d = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i)
    for (int k = 0; k < m.cols(); ++k) d.push_back(number(m(i, k)));
  j["data"] = d;
  return j;
}
}  // namespace

nlohmann::json summaryJson(const std::string& experiment, const SimulationResult& r,
                           const YAML::Node& config, double wall_seconds) {
  nlohmann::json j;
  j["experiment"] = experiment;
  j["diverged"] = r.diverged;
  j["diverged_at"] = r.diverged ? nlohmann::json(r.diverged_at) : nlohmann::json(nullptr);
  j["steps"] = r.steps;
  j["wall_seconds"] = wall_seconds;
  nlohmann::json m = nlohmann::json::object();
  for (const auto& kv : r.metrics) m[kv.first] = number(kv.second);
  j["metrics"] = m;
  nlohmann::json st;
  st["law"] = r.final_status.law;
  st["gain_type"] = r.final_status.gain_type;
  st["learning_enabled"] = r.final_status.learning_enabled;
  st["updates"] = r.final_status.updates;
  st["theta"] = matrixJson(r.final_status.theta);
  j["final_status"] = st;
  j["config"] = yamlToJson(config);
  return j;
}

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
