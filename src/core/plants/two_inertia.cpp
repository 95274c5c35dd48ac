// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/plants/two_inertia.hpp"

#include <cmath>

#include "feedback_error_learning/core/plants/plant_checks.hpp"

namespace fel {

using namespace plant_checks;

void TwoInertiaPlant::Params::validate() const {
  requirePositive(m1, "m1", "kg");
  requirePositive(m2, "m2", "kg");
  requirePositive(k, "k", "N/m");
  requireNonNegative(d, "d", "N s/m");
  requireState(x0, 4);
  require(substeps >= 1, "plant.substeps: must be >= 1");
}

StateSpace TwoInertiaPlant::modelOf(const Params& p) {
  StateSpace ss;
  ss.A = pairA(p.m1, p.m2, p.k, p.d);
  ss.B = Mat::Zero(4, 1);
  ss.B(1, 0) = 1.0 / p.m1;
  ss.C = Mat::Zero(1, 4);
  ss.C(0, p.load_side ? 2 : 0) = 1.0;
  ss.D = Mat::Zero(1, 1);
  return ss;
}

TwoInertiaPlant::TwoInertiaPlant(Params p)
    : ParametricLtiPlant((p.validate(), initial(p.x0, 4)), p.substeps, p.integrator), p_(std::move(p)) {
  setModel(modelOf(p_));
}

void TwoInertiaPlant::outputRateInto(Vec& y_dot) const {
  y_dot.resize(1);
  y_dot(0) = x_(p_.load_side ? 3 : 1);
}

void TwoInertiaPlant::outputRateAt(const Eigen::Ref<const Vec>& x, Vec& y_dot) const {
  y_dot.resize(1);
  y_dot(0) = x(p_.load_side ? 3 : 1);
}

void TwoInertiaPlant::setParameter(const std::string& name, double value) {
  p_ = withPairParameter(p_, type(), parameterNames(), name, value);
  setModel(modelOf(p_));
}

double TwoInertiaPlant::parameter(const std::string& name) const {
  return pairParameter(p_, type(), parameterNames(), name);
}

std::vector<Channel> TwoInertiaPlant::outputChannels() const { return {{p_.load_side ? "load_position" : "motor_position", "m"}}; }
std::vector<Channel> TwoInertiaPlant::inputChannels() const { return {{"force", "N"}}; }
std::vector<Channel> TwoInertiaPlant::stateChannels() const {
  return {{"motor_position", "m"}, {"motor_velocity", "m/s"}, {"load_position", "m"}, {"load_velocity", "m/s"}};
}

}  // namespace fel
