// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/plants/lti_plant.hpp"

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
}

Vec LtiPlant::outputRate() const {
  if (!rate_available_) return Vec();
  return p_.ss.C * p_.ss.A * x_;
}

Vec LtiPlant::derivative(double t, const Vec& x, const Vec& u) const {
  const Vec d = disturbance(t);
  if (d.size()) return p_.ss.A * x + p_.ss.B * (u + d);
  return p_.ss.A * x + p_.ss.B * u;
}

void LtiPlant::step(const Vec& u, double Ts) {
  if (p_.integrator == Integrator::kRk4) {
    OdePlant::step(u, Ts);
    return;
  }
  if (u.size() != numInputs())  // checked every step: no message unless it fails
    throw Error("plant input has size " + std::to_string(u.size()) + ", expected " +
                std::to_string(numInputs()));
  if (zoh_.Ts != Ts) zoh_ = discretizeZoh(p_.ss, Ts);
  // The disturbance is held at its value at the start of the period (ZOH), like u.
  const Vec d = disturbance(t_);
  tmp_.noalias() = zoh_.Ad * x_;
  if (d.size()) tmp_.noalias() += zoh_.Bd * (u + d);
  else tmp_.noalias() += zoh_.Bd * u;
  x_.swap(tmp_);
  advanceTime(Ts);
}

}  // namespace fel
