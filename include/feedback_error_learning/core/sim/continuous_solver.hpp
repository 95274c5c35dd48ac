// SPDX-License-Identifier: BSD-3-Clause
/// @file continuous_solver.hpp
/// The adaptive, error-controlled ODE solver of simulation.integrator: continuous, and the
/// sampling of its dense output on the Ts grid.
///
/// The solver is Boost.Odeint's (header-only; only this file's source includes it): the
/// Dormand-Prince 5(4) pair with its 4th-order dense output (dopri5), or, for stiff loops, the
/// Rosenbrock 4(3) method of Shampine with its dense output (rosenbrock4; the Jacobian by
/// central differences of the right-hand side, exact for the bilinear loop up to round-off).
/// It integrates one segment [t0, t1] at a time, a segment ending where the right-hand side
/// jumps (a scheduled event, an edge of a square or step reference): no step straddles a jump,
/// and the samples t_k = k Ts of the segment are interpolated from the dense output.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "feedback_error_learning/core/types.hpp"

namespace fel {

/// The continuous-time integrator's settings (YAML simulation.continuous.*; doc/design.md §3).
struct ContinuousParams {
  /// dopri5, rosenbrock4, or auto: rosenbrock4 when the loop's fastest mode at t = 0 (the
  /// largest |eigenvalue| of its Jacobian) exceeds stiff_above, dopri5 otherwise.
  enum class Stepper { kAuto, kDopri5, kRosenbrock4 };
  Stepper stepper = Stepper::kAuto;
  double rel_tol = 1e-8;   ///< relative error tolerance per step
  double abs_tol = 1e-10;  ///< absolute error tolerance per step
  double stiff_above = 2e4;  ///< auto: [rad/s]
  double max_step = 0.0;   ///< largest step [s]; 0: no limit but the segment's end
  /// Steps allowed between two samples before the run is given up as a blow-up (reported as a
  /// divergence at that time).
  int max_steps_per_sample = 100000;
  /// @throws Error naming the key (relative to simulation.continuous).
  void validate() const;
  /// "auto" | "dopri5" | "rosenbrock4". @throws Error (key "stepper") otherwise.
  static Stepper parseStepper(const std::string& s);
  static std::string stepperName(Stepper s);
};

/// Work done by the continuous-time solver (all zero for a sampled run).
struct SolverStats {
  std::string stepper;                ///< dopri5 / rosenbrock4 (empty: sampled)
  unsigned long long steps = 0;       ///< accepted steps
  unsigned long long rhs_evaluations = 0;  ///< including those of the Jacobians
  unsigned long long jacobians = 0;
  unsigned long long segments = 0;    ///< restarts at events and reference jumps, plus one
  double fastest_mode = 0.0;          ///< largest |eigenvalue| of the Jacobian at t = 0 [rad/s]
};

/// An ODE x' = f(t, x) of dimension n over raw arrays (the solver's state types differ).
struct OdeSystem {
  int n = 0;
  std::function<void(double t, const double* x, double* dx)> rhs;
};

class ContinuousSolver {
 public:
  /// Called with the sample k at t_k and the state there; returning false stops the run.
  using SampleFn = std::function<bool(unsigned long long k, double t, const Vec& x)>;
  enum class Outcome { kDone, kStopped, kFailed };

  /// @pre p.validate() passed. p.stepper kAuto is decided by the first segment (fastestMode).
  explicit ContinuousSolver(ContinuousParams p);
  ~ContinuousSolver();
  ContinuousSolver(const ContinuousSolver&) = delete;
  ContinuousSolver& operator=(const ContinuousSolver&) = delete;

  /// Integrates from x at t0 to t1, with the right-hand side smooth on [t0, t1) (its value at
  /// t1 may jump: no stage is evaluated beyond t1), and calls sample() for k in [k0, k1) with
  /// t_k = k Ts (the caller picks k0, k1 so that t0 <= t_k <= t1). On kDone x is the state at
  /// t1; on kFailed (no progress: the step size collapsed, max_steps_per_sample, or a
  /// non-finite state) failedAt() is the time the solver reached.
  Outcome segment(const OdeSystem& sys, Vec& x, double t0, double t1, unsigned long long k0,
                  unsigned long long k1, double Ts, const SampleFn& sample);
  double failedAt() const { return failed_at_; }
  const SolverStats& stats() const { return stats_; }
  /// The stepper in use (after the first segment for auto).
  ContinuousParams::Stepper stepper() const { return stepper_; }

  /// The Jacobian df/dx at (t, x) by central differences (n pairs of evaluations).
  static void jacobian(const OdeSystem& sys, double t, const Vec& x, Mat& J);
  /// The largest |eigenvalue| of the Jacobian at (t, x) [rad/s].
  static double fastestMode(const OdeSystem& sys, double t, const Vec& x);

 private:
  struct Impl;
  ContinuousParams p_;
  ContinuousParams::Stepper stepper_;
  std::unique_ptr<Impl> impl_;
  SolverStats stats_;
  double failed_at_ = -1.0;
};

}  // namespace fel
