// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/learning_law.hpp"

namespace fel {

LawStatus LearningLaw::status() const {
  LawStatus s;
  s.law = id();
  s.learning_enabled = learning_enabled_;
  s.updates = updates_;
  const auto p = parameters();
  auto it = p.find("theta");
  if (it != p.end()) s.theta = it->second;
  return s;
}

void LearningLaw::setParameters(const std::map<std::string, Mat>& p) {
  if (!p.empty()) throw Error("law '" + id() + "' has no parameter block '" + p.begin()->first + "'");
}

LawOutput FbOnlyLaw::output(const LawInput& in) const {
  LawOutput o;
  o.fb_reference = use_prefilter_ ? in.w : in.r;
  if (use_prefilter_ && in.w_derivs.rows() > 1) o.fb_reference_dot = in.w_derivs.row(1).transpose();
  else if (!use_prefilter_) o.fb_reference_dot = in.r_dot;
  o.u_ff = Vec::Zero(n_);
  return o;
}

}  // namespace fel
