// SPDX-License-Identifier: BSD-3-Clause
/// @file learning_law.hpp
/// The learning-law interface every feedforward compensator law implements (DESIGN §2):
/// fb_only, the linear FEL family (fel_gradient, fel_muramatsu, pit_fel, pit_fel_improved,
/// vfel) and the neural laws (nn_online, nn_offline, nn_integrated, nn_cascade).
///
/// Per-step order (DESIGN §3), called by the Compensator:
///   1. out_k = output(in_k)                      (const)
///   2. the controller forms e_k, u_fb_k, u_k     (outside)
///   3. update(in_k, out_k, fb_k, Ts)             advances the law's filters to k+1 and, when
///                                                learning is enabled, its parameters.
/// Laws are owned by the Compensator and switched between two steps; an inactive law is not
/// stepped, and keeps its learned parameters. start() is called when a law becomes active
/// (it may re-initialise its signal filters, never its learned parameters), stop() when it
/// stops being active.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/core/laws/law_state.hpp"
#include "feedback_error_learning/core/laws/parameter_fill.hpp"
#include "feedback_error_learning/core/tunable.hpp"
#include "feedback_error_learning/core/types.hpp"

namespace fel {

/// Signals the compensator gives every law at step k.
struct LawInput {
  double t = 0.0;
  Vec r, r_dot, r_ddot;  ///< reference and its derivatives
  Vec w;                 ///< prefiltered reference W r
  Mat w_derivs;          ///< row j: d^j w / dt^j (j = 0..max prefilter degree)
  Vec xi_w;              ///< prefilter state (Noguchi's xi_w)
};

/// What a law produces at step k.
struct LawOutput {
  Vec fb_reference;      ///< reference the feedback controller tracks (w for FEL, r for NN, u~ for VFEL)
  Vec fb_reference_dot;  ///< its rate if known (for derivative feedback), else empty
  Vec u_ff;              ///< feedforward added at the plant input (0 for VFEL)
};

/// What the feedback loop produced at step k (the teaching signals).
struct LawFeedback {
  Vec e, u_fb, u, y;
};

/// Snapshot for status messages and logs.
struct LawStatus {
  std::string law;
  std::string gain_type;  ///< "fixed" / "variable" / "forgetting" / "" where not applicable
  bool learning_enabled = true;
  Mat theta;              ///< the learned parameters as one matrix (rows x cols), may be empty
  double epsilon_norm = 0.0;  ///< |learning error| at the last update (law-specific)
  unsigned long long updates = 0;
  std::map<std::string, double> values;  ///< law-specific scalars (e.g. "block_b_y2_abs")
};

class LearningLaw {
 public:
  virtual ~LearningLaw() = default;
  /// Law id as used by set_learning_law ("pit_fel", "nn_online", ...).
  virtual std::string id() const = 0;
  /// Sizes it needs: reference channels m and plant inputs.
  virtual int numChannels() const = 0;
  virtual int numInputs() const = 0;

  /// out_k into `out` (reused from step to step: write every field, allocate nothing once the
  /// vectors have their sizes; an absent fb_reference_dot is left empty).
  virtual void outputInto(const LawInput& in, LawOutput& out) const = 0;
  LawOutput output(const LawInput& in) const {
    LawOutput o;
    outputInto(in, o);
    return o;
  }
  virtual void update(const LawInput& in, const LawOutput& out, const LawFeedback& fb,
                      double Ts) = 0;
  /// The output that leaves the loop to feedback alone (the divergence guard's fallback): by
  /// default fb_only's with the prefilter (fb_reference = w and its rate, u_ff = 0); the NN laws
  /// track r. VFEL's default (w) is its FB-only loop. Allocates nothing once `out` is sized.
  virtual void safeOutputInto(const LawInput& in, LawOutput& out) const;
  /// max |entry| of the learned parameters, +inf when one is not finite (the guard's Theta
  /// test, every step: laws override it without allocating; the default reads parameters()).
  virtual double parameterMaxAbs() const;
  /// |learning error| of the last update (the guard's epsilon test); 0 where the law has none.
  virtual double epsilonNorm() const { return 0.0; }
  /// True when outputInto()/update() read LawInput::r_dot or r_ddot. The sampled engine
  /// samples the reference's rates only if a configured law says so (otherwise they are left
  /// empty); the ROS graph and the continuous-time loop always provide them.
  virtual bool usesReferenceRates() const { return false; }
  /// True when update() reads its LawFeedback (every law that learns): the engine fills it only
  /// then. The default says yes.
  virtual bool usesFeedback() const { return true; }
  /// Back to the initial parameters and zero filter states.
  virtual void reset() = 0;
  virtual void start() {}
  virtual void stop() {}

  void setLearningEnabled(bool on) { learning_enabled_ = on; }
  bool learningEnabled() const { return learning_enabled_; }
  virtual LawStatus status() const;

  /// Named parameter blocks (e.g. "theta", "W1", "W2") for save/load. The default has none.
  virtual std::map<std::string, Mat> parameters() const { return {}; }
  /// parameters() into `out`, reused from call to call (the divergence guard's periodic
  /// checkpoint): when `out` already holds the same blocks with the same shapes (the steady
  /// state) only the values are copied, nothing is allocated; otherwise `out` is rebuilt. The
  /// result equals parameters() bit for bit. The default rebuilds (out = parameters()); every
  /// law with parameters overrides it (core/laws/parameter_fill.hpp).
  virtual void parametersInto(std::map<std::string, Mat>& out) const { out = parameters(); }
  /// @throws Error naming the block when a name is unknown or a size does not fit; then nothing
  ///         is changed.
  virtual void setParameters(const std::map<std::string, Mat>& p);

  /// The law's dynamic state: what, with parameters(), a checkpoint needs for the law to go on
  /// exactly as the uninterrupted one (its signal filters, the gain's internal matrices,
  /// counters; "updates" for every law). A law restored with setParameters(parameters()) then
  /// setState(state()) gives the same next steps bit for bit.
  StateBlocks state() const;
  /// @throws Error naming the block when one is missing, unknown or of the wrong size; then
  ///         nothing is changed.
  void setState(const StateBlocks& s);

  /// The learning gains that may change while the law runs (fixed gain: alpha; variable /
  /// forgetting: sigma, lambda; NN: eta, alpha = momentum, epsilon, n_epsilon), with their
  /// current values and the ranges the law's validation accepts. The default has none.
  virtual std::vector<TunableGain> gains() const { return {}; }
  /// Sets one of gains() from the next update on. @throws Error(name, why) when the name is
  /// unknown or the law's validation refuses the value; then nothing is changed.
  virtual void setGain(const std::string& name, double value);

  virtual std::unique_ptr<LearningLaw> clone() const = 0;

  /// @name Continuous-time form (simulation.integrator: continuous; doc/design.md §3)
  /// The law as an ODE with state x: its signal filters and its learned parameters, integrated
  /// with the rest of the loop. At any instant: out = continuousOutput(in, x), the loop forms
  /// e, u_fb, u, and continuousDerivative(in, out, fb, x) gives x' (the parameters move only
  /// while learning is enabled). A law without one (the neural laws: discrete-time by
  /// definition) keeps hasContinuousForm() false and the continuous integrator refuses it.
  ///@{
  virtual bool hasContinuousForm() const { return false; }
  /// Size of x.
  virtual int continuousStates() const { return 0; }
  /// x at the law's current filter states and parameters.
  virtual void packContinuous(Eigen::Ref<Vec> x) const;
  /// Takes x back (at an event and at the end of a run): parameters, filter states.
  virtual void unpackContinuous(const Eigen::Ref<const Vec>& x);
  virtual void continuousOutput(const LawInput& in, const Eigen::Ref<const Vec>& x, LawOutput& out) const;
  virtual void continuousDerivative(const LawInput& in, const LawOutput& out, const LawFeedback& fb,
                                    const Eigen::Ref<const Vec>& x, Eigen::Ref<Vec> dx) const;
  /// Called at every sample of the Ts grid right after continuousOutput() at that sample's
  /// state, so that status() follows the run (Theta, the learning error, counters).
  virtual void continuousSample(const LawInput& in, const LawFeedback& fb, const Eigen::Ref<const Vec>& x);
  ///@}

 protected:
  /// The law's own blocks of state() / setState() (the default: none). loadState may throw
  /// (StateReader); setState() calls it on a clone first, so a refused state changes nothing.
  virtual void saveState(StateWriter&) const {}
  virtual void loadState(const StateReader&) {}
  bool learning_enabled_ = true;
  unsigned long long updates_ = 0;
};

}  // namespace fel
