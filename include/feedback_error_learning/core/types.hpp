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
/// message names the offending parameter so that the config layer can prefix its YAML path.
class Error : public std::invalid_argument {
 public:
  explicit Error(const std::string& what) : std::invalid_argument(what) {}
};

/// Throws fel::Error(message) unless `condition` holds.
inline void require(bool condition, const std::string& message) {
  if (!condition) throw Error(message);
}

/// True when every entry of `v` is finite (no NaN, no Inf).
inline bool allFinite(const Mat& m) { return m.allFinite(); }

}  // namespace fel
