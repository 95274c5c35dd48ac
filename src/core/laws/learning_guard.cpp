// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/learning_guard.hpp"

#include <cmath>
#include <cstdio>

namespace fel {

namespace {
void checkBounds(const GuardBounds& b, const std::string& prefix) {
  requireKey(b.theta > 0.0, prefix + "theta_bound", "must be > 0 (.inf: no bound)");
  requireKey(b.u_ff > 0.0, prefix + "u_ff_bound", "must be > 0 (.inf: no bound)");
  requireKey(b.epsilon > 0.0, prefix + "epsilon_bound", "must be > 0 (.inf: no bound)");
}
std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
}  // namespace

GuardParams::GuardParams() {
  defaults.theta = 1e6;
  defaults.u_ff = 1e4;
  defaults.epsilon = 1e6;
}

void GuardParams::validate() const {
  checkBounds(defaults, "");
  for (const auto& kv : laws) checkBounds(kv.second, "laws." + kv.first + ".");
}

const GuardBounds& GuardParams::boundsFor(const std::string& law) const {
  auto it = laws.find(law);
  return it == laws.end() ? defaults : it->second;
}

LearningGuard::LearningGuard(GuardParams p) : p_(std::move(p)) { p_.validate(); }

std::string LearningGuard::checkParameters(const std::string& law, double theta_max, double eps) {
  const GuardBounds& b = p_.boundsFor(law);
  if (std::isfinite(theta_max) && theta_max > max_theta_) max_theta_ = theta_max;
  if (std::isfinite(eps) && eps > max_eps_) max_eps_ = eps;
  if (!std::isfinite(theta_max)) return "learned parameters not finite";
  if (theta_max > b.theta) return "|theta| = " + number(theta_max) + " above theta_bound " + number(b.theta);
  if (!std::isfinite(eps)) return "learning error not finite";
  if (eps > b.epsilon) return "|epsilon| = " + number(eps) + " above epsilon_bound " + number(b.epsilon);
  return std::string();
}

std::string LearningGuard::checkFeedforward(const std::string& law, const Vec& u_ff) {
  if (!u_ff.allFinite()) return "u_ff not finite";
  const double m = u_ff.size() ? u_ff.cwiseAbs().maxCoeff() : 0.0;
  if (m > max_uff_) max_uff_ = m;
  const GuardBounds& b = p_.boundsFor(law);
  if (m > b.u_ff) return "|u_ff| = " + number(m) + " above u_ff_bound " + number(b.u_ff);
  return std::string();
}

void LearningGuard::trip(unsigned long long step, double t, const std::string& law, const std::string& cause) {
  tripped_ = true;
  cause_ = cause;
  trips_.push_back(GuardTrip{step, t, law, cause});
}

void LearningGuard::checkpoint(const std::string& law, std::map<std::string, Mat> params) {
  older_law_ = std::move(newer_law_);
  older_ = std::move(newer_);
  newer_law_ = law;
  newer_ = std::move(params);
}

void LearningGuard::forgetCheckpoints() {
  older_law_.clear();
  newer_law_.clear();
  older_.clear();
  newer_.clear();
}

const std::map<std::string, Mat>* LearningGuard::lastGood(const std::string& law) const {
  if (older_law_ == law) return &older_;
  if (newer_law_ == law) return &newer_;
  return nullptr;
}

}  // namespace fel
