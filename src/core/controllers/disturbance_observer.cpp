// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/controllers/disturbance_observer.hpp"

#include <cmath>
#include <limits>

namespace fel {

void DisturbanceObserver::Params::validate() const {
  const std::string path = "feedback_controller.disturbance_observer";
  require(!nominal.empty(), path + ".nominal: needs a nominal plant per channel");
  require(std::isfinite(cutoff) && cutoff > 0.0, path + ".cutoff: must be > 0 [rad/s]");
  require(order >= 0, path + ".order: must be >= 1 (or 0 = the relative degree of the nominal plant)");
  int rmax = 0;
  for (size_t i = 0; i < nominal.size(); ++i) {
    const auto& g = nominal[i];
    const std::string ch = " (channel " + std::to_string(i) + ")";
    require(!g.num().isZero(), path + ".nominal: must be nonzero" + ch);
    require(g.isStrictlyProper(), path + ".nominal: must be strictly proper" + ch);
    require(g.isMinimumPhase(), path + ".nominal: must be minimum phase (P_n^-1 is realised)" + ch);
    rmax = std::max(rmax, g.relativeDegree());
  }
  require(order == 0 || order >= rmax,
          path + ".order: must be >= the relative degree " + std::to_string(rmax) +
              " of the nominal plant (Q/P_n must be proper)");
}

DisturbanceObserver::DisturbanceObserver(Params p, std::unique_ptr<FeedbackController> inner, double Ts)
    : p_(std::move(p)), inner_(std::move(inner)) {
  p_.validate();
  require(inner_ != nullptr, "feedback_controller.disturbance_observer: needs an inner controller");
  const int m = inner_->numOutputs();
  require(inner_->numInputs() == m,
          "feedback_controller.disturbance_observer: needs a square loop (as many plant inputs as outputs)");
  if (p_.nominal.size() == 1 && m > 1) p_.nominal.assign(static_cast<size_t>(m), p_.nominal[0]);
  require(static_cast<int>(p_.nominal.size()) == m,
          "feedback_controller.disturbance_observer.nominal: has " + std::to_string(p_.nominal.size()) +
              " channels, the controller has " + std::to_string(m));
  r_ = p_.order;
  if (r_ == 0)
    for (const auto& g : p_.nominal) r_ = std::max(r_, g.relativeDegree());
  // Q = g^r / (s + g)^r.
  Polynomial qden = Polynomial::constant(1.0);
  for (int i = 0; i < r_; ++i) qden = qden * Polynomial({1.0, p_.cutoff});
  const double gr = std::pow(p_.cutoff, r_);
  std::vector<TransferFunction> f1, f2;
  for (const auto& g : p_.nominal) {
    f1.emplace_back(g.den() * gr, g.num() * qden);  // Q / P_n
    f2.emplace_back(Polynomial::constant(gr), qden);
  }
  // Q/P_n acts on the sampled output y, a smooth signal: the triangle hold (y linear between
  // samples) keeps the observer transparent for P = P_n up to O(Ts^2). With a held y the
  // biproper Q/P_n (feedthrough J_n g^2 for the rigid body) turns the staircase's sawtooth into
  // an O(g^2 Ts) estimate error that degrades the loop (measured on the 2-link arm: RMS error
  // 0.017 vs 0.010 rad without DOB). Q acts on u, which is held: ZOH is exact there.
  q_over_pn_ = LtiBlock(TfMatrix::diagonal(f1).realize(), Ts, Hold::kFoh);
  q_ = LtiBlock(TfMatrix::diagonal(f2), Ts);
}

DisturbanceObserver::DisturbanceObserver(const DisturbanceObserver& o)
    : FeedbackController(o), p_(o.p_), r_(o.r_), inner_(o.inner_->clone()),
      q_over_pn_(o.q_over_pn_), q_(o.q_) {}

Vec DisturbanceObserver::estimate(const ControllerInput& in) const {
  Vec d;
  estimateInto(in, d);
  return d;
}

void DisturbanceObserver::estimateInto(const ControllerInput& in, Vec& d) const {
  const int m = numOutputs();
  require(in.y.size() == m && in.u_ff.size() == m,
          "feedback_controller.disturbance_observer: needs the plant output y and the feedforward "
          "u_ff from the loop (ControllerInput::y, ::u_ff)");
  q_over_pn_.outputInto(in.y, d);
  q_.stateOutputInto(qy_);
  d -= qy_;
}

void DisturbanceObserver::outputInto(const ControllerInput& in, Vec& u) const {
  inner_->outputInto(in, u);
  estimateInto(in, est_);
  u -= est_;
}

void DisturbanceObserver::step(const ControllerInput& in) {
  outputInto(in, u_);
  u_ += in.u_ff;
  inner_->step(in);
  q_over_pn_.step(in.y);
  q_.step(u_);
}

void DisturbanceObserver::reset() {
  inner_->reset();
  q_over_pn_.reset();
  q_.reset();
}

Vec DisturbanceObserver::state() const {
  const Vec a = inner_->state();
  Vec x(a.size() + q_over_pn_.numStates() + q_.numStates());
  x << a, q_over_pn_.state(), q_.state();
  return x;
}

}  // namespace fel
