// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/references/sine.hpp"

#include <cmath>

namespace fel {

void SineReference::Params::validate() const {
  require(std::isfinite(amplitude), "reference.amplitude: must be finite");
  require(frequency > 0.0 && std::isfinite(frequency), "reference.frequency: must be > 0 [Hz]");
  require(std::isfinite(phase) && std::isfinite(offset), "reference.phase/offset: must be finite");
}

SineReference::SineReference(Params p) : p_(p) { p_.validate(); }

void SineReference::sample(double t, double& r, double& r_dot, double& r_ddot) const {
  const double w = 2.0 * M_PI * p_.frequency;
  const double a = w * t + p_.phase;
  r = p_.offset + p_.amplitude * std::sin(a);
  r_dot = p_.amplitude * w * std::cos(a);
  r_ddot = -p_.amplitude * w * w * std::sin(a);
}

double SineReference::value(double t) const {  // sample()'s r, the same operations
  const double w = 2.0 * M_PI * p_.frequency;
  const double a = w * t + p_.phase;
  return p_.offset + p_.amplitude * std::sin(a);
}

void SineReference::peaks(double& r, double& r_dot, double& r_ddot) const {
  const double w = 2.0 * M_PI * p_.frequency;
  r = std::abs(p_.offset) + std::abs(p_.amplitude);
  r_dot = std::abs(p_.amplitude) * w;
  r_ddot = std::abs(p_.amplitude) * w * w;
}

}  // namespace fel
