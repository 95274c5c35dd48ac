// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/config_node.hpp"

#include "feedback_error_learning/core/size_limits.hpp"

#include <sys/stat.h>

#include <cmath>
#include <sstream>

namespace fel {
namespace config {

namespace {
std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}
std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  return "a map";
}
}  // namespace

bool ConfigNode::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

ConfigNode ConfigNode::operator[](const std::string& key) const {
  if (!node_.IsMap()) fail("expected a map with key '" + key + "', found " + describe(node_));
  const YAML::Node c = node_[key];
  if (!c.IsDefined() || c.IsNull()) throw ConfigError(child(key), "missing");
  return ConfigNode(c, child(key));
}

ConfigNode ConfigNode::optional(const std::string& key) const {
  if (!node_.IsDefined() || node_.IsNull()) return ConfigNode(YAML::Node(), child(key));
  if (!node_.IsMap()) fail("expected a map, found " + describe(node_));
  return ConfigNode(node_[key], child(key));
}

ConfigNode ConfigNode::at(size_t i) const {
  if (!node_.IsSequence()) fail("expected a list, found " + describe(node_));
  if (i >= node_.size()) fail("index " + std::to_string(i) + " out of range");
  return ConfigNode(node_[i], path_ + "[" + std::to_string(i) + "]");
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> k;
  if (!node_.IsMap()) return k;
  for (const auto& kv : node_) k.push_back(kv.first.as<std::string>());
  return k;
}

double ConfigNode::asDouble() const {
  if (!node_.IsScalar()) fail("expected a number, found " + describe(node_));
  try {
    const double v = node_.as<double>();
    if (!std::isfinite(v)) fail("expected a finite number, found " + describe(node_));
    return v;
  } catch (const YAML::Exception&) {
    fail("expected a number, found " + describe(node_));
  }
}

int ConfigNode::asInt() const {
  const double v = asDouble();
  if (v != std::floor(v) || std::abs(v) > 2e9) fail("expected an integer, found " + describe(node_));
  return static_cast<int>(v);
}

bool ConfigNode::asBool() const {
  if (!node_.IsScalar()) fail("expected true or false, found " + describe(node_));
  try {
    return node_.as<bool>();
  } catch (const YAML::Exception&) {
    fail("expected true or false, found " + describe(node_));
  }
}

std::string ConfigNode::asString() const {
  if (!node_.IsScalar()) fail("expected a string, found " + describe(node_));
  return node_.Scalar();
}

std::vector<double> ConfigNode::asDoubleVector() const {
  if (node_.IsScalar()) return {asDouble()};
  if (!node_.IsSequence()) fail("expected a list of numbers, found " + describe(node_));
  std::vector<double> v;
  for (size_t i = 0; i < node_.size(); ++i) v.push_back(at(i).asDouble());
  return v;
}

Vec ConfigNode::asVector() const {
  const auto v = asDoubleVector();
  return Eigen::Map<const Vec>(v.data(), static_cast<Eigen::Index>(v.size()));
}

Mat ConfigNode::asMatrix() const {
  if (node_.IsScalar()) return Mat::Constant(1, 1, asDouble());
  if (!node_.IsSequence()) fail("expected a number or a list of rows, found " + describe(node_));
  if (node_.size() == 0) return Mat(0, 0);
  if (!node_[0].IsSequence()) {
    const Vec v = asVector();
    return v;
  }
  const size_t rows = node_.size();
  const size_t cols = node_[0].size();
  Mat m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (size_t i = 0; i < rows; ++i) {
    const ConfigNode row = at(i);
    const auto v = row.asDoubleVector();
    if (v.size() != cols)
      row.fail("row has " + std::to_string(v.size()) + " entries, expected " + std::to_string(cols));
    for (size_t j = 0; j < cols; ++j) m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = v[j];
  }
  return m;
}

Polynomial ConfigNode::asPolynomial() const {
  const auto c = asDoubleVector();
  if (c.empty()) fail("expected a list of coefficients (descending powers)");
  if (c.size() > static_cast<size_t>(limits::kMaxPolynomialDegree) + 1)
    fail("degree " + std::to_string(c.size() - 1) + " is above the bound of " +
         std::to_string(limits::kMaxPolynomialDegree));
  return Polynomial(c);
}

std::string ConfigNode::asEnum(std::initializer_list<const char*> allowed) const {
  const std::string s = asString();
  std::vector<std::string> a;
  for (const char* x : allowed) {
    if (s == x) return s;
    a.emplace_back(x);
  }
  fail("unknown value '" + s + "' (expected one of: " + join(a) + ")");
}

double ConfigNode::get(const std::string& key, double def) const {
  return has(key) ? (*this)[key].asDouble() : def;
}
int ConfigNode::get(const std::string& key, int def) const {
  return has(key) ? (*this)[key].asInt() : def;
}
bool ConfigNode::get(const std::string& key, bool def) const {
  return has(key) ? (*this)[key].asBool() : def;
}
std::string ConfigNode::get(const std::string& key, const char* def) const {
  return has(key) ? (*this)[key].asString() : std::string(def);
}

void ConfigNode::allowKeys(std::initializer_list<const char*> allowed) const {
  allowKeys(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void ConfigNode::allowKeys(const std::vector<std::string>& allowed) const {
  if (!node_.IsDefined() || node_.IsNull()) return;
  if (!node_.IsMap()) fail("expected a map, found " + describe(node_));
  for (const auto& k : keys()) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || k == a;
    if (!ok) throw ConfigError(child(k), "unknown key (expected one of: " + join(allowed) + ")");
  }
}

void ConfigNode::fail(const std::string& message) const { throw ConfigError(path_, message); }

void checkYamlSize(const YAML::Node& root, const std::string& what) {
  // Counts the nodes as a reader of the tree sees them: an alias is visited (and counted) once
  // per reference, without expanding anything. Stops at the bound, so it costs at most
  // kMaxYamlNodes visits; an explicit stack, so deep nesting cannot overflow it.
  std::vector<YAML::Node> stack{root};
  size_t count = 0;
  while (!stack.empty()) {
    const YAML::Node n = stack.back();
    stack.pop_back();
    if (++count > limits::kMaxYamlNodes)
      throw ConfigError(what, "has more than " + std::to_string(limits::kMaxYamlNodes) +
                                  " YAML nodes with its aliases expanded (an alias bomb?); refused before use");
    if (n.IsSequence()) {
      for (const auto& c : n) stack.push_back(c);
    } else if (n.IsMap()) {
      for (const auto& kv : n) {
        stack.push_back(kv.first);
        stack.push_back(kv.second);
      }
    }
  }
}

YAML::Node loadYamlFile(const std::string& file) {
  struct stat st;
  if (::stat(file.c_str(), &st) == 0 && static_cast<unsigned long long>(st.st_size) > limits::kMaxYamlFileBytes)
    throw ConfigError(file, "is " + std::to_string(st.st_size) + " bytes, above the bound of " +
                                std::to_string(limits::kMaxYamlFileBytes) + " bytes for a YAML file");
  try {
    YAML::Node root = YAML::LoadFile(file);
    checkYamlSize(root, file);
    return root;
  } catch (const YAML::BadFile&) {
    throw ConfigError(file, "cannot read the file");
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << "YAML syntax error at line " << e.mark.line + 1 << ", column " << e.mark.column + 1
       << ": " << e.msg;
    throw ConfigError(file, os.str());
  }
}

void applyOverride(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + assignment, "expected key.path=value");
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ss(key);
  std::string p;
  while (std::getline(ss, p, '.')) {
    if (p.empty()) throw ConfigError("--set " + assignment, "empty key component");
    parts.push_back(p);
  }
  YAML::Node v;
  try {
    v = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + key, "value is not valid YAML: " + e.msg);
  }
  // Walk with fresh handles (yaml-cpp nodes are references; reassigning would alias).
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[parts[i]];
    } else if (!next.IsMap()) {
      throw ConfigError("--set " + key, "'" + parts[i] + "' is not a map");
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = v;
}

}  // namespace config
}  // namespace fel
