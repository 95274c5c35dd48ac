// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/sim/continuous_loop.hpp"

#include <algorithm>

#include "feedback_error_learning/core/sim/engine.hpp"

namespace fel {

namespace {
[[noreturn]] void refuse(const std::string& what) {
  throw Error("integrator", "continuous is not available for " + what + "; use sampled");
}
}  // namespace

void ContinuousLoop::checkSupport(const Plant& plant, const FeedbackController& controller,
                                  const Compensator& compensator,
                                  const std::vector<ScheduledEvent>& events) {
  if (!plant.hasContinuousForm())
    refuse("plant '" + plant.type() + "' (the LTI plants, the coupled carts, the two-inertia system "
           "and the model car have a continuous-time form)");
  if (!controller.hasContinuousForm())
    refuse("feedback_controller '" + controller.type() + "' (the LTI controllers tf, static_gain, pd, pi "
           "have a continuous-time form)");
  std::vector<std::string> laws{compensator.activeId()};
  for (const auto& ev : events)
    if (ev.kind == ScheduledEvent::Kind::kSwitchLaw) laws.push_back(ev.name);
  for (const auto& id : laws) {
    if (!compensator.hasLaw(id)) continue;  // the event check reports it
    if (!compensator.law(id).hasContinuousForm())
      refuse("law '" + id + "' (the neural laws are discrete-time by definition; Block B needs a "
             "plant and controller with a continuous-time form)");
  }
}

ContinuousLoop::ContinuousLoop(Plant& plant, const Reference& reference, FeedbackController& controller,
                               Compensator& compensator)
    : plant_(plant), reference_(reference), controller_(controller), compensator_(compensator) {
  checkSupport(plant, controller, compensator, {});
  K_ = controller_.continuousModel();
  Kd_ = controller_.continuousRateGain();
  W_ = compensator_.prefilter().continuousModel();
  np_ = plant_.numStates();
  nk_ = K_.numStates();
  nw_ = W_.numStates();
  nl_ = compensator_.active().continuousStates();
  n_ = np_ + nk_ + nw_ + nl_;
}

Vec ContinuousLoop::initialState() const {
  Vec x = Vec::Zero(n_);
  x.head(np_) = plant_.state();
  // The controller and the prefilter start at rest (a run starts at t = 0).
  compensator_.active().packContinuous(x.tail(nl_));
  return x;
}

void ContinuousLoop::unpackLaw(const Vec& x) { compensator_.active().unpackContinuous(x.tail(nl_)); }

void ContinuousLoop::repackLaw(Vec& x) {
  nl_ = compensator_.active().continuousStates();
  const int fixed = np_ + nk_ + nw_;
  x.conservativeResize(fixed + nl_);
  n_ = fixed + nl_;
  compensator_.active().packContinuous(x.tail(nl_));
}

void ContinuousLoop::unpackAll(const Vec& x, double t) {
  evaluate(t, x.data());  // e at t, for the controller's sampled coordinates
  plant_.setStateAt(x.head(np_), t);
  if (nk_) controller_.setContinuousState(x.segment(np_, nk_), fb_.e);
  if (nw_) compensator_.setPrefilterState(x.segment(np_ + nk_, nw_));
  unpackLaw(x);
}

void ContinuousLoop::evaluate(double t, const double* xp) const {
  const Eigen::Map<const Vec> x(xp, n_);
  const auto xpl = x.head(np_);
  plant_.outputAt(xpl, fb_.y);
  reference_.sampleInto(std::min(t, ref_limit_), ref_);
  compensator_.continuousInputInto(t, ref_, x.segment(np_ + nk_, nw_), in_);
  const LearningLaw& law = compensator_.active();
  law.continuousOutput(in_, x.tail(nl_), out_);
  fb_.e = out_.fb_reference - fb_.y;
  fb_.u_fb.noalias() = K_.D * fb_.e;
  if (nk_) fb_.u_fb.noalias() += K_.C * x.segment(np_, nk_);
  if (Kd_.size()) {
    plant_.outputRateAt(xpl, y_dot_);
    require(y_dot_.size() == fb_.e.size() && out_.fb_reference_dot.size() == fb_.e.size(),
            "feedback_controller.derivative_gain: needs the error rate (a plant whose output "
            "rate is known and a law that gives the reference rate)");
    e_dot_ = out_.fb_reference_dot - y_dot_;
    fb_.u_fb.noalias() += Kd_ * e_dot_;
  }
  fb_.u = fb_.u_fb + out_.u_ff;
}

void ContinuousLoop::rhs(double t, const double* xp, double* dxp) const {
  evaluate(t, xp);
  const Eigen::Map<const Vec> x(xp, n_);
  Eigen::Map<Vec> dx(dxp, n_);
  plant_.derivativeAt(t, x.head(np_), fb_.u, dx.head(np_));
  if (nk_) {
    dx.segment(np_, nk_).noalias() = K_.A * x.segment(np_, nk_);
    dx.segment(np_, nk_).noalias() += K_.B * fb_.e;
  }
  if (nw_) {
    dx.segment(np_ + nk_, nw_).noalias() = W_.A * x.segment(np_ + nk_, nw_);
    dx.segment(np_ + nk_, nw_).noalias() += W_.B * in_.r;
  }
  if (nl_) compensator_.active().continuousDerivative(in_, out_, fb_, x.tail(nl_), dx.tail(nl_));
}

OdeSystem ContinuousLoop::system() const {
  OdeSystem s;
  s.n = n_;
  s.rhs = [this](double t, const double* x, double* dx) { rhs(t, x, dx); };
  return s;
}

void ContinuousLoop::sample(double t, const Vec& x, StepSignals& s) {
  evaluate(t, x.data());
  s.t = t;
  s.ref = ref_;
  s.w = in_.w;
  s.fb_reference = out_.fb_reference;
  s.u_ff = out_.u_ff;
  s.e = fb_.e;
  s.u_fb = fb_.u_fb;
  s.u = fb_.u;
  s.y = fb_.y;
  s.x = x.head(np_);
  compensator_.active().continuousSample(in_, fb_, x.tail(nl_));
}

}  // namespace fel
