// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/compensator.hpp"

#include <algorithm>

#include "feedback_error_learning/core/vec_ops.hpp"

namespace fel {

Compensator::Compensator(Prefilter prefilter, int num_inputs)
    : prefilter_(std::move(prefilter)), num_inputs_(num_inputs) {
  require(num_inputs > 0, "compensator: plant must have at least one input");
  for (int i = 0; i < prefilter_.size(); ++i) max_order_ = std::max(max_order_, prefilter_.degree(i));
  max_order_ = std::max(max_order_, 1);
}

Compensator::Compensator(const Compensator& o)
    : prefilter_(o.prefilter_), num_inputs_(o.num_inputs_), max_order_(o.max_order_),
      active_(o.active_), pending_(o.pending_), pending_reset_(o.pending_reset_),
      learning_enabled_(o.learning_enabled_), guard_(o.guard_), steps_(o.steps_) {
  for (const auto& kv : o.laws_) laws_[kv.first] = kv.second->clone();
  if (!active_.empty()) active_law_ = laws_.at(active_).get();
  active_bounds_ = o.active_bounds_;
  uses_rates_ = o.uses_rates_;
  cacheCheckpointed();
}

Compensator& Compensator::operator=(const Compensator& o) {
  if (this != &o) {
    Compensator c(o);
    *this = std::move(c);
  }
  return *this;
}

void Compensator::addLaw(std::unique_ptr<LearningLaw> law) {
  require(law != nullptr, "compensator: null law");
  require(law->numChannels() == numChannels(),
          "compensator.laws." + law->id() + ": has " + std::to_string(law->numChannels()) +
              " reference channels, the prefilter has " + std::to_string(numChannels()));
  require(law->numInputs() == num_inputs_,
          "compensator.laws." + law->id() + ": has " + std::to_string(law->numInputs()) +
              " outputs, the plant has " + std::to_string(num_inputs_) + " inputs");
  law->setLearningEnabled(learning_enabled_);
  uses_rates_ = uses_rates_ || law->usesReferenceRates();
  const std::string id = law->id();
  laws_[id] = std::move(law);
  if (active_.empty()) active_ = id;
  if (active_ == id) active_law_ = laws_.at(id).get();
  cacheBounds();
}

std::vector<std::string> Compensator::lawIds() const {
  std::vector<std::string> ids;
  for (const auto& kv : laws_) ids.push_back(kv.first);
  return ids;
}

void Compensator::activate(const std::string& id) {
  require(laws_.count(id) > 0, "compensator: unknown or unconfigured law '" + id + "'");
  if (!active_.empty() && active_ != id) laws_.at(active_)->stop();
  active_ = id;
  active_law_ = laws_.at(id).get();
  cacheBounds();
  active_law_->start();
}

void Compensator::requestLaw(const std::string& id, bool reset) {
  std::string known;
  for (const auto& kv : laws_) known += (known.empty() ? "" : ", ") + kv.first;
  require(laws_.count(id) > 0, "unknown or unconfigured law '" + id + "' (configured: " + known + ")");
  pending_ = id;
  pending_reset_ = reset;
}

void Compensator::applyPendingNow() {
  const std::string id = pending_;
  pending_.clear();
  if (pending_reset_) laws_.at(id)->reset();
  pending_reset_ = false;
  if (id != active_) activate(id);
}

void Compensator::noLaw() { throw Error("compensator: no law configured"); }

LearningLaw& Compensator::law(const std::string& id) {
  require(laws_.count(id) > 0, "compensator: unknown law '" + id + "'");
  return *laws_.at(id);
}

const LearningLaw& Compensator::law(const std::string& id) const {
  require(laws_.count(id) > 0, "compensator: unknown law '" + id + "'");
  return *laws_.at(id);
}

void Compensator::setLearningEnabled(bool on) {
  learning_enabled_ = on;
  for (auto& kv : laws_) kv.second->setLearningEnabled(on);
  if (on && guard_.tripped()) {
    guard_.clear();
    guard_.forgetCheckpoints();
    active_checkpointed_ = false;
  }
}

void Compensator::reset() {
  prefilter_.reset();
  for (auto& kv : laws_) kv.second->reset();
  guard_.clear();
  guard_.forgetCheckpoints();
  active_checkpointed_ = false;
}

void Compensator::resetLaw(const std::string& id) {
  law(id).reset();
  if (id == active_) {
    guard_.clear();
    guard_.forgetCheckpoints();
    active_checkpointed_ = false;
  }
}

void Compensator::setGuard(GuardParams p) {
  guard_ = LearningGuard(std::move(p));
  cacheBounds();
}

void Compensator::tripGuard(double t, const std::string& cause) {
  LearningLaw& a = active();
  guard_.trip(steps_, t, active_, cause);
  // Freeze (every law: the flag is the compensator's) and roll back to the last good checkpoint.
  learning_enabled_ = false;
  for (auto& kv : laws_) kv.second->setLearningEnabled(false);
  if (const auto* good = guard_.lastGood(active_)) {
    try {
      a.setParameters(*good);
    } catch (const std::exception&) {
      a.reset();  // cannot happen (the blocks came from this law); the initial parameters then
    }
  }
}

LawInput Compensator::input(double t, const ReferenceSample& ref) const {
  LawInput in;
  inputInto(t, ref, in);
  return in;
}

void Compensator::inputInto(double t, const ReferenceSample& ref, LawInput& in) const {
  in.t = t;
  vec::copy(in.r, ref.r);  // entry by entry (the per-step path; r_dot / r_ddot may be empty)
  vec::copy(in.r_dot, ref.r_dot);
  vec::copy(in.r_ddot, ref.r_ddot);
  prefilter_.inputInto(ref.r, max_order_, in.w, in.w_derivs, in.xi_w);
}

void Compensator::continuousInputInto(double t, const ReferenceSample& ref,
                                      const Eigen::Ref<const Vec>& xi_w, LawInput& in) const {
  in.t = t;
  in.r = ref.r;
  in.r_dot = ref.r_dot;
  in.r_ddot = ref.r_ddot;
  prefilter_.outputAt(xi_w, ref.r, in.w);
  prefilter_.derivativesAt(xi_w, ref.r, max_order_, in.w_derivs);
  in.xi_w = xi_w;
}

LawOutput Compensator::output(const LawInput& in) {
  LawOutput o;
  outputInto(in, o);
  return o;
}

void Compensator::outputInto(const LawInput& in, LawOutput& out) {
  applyPending();
  LearningLaw& a = active();
  if (guard_.tripped()) {
    a.safeOutputInto(in, out);
    return;
  }
  a.outputInto(in, out);
  if (!guard_.enabled() || guard_.feedforwardWithin(active_bounds_, out.u_ff)) return;
  feedforwardOutside(in, out);
}

void Compensator::feedforwardOutside(const LawInput& in, LawOutput& out) {
  const std::string cause = guard_.checkFeedforward(active_, out.u_ff);
  if (cause.empty()) return;
  tripGuard(in.t, cause);
  active().safeOutputInto(in, out);
}

void Compensator::update(const LawInput& in, const LawOutput& out, const LawFeedback& fb,
                         double Ts) {
  LearningLaw& a = active();
  if (guard_.enabled() && !guard_.tripped() && !active_checkpointed_ &&
      a.parameterMaxAbs() <= active_bounds_.theta) {
    guard_.checkpoint(active_, a);  // the parameters the law starts from
    active_checkpointed_ = true;
  }
  a.update(in, out, fb, Ts);
  prefilter_.step(in.r);
  ++steps_;
  if (!guard_.enabled() || guard_.tripped()) return;
  const double theta_max = a.parameterMaxAbs(), eps = a.epsilonNorm();
  if (!guard_.parametersWithin(active_bounds_, theta_max, eps) && parametersOutside(in.t, theta_max, eps))
    return;
  if (checkpointDue()) {
    guard_.checkpoint(active_, a);
    active_checkpointed_ = true;
  }
}


bool Compensator::parametersOutside(double t, double theta_max, double eps) {
  const std::string cause = guard_.checkParameters(active_, theta_max, eps);
  if (cause.empty()) return false;
  tripGuard(t, cause);
  return true;
}

StateBlocks Compensator::state() const {
  StateBlocks s;
  StateWriter w(s, "");
  w.scalar("steps", static_cast<double>(steps_));
  w.vec("prefilter.xi_w", prefilter_.state());
  for (const auto& kv : active().state()) s["law." + kv.first] = kv.second;
  return s;
}

void Compensator::setState(const StateBlocks& s) {
  const StateReader r(s, "compensator");
  const double steps = r.scalar("steps");
  if (!(steps >= 0.0)) throw Error("compensator: state block 'steps' must be >= 0");
  const Vec xi = r.vec("prefilter.xi_w", prefilter_.numStates());
  StateBlocks law;
  for (const auto& kv : s)
    if (kv.first.compare(0, 4, "law.") == 0) law[kv.first.substr(4)] = kv.second;
    else if (kv.first != "steps" && kv.first != "prefilter.xi_w")
      throw Error("compensator: unknown state block '" + kv.first + "'");
  active().setState(law);  // validates before it changes anything
  if (xi.size()) prefilter_.setState(xi);
  steps_ = static_cast<unsigned long long>(steps);
}

void Compensator::skipStep(const ReferenceSample& ref) {
  prefilter_.step(ref.r);
  ++steps_;
}

}  // namespace fel
