// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/plants/model_car.hpp"

#include <cmath>

#include "feedback_error_learning/core/plants/plant_checks.hpp"

namespace fel {

using namespace plant_checks;

void ModelCarPlant::Params::validate() const {
  requireFinite(v, "v");
  require(v != 0.0, "plant.v: must be != 0 [m/s]");
  requirePositive(l, "l", "m");
  requireState(x0, 3);
  require(substeps >= 1, "plant.substeps: must be >= 1");
}

ModelCarPlant::ModelCarPlant(Params p) : OdePlant(initial(p.x0, 3), p.substeps), p_(std::move(p)) {
  p_.validate();
}

void ModelCarPlant::outputRateInto(Vec& y_dot) const {
  y_dot.resize(1);
  y_dot(0) = p_.linear ? p_.v * x_(0) : p_.v * std::sin(x_(0));
}

void ModelCarPlant::derivativeAt(double t, const Eigen::Ref<const Vec>& x, const Vec& u_in,
                                 Eigen::Ref<Vec> dx) const {
  const double u = inputWithDisturbance(u_in, t)(0);
  if (p_.linear) {
    dx << (p_.v / p_.l) * u, p_.v * x(0), p_.v;
  } else {
    dx << (p_.v / p_.l) * std::tan(u), p_.v * std::sin(x(0)), p_.v * std::cos(x(0));
  }
}

void ModelCarPlant::outputAt(const Eigen::Ref<const Vec>& x, Vec& y) const {
  y.resize(1);
  y(0) = x(1);
}

void ModelCarPlant::outputRateAt(const Eigen::Ref<const Vec>& x, Vec& y_dot) const {
  y_dot.resize(1);
  y_dot(0) = p_.linear ? p_.v * x(0) : p_.v * std::sin(x(0));
}

void ModelCarPlant::derivative(double t, const Vec& x, const Vec& u_in, Vec& dx) const {
  const double u = inputWithDisturbance(u_in, t)(0);
  if (p_.linear) {
    dx << (p_.v / p_.l) * u, p_.v * x(0), p_.v;
  } else {
    dx << (p_.v / p_.l) * std::tan(u), p_.v * std::sin(x(0)), p_.v * std::cos(x(0));
  }
}

void ModelCarPlant::setParameter(const std::string& name, double value) {
  Params q = p_;
  if (name == "v") q.v = value;
  else if (name == "l") q.l = value;
  else unknownParameter(type(), name, parameterNames());
  q.validate();
  p_ = q;
}

double ModelCarPlant::parameter(const std::string& name) const {
  if (name == "v") return p_.v;
  if (name == "l") return p_.l;
  unknownParameter(type(), name, parameterNames());
}

std::vector<Channel> ModelCarPlant::outputChannels() const { return {{"lateral_position", "m"}}; }
std::vector<Channel> ModelCarPlant::inputChannels() const { return {{"steering_angle", "rad"}}; }
std::vector<Channel> ModelCarPlant::stateChannels() const {
  return {{"heading", "rad"}, {"lateral_position", "m"}, {"longitudinal_position", "m"}};
}

}  // namespace fel
