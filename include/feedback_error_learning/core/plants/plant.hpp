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
/// The same, writing d(t) into its argument (no allocation once it is sized): the form the
/// config layer gives, so that the per-step path allocates nothing.
using InputDisturbanceInto = std::function<void(double t, Vec& d)>;

/// Name and unit of one signal channel (e.g. {"theta", "rad"}): what the ROS graph publishes on
/// `plant/description` and what plots label their axes with. The unit is SI ("" = unitless or
/// unknown, e.g. a transfer function given without units).
struct Channel {
  std::string name;
  std::string unit;
};

class Plant {
 public:
  virtual ~Plant() = default;
  virtual std::string type() const = 0;
  virtual int numInputs() const = 0;
  virtual int numOutputs() const = 0;
  virtual int numStates() const = 0;

  /// y_k from the state only (all plants are strictly proper), into y (no allocation once y
  /// has its size: the per-step path).
  virtual void outputInto(Vec& y) const = 0;
  Vec output() const {
    Vec y;
    outputInto(y);
    return y;
  }
  /// dy/dt at the current state, if the plant can give it without knowing u (relative degree
  /// >= 2 in every channel); an empty vector otherwise. Used for derivative feedback.
  virtual void outputRateInto(Vec& y_dot) const { y_dot.resize(0); }
  Vec outputRate() const {
    Vec r;
    outputRateInto(r);
    return r;
  }
  /// Full state, for logging and visualisation.
  virtual const Vec& state() const = 0;
  /// Advances from t_k to t_k + Ts with u held. @pre u.size() == numInputs(), Ts > 0.
  virtual void step(const Vec& u, double Ts) = 0;
  /// Back to the initial state and t = 0 (parameters keep their current values).
  virtual void reset() = 0;

  /// Run-time parameters (e.g. "J_L", "winding_temperature"). @throws Error naming the
  /// parameter when it is unknown or the value is out of its range.
  virtual void setParameter(const std::string& name, double value);
  virtual double parameter(const std::string& name) const;
  virtual std::vector<std::string> parameterNames() const { return {}; }

  /// The output channels y_0..y_{m-1}; the reference r, the prefiltered w, fb_reference and e
  /// share them (r is a reference for y). Default (the generic `lti` plant): "y0", "y1", ...
  /// without unit.
  virtual std::vector<Channel> outputChannels() const;
  /// The input channels u_0..u_{n-1} (u, u_fb and u_ff share them). Default: "u0", ... no unit.
  virtual std::vector<Channel> inputChannels() const;
  /// The state channels x_0.. as state() returns them. Default: "x0", ... no unit.
  virtual std::vector<Channel> stateChannels() const;

  /// @name Continuous-time form (simulation.integrator: continuous; doc/design.md §3)
  /// x' = f(t, x, u) (u plus the input disturbance at t), y = h(x), at the current parameters,
  /// for any state x. A plant that has one returns true from hasContinuousForm() and overrides
  /// the three functions below; the defaults throw. The plants given by ODEs other than the
  /// LTI models and the model car do not have one (the continuous integrator refuses them).
  ///@{
  virtual bool hasContinuousForm() const { return false; }
  /// dx = f(t, x, u). @pre dx has numStates() entries.
  virtual void derivativeAt(double t, const Eigen::Ref<const Vec>& x, const Vec& u,
                            Eigen::Ref<Vec> dx) const;
  /// y = h(x).
  virtual void outputAt(const Eigen::Ref<const Vec>& x, Vec& y) const;
  /// y' at x where outputRate() gives it (relative degree >= 2); y_dot is emptied otherwise.
  virtual void outputRateAt(const Eigen::Ref<const Vec>& x, Vec& y_dot) const;
  /// Puts the plant at state x and its clock at t (the end of a continuous-time run).
  void setStateAt(const Vec& x, double t);
  ///@}

  void setInputDisturbance(InputDisturbanceInto d) { disturbance_ = std::move(d); }
  void setInputDisturbance(InputDisturbance d) {
    disturbance_ = [d](double t, Vec& v) { v = d(t); };
  }
  /// True when an input disturbance is configured.
  bool hasInputDisturbance() const { return static_cast<bool>(disturbance_); }
  double time() const { return t_; }

  virtual std::unique_ptr<Plant> clone() const = 0;

 protected:
  /// d(t) (empty when none is configured), in a member buffer.
  const Vec& disturbance(double t) const {
    if (disturbance_) disturbance_(t, d_);
    return d_;
  }
  /// u + d(t), or u itself without a disturbance (a member buffer; no allocation).
  /// @throws Error when d has another size than u.
  /// Inline for the test alone (every step); the rest out of line (disturbedInput).
  const Vec& inputWithDisturbance(const Vec& u, double t) const {
    if (!disturbance_) return u;
    return disturbedInput(u, t);
  }
  /// setStateAt's state part (ODE plants: OdePlant::setState).
  virtual void assignState(const Vec& x);
  /// t_ += Ts, counted so that t_ = t_base + n Ts: after k equal steps from 0, t_ == k Ts
  /// exactly (the engine's t_k), instead of drifting by repeated addition (1e-10 after 1e5
  /// steps of 1 ms), which would shift a disturbance step or edge by a period. Rebases when Ts
  /// changes or t_ was set elsewhere (t_ is then not the value this function last wrote, which
  /// is always time_base_ + time_steps_ Ts: the test without recomputing it).
  void advanceTime(double Ts) {
    if (Ts != time_ts_ || t_ != time_written_) {
      time_base_ = t_;
      time_steps_ = 0;
      time_ts_ = Ts;
    }
    t_ = time_base_ + static_cast<double>(++time_steps_) * Ts;
    time_written_ = t_;
  }
  double t_ = 0.0;

 private:
  /// inputWithDisturbance() with a disturbance configured.
  const Vec& disturbedInput(const Vec& u, double t) const;
  InputDisturbanceInto disturbance_;
  mutable Vec d_, ud_;
  double time_base_ = 0.0, time_ts_ = 0.0;
  double time_written_ = 0.0;  // = time_base_ + time_steps_ * time_ts_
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
  const Vec& state() const override { return x_; }
  void step(const Vec& u, double Ts) override;
  void reset() override { x_ = x0_; t_ = 0.0; }
  void setState(const Vec& x);
  int substeps() const { return substeps_; }

 protected:
  void assignState(const Vec& x) override { setState(x); }
  /// dx = f(t, x, u) (dx has x's size; write every entry, allocate nothing).
  virtual void derivative(double t, const Vec& x, const Vec& u, Vec& dx) const = 0;
  Vec x_, x0_;
  int substeps_;

 private:
  Vec k1_, k2_, k3_, k4_, xs_;  // RK4 stages (per-step buffers)
};

}  // namespace fel
