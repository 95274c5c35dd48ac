// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/references/step.hpp"

#include <cmath>
#include <limits>

namespace fel {

namespace {
bool finite(double v) { return std::isfinite(v); }
}  // namespace

void StepReference::Params::validate() const {
  require(finite(amplitude), "reference.amplitude: must be finite");
  require(finite(time) && time >= 0.0, "reference.time: must be >= 0 [s]");
  require(finite(offset), "reference.offset: must be finite");
}

StepReference::StepReference(Params p) : p_(p) { p_.validate(); }

void StepReference::sample(double t, double& r, double& r_dot, double& r_ddot) const {
  r = t >= p_.time ? p_.offset + p_.amplitude : p_.offset;
  r_dot = r_ddot = 0.0;
}

double StepReference::nextBreak(double t) const {
  return t < p_.time ? p_.time : std::numeric_limits<double>::infinity();
}

void StepReference::peaks(double& r, double& r_dot, double& r_ddot) const {
  r = std::max(std::abs(p_.offset), std::abs(p_.offset + p_.amplitude));
  r_dot = r_ddot = 0.0;
}

}  // namespace fel
