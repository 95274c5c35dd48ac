// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/sim/engine.hpp"

#include "feedback_error_learning/core/sim/continuous_loop.hpp"
#include "feedback_error_learning/core/size_limits.hpp"
#include "feedback_error_learning/core/vec_ops.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fel {

namespace {
const char* const kSignals[] = {"r", "w", "fb_reference", "u_ff", "e", "u_fb", "u", "y"};
enum SignalIndex { kR, kW, kFbRef, kUff, kE, kUfb, kU, kY };

}

SimulationParams::Integrator SimulationParams::parseIntegrator(const std::string& s) {
  if (s == "sampled") return Integrator::kSampled;
  if (s == "continuous") return Integrator::kContinuous;
  throw Error("integrator", "unknown integrator '" + s + "' (expected sampled or continuous)");
}

std::string SimulationParams::integratorName(Integrator i) {
  return i == Integrator::kContinuous ? "continuous" : "sampled";
}

void SimulationParams::validate() const {
  require(Ts > 0.0 && std::isfinite(Ts), "simulation.Ts: must be > 0 [s]");
  try {
    continuous.validate();
  } catch (const Error& e) {
    throw Error("simulation.continuous." + e.key() + ": " + e.detail());
  }
  require(horizon > 0.0 && std::isfinite(horizon), "simulation.horizon: must be > 0 [s]");
  require(horizon >= Ts, "simulation.horizon: must be at least one period Ts");
  // Size bounds (core/size_limits.hpp): checked before any history is reserved.
  if (Ts < limits::kMinTs)
    throw Error("simulation.Ts: must be >= " + limits::show(limits::kMinTs) + " s (got " + limits::show(Ts) + ")");
  if (horizon / Ts > limits::kMaxSteps)
    throw Error("simulation.horizon: " + limits::show(horizon) + " s at Ts = " + limits::show(Ts) + " s is " +
                limits::show(horizon / Ts) + " steps, above the bound of " + limits::show(limits::kMaxSteps) +
                " steps");
  require(divergence_bound > 0.0, "simulation.divergence_bound: must be > 0");
  for (size_t i = 0; i < events.size(); ++i)
    require(events[i].t >= 0.0 && std::isfinite(events[i].t),
            "simulation.events[" + std::to_string(i) + "].t: must be >= 0 [s]");
  for (const auto& m : metrics) {
    m.validate();
    bool known = false;
    for (const char* s : kSignals) known = known || m.signal == s;
    require(known, "simulation.metrics." + m.name + ".signal: unknown signal '" + m.signal +
                       "' (expected r, w, fb_reference, u_ff, e, u_fb, u, y)");
  }
}

unsigned long long SimulationParams::numSteps() const {
  return static_cast<unsigned long long>(std::llround(horizon / Ts));
}

Simulation::Simulation(SimulationParams p, std::unique_ptr<Plant> plant, Reference reference,
                       std::unique_ptr<FeedbackController> controller, Compensator compensator)
    : p_(std::move(p)), plant_(std::move(plant)), reference_(std::move(reference)),
      controller_(std::move(controller)), compensator_(std::move(compensator)) {
  p_.validate();
  require(plant_ && controller_, "simulation: plant and controller are required");
  const int m = reference_.size();
  require(m == compensator_.numChannels(),
          "reference: has " + std::to_string(m) + " channels, the prefilter has " +
              std::to_string(compensator_.numChannels()));
  require(plant_->numOutputs() == m, "reference: has " + std::to_string(m) +
                                         " channels, the plant has " +
                                         std::to_string(plant_->numOutputs()) + " outputs");
  require(controller_->numInputs() == m,
          "feedback_controller: takes " + std::to_string(controller_->numInputs()) +
              " error channels, the plant has " + std::to_string(m) + " outputs");
  require(controller_->numOutputs() == plant_->numInputs(),
          "feedback_controller: has " + std::to_string(controller_->numOutputs()) +
              " outputs, the plant has " + std::to_string(plant_->numInputs()) + " inputs");
  require(compensator_.numInputs() == plant_->numInputs(),
          "compensator: sized for " + std::to_string(compensator_.numInputs()) +
              " plant inputs, the plant has " + std::to_string(plant_->numInputs()));
  std::stable_sort(p_.events.begin(), p_.events.end(),
                   [](const ScheduledEvent& a, const ScheduledEvent& b) { return a.t < b.t; });
  const size_t n = static_cast<size_t>(p_.numSteps());
  const bool continuous = p_.integrator == SimulationParams::Integrator::kContinuous;
  if (continuous) {
    try {
      ContinuousLoop::checkSupport(*plant_, *controller_, compensator_, p_.events);
    } catch (const Error& e) {
      throw Error("simulation." + e.key() + ": " + e.detail());
    }
  }
  for (const char* s : kSignals) {
    const std::string name(s);
    const int width = (name == "u_ff" || name == "u_fb" || name == "u") ? plant_->numInputs() : m;
    hist_.emplace_back(width, p_.Ts, p_.record_history ? n : 0,
                       continuous ? SignalHistory::Samples::kPoints : SignalHistory::Samples::kHeld);
  }
  // The metrics stream (metric_accumulator.hpp): the same numbers as over the histories, which
  // are kept only for history() (simulation.record_history).
  metrics_ = MetricSet(p_.metrics, m, plant_->numInputs(), p_.Ts, p_.horizon,
                       continuous ? SignalHistory::Samples::kPoints : SignalHistory::Samples::kHeld);
}

void Simulation::applyEvent(const ScheduledEvent& ev) {
  switch (ev.kind) {
    case ScheduledEvent::Kind::kPlantParameter: plant_->setParameter(ev.name, ev.value); break;
    case ScheduledEvent::Kind::kSwitchLaw: compensator_.requestLaw(ev.name, ev.reset); break;
    case ScheduledEvent::Kind::kLearningEnabled: compensator_.setLearningEnabled(ev.value != 0.0); break;
    case ScheduledEvent::Kind::kResetLaw: compensator_.resetLaw(ev.name); break;
    case ScheduledEvent::Kind::kLawParameter: compensator_.law(ev.law).setGain(ev.name, ev.value); break;
    case ScheduledEvent::Kind::kControllerParameter: controller_->setGain(ev.name, ev.value); break;
  }
}

// Inline: called once a step, from stepOnce() (and runContinuous()).
inline void Simulation::record(const StepSignals& s) {
  metrics_.push(s);
  if (!p_.record_history) return;
  hist_[kR].push(s.ref.r);
  hist_[kW].push(s.w);
  hist_[kFbRef].push(s.fb_reference);
  hist_[kUff].push(s.u_ff);
  hist_[kE].push(s.e);
  hist_[kUfb].push(s.u_fb);
  hist_[kU].push(s.u);
  hist_[kY].push(s.y);
}

bool Simulation::stepOnce() {
  if (diverged_) return false;
  const double t = static_cast<double>(k_) * p_.Ts;
  while (next_event_ < p_.events.size() &&
         std::llround(p_.events[next_event_].t / p_.Ts) <= static_cast<long long>(k_))
    applyEvent(p_.events[next_event_++]);

  StepSignals& s = last_;
  s.k = k_;
  s.t = t;
  plant_->outputInto(s.y);
  reference_.sampleInto(t, s.ref, compensator_.usesReferenceRates());  // r' and r'' if a law reads them
  compensator_.inputInto(t, s.ref, in_);
  const LawInput& in = in_;
  compensator_.outputInto(in, out_);
  const LawOutput& out = out_;
  vec::copy(s.w, in.w);
  vec::copy(s.fb_reference, out.fb_reference);
  vec::copy(s.u_ff, out.u_ff);
  ControllerInput& ci = ci_;
  vec::diff(ci.e, out.fb_reference, s.y);
  // y' only where derivative feedback uses it; e_dot keeps its storage from step to step.
  bool has_e_dot = false;
  if (controller_->usesErrorRate() && out.fb_reference_dot.size() == ci.e.size()) {
    plant_->outputRateInto(y_dot_);
    if (y_dot_.size() == ci.e.size()) {
      vec::diff(ci.e_dot, out.fb_reference_dot, y_dot_);
      has_e_dot = true;
    }
  }
  if (!has_e_dot && ci.e_dot.size() != 0) ci.e_dot.resize(0);
  if (controller_->usesLoopSignals()) {
    vec::copy(ci.y, s.y);
    vec::copy(ci.u_ff, s.u_ff);
  }
  vec::copy(s.e, ci.e);
  controller_->outputInto(ci, s.u_fb);
  vec::sum(s.u, s.u_fb, s.u_ff);
  vec::copy(s.x, plant_->state());

  record(s);

  if (p_.diverged(s.e, s.u, s.y)) {
    diverged_ = true;
    diverged_at_ = t;
    ++k_;
    return false;
  }
  if (compensator_.active().usesFeedback()) {  // same sizes every step: no allocation
    vec::copy(fb_.e, s.e);
    vec::copy(fb_.u_fb, s.u_fb);
    vec::copy(fb_.u, s.u);
    vec::copy(fb_.y, s.y);
  }
  compensator_.update(in, out, fb_, p_.Ts);
  controller_->step(ci);
  plant_->step(s.u, p_.Ts);
  ++k_;
  return true;
}

SimulationResult Simulation::run(const std::function<void(const StepSignals&)>& observer) {
  if (p_.integrator == SimulationParams::Integrator::kContinuous) return runContinuous(observer);
  const unsigned long long n = p_.numSteps();
  while (k_ < n) {
    const bool ok = stepOnce();
    if (observer) observer(last_);
    if (!ok) break;
  }
  return result();
}

SimulationResult Simulation::result() const {
  SimulationResult r;
  r.diverged = diverged_;
  r.diverged_at = diverged_at_;
  r.steps = k_;
  metrics_.report(diverged_, r.metrics, r.metric_notes);
  r.final_status = compensator_.active().status();
  r.solver = solver_;
  r.guard_trips = compensator_.guard().trips();
  return r;
}

// ---------------------------------------------------------------------------------------------
// simulation.integrator: continuous (the loop: continuous_loop.hpp, the solver:
// continuous_solver.hpp). Kept apart from stepOnce(): the sampled path does not see it.
// ---------------------------------------------------------------------------------------------
SimulationResult Simulation::runContinuous(const std::function<void(const StepSignals&)>& observer) {
  require(k_ == 0, "simulation.integrator: a continuous-time run starts at t = 0 (run() once)");
  ContinuousLoop loop(*plant_, reference_, *controller_, compensator_);
  ContinuousSolver solver(p_.continuous);
  const double Ts = p_.Ts;
  const unsigned long long N = p_.numSteps();
  const double T = static_cast<double>(N) * Ts;
  Vec x = loop.initialState();
  unsigned long long k = 0;  // the next sample
  double t = 0.0;            // the time of x
  auto eventStep = [&](size_t i) {
    return static_cast<unsigned long long>(std::max(0LL, std::llround(p_.events[i].t / Ts)));
  };
  const auto onSample = [&](unsigned long long kk, double tk, const Vec& xk) {
    loop.sample(tk, xk, last_);
    last_.k = kk;
    record(last_);
    k_ = std::min(kk + 1, N);  // periods covered (the sample at T closes the last one)
    const bool bad = p_.diverged(last_.e, last_.u, last_.y);
    if (bad) {
      diverged_ = true;
      diverged_at_ = tk;
    }
    if (observer) observer(last_);
    return !bad;
  };
  while (k <= N && !diverged_) {
    // Events due at sample k act before it (as in stepOnce()); the law part is re-packed.
    if (next_event_ < p_.events.size() && eventStep(next_event_) <= k) {
      loop.unpackLaw(x);
      while (next_event_ < p_.events.size() && eventStep(next_event_) <= k) applyEvent(p_.events[next_event_++]);
      compensator_.applyPending();
      loop.repackLaw(x);
    }
    // The segment ends at the next event, the next jump of r, or the horizon.
    double t1 = T;
    unsigned long long k1 = N + 1;  // samples [k, k1) in this segment; the last one at T
    if (next_event_ < p_.events.size()) {
      k1 = std::min(k1, eventStep(next_event_));
      t1 = std::min(t1, static_cast<double>(k1) * Ts);
    }
    const double jump = reference_.nextBreak(t);
    const bool at_jump = jump < t1;
    if (at_jump) {
      t1 = jump;
      // Samples before the jump belong here (one within 1e-6 Ts of it goes to the next segment).
      k1 = std::min(k1, static_cast<unsigned long long>(std::ceil(jump / Ts - 1e-6)));
    }
    loop.setReferenceLimit(at_jump ? t1 - 1e-9 * std::max(1.0, std::abs(t1))
                                   : std::numeric_limits<double>::infinity());
    const auto out = solver.segment(loop.system(), x, t, t1, k, k1, Ts, onSample);
    if (out == ContinuousSolver::Outcome::kFailed) {  // x stays at t
      diverged_ = true;
      diverged_at_ = solver.failedAt();
      break;
    }
    if (out == ContinuousSolver::Outcome::kStopped) {  // x at the sample that diverged
      t = last_.t;
      break;
    }
    k = std::max(k, k1);
    t = t1;
    if (t1 >= T && k > N) break;
  }
  loop.setReferenceLimit(std::numeric_limits<double>::infinity());
  loop.unpackAll(x, t);
  solver_ = solver.stats();
  return result();
}

const SignalHistory& Simulation::history(const std::string& signal) const {
  for (size_t i = 0; i < hist_.size(); ++i)
    if (signal == kSignals[i]) return hist_[i];
  throw Error("simulation: no history for signal '" + signal + "'");
}

}  // namespace fel
