// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/plants/dc_servo.hpp"

#include <algorithm>
#include <cmath>

namespace fel {

namespace {
Vec initialState(const DcServoPlant::Params& p) {
  Vec x(3);
  x << p.theta0, p.omega0, p.ambient_temperature;
  return x;
}
}  // namespace

void DcServoPlant::Params::validate() const {
  require(K_t > 0.0 && std::isfinite(K_t), "plant.K_t: must be > 0 [N m/A]");
  require(R25 > 0.0 && std::isfinite(R25), "plant.R25: must be > 0 [Ohm]");
  require(J_M > 0.0 && std::isfinite(J_M), "plant.J_M: must be > 0 [kg m^2]");
  require(J_L >= 0.0 && std::isfinite(J_L), "plant.J_L: must be >= 0 [kg m^2]");
  require(alpha_cu >= 0.0 && std::isfinite(alpha_cu), "plant.alpha_cu: must be >= 0 [1/degC]");
  require(tau_h > 0.0 && std::isfinite(tau_h), "plant.tau_h: must be > 0 [s]");
  require(std::isfinite(ambient_temperature) && ambient_temperature > -273.15,
          "plant.ambient_temperature: must be a temperature above absolute zero [degC]");
  require(std::isfinite(target_temperature) && target_temperature > -273.15,
          "plant.target_temperature: must be a temperature above absolute zero [degC]");
  require(amplifier_gain != 0.0 && std::isfinite(amplifier_gain), "plant.amplifier_gain: must be non-zero");
  require(voltage_limit >= 0.0, "plant.voltage_limit: must be >= 0 [V] (0 = no limit)");
  require(std::isfinite(theta0) && std::isfinite(omega0), "plant.theta0/omega0: must be finite");
  require(substeps >= 1, "plant.substeps: must be >= 1");
  // R(T) must stay positive over the temperatures we can reach (between T_b and T_e).
  const double tmin = std::min(ambient_temperature, target_temperature);
  require(1.0 + alpha_cu * (tmin - 25.0) > 0.0,
          "plant.ambient_temperature: R(T) = R25 [1 + alpha_cu (T - 25)] must stay > 0");
}

DcServoPlant::DcServoPlant(Params p) : OdePlant(initialState(p), p.substeps), p_(std::move(p)) {
  p_.validate();
}

void DcServoPlant::reset() {
  x0_ = initialState(p_);
  OdePlant::reset();
}

double DcServoPlant::resistance(double temperature) const {
  return p_.R25 * (1.0 + p_.alpha_cu * (temperature - 25.0));
}

void DcServoPlant::transferFunction(double temperature, double& A, double& B) const {
  const double J = p_.J_M + p_.J_L;
  A = 1.0 / p_.K_t;
  B = J * resistance(temperature) / (p_.K_t * p_.K_t);
}

void DcServoPlant::derivative(double t, const Vec& x, const Vec& u, Vec& dx) const {
  const Vec& d = disturbance(t);
  double v = p_.amplifier_gain * (u(0) + (d.size() ? d(0) : 0.0));
  if (p_.voltage_limit > 0.0) v = std::clamp(v, -p_.voltage_limit, p_.voltage_limit);
  const double J = p_.J_M + p_.J_L;
  const double R = resistance(x(2));
  dx(0) = x(1);
  dx(1) = p_.K_t / (J * R) * (v - p_.K_t * x(1));  // (4.3)
  dx(2) = (p_.target_temperature - x(2)) / p_.tau_h;  // generator of (7.2')/(7.3')
}

std::vector<std::string> DcServoPlant::parameterNames() const {
  return {"J_L", "R25", "winding_temperature", "target_temperature", "ambient_temperature"};
}

void DcServoPlant::setParameter(const std::string& name, double value) {
  Params q = p_;
  if (name == "J_L") {
    q.J_L = value;
  } else if (name == "R25") {
    q.R25 = value;
  } else if (name == "target_temperature") {
    q.target_temperature = value;
  } else if (name == "ambient_temperature") {
    q.ambient_temperature = value;
  } else if (name == "winding_temperature") {
    require(std::isfinite(value) && 1.0 + p_.alpha_cu * (value - 25.0) > 0.0,
            "plant parameter winding_temperature: R(T) must stay > 0 [degC]");
    x_(2) = value;
    return;
  } else {
    Plant::setParameter(name, value);
  }
  try {
    q.validate();
  } catch (const Error& e) {
    throw Error("plant parameter " + name + ": " + e.what());
  }
  p_ = q;
}

double DcServoPlant::parameter(const std::string& name) const {
  if (name == "J_L") return p_.J_L;
  if (name == "R25") return p_.R25;
  if (name == "target_temperature") return p_.target_temperature;
  if (name == "ambient_temperature") return p_.ambient_temperature;
  if (name == "winding_temperature") return x_(2);
  return Plant::parameter(name);
}

std::vector<Channel> DcServoPlant::outputChannels() const { return {{"theta", "rad"}}; }
std::vector<Channel> DcServoPlant::inputChannels() const { return {{"voltage", "V"}}; }
std::vector<Channel> DcServoPlant::stateChannels() const {
  return {{"theta", "rad"}, {"omega", "rad/s"}, {"winding_temperature", "degC"}};
}

}  // namespace fel
