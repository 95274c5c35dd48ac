// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/references/multisine.hpp"

#include <cmath>

namespace fel {

void MultisineReference::Params::validate() const {
  require(!components.empty(), "multisine: needs at least one component");
  for (const auto& c : components)
    require(std::isfinite(c.amplitude) && std::isfinite(c.phase) && std::isfinite(c.frequency) &&
                c.frequency >= 0.0,
            "multisine: every component needs finite amplitude, phase and frequency >= 0 [Hz]");
  require(std::isfinite(offset), "multisine: offset must be finite");
}

MultisineReference::MultisineReference(Params p) : p_(std::move(p)) { p_.validate(); }

void MultisineReference::sample(double t, double& r, double& r_dot, double& r_ddot) const {
  r = p_.offset;
  r_dot = 0.0;
  r_ddot = 0.0;
  for (const auto& c : p_.components) {
    const double w = 2.0 * M_PI * c.frequency;
    r += c.amplitude * std::sin(w * t + c.phase);
    r_dot += c.amplitude * w * std::cos(w * t + c.phase);
    r_ddot -= c.amplitude * w * w * std::sin(w * t + c.phase);
  }
}

double MultisineReference::value(double t) const {  // sample()'s r, the same operations
  double r = p_.offset;
  for (const auto& c : p_.components) {
    const double w = 2.0 * M_PI * c.frequency;
    r += c.amplitude * std::sin(w * t + c.phase);
  }
  return r;
}

void MultisineReference::peaks(double& r, double& r_dot, double& r_ddot) const {
  r = std::abs(p_.offset);
  r_dot = r_ddot = 0.0;
  for (const auto& c : p_.components) {
    const double w = 2.0 * M_PI * c.frequency;
    r += std::abs(c.amplitude);
    r_dot += std::abs(c.amplitude) * w;
    r_ddot += std::abs(c.amplitude) * w * w;
  }
}

}  // namespace fel
