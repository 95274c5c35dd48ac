// SPDX-License-Identifier: BSD-3-Clause
/// @file config_node.hpp
/// A YAML node that knows its path in the experiment file, so that every error names the
/// offending key ("plant.tf.den: expected a list of numbers") — used by fel_sim and, through
/// an XmlRpc -> YAML conversion, by the ROS nodes, so both read a section the same way.
#pragma once

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include "feedback_error_learning/core/lti/polynomial.hpp"
#include "feedback_error_learning/core/types.hpp"

namespace fel {
namespace config {

/// A configuration error; what() is "<path>: <message>".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& path, const std::string& message)
      : std::runtime_error(path.empty() ? message : path + ": " + message), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

class ConfigNode {
 public:
  ConfigNode() = default;
  ConfigNode(YAML::Node node, std::string path) : node_(std::move(node)), path_(std::move(path)) {}

  const std::string& path() const { return path_; }
  const YAML::Node& yaml() const { return node_; }
  bool defined() const { return node_.IsDefined() && !node_.IsNull(); }
  bool isMap() const { return node_.IsMap(); }
  bool isSequence() const { return node_.IsSequence(); }
  bool isScalar() const { return node_.IsScalar(); }
  size_t size() const { return node_.size(); }

  bool has(const std::string& key) const;
  /// A required child. @throws ConfigError "<path>.<key>: missing".
  ConfigNode operator[](const std::string& key) const;
  /// A child that may be absent (then !defined()).
  ConfigNode optional(const std::string& key) const;
  ConfigNode at(size_t i) const;
  /// Keys of a map, in file order.
  std::vector<std::string> keys() const;

  double asDouble() const;
  int asInt() const;
  bool asBool() const;
  std::string asString() const;
  std::vector<double> asDoubleVector() const;
  /// A number, a list (column vector) or a list of lists (rows).
  Mat asMatrix() const;
  Vec asVector() const;
  /// A polynomial as a list of descending coefficients (or a number).
  Polynomial asPolynomial() const;
  /// One of `allowed`. @throws ConfigError listing them.
  std::string asEnum(std::initializer_list<const char*> allowed) const;

  double get(const std::string& key, double def) const;
  int get(const std::string& key, int def) const;
  bool get(const std::string& key, bool def) const;
  std::string get(const std::string& key, const char* def) const;

  /// @throws ConfigError naming the first key not in `allowed` (with the allowed list).
  void allowKeys(std::initializer_list<const char*> allowed) const;
  void allowKeys(const std::vector<std::string>& allowed) const;
  /// @throws ConfigError at this node's path.
  [[noreturn]] void fail(const std::string& message) const;

  /// Runs `fn`, turning a core fel::Error into a ConfigError at this node's path (at the child
  /// `<path>.<key>` when the error names a key).
  template <typename F>
  auto wrap(F&& fn) const -> decltype(fn()) {
    try {
      return fn();
    } catch (const fel::Error& e) {
      if (!e.key().empty()) throw ConfigError(child(e.key()), e.detail());
      fail(e.what());
    }
  }

 private:
  std::string child(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  YAML::Node node_;
  std::string path_;
};

/// Reads a YAML file. @throws ConfigError with the file name and the parser's line/column,
/// or naming the file when it is larger than limits::kMaxYamlFileBytes or has more than
/// limits::kMaxYamlNodes nodes with its aliases expanded (checkYamlSize).
YAML::Node loadYamlFile(const std::string& file);
/// @throws ConfigError at `what` if `root` has more than limits::kMaxYamlNodes nodes, every
/// alias counted once per reference (yaml-cpp shares an alias's node, so loading a bomb is
/// cheap; it is every reader that walks the tree -- a copy, the summary -- that expands it).
void checkYamlSize(const YAML::Node& root, const std::string& what);
/// Applies a `--set a.b.c=value` override (value parsed as YAML; creates missing maps).
/// @throws ConfigError for a malformed override.
void applyOverride(YAML::Node& root, const std::string& assignment);

}  // namespace config
}  // namespace fel
