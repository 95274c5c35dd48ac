// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/learning_law.hpp"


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

void LearningLaw::setGain(const std::string& name, double) {
  std::string known;
  for (const auto& g : gains()) known += (known.empty() ? "" : ", ") + g.name;
  throw Error(name, "law '" + id() + "' has no run-time gain '" + name + "' (" +
                        (known.empty() ? std::string("it has none") : "gains: " + known) + ")");
}

namespace {
[[noreturn]] void noContinuousForm(const std::string& id) {
  throw Error("integrator", "continuous is not available for law '" + id +
                                "' (it is discrete-time by definition); use sampled");
}
}  // namespace

void LearningLaw::packContinuous(Eigen::Ref<Vec>) const { noContinuousForm(id()); }
void LearningLaw::unpackContinuous(const Eigen::Ref<const Vec>&) { noContinuousForm(id()); }
void LearningLaw::continuousOutput(const LawInput&, const Eigen::Ref<const Vec>&, LawOutput&) const {
  noContinuousForm(id());
}
void LearningLaw::continuousDerivative(const LawInput&, const LawOutput&, const LawFeedback&,
                                       const Eigen::Ref<const Vec>&, Eigen::Ref<Vec>) const {
  noContinuousForm(id());
}
void LearningLaw::continuousSample(const LawInput&, const LawFeedback&, const Eigen::Ref<const Vec>&) {
  noContinuousForm(id());
}

}  // namespace fel
