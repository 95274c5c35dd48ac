// SPDX-License-Identifier: BSD-3-Clause
/// @file compensator.hpp
/// The learning feedforward compensator: the prefilter W = L^{-1} shared by all laws, and the
/// set of configured laws of which one is active. Switching is ros_control-style: a request is
/// validated when it is made (requestLaw) and applied between two steps (at the start of the
/// next output()).
///
/// Per-step order: in_k = input(ref_k) (prefilter output/state at k), out_k = output(in_k),
/// then update(in_k, out_k, fb_k, Ts) steps the active law and the prefilter to k+1.
///
/// The divergence guard (learning_guard.hpp) sits here, so that every runner (fel_sim's engine,
/// the compensator node) applies it identically: output() checks u_ff, update() checks Theta
/// and the learning error; on a trip learning freezes, the parameters roll back to the last
/// good checkpoint and output() gives the law's safe output until setLearningEnabled(true),
/// reset() or resetLaw() of the active law resumes. Within its bounds the guard changes no
/// number.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/core/laws/learning_guard.hpp"
#include "feedback_error_learning/core/laws/learning_law.hpp"
#include "feedback_error_learning/core/laws/prefilter.hpp"
#include "feedback_error_learning/core/references/reference.hpp"

namespace fel {

class Compensator {
 public:
  Compensator() = default;
  Compensator(Prefilter prefilter, int num_inputs);
  Compensator(const Compensator& o);
  Compensator& operator=(const Compensator& o);
  Compensator(Compensator&&) = default;
  Compensator& operator=(Compensator&&) = default;

  /// Adds a law (replacing one with the same id). @throws Error if its sizes do not fit.
  void addLaw(std::unique_ptr<LearningLaw> law);
  bool hasLaw(const std::string& id) const { return laws_.count(id) > 0; }
  std::vector<std::string> lawIds() const;
  /// Makes `id` active immediately (for set-up). @throws Error if unknown.
  void activate(const std::string& id);
  /// Validates and queues a switch, applied before the next step; `reset` resets that law.
  /// @throws Error (and queues nothing) if the id is unknown.
  void requestLaw(const std::string& id, bool reset = false);
  /// Applies a queued switch now (called at the start of every step by output()).
  void applyPending() {  // inline: called every step, nothing to do but on a switch
    if (!pending_.empty()) applyPendingNow();
  }
  const std::string& activeId() const { return active_; }
  LearningLaw& active() {
    if (active_law_ == nullptr) noLaw();
    return *active_law_;
  }
  const LearningLaw& active() const {
    if (active_law_ == nullptr) noLaw();
    return *active_law_;
  }
  LearningLaw& law(const std::string& id);
  const LearningLaw& law(const std::string& id) const;

  /// on = true also resumes after a guard trip.
  void setLearningEnabled(bool on);
  bool learningEnabled() const { return learning_enabled_; }
  /// Resets the prefilter, every law's filters and parameters (and clears a guard trip).
  void reset();
  /// Resets one law's parameters (the reset service / reset_law event); clears a guard trip
  /// when it is the active law. @throws Error if unknown.
  void resetLaw(const std::string& id);

  /// The divergence guard (on by default with GuardParams' bounds).
  void setGuard(GuardParams p);
  const LearningGuard& guard() const { return guard_; }
  bool guardTripped() const { return guard_.tripped(); }
  /// Updates so far (= the step k of the next update in a run).
  unsigned long long steps() const { return steps_; }

  /// True when a configured law reads the reference's rates (LearningLaw::usesReferenceRates):
  /// the engine samples them only then.
  bool usesReferenceRates() const { return uses_rates_; }
  int numChannels() const { return prefilter_.size(); }
  int numInputs() const { return num_inputs_; }
  const Prefilter& prefilter() const { return prefilter_; }
  /// Sets the prefilter's state (the end of a continuous-time run).
  void setPrefilterState(const Vec& xi_w) { prefilter_.setState(xi_w); }

  /// The dynamic state a checkpoint needs beyond the learned parameters: "steps", the
  /// prefilter's "prefilter.xi_w" and the active law's state() under "law.". With the active
  /// law's parameters() and this, a fresh Compensator of the same configuration given
  /// activate(law), setParameters() and setState() goes on bit for bit. The divergence guard's
  /// own checkpoint is not part of it (it takes a new one from the restored parameters).
  StateBlocks state() const;
  /// @throws Error naming the block (missing, unknown, wrong size); then nothing is changed.
  void setState(const StateBlocks& s);
  /// A step the compensator did not take part in (a respawned compensator catching up to the
  /// loop): the prefilter steps with r_k, as update() would step it; no law is stepped.
  void skipStep(const ReferenceSample& ref);

  /// The law input at step k for reference sample `ref`.
  LawInput input(double t, const ReferenceSample& ref) const;
  /// In-place input() (no allocation once `in` is sized).
  void inputInto(double t, const ReferenceSample& ref, LawInput& in) const;
  /// inputInto() with the prefilter at the stacked state xi_w (continuous time).
  void continuousInputInto(double t, const ReferenceSample& ref, const Eigen::Ref<const Vec>& xi_w,
                           LawInput& in) const;
  LawOutput output(const LawInput& in);
  /// output() into `out` (reused; no allocation once sized: the engine's per-step path).
  void outputInto(const LawInput& in, LawOutput& out);
  void update(const LawInput& in, const LawOutput& out, const LawFeedback& fb, double Ts);

 private:
  Prefilter prefilter_;
  int num_inputs_ = 0;
  int max_order_ = 0;
  std::map<std::string, std::unique_ptr<LearningLaw>> laws_;
  std::string active_;
  LearningLaw* active_law_ = nullptr;  ///< laws_.at(active_), cached (the per-step lookup)
  GuardBounds active_bounds_;          ///< guard_.params().boundsFor(active_), cached likewise
  bool uses_rates_ = false;            ///< a configured law reads r_dot / r_ddot
  std::string pending_;
  bool pending_reset_ = false;
  bool learning_enabled_ = true;
  LearningGuard guard_;
  unsigned long long steps_ = 0;
  /// guard_.hasCheckpoint(active_), cached (a string comparison every step otherwise): set
  /// wherever the active law or the guard's checkpoints change.
  bool active_checkpointed_ = false;
  unsigned long long due_period_ = 0, due_at_ = 0;  ///< checkpointDue()'s next multiple
  /// = guard_.checkpointDue(steps_) (steps_ a multiple of the period), with a division only at
  /// the multiples: due_at_ is a multiple of due_period_, so a steps_ less than a period below
  /// it is none. Recomputed whenever that does not hold (the period changed, steps_ was set).
  bool checkpointDue() {
    const unsigned long long cs = guard_.params().checkpoint_steps;
    if (cs == 0) return false;
    if (cs == due_period_ && steps_ < due_at_ && due_at_ - steps_ < cs) return false;
    due_period_ = cs;
    due_at_ = (steps_ / cs + 1) * cs;
    return steps_ % cs == 0;
  }
  void cacheCheckpointed() { active_checkpointed_ = guard_.hasCheckpoint(active_); }
  void tripGuard(double t, const std::string& cause);
  /// The guard's tests when a per-step form found a value outside (out of line: the string of
  /// the cause stays off the per-step path). parametersOutside: true when it tripped.
  void feedforwardOutside(const LawInput& in, LawOutput& out);
  bool parametersOutside(double t, double theta_max, double eps);
  void applyPendingNow();
  [[noreturn]] static void noLaw();
  void cacheBounds() {
    active_bounds_ = guard_.params().boundsFor(active_);
    cacheCheckpointed();
  }
};

}  // namespace fel
