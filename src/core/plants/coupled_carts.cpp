// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/plants/coupled_carts.hpp"

#include <cmath>

#include "feedback_error_learning/core/plants/plant_checks.hpp"

namespace fel {

using namespace plant_checks;

void CoupledCartsPlant::Params::validate() const {
  requirePositive(m1, "m1", "kg");
  requirePositive(m2, "m2", "kg");
  requireNonNegative(k, "k", "N/m");
  requireNonNegative(d, "d", "N s/m");
  requireState(x0, 4);
  require(substeps >= 1, "plant.substeps: must be >= 1");
}

StateSpace CoupledCartsPlant::modelOf(const Params& p) {
  StateSpace ss;
  ss.A = pairA(p.m1, p.m2, p.k, p.d);
  ss.B = Mat::Zero(4, 2);
  ss.B(1, 0) = 1.0 / p.m1;
  ss.B(3, 1) = 1.0 / p.m2;
  ss.C = Mat::Zero(2, 4);
  ss.C(0, 0) = 1.0;
  ss.C(1, 2) = 1.0;
  ss.D = Mat::Zero(2, 2);
  return ss;
}

CoupledCartsPlant::CoupledCartsPlant(Params p)
    : ParametricLtiPlant((p.validate(), initial(p.x0, 4)), p.substeps, p.integrator), p_(std::move(p)) {
  setModel(modelOf(p_));
}

void CoupledCartsPlant::outputRateInto(Vec& y_dot) const {
  y_dot.resize(2);
  y_dot << x_(1), x_(3);
}

void CoupledCartsPlant::outputRateAt(const Eigen::Ref<const Vec>& x, Vec& y_dot) const {
  y_dot.resize(2);
  y_dot << x(1), x(3);
}

void CoupledCartsPlant::setParameter(const std::string& name, double value) {
  p_ = withPairParameter(p_, type(), parameterNames(), name, value);
  setModel(modelOf(p_));
}

double CoupledCartsPlant::parameter(const std::string& name) const {
  return pairParameter(p_, type(), parameterNames(), name);
}

std::vector<Channel> CoupledCartsPlant::outputChannels() const { return {{"cart_A_position", "m"}, {"cart_B_position", "m"}}; }
std::vector<Channel> CoupledCartsPlant::inputChannels() const { return {{"force_on_A", "N"}, {"force_on_B", "N"}}; }
std::vector<Channel> CoupledCartsPlant::stateChannels() const {
  return {{"cart_A_position", "m"}, {"cart_A_velocity", "m/s"}, {"cart_B_position", "m"}, {"cart_B_velocity", "m/s"}};
}

}  // namespace fel
