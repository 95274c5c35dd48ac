// SPDX-License-Identifier: BSD-3-Clause
/// @file parametric_lti_plant.hpp
/// The base of the LTI plants given by physical parameters (coupled carts, two-inertia system).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/core/lti/state_space.hpp"
#include "feedback_error_learning/core/plants/plant.hpp"
#include "feedback_error_learning/core/lti/gemv.hpp"

namespace fel {

/// Base of the parametric LTI plants: the state-space model is rebuilt from the physical
/// parameters whenever one changes; integrated by exact ZOH (default) or RK4.
class ParametricLtiPlant : public OdePlant {
 public:
  ParametricLtiPlant(Vec x0, int substeps, Integrator integrator);
  int numInputs() const override { return ss_.numInputs(); }
  int numOutputs() const override { return ss_.numOutputs(); }
  void outputInto(Vec& y) const override { gemv(ss_.C, x_, y); }
  void step(const Vec& u, double Ts) override;
  bool hasContinuousForm() const override { return true; }
  void derivativeAt(double t, const Eigen::Ref<const Vec>& x, const Vec& u, Eigen::Ref<Vec> dx) const override;
  void outputAt(const Eigen::Ref<const Vec>& x, Vec& y) const override { y.noalias() = ss_.C * x; }
  /// The current continuous-time model.
  const StateSpace& model() const { return ss_; }
  Integrator integrator() const { return integrator_; }

 protected:
  /// Sets the model (called by the subclass after any parameter change).
  void setModel(StateSpace ss);
  void derivative(double t, const Vec& x, const Vec& u, Vec& dx) const override;

 private:
  StateSpace ss_;
  Integrator integrator_;
  DiscreteStateSpace zoh_;  // cached for the last Ts; invalidated by setModel
  Vec tmp_;                 // scratch for the allocation-free ZOH step
};

}  // namespace fel
