// SPDX-License-Identifier: BSD-3-Clause
/// @file continuous_loop.hpp
/// The whole feedback loop as one ODE, for simulation.integrator: continuous (doc/design.md §3):
/// the theses' own setting, in which no signal is sampled or held.
///
/// State x = [plant | feedback controller | prefilter | active law (its filters and its learned
/// parameters)], each block in its continuous-time form (Plant::derivativeAt, the controller's
/// realization, Prefilter::continuousModel, LearningLaw::continuousDerivative). At any instant t:
///   y = h(x_p); r = r(t); w, its derivatives and xi_w from x_w; fb_reference, u_ff from the law;
///   e = fb_reference - y; u_fb = C_K x_K + D_K e (+ K_d (fb_reference' - y')); u = u_fb + u_ff;
/// then every block's derivative with these signals. There is no algebraic loop: the plants are
/// strictly proper and the laws' outputs depend on their states and r only.
///
/// Simulation::run drives it segment by segment (ContinuousSolver) and records the samples
/// t_k = k Ts from the dense output through sample().
#pragma once

#include <limits>
#include <vector>

#include "feedback_error_learning/core/controllers/controller.hpp"
#include "feedback_error_learning/core/laws/compensator.hpp"
#include "feedback_error_learning/core/plants/plant.hpp"
#include "feedback_error_learning/core/references/reference.hpp"
#include "feedback_error_learning/core/sim/continuous_solver.hpp"

namespace fel {

struct ScheduledEvent;
struct StepSignals;

class ContinuousLoop {
 public:
  /// @throws Error (key "integrator") naming the first block without a continuous-time form:
  /// the plant, the feedback controller, or a law that can become active (the active one and
  /// those that `events` switch to).
  static void checkSupport(const Plant& plant, const FeedbackController& controller,
                           const Compensator& compensator, const std::vector<ScheduledEvent>& events);

  /// The blocks are used in place (the loop writes their states back at the end, unpackAll).
  /// @throws Error as checkSupport (for the active law).
  ContinuousLoop(Plant& plant, const Reference& reference, FeedbackController& controller,
                 Compensator& compensator);

  int size() const { return n_; }
  /// The state at the start of a run: the plant's state, the controller and the prefilter at
  /// rest, the active law's packContinuous().
  Vec initialState() const;
  /// Before an event: the active law takes its part of x back.
  void unpackLaw(const Vec& x);
  /// After an event (law switch, reset, parameters): x gets the (new) active law's part.
  void repackLaw(Vec& x);
  /// At the end of a run: every block takes its part of x (at time t) back.
  void unpackAll(const Vec& x, double t);

  /// The reference is evaluated at min(t, limit): the left limit when a segment ends at a jump
  /// of r (ContinuousSolver never evaluates beyond a segment's end). +inf: no limit.
  void setReferenceLimit(double limit) { ref_limit_ = limit; }
  /// dx = f(t, x).
  void rhs(double t, const double* x, double* dx) const;
  /// The system for ContinuousSolver (bound to this loop).
  OdeSystem system() const;
  /// The signals at (t, x) into s (all but s.k), and the law's continuousSample().
  void sample(double t, const Vec& x, StepSignals& s);

 private:
  /// The loop's signals at (t, x) into the scratch members.
  void evaluate(double t, const double* x) const;

  Plant& plant_;
  const Reference& reference_;
  FeedbackController& controller_;
  Compensator& compensator_;
  StateSpace K_;  ///< the controller's realization
  Mat Kd_;        ///< derivative feedback gain (empty: none)
  StateSpace W_;  ///< the prefilter's stacked realization
  int np_ = 0, nk_ = 0, nw_ = 0, nl_ = 0, n_ = 0;
  double ref_limit_ = std::numeric_limits<double>::infinity();
  // Scratch of evaluate() (the right-hand side allocates nothing once sized).
  mutable ReferenceSample ref_;
  mutable LawInput in_;
  mutable LawOutput out_;
  mutable LawFeedback fb_;
  mutable Vec y_dot_, e_dot_;
};

}  // namespace fel
