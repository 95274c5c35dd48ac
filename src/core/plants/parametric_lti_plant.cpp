// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/plants/parametric_lti_plant.hpp"

#include <cmath>

#include "feedback_error_learning/core/plants/plant_checks.hpp"

namespace fel {

using namespace plant_checks;

ParametricLtiPlant::ParametricLtiPlant(Vec x0, int substeps, Integrator integrator)
    : OdePlant(std::move(x0), substeps), integrator_(integrator) {}

void ParametricLtiPlant::setModel(StateSpace ss) {
  ss.validate();
  require(ss.numStates() == numStates(), "plant: model has the wrong number of states");
  ss_ = std::move(ss);
  zoh_ = DiscreteStateSpace();  // recomputed at the next step
}

Vec ParametricLtiPlant::derivative(double t, const Vec& x, const Vec& u) const {
  return ss_.A * x + ss_.B * plus(u, disturbance(t));
}

void ParametricLtiPlant::step(const Vec& u, double Ts) {
  if (integrator_ == Integrator::kRk4) {
    OdePlant::step(u, Ts);
    return;
  }
  require(u.size() == numInputs(), "plant input has size " + std::to_string(u.size()) +
                                       ", expected " + std::to_string(numInputs()));
  require(Ts > 0.0, "plant step: Ts must be > 0");
  if (zoh_.Ts != Ts) zoh_ = discretizeZoh(ss_, Ts);
  // The disturbance is held at its value at the start of the period (ZOH), like u.
  x_ = zoh_.Ad * x_ + zoh_.Bd * plus(u, disturbance(t_));
  advanceTime(Ts);
}

}  // namespace fel
