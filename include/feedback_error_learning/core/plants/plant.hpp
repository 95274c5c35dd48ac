// SPDX-License-Identifier: BSD-3-Clause
/// @file plant.hpp
/// The plant interface and the base of the plants given by ODEs (RK4 with substeps).
///
/// Per-step order (DESIGN §3): the plant is strictly proper, so y_k = output() depends on the
/// state only; then step(u_k, Ts) advances the state over one period with u_k held (plus the
/// plant's own input disturbance d(t), if configured).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/core/types.hpp"

namespace fel {

/// A time function per input channel, added to the plant input (e.g. D(t) = 0.01 sin(150.8 t)).
using InputDisturbance = std::function<Vec(double t)>;

class Plant {
 public:
  virtual ~Plant() = default;
  virtual std::string type() const = 0;
  virtual int numInputs() const = 0;
  virtual int numOutputs() const = 0;
  virtual int numStates() const = 0;

  /// y_k from the state only (all plants are strictly proper).
  virtual Vec output() const = 0;
  /// dy/dt at the current state, if the plant can give it without knowing u (relative degree
  /// >= 2 in every channel); an empty vector otherwise. Used for derivative feedback.
  virtual Vec outputRate() const { return Vec(); }
  /// Full state, for logging and visualisation.
  virtual Vec state() const = 0;
  /// Advances from t_k to t_k + Ts with u held. @pre u.size() == numInputs(), Ts > 0.
  virtual void step(const Vec& u, double Ts) = 0;
  /// Back to the initial state and t = 0 (parameters keep their current values).
  virtual void reset() = 0;

  /// Run-time parameters (e.g. "J_L", "winding_temperature"). @throws Error naming the
  /// parameter when it is unknown or the value is out of its range.
  virtual void setParameter(const std::string& name, double value);
  virtual double parameter(const std::string& name) const;
  virtual std::vector<std::string> parameterNames() const { return {}; }

  void setInputDisturbance(InputDisturbance d) { disturbance_ = std::move(d); }
  /// True when an input disturbance is configured.
  bool hasInputDisturbance() const { return static_cast<bool>(disturbance_); }
  double time() const { return t_; }

  virtual std::unique_ptr<Plant> clone() const = 0;

 protected:
  Vec disturbance(double t) const { return disturbance_ ? disturbance_(t) : Vec(); }
  /// t_ += Ts, counted so that t_ = t_base + n Ts: after k equal steps from 0, t_ == k Ts
  /// exactly (the engine's t_k), instead of drifting by repeated addition (1e-10 after 1e5
  /// steps of 1 ms), which would shift a disturbance step or edge by a period. Rebases when Ts
  /// changes or t_ was set elsewhere.
  void advanceTime(double Ts) {
    if (Ts != time_ts_ || t_ != time_base_ + static_cast<double>(time_steps_) * Ts) {
      time_base_ = t_;
      time_steps_ = 0;
      time_ts_ = Ts;
    }
    t_ = time_base_ + static_cast<double>(++time_steps_) * Ts;
  }
  double t_ = 0.0;

 private:
  InputDisturbance disturbance_;
  double time_base_ = 0.0, time_ts_ = 0.0;
  unsigned long long time_steps_ = 0;
};

/// How a plant's continuous dynamics are advanced over a period.
enum class Integrator { kZoh, kRk4 };

/// A plant given by nonlinear ODEs x' = f(t, x, u), y = h(x), advanced by fixed-step RK4 with
/// `substeps` substeps per period; u is held over the period, the disturbance is evaluated at
/// each RK4 stage time.
class OdePlant : public Plant {
 public:
  OdePlant(Vec x0, int substeps);
  int numStates() const override { return static_cast<int>(x_.size()); }
  Vec state() const override { return x_; }
  void step(const Vec& u, double Ts) override;
  void reset() override { x_ = x0_; t_ = 0.0; }
  void setState(const Vec& x);
  int substeps() const { return substeps_; }

 protected:
  virtual Vec derivative(double t, const Vec& x, const Vec& u) const = 0;
  Vec x_, x0_;
  int substeps_;
};

}  // namespace fel
