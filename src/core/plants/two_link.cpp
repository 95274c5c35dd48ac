// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/plants/two_link.hpp"

#include <cmath>

#include "feedback_error_learning/core/plants/plant_checks.hpp"

namespace fel {

using namespace plant_checks;

void TwoLinkPlant::Params::validate() const {
  requireNonNegative(m1, "m1", "kg");
  requireNonNegative(m2, "m2", "kg");
  requirePositive(l, "l", "m");
  requireNonNegative(J_m1, "J_m1", "kg m^2");
  requireNonNegative(J_m2, "J_m2", "kg m^2");
  // det M = a1 a2 - (m2 l^2 cos)^2 with a_i = J_mi + (m1+m2) l^2 >= J_mi + m1 l^2 + m2 l^2 |cos|,
  // so M > 0 for every q iff J_mi + m1 l^2 > 0 for both i.
  require(J_m1 + m1 * l * l > 0.0 && J_m2 + m1 * l * l > 0.0,
          "plant: the inertia matrix is singular at q2 - q1 = 0 (need J_m1, J_m2 > 0 or m1 > 0)");
  requireState(x0, 4);
  require(substeps >= 1, "plant.substeps: must be >= 1");
}

TwoLinkPlant::TwoLinkPlant(Params p) : OdePlant((p.validate(), initial(p.x0, 4)), p.substeps), p_(std::move(p)) {}

void TwoLinkPlant::inertiaInto(const Vec& q, Mat& M) const {
  const double l2 = p_.l * p_.l, c = std::cos(q(1) - q(0));
  M.resize(2, 2);
  M << p_.J_m1 + (p_.m1 + p_.m2) * l2, p_.m2 * l2 * c,
      p_.m2 * l2 * c, p_.J_m2 + (p_.m1 + p_.m2) * l2;
}

Mat TwoLinkPlant::inertia(const Vec& q) const {
  Mat M;
  inertiaInto(q, M);
  return M;
}

void TwoLinkPlant::coriolisInto(const Vec& q, const Vec& qd, Vec& c) const {
  const double k = p_.m2 * p_.l * p_.l * std::sin(q(1) - q(0));
  c.resize(2);
  c << -k * qd(1) * qd(1), k * qd(0) * qd(0);
}

Vec TwoLinkPlant::coriolis(const Vec& q, const Vec& qd) const {
  Vec c;
  coriolisInto(q, qd, c);
  return c;
}

double TwoLinkPlant::kineticEnergy(const Vec& x) const {
  const Vec qd = x.tail(2);
  return 0.5 * qd.dot(inertia(x.head(2)) * qd);
}

void TwoLinkPlant::derivative(double t, const Vec& x, const Vec& u, Vec& dx) const {
  const Vec& tau = inputWithDisturbance(u, t);
  q_ = x.head(2);
  qd_ = x.tail(2);
  inertiaInto(q_, M_);
  coriolisInto(q_, qd_, rhs_);
  rhs_ = tau - rhs_;
  ldlt_.compute(M_);  // M is symmetric positive definite
  qdd_ = ldlt_.solve(rhs_);
  dx << qd_, qdd_;
}

void TwoLinkPlant::setParameter(const std::string& name, double value) {
  Params q = p_;
  if (name == "m1") q.m1 = value;
  else if (name == "m2") q.m2 = value;
  else if (name == "l") q.l = value;
  else if (name == "J_m1") q.J_m1 = value;
  else if (name == "J_m2") q.J_m2 = value;
  else unknownParameter(type(), name, parameterNames());
  q.validate();
  p_ = q;
}

double TwoLinkPlant::parameter(const std::string& name) const {
  if (name == "m1") return p_.m1;
  if (name == "m2") return p_.m2;
  if (name == "l") return p_.l;
  if (name == "J_m1") return p_.J_m1;
  if (name == "J_m2") return p_.J_m2;
  unknownParameter(type(), name, parameterNames());
}

std::vector<Channel> TwoLinkPlant::outputChannels() const { return {{"q1", "rad"}, {"q2", "rad"}}; }
std::vector<Channel> TwoLinkPlant::inputChannels() const { return {{"tau1", "N m"}, {"tau2", "N m"}}; }
std::vector<Channel> TwoLinkPlant::stateChannels() const {
  return {{"q1", "rad"}, {"q2", "rad"}, {"q1_dot", "rad/s"}, {"q2_dot", "rad/s"}};
}

}  // namespace fel
