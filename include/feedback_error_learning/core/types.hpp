// SPDX-License-Identifier: BSD-3-Clause
/// @file types.hpp
/// Common aliases and the error type of the ROS-free core. SI units everywhere inside the core
/// (rad, m, s, V); degrees appear only in reports.
#pragma once

#include <Eigen/Dense>

#include <stdexcept>
#include <string>

namespace fel {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

/// Thrown when a precondition of the core is violated (bad parameter, bad dimension). The
/// message names the offending parameter. An error about one parameter of a block can carry
/// that parameter's key, relative to the block's configuration section (e.g. "alpha" of a law):
/// the config layer then reports it at "<section>.<key>" (ConfigNode::wrap), so the core never
/// needs to know where in a YAML file the block was configured.
class Error : public std::invalid_argument {
 public:
  explicit Error(const std::string& what) : std::invalid_argument(what), detail_(what) {}
  Error(const std::string& key, const std::string& message)
      : std::invalid_argument(key + ": " + message), key_(key), detail_(message) {}
  /// The parameter's key ("" when the error names none).
  const std::string& key() const { return key_; }
  /// The message without the key.
  const std::string& detail() const { return detail_; }

 private:
  std::string key_, detail_;
};

/// Throws fel::Error(message) unless `condition` holds. On a per-step path pass a string
/// literal (the const char* overload builds no string unless it throws) or test the condition
/// first: a concatenated message is built, and allocated, on every call.
inline void require(bool condition, const std::string& message) {
  if (!condition) throw Error(message);
}
inline void require(bool condition, const char* message) {
  if (!condition) throw Error(message);
}
/// Throws fel::Error(key, message) unless `condition` holds.
inline void requireKey(bool condition, const std::string& key, const std::string& message) {
  if (!condition) throw Error(key, message);
}

/// True when every entry of `v` is finite (no NaN, no Inf).
inline bool allFinite(const Mat& m) { return m.allFinite(); }

}  // namespace fel
