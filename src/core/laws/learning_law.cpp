// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/learning_law.hpp"

#include <algorithm>
#include <limits>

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

void LearningLaw::safeOutputInto(const LawInput& in, LawOutput& o) const {
  o.fb_reference = in.w;
  if (in.w_derivs.rows() > 1) o.fb_reference_dot = in.w_derivs.row(1).transpose();
  else o.fb_reference_dot.resize(0);
  o.u_ff.setZero(numInputs());
}

double LearningLaw::parameterMaxAbs() const {
  double m = 0.0;
  for (const auto& kv : parameters()) {
    if (!kv.second.allFinite()) return std::numeric_limits<double>::infinity();
    if (kv.second.size()) m = std::max(m, kv.second.cwiseAbs().maxCoeff());
  }
  return m;
}

void LearningLaw::setParameters(const std::map<std::string, Mat>& p) {
  if (!p.empty()) throw Error("law '" + id() + "' has no parameter block '" + p.begin()->first + "'");
}

StateBlocks LearningLaw::state() const {
  StateBlocks s;
  StateWriter w(s, "");
  w.scalar("updates", static_cast<double>(updates_));
  saveState(w);
  return s;
}

void LearningLaw::setState(const StateBlocks& s) {
  auto load = [&s](LearningLaw& l) {
    const StateReader r(s, "law '" + l.id() + "'");
    const double u = r.scalar("updates");
    if (!(u >= 0.0)) throw Error("law '" + l.id() + "': state block 'updates' must be >= 0");
    l.loadState(r);
    r.finish();
    l.updates_ = static_cast<unsigned long long>(u);
  };
  load(*clone());  // validates: a refused state changes nothing
  load(*this);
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
