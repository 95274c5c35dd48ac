// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/plant_models.hpp"

#include <cmath>
#include <cstdio>

namespace fel {

namespace {

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

void requireFinite(double v, const std::string& name) {
  require(std::isfinite(v), "plant." + name + ": must be finite (got " + num(v) + ")");
}
void requirePositive(double v, const std::string& name, const std::string& unit) {
  require(std::isfinite(v) && v > 0.0, "plant." + name + ": must be > 0 [" + unit + "] (got " + num(v) + ")");
}
void requireNonNegative(double v, const std::string& name, const std::string& unit) {
  require(std::isfinite(v) && v >= 0.0, "plant." + name + ": must be >= 0 [" + unit + "] (got " + num(v) + ")");
}
void requireState(const Vec& x0, int n) {
  require(x0.size() == 0 || x0.size() == n, "plant.x0: has " + std::to_string(x0.size()) +
                                                " entries, the plant has " + std::to_string(n) + " states");
  require(x0.allFinite(), "plant.x0: must be finite");
}
Vec initial(const Vec& x0, int n) { return x0.size() ? x0 : Vec(Vec::Zero(n)); }

[[noreturn]] void unknownParameter(const std::string& type, const std::string& name,
                                   const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw Error("plant '" + type + "' has no run-time parameter '" + name + "' (expected one of: " + list + ")");
}

// The shared mass-spring-damper pair of the carts and the two-inertia system.
Mat pairA(double m1, double m2, double k, double d) {
  Mat A(4, 4);
  A << 0, 1, 0, 0,
      -k / m1, -d / m1, k / m1, d / m1,
      0, 0, 0, 1,
      k / m2, d / m2, -k / m2, -d / m2;
  return A;
}

// Input plus the disturbance at time t (if any).
Vec plus(const Vec& u, const Vec& d) {
  if (!d.size()) return u;
  require(d.size() == u.size(), "plant.disturbance: has " + std::to_string(d.size()) +
                                    " channels, the plant has " + std::to_string(u.size()) + " inputs");
  return u + d;
}


// The coupled carts and the two-inertia system share the parameters m1, m2, k, d of one
// mass-spring-damper pair; one accessor serves both (returns nullptr for another name).
template <typename P>
auto pairField(P& p, const std::string& name) -> decltype(&p.m1) {
  if (name == "m1") return &p.m1;
  if (name == "m2") return &p.m2;
  if (name == "k") return &p.k;
  if (name == "d") return &p.d;
  return nullptr;
}

// Params p with the pair parameter `name` set to value and validated (p is left untouched on
// any error); the name check is that of pairField.
template <typename P>
P withPairParameter(const P& p, const std::string& type, const std::vector<std::string>& names,
                    const std::string& name, double value) {
  P q = p;
  double* field = pairField(q, name);
  if (!field) unknownParameter(type, name, names);
  *field = value;
  q.validate();
  return q;
}

template <typename P>
double pairParameter(const P& p, const std::string& type, const std::vector<std::string>& names,
                     const std::string& name) {
  const double* field = pairField(p, name);
  if (!field) unknownParameter(type, name, names);
  return *field;
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// Model car
// ---------------------------------------------------------------------------------------------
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

Vec ModelCarPlant::outputRate() const {
  Vec r(1);
  r(0) = p_.linear ? p_.v * x_(0) : p_.v * std::sin(x_(0));
  return r;
}

Vec ModelCarPlant::derivative(double t, const Vec& x, const Vec& u_in) const {
  const double u = plus(u_in, disturbance(t))(0);
  Vec dx(3);
  if (p_.linear) {
    dx << (p_.v / p_.l) * u, p_.v * x(0), p_.v;
  } else {
    dx << (p_.v / p_.l) * std::tan(u), p_.v * std::sin(x(0)), p_.v * std::cos(x(0));
  }
  return dx;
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

// ---------------------------------------------------------------------------------------------
// Parametric LTI base
// ---------------------------------------------------------------------------------------------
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

// ---------------------------------------------------------------------------------------------
// Coupled carts
// ---------------------------------------------------------------------------------------------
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

Vec CoupledCartsPlant::outputRate() const {
  Vec r(2);
  r << x_(1), x_(3);
  return r;
}

void CoupledCartsPlant::setParameter(const std::string& name, double value) {
  p_ = withPairParameter(p_, type(), parameterNames(), name, value);
  setModel(modelOf(p_));
}

double CoupledCartsPlant::parameter(const std::string& name) const {
  return pairParameter(p_, type(), parameterNames(), name);
}

// ---------------------------------------------------------------------------------------------
// Two-inertia resonance system
// ---------------------------------------------------------------------------------------------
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

Vec TwoInertiaPlant::outputRate() const {
  Vec r(1);
  r(0) = x_(p_.load_side ? 3 : 1);
  return r;
}

void TwoInertiaPlant::setParameter(const std::string& name, double value) {
  p_ = withPairParameter(p_, type(), parameterNames(), name, value);
  setModel(modelOf(p_));
}

double TwoInertiaPlant::parameter(const std::string& name) const {
  return pairParameter(p_, type(), parameterNames(), name);
}

// ---------------------------------------------------------------------------------------------
// 2-link manipulator
// ---------------------------------------------------------------------------------------------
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

Mat TwoLinkPlant::inertia(const Vec& q) const {
  const double l2 = p_.l * p_.l, c = std::cos(q(1) - q(0));
  Mat M(2, 2);
  M << p_.J_m1 + (p_.m1 + p_.m2) * l2, p_.m2 * l2 * c,
      p_.m2 * l2 * c, p_.J_m2 + (p_.m1 + p_.m2) * l2;
  return M;
}

Vec TwoLinkPlant::coriolis(const Vec& q, const Vec& qd) const {
  const double k = p_.m2 * p_.l * p_.l * std::sin(q(1) - q(0));
  Vec c(2);
  c << -k * qd(1) * qd(1), k * qd(0) * qd(0);
  return c;
}

double TwoLinkPlant::kineticEnergy(const Vec& x) const {
  const Vec qd = x.tail(2);
  return 0.5 * qd.dot(inertia(x.head(2)) * qd);
}

Vec TwoLinkPlant::derivative(double t, const Vec& x, const Vec& u) const {
  const Vec tau = plus(u, disturbance(t));
  const Vec q = x.head(2), qd = x.tail(2);
  const Mat M = inertia(q);
  const Vec qdd = M.ldlt().solve(tau - coriolis(q, qd));  // M is symmetric positive definite
  Vec dx(4);
  dx << qd, qdd;
  return dx;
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

}  // namespace fel
