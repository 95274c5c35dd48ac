// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/learning_guard.hpp"

#include <utility>

#include "feedback_error_learning/core/laws/learning_law.hpp"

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

void LearningGuard::checkpoint(const std::string& id, const LearningLaw& law) {
  if (newer_law_ != id) {
    // The law's first: the newer slot takes it; the older one gets the same blocks (its sizes
    // for the next checkpoint) but no name, so lastGood() gives the newer until then.
    newer_law_ = id;
    law.parametersInto(newer_);
    law.parametersInto(older_);
    older_law_.clear();
    if (older_law_.capacity() < id.size()) older_law_.reserve(id.size());
    return;
  }
  newer_.swap(older_);
  newer_law_.swap(older_law_);
  newer_law_ = id;  // fits: the string held id, or was reserved for it
  law.parametersInto(newer_);
}

void LearningGuard::forgetCheckpoints() {
  older_law_.clear();
  newer_law_.clear();
}

const std::map<std::string, Mat>* LearningGuard::lastGood(const std::string& law) const {
  if (older_law_ == law) return &older_;
  if (newer_law_ == law) return &newer_;
  return nullptr;
}

}  // namespace fel
