// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/references/reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fel {

void ReferenceChannel::peaks(double& r, double& r_dot, double& r_ddot) const {
  r = r_dot = r_ddot = 0.0;
}

double ReferenceChannel::value(double t) const {
  double r, r_dot, r_ddot;
  sample(t, r, r_dot, r_ddot);
  return r;
}

double ReferenceChannel::nextBreak(double) const { return std::numeric_limits<double>::infinity(); }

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

void Reference::sampleInto(double t, ReferenceSample& s) const { sampleInto(t, s, true); }

void Reference::sampleSlow(double t, ReferenceSample& s, bool rates) const {
  const int m = size();
  if (!rates) {
    if (s.r.size() != m) s.r.resize(m);
    if (s.r_dot.size() != 0) s.r_dot.resize(0);
    if (s.r_ddot.size() != 0) s.r_ddot.resize(0);
    double* r = s.r.data();
    for (int i = 0; i < m; ++i) r[i] = channels_[static_cast<size_t>(i)]->value(t);
    return;
  }
  s.r.resize(m);
  s.r_dot.resize(m);
  s.r_ddot.resize(m);
  for (int i = 0; i < m; ++i) channels_[static_cast<size_t>(i)]->sample(t, s.r(i), s.r_dot(i), s.r_ddot(i));
}

double Reference::nextBreak(double t) const {
  double b = std::numeric_limits<double>::infinity();
  for (const auto& c : channels_) b = std::min(b, c->nextBreak(t));
  return b;
}

}  // namespace fel
