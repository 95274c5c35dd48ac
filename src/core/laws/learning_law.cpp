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

}  // namespace fel
