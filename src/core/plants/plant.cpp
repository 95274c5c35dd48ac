// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/plants/plant.hpp"

#include <cmath>

namespace fel {

void Plant::setParameter(const std::string& name, double) {
  throw Error("plant '" + type() + "' has no run-time parameter '" + name + "'");
}

double Plant::parameter(const std::string& name) const {
  throw Error("plant '" + type() + "' has no run-time parameter '" + name + "'");
}

namespace {
std::vector<Channel> numbered(const char* prefix, int n) {
  std::vector<Channel> c;
  for (int i = 0; i < n; ++i) c.push_back({prefix + std::to_string(i), ""});
  return c;
}
}  // namespace

std::vector<Channel> Plant::outputChannels() const { return numbered("y", numOutputs()); }
std::vector<Channel> Plant::inputChannels() const { return numbered("u", numInputs()); }
std::vector<Channel> Plant::stateChannels() const { return numbered("x", numStates()); }

void Plant::derivativeAt(double, const Eigen::Ref<const Vec>&, const Vec&, Eigen::Ref<Vec>) const {
  throw Error("plant '" + type() + "' has no continuous-time form (simulation.integrator: continuous)");
}

void Plant::outputAt(const Eigen::Ref<const Vec>&, Vec&) const {
  throw Error("plant '" + type() + "' has no continuous-time form (simulation.integrator: continuous)");
}

void Plant::outputRateAt(const Eigen::Ref<const Vec>&, Vec& y_dot) const { y_dot.resize(0); }

const Vec& Plant::disturbedInput(const Vec& u, double t) const {
  const Vec& d = disturbance(t);
  if (d.size() == 0) return u;
  if (d.size() != u.size())
    throw Error("plant.disturbance: has " + std::to_string(d.size()) + " channels, the plant has " +
                std::to_string(u.size()) + " inputs");
  ud_ = u + d;
  return ud_;
}

void Plant::assignState(const Vec&) {
  throw Error("plant '" + type() + "': its state cannot be set");
}

void Plant::setStateAt(const Vec& x, double t) {
  assignState(x);
  t_ = t;
}

OdePlant::OdePlant(Vec x0, int substeps) : x_(x0), x0_(std::move(x0)), substeps_(substeps) {
  require(substeps >= 1, "substeps must be >= 1");
}

void OdePlant::setState(const Vec& x) {
  require(x.size() == x_.size(), "plant state has size " + std::to_string(x.size()) +
                                     ", expected " + std::to_string(x_.size()));
  x_ = x;
}

void OdePlant::step(const Vec& u, double Ts) {
  if (u.size() != numInputs())  // checked every step: no message unless it fails
    throw Error("plant input has size " + std::to_string(u.size()) + ", expected " +
                std::to_string(numInputs()));
  require(Ts > 0.0, "plant step: Ts must be > 0");
  const double h = Ts / substeps_;
  const double t0 = t_;
  for (int i = 0; i < substeps_; ++i) {
    const double t = t0 + i * h;
    k1_.resize(x_.size());
    k2_.resize(x_.size());
    k3_.resize(x_.size());
    k4_.resize(x_.size());
    derivative(t, x_, u, k1_);
    xs_ = x_ + 0.5 * h * k1_;
    derivative(t + 0.5 * h, xs_, u, k2_);
    xs_ = x_ + 0.5 * h * k2_;
    derivative(t + 0.5 * h, xs_, u, k3_);
    xs_ = x_ + h * k3_;
    derivative(t + h, xs_, u, k4_);
    x_ += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  }
  advanceTime(Ts);
}

}  // namespace fel
