// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/controllers/parallel_pid.hpp"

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
  derive();
  reset();
}

void ParallelPid::derive() {
  const Eigen::Index m = p_.Kp.size();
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
}

std::vector<TunableGain> ParallelPid::gains() const {
  const GainRange finite;
  const Eigen::Index m = p_.Kp.size();
  std::vector<TunableGain> g;
  const struct { const char* name; const Vec* v; const char* what; } ks[] = {
      {"Kp", &p_.Kp, "proportional gain"}, {"Ki", &p_.Ki, "integral gain [1/s]"}, {"Kd", &p_.Kd, "derivative gain [s]"}};
  for (const auto& k : ks)
    for (Eigen::Index i = 0; i < m; ++i)
      g.push_back({m == 1 ? std::string(k.name) : std::string(k.name) + "[" + std::to_string(i) + "]", (*k.v)(i),
                   finite, std::string(k.what) + (m == 1 ? "" : " of channel " + std::to_string(i))});
  return g;
}

void ParallelPid::setGain(const std::string& name, double value) {
  Params p = p_;
  Vec* target = nullptr;
  const std::string base = name.substr(0, 2);
  if (base == "Kp") target = &p.Kp;
  if (base == "Ki") target = &p.Ki;
  if (base == "Kd") target = &p.Kd;
  Eigen::Index i = -1;
  const Eigen::Index m = p_.Kp.size();
  if (target && name.size() == 2 && m == 1) i = 0;
  if (target && m > 1 && name.size() > 4 && name[2] == '[' && name.back() == ']') {
    const std::string idx = name.substr(3, name.size() - 4);
    if (!idx.empty() && idx.find_first_not_of("0123456789") == std::string::npos) i = std::stol(idx);
  }
  if (!target || i < 0 || i >= m) throw unknownGain(name);
  (*target)(i) = value;
  requireKey(std::isfinite(value), name, "must be finite");
  try {
    p.validate(Ts_);
  } catch (const Error& e) {
    throw Error(name, e.what());
  }
  p_ = p;
  derive();
}

void ParallelPid::reset() {
  xi_ = Vec::Zero(p_.Kp.size());
  xf_ = Vec::Zero(p_.Kp.size());
  fresh_ = true;
}

Vec ParallelPid::unsaturated(const Vec& e) const {
  Vec u;
  unsaturatedInto(e, u);
  return u;
}

void ParallelPid::unsaturatedInto(const Vec& e, Vec& u) const {
  if (e.size() != p_.Kp.size())  // checked every step: the message is built only on failure
    throw Error("pid: error has size " + std::to_string(e.size()) + ", expected " +
                std::to_string(p_.Kp.size()));
  // Continuous states at t_k: x = xi + G2 e (0 before the first step).
  if (fresh_) {
    xI_.setZero(e.size());
    xF_.setZero(e.size());
  } else {
    xI_ = xi_ + g2i_.cwiseProduct(e);
    xF_ = xf_ + g2f_ * e;
  }
  u = p_.Kp.cwiseProduct(e) + xI_;
  if (p_.tau > 0.0) u += (p_.Kd / p_.tau).cwiseProduct(e - xF_);
}

void ParallelPid::outputInto(const ControllerInput& in, Vec& u) const {
  unsaturatedInto(in.e, u);
  u = u.cwiseMax(p_.u_min).cwiseMin(p_.u_max);
}

void ParallelPid::step(const ControllerInput& in) {
  unsaturatedInto(in.e, u_);
  us_ = u_.cwiseMax(p_.u_min).cwiseMin(p_.u_max);
  const Vec& u = u_;
  const Vec& us = us_;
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

}  // namespace fel
