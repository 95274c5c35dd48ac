// SPDX-License-Identifier: BSD-3-Clause
/// @file conversions.hpp
/// Message vectors <-> Eigen, the sim-time stamp of a step, and the adapters' wall-clock
/// throttle.
#pragma once

#include <ros/ros.h>

#include <cstdio>
#include <string>
#include <vector>

#include "feedback_error_learning/core/types.hpp"

namespace fel {
namespace graph {

inline Vec toVec(const std::vector<double>& v) {
  return v.empty() ? Vec() : Vec(Eigen::Map<const Vec>(v.data(), static_cast<Eigen::Index>(v.size())));
}
inline std::vector<double> toStd(const Vec& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
/// toVec / toStd into existing storage: no allocation once `out` has held this size (the
/// per-step paths, doc/testing.md "Allocation").
inline void copyInto(const std::vector<double>& v, Vec& out) {
  if (out.size() != static_cast<Eigen::Index>(v.size())) out.resize(static_cast<Eigen::Index>(v.size()));
  if (!v.empty()) out = Eigen::Map<const Vec>(v.data(), static_cast<Eigen::Index>(v.size()));
}
inline void copyInto(const Vec& v, std::vector<double>& out) { out.assign(v.data(), v.data() + v.size()); }
/// Header stamp of step k: t_k = k Ts (the sim time every node agrees on).
inline ros::Time stampOf(unsigned long long k, double Ts) { return ros::Time(static_cast<double>(k) * Ts); }

/// A number in a service answer or log line: printf's %g (2.25e-06, 0.5, 30), never
/// std::to_string's fixed six decimals (which prints 2.25e-6 as 0.000002).
inline std::string numberText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// True (and `last` := now) when at least `period_s` of wall time has passed since `last`: the
/// adapters' 1 Hz diagnostics throttle.
inline bool wallPeriodDue(ros::WallTime& last, double period_s) {
  const ros::WallTime now = ros::WallTime::now();
  if ((now - last).toSec() < period_s) return false;
  last = now;
  return true;
}

}  // namespace graph
}  // namespace fel
