// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/plants/lti_plant.hpp"
#include "feedback_error_learning/core/lti/gemv.hpp"

namespace fel {

void LtiPlant::Params::validate() const {
  ss.validate();
  require(ss.numStates() > 0, "plant: an LTI plant needs at least one state");
  require(ss.D.cwiseAbs().maxCoeff() == 0.0,
          "plant: must be strictly proper (D = 0): y_k may not depend on u_k");
  require(x0.size() == 0 || x0.size() == ss.numStates(),
          "plant.x0: has " + std::to_string(x0.size()) + " entries, the plant has " +
              std::to_string(ss.numStates()) + " states");
  require(substeps >= 1, "plant.substeps: must be >= 1");
}

LtiPlant::LtiPlant(Params p)
    : OdePlant(p.x0.size() ? p.x0 : Vec::Zero(p.ss.numStates()), p.substeps), p_(std::move(p)) {
  p_.validate();
  // dy/dt = C A x + C B u is known without u when C B = 0 (relative degree >= 2 in every row).
  rate_available_ = (p_.ss.C * p_.ss.B).cwiseAbs().maxCoeff() == 0.0;
  CA_ = p_.ss.C * p_.ss.A;
}

void LtiPlant::outputRateInto(Vec& y_dot) const {
  if (!rate_available_) {
    y_dot.resize(0);
    return;
  }
  gemv(CA_, x_, y_dot);
}

void LtiPlant::derivative(double t, const Vec& x, const Vec& u, Vec& dx) const {
  gemv(p_.ss.A, x, dx);  // = A x + B (u + d), as Eigen's "product + product" assignment
  gemvAdd(p_.ss.B, inputWithDisturbance(u, t), dx);
}

void LtiPlant::derivativeAt(double t, const Eigen::Ref<const Vec>& x, const Vec& u,
                            Eigen::Ref<Vec> dx) const {
  dx.noalias() = p_.ss.A * x;
  dx.noalias() += p_.ss.B * inputWithDisturbance(u, t);
}

void LtiPlant::outputRateAt(const Eigen::Ref<const Vec>& x, Vec& y_dot) const {
  if (!rate_available_) {
    y_dot.resize(0);
    return;
  }
  y_dot.noalias() = CA_ * x;
}

void LtiPlant::step(const Vec& u, double Ts) {
  if (p_.integrator == Integrator::kRk4) {
    OdePlant::step(u, Ts);
    return;
  }
  if (u.size() != p_.ss.numInputs())  // checked every step: no message unless it fails
    throw Error("plant input has size " + std::to_string(u.size()) + ", expected " +
                std::to_string(numInputs()));
  if (zoh_.Ts != Ts) zoh_ = discretizeZoh(p_.ss, Ts);
  // The disturbance is held at its value at the start of the period (ZOH), like u.
  ltiStep(zoh_.Ad, zoh_.Bd, x_, inputWithDisturbance(u, t_), tmp_);
  advanceTime(Ts);
}

}  // namespace fel
