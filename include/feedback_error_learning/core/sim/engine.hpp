// SPDX-License-Identifier: BSD-3-Clause
/// @file engine.hpp
/// The simulation engine: wires plant, reference, compensator and feedback controller in the
/// per-step order of DESIGN §3, applies scheduled events, records a trace and the metric
/// histories.
///
/// Step k (t_k = k Ts):
///   0. events scheduled at step k are applied; a queued law switch takes effect
///   1. y_k = plant.output(), y'_k = plant.outputRate()
///   2. ref_k = reference.sample(t_k); in_k = compensator.input(t_k, ref_k)
///   3. out_k = compensator.output(in_k)  -> fb_reference_k, u_ff_k
///   4. e_k = fb_reference_k - y_k; u_fb_k = controller.output(e_k); u_k = u_fb_k + u_ff_k
///   5. record step k
///   6. compensator.update(in_k, out_k, {e_k, u_fb_k, u_k, y_k}); controller.step(e_k);
///      plant.step(u_k, Ts)
#pragma once

#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/core/laws/compensator.hpp"
#include "feedback_error_learning/core/controllers/controller.hpp"
#include "feedback_error_learning/core/sim/continuous_solver.hpp"
#include "feedback_error_learning/core/sim/metric_accumulator.hpp"
#include "feedback_error_learning/core/sim/metrics.hpp"
#include "feedback_error_learning/core/plants/plant.hpp"
#include "feedback_error_learning/core/references/reference.hpp"

namespace fel {

/// A change applied exactly at step round(t / Ts).
struct ScheduledEvent {
  double t = 0.0;
  enum class Kind {
    kPlantParameter, kSwitchLaw, kLearningEnabled, kResetLaw,
    kLawParameter,        ///< a learning gain of law `law` (LearningLaw::setGain)
    kControllerParameter  ///< a feedback gain (FeedbackController::setGain)
  } kind = Kind::kPlantParameter;
  std::string name;   ///< plant parameter name, law id, or the gain's name
  double value = 0.0; ///< parameter value; for kLearningEnabled 0/1
  bool reset = false; ///< kSwitchLaw: reset the new law
  std::string law;    ///< kLawParameter: the law whose gain changes
};

/// All signals of one step.
struct StepSignals {
  unsigned long long k = 0;
  double t = 0.0;
  ReferenceSample ref;
  Vec w, fb_reference, u_ff, e, u_fb, u, y, x;
};

struct SimulationParams {
  /// sampled: every block a discrete-time system at Ts (what the ROS graph runs); continuous:
  /// the whole loop as one ODE (plant, controller, prefilter, the law's filters and its learning
  /// ODEs) integrated by an adaptive, error-controlled solver and sampled on the Ts grid from its
  /// dense output (the theses' own, continuous-time setting).
  enum class Integrator { kSampled, kContinuous };
  Integrator integrator = Integrator::kSampled;
  ContinuousParams continuous;
  static Integrator parseIntegrator(const std::string& s);
  static std::string integratorName(Integrator i);
  double Ts = 1e-3;        ///< control period [s]
  double horizon = 10.0;   ///< [s]
  double divergence_bound = 1e8;  ///< |e|, |u| or |y| above this (or NaN/Inf) stops the run
  /// Keep the per-step signal histories (for history(); `metrics` stream without them). Long batch runs
  /// that compute their own figures in the observer (e.g. the random search) turn it off:
  /// 8 signals x 1e6 steps is 64 MB per 1000 s run at 1 ms.
  bool record_history = true;
  std::vector<ScheduledEvent> events;
  std::vector<MetricSpec> metrics;
  void validate() const;
  unsigned long long numSteps() const;
  /// The divergence test of a step: any of e, u, y non-finite or above divergence_bound in
  /// magnitude. The engine and the ROS plant node both use it, so that lockstep and offline
  /// stop at the same step.
  bool diverged(const Vec& e, const Vec& u, const Vec& y) const {
    return outside(e) || outside(u) || outside(y);
  }

 private:
  /// An entry of v not finite or above divergence_bound in magnitude; entry by entry (no Eigen
  /// reductions on the per-step path), inline (every step).
  bool outside(const Vec& v) const {
    const double* d = v.data();
    for (Eigen::Index i = 0, n = v.size(); i < n; ++i) {
      const double a = std::abs(d[i]);
      if (!std::isfinite(a) || a > divergence_bound) return true;
    }
    return false;
  }
};

/// Outcome of a run.
struct SimulationResult {
  bool diverged = false;
  double diverged_at = -1.0;  ///< [s]
  unsigned long long steps = 0;
  SolverStats solver;
  std::vector<std::pair<std::string, double>> metrics;  ///< NaN: absent (see metric_notes)
  std::map<std::string, std::string> metric_notes;      ///< why a metric is absent (runMetric)
  LawStatus final_status;
  std::vector<GuardTrip> guard_trips;  ///< the divergence guard's trips (compensator.guard)
};

class Simulation {
 public:
  Simulation(SimulationParams p, std::unique_ptr<Plant> plant, Reference reference,
             std::unique_ptr<FeedbackController> controller, Compensator compensator);

  /// Runs one step (k -> k+1). Returns false once the run diverged.
  bool stepOnce();
  /// Runs to the horizon (or divergence). `observer` is called with every step's signals.
  /// With simulation.integrator: continuous the whole run is integrated in continuous time
  /// (ContinuousLoop); the observer then sees the samples t_k = k Ts, k = 0..N, of the
  /// continuous signals (N + 1 of them: the end point included).
  SimulationResult run(const std::function<void(const StepSignals&)>& observer = {});
  /// Metrics so far.
  SimulationResult result() const;

  unsigned long long step() const { return k_; }
  const StepSignals& last() const { return last_; }
  const SignalHistory& history(const std::string& signal) const;
  Plant& plant() { return *plant_; }
  Compensator& compensator() { return compensator_; }
  FeedbackController& controller() { return *controller_; }
  const SimulationParams& params() const { return p_; }

  /// Applies one event now (also used by ROS adapters). @throws Error on a bad event.
  void applyEvent(const ScheduledEvent& ev);

 private:
  /// run() with simulation.integrator: continuous (continuous_loop.hpp).
  SimulationResult runContinuous(const std::function<void(const StepSignals&)>& observer);
  void record(const StepSignals& s);
  SolverStats solver_;
  SimulationParams p_;
  std::unique_ptr<Plant> plant_;
  Reference reference_;
  std::unique_ptr<FeedbackController> controller_;
  Compensator compensator_;
  unsigned long long k_ = 0;
  size_t next_event_ = 0;
  bool diverged_ = false;
  double diverged_at_ = -1.0;
  StepSignals last_;
  LawInput in_;          // per-step scratch, reused so the loop does not allocate
  LawOutput out_;
  Vec y_dot_;
  ControllerInput ci_;
  LawFeedback fb_;
  /// Histories of r, w, fb_reference, u_ff, e, u_fb, u, y (in that order, see kSignals).
  std::vector<SignalHistory> hist_;
  MetricSet metrics_;  ///< simulation.metrics, streamed (kept whether or not record_history)
};

}  // namespace fel
