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
    const Vec k1 = derivative(t, x_, u);
    const Vec k2 = derivative(t + 0.5 * h, x_ + 0.5 * h * k1, u);
    const Vec k3 = derivative(t + 0.5 * h, x_ + 0.5 * h * k2, u);
    const Vec k4 = derivative(t + h, x_ + h * k3, u);
    x_ += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  advanceTime(Ts);
}

}  // namespace fel
