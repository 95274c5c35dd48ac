// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/reference.hpp"

#include <cmath>

namespace fel {

void ReferenceChannel::peaks(double& r, double& r_dot, double& r_ddot) const {
  r = r_dot = r_ddot = 0.0;
}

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

void SineReference::peaks(double& r, double& r_dot, double& r_ddot) const {
  const double w = 2.0 * M_PI * p_.frequency;
  r = std::abs(p_.offset) + std::abs(p_.amplitude);
  r_dot = std::abs(p_.amplitude) * w;
  r_ddot = std::abs(p_.amplitude) * w * w;
}

Reference::Reference(std::vector<std::unique_ptr<ReferenceChannel>> channels)
    : channels_(std::move(channels)) {
  for (const auto& c : channels_) require(c != nullptr, "reference: null channel");
}

Reference::Reference(const Reference& o) {
  for (const auto& c : o.channels_) channels_.push_back(c->clone());
}

Reference& Reference::operator=(const Reference& o) {
  if (this != &o) {
    channels_.clear();
    for (const auto& c : o.channels_) channels_.push_back(c->clone());
  }
  return *this;
}

ReferenceSample Reference::sample(double t) const {
  ReferenceSample s;
  sampleInto(t, s);
  return s;
}

void Reference::sampleInto(double t, ReferenceSample& s) const {
  const int m = size();
  s.r.resize(m);
  s.r_dot.resize(m);
  s.r_ddot.resize(m);
  for (int i = 0; i < m; ++i) channels_[static_cast<size_t>(i)]->sample(t, s.r(i), s.r_dot(i), s.r_ddot(i));
}

}  // namespace fel
