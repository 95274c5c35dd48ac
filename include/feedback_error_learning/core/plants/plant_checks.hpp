// SPDX-License-Identifier: BSD-3-Clause
/// @file plant_checks.hpp
/// Shared checks and helpers for plant implementations (the physical plants use them): parameter
/// checks that name the key (plant.<name>), the mass-spring-damper pair of the coupled carts and
/// the two-inertia system.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "feedback_error_learning/core/lti/state_space.hpp"

namespace fel {
namespace plant_checks {

inline std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

inline void requireFinite(double v, const std::string& name) {
  require(std::isfinite(v), "plant." + name + ": must be finite (got " + num(v) + ")");
}
inline void requirePositive(double v, const std::string& name, const std::string& unit) {
  require(std::isfinite(v) && v > 0.0, "plant." + name + ": must be > 0 [" + unit + "] (got " + num(v) + ")");
}
inline void requireNonNegative(double v, const std::string& name, const std::string& unit) {
  require(std::isfinite(v) && v >= 0.0, "plant." + name + ": must be >= 0 [" + unit + "] (got " + num(v) + ")");
}
inline void requireState(const Vec& x0, int n) {
  require(x0.size() == 0 || x0.size() == n, "plant.x0: has " + std::to_string(x0.size()) +
                                                " entries, the plant has " + std::to_string(n) + " states");
  require(x0.allFinite(), "plant.x0: must be finite");
}
inline Vec initial(const Vec& x0, int n) { return x0.size() ? x0 : Vec(Vec::Zero(n)); }

[[noreturn]] inline void unknownParameter(const std::string& type, const std::string& name,
                                   const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw Error("plant '" + type + "' has no run-time parameter '" + name + "' (expected one of: " + list + ")");
}

// The shared mass-spring-damper pair of the carts and the two-inertia system.
inline Mat pairA(double m1, double m2, double k, double d) {
  Mat A(4, 4);
  A << 0, 1, 0, 0,
      -k / m1, -d / m1, k / m1, d / m1,
      0, 0, 0, 1,
      k / m2, d / m2, -k / m2, -d / m2;
  return A;
}

// The coupled carts and the two-inertia system share the parameters m1, m2, k, d of one
// mass-spring-damper pair; one accessor serves both (returns nullptr for another name).
template <typename P>
auto pairField(P& p, const std::string& name) -> decltype(&p.m1) {
  if (name == "m1") return &p.m1;
  if (name == "m2") return &p.m2;
  if (name == "k") return &p.k;
  if (name == "d") return &p.d;
  return nullptr;
}

// Params p with the pair parameter `name` set to value and validated (p is left untouched on
// any error); the name check is that of pairField.
template <typename P>
P withPairParameter(const P& p, const std::string& type, const std::vector<std::string>& names,
                    const std::string& name, double value) {
  P q = p;
  double* field = pairField(q, name);
  if (!field) unknownParameter(type, name, names);
  *field = value;
  q.validate();
  return q;
}

template <typename P>
double pairParameter(const P& p, const std::string& type, const std::vector<std::string>& names,
                     const std::string& name) {
  const double* field = pairField(p, name);
  if (!field) unknownParameter(type, name, names);
  return *field;
}

}  // namespace plant_checks
}  // namespace fel
