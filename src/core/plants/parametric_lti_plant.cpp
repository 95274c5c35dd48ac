// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/plants/parametric_lti_plant.hpp"

#include <cmath>

#include "feedback_error_learning/core/plants/plant_checks.hpp"
#include "feedback_error_learning/core/lti/gemv.hpp"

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

void ParametricLtiPlant::derivative(double t, const Vec& x, const Vec& u, Vec& dx) const {
  gemv(ss_.A, x, dx);  // = A x + B (u + d), as Eigen's "product + product" assignment
  gemvAdd(ss_.B, inputWithDisturbance(u, t), dx);
}

void ParametricLtiPlant::derivativeAt(double t, const Eigen::Ref<const Vec>& x, const Vec& u,
                                      Eigen::Ref<Vec> dx) const {
  dx.noalias() = ss_.A * x;
  dx.noalias() += ss_.B * inputWithDisturbance(u, t);
}

void ParametricLtiPlant::step(const Vec& u, double Ts) {
  if (integrator_ == Integrator::kRk4) {
    OdePlant::step(u, Ts);
    return;
  }
  if (u.size() != numInputs())  // checked every step: no message unless it fails
    throw Error("plant input has size " + std::to_string(u.size()) + ", expected " +
                std::to_string(numInputs()));
  require(Ts > 0.0, "plant step: Ts must be > 0");
  if (zoh_.Ts != Ts) zoh_ = discretizeZoh(ss_, Ts);
  // The disturbance is held at its value at the start of the period (ZOH), like u.
  // = Ad x + Bd (u + d), as Eigen's "product + product" assignment
  ltiStep(zoh_.Ad, zoh_.Bd, x_, inputWithDisturbance(u, t_), tmp_);
  advanceTime(Ts);
}

}  // namespace fel
