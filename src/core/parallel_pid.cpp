// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/parallel_pid.hpp"

#include <cmath>
#include <limits>

namespace fel {

// ---------------------------------------------------------------------------------------------
// Parallel PID
// ---------------------------------------------------------------------------------------------
void ParallelPid::Params::validate(double Ts) const {
  const auto m = Kp.size();
  require(m >= 1, "feedback_controller.Kp: needs at least one channel");
  require(Ki.size() == m, "feedback_controller.Ki: has " + std::to_string(Ki.size()) +
                              " channels, Kp has " + std::to_string(m));
  require(Kd.size() == m, "feedback_controller.Kd: has " + std::to_string(Kd.size()) +
                              " channels, Kp has " + std::to_string(m));
  require(Kp.allFinite() && Ki.allFinite() && Kd.allFinite(), "feedback_controller: gains must be finite");
  require(Ts > 0.0 && std::isfinite(Ts), "feedback_controller: Ts must be > 0 [s]");
  if (Kd.cwiseAbs().maxCoeff() > 0.0)
    require(std::isfinite(tau) && tau > 0.0,
            "feedback_controller.tau: must be > 0 [s] (derivative K_d s/(tau s + 1))");
  require(u_min.size() == 0 || u_min.size() == m, "feedback_controller.u_min: has " +
                                                      std::to_string(u_min.size()) + " channels, expected " +
                                                      std::to_string(m));
  require(u_max.size() == 0 || u_max.size() == m, "feedback_controller.u_max: has " +
                                                      std::to_string(u_max.size()) + " channels, expected " +
                                                      std::to_string(m));
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(m); ++i) {
    const double lo = u_min.size() ? u_min(i) : -std::numeric_limits<double>::infinity();
    const double hi = u_max.size() ? u_max(i) : std::numeric_limits<double>::infinity();
    require(!std::isnan(lo) && !std::isnan(hi) && lo < hi,
            "feedback_controller.u_min/u_max: need u_min < u_max (channel " + std::to_string(i) + ")");
  }
  if (anti_windup == AntiWindup::kBackCalculation) {
    for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(m); ++i) {
      double kb = Kb;
      if (kb < 0.0) {
        require(Kp(i) > 0.0 && Ki(i) > 0.0,
                "feedback_controller.anti_windup_gain: the default K_i/K_p needs K_p, K_i > 0; "
                "give anti_windup_gain [1/s]");
        kb = Ki(i) / Kp(i);
      }
      require(std::isfinite(kb) && kb > 0.0 && kb * Ts <= 1.0,
              "feedback_controller.anti_windup_gain: need 0 < K_b Ts <= 1 (K_b = " + std::to_string(kb) +
                  " 1/s, Ts = " + std::to_string(Ts) + " s)");
    }
  }
}

ParallelPid::ParallelPid(Params p, double Ts) : p_(std::move(p)), Ts_(Ts) {
  p_.validate(Ts);
  const Eigen::Index m = p_.Kp.size();
  if (!p_.u_min.size()) p_.u_min = Vec::Constant(m, -std::numeric_limits<double>::infinity());
  if (!p_.u_max.size()) p_.u_max = Vec::Constant(m, std::numeric_limits<double>::infinity());
  a_ = p_.tau > 0.0 ? std::exp(-Ts_ / p_.tau) : 0.0;
  const bool foh = p_.hold == Hold::kFoh;
  // discretizeFoh for tau x_f' = e - x_f: G1 = 1 - a, G2 = 1 - (tau/Ts)(1 - a); for K_i/s:
  // G2 = K_i Ts/2. The xi-form input gain is G1 + (Phi - 1) G2.
  g2f_ = (foh && p_.tau > 0.0) ? 1.0 - (p_.tau / Ts_) * (1.0 - a_) : 0.0;
  bf_ = (1.0 - a_) + (a_ - 1.0) * g2f_;
  g2i_ = foh ? Vec(p_.Ki * (0.5 * Ts_)) : Vec(Vec::Zero(m));
  kb_ = Vec::Zero(m);
  if (p_.anti_windup == AntiWindup::kBackCalculation)
    for (Eigen::Index i = 0; i < m; ++i) kb_(i) = p_.Kb < 0.0 ? p_.Ki(i) / p_.Kp(i) : p_.Kb;
  reset();
}

void ParallelPid::reset() {
  xi_ = Vec::Zero(p_.Kp.size());
  xf_ = Vec::Zero(p_.Kp.size());
  fresh_ = true;
}

Vec ParallelPid::unsaturated(const Vec& e) const {
  require(e.size() == p_.Kp.size(), "pid: error has size " + std::to_string(e.size()) + ", expected " +
                                        std::to_string(p_.Kp.size()));
  // Continuous states at t_k: x = xi + G2 e (0 before the first step).
  const Vec xI = fresh_ ? Vec(Vec::Zero(e.size())) : Vec(xi_ + g2i_.cwiseProduct(e));
  const Vec xF = fresh_ ? Vec(Vec::Zero(e.size())) : Vec(xf_ + g2f_ * e);
  Vec u = p_.Kp.cwiseProduct(e) + xI;
  if (p_.tau > 0.0) u += (p_.Kd / p_.tau).cwiseProduct(e - xF);
  return u;
}

Vec ParallelPid::output(const ControllerInput& in) const {
  return unsaturated(in.e).cwiseMax(p_.u_min).cwiseMin(p_.u_max);
}

void ParallelPid::step(const ControllerInput& in) {
  const Vec u = unsaturated(in.e);
  const Vec us = u.cwiseMax(p_.u_min).cwiseMin(p_.u_max);
  if (fresh_) {  // xi_0 = -G2 e_0 (continuous states 0 at t = 0)
    xi_ = -g2i_.cwiseProduct(in.e);
    xf_ = -g2f_ * in.e;
    fresh_ = false;
  }
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const double rate = p_.Ki(i) * in.e(i);
    switch (p_.anti_windup) {
      case AntiWindup::kNone: xi_(i) += Ts_ * rate; break;
      case AntiWindup::kBackCalculation: xi_(i) += Ts_ * (rate + kb_(i) * (us(i) - u(i))); break;
      case AntiWindup::kClamping: {
        const bool pushes_up = u(i) > p_.u_max(i) && rate > 0.0;
        const bool pushes_down = u(i) < p_.u_min(i) && rate < 0.0;
        if (!pushes_up && !pushes_down) xi_(i) += Ts_ * rate;
        break;
      }
    }
  }
  if (p_.tau > 0.0) xf_ = a_ * xf_ + bf_ * in.e;
}

Vec ParallelPid::state() const {
  Vec x(xi_.size() + xf_.size());
  x << xi_, xf_;
  return x;
}

// ---------------------------------------------------------------------------------------------
// Disturbance observer
// ---------------------------------------------------------------------------------------------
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
  const int m = numOutputs();
  require(in.y.size() == m && in.u_ff.size() == m,
          "feedback_controller.disturbance_observer: needs the plant output y and the feedforward "
          "u_ff from the loop (ControllerInput::y, ::u_ff)");
  return q_over_pn_.output(in.y) - q_.stateOutput();
}

Vec DisturbanceObserver::output(const ControllerInput& in) const {
  return inner_->output(in) - estimate(in);
}

void DisturbanceObserver::step(const ControllerInput& in) {
  const Vec u = output(in) + in.u_ff;
  inner_->step(in);
  q_over_pn_.step(in.y);
  q_.step(u);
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
