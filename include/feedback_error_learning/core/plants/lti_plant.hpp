// SPDX-License-Identifier: BSD-3-Clause
/// @file lti_plant.hpp
/// The generic LTI plant (`plant.type: lti`).
#pragma once

#include <memory>
#include <string>

#include "feedback_error_learning/core/lti/state_space.hpp"
#include "feedback_error_learning/core/plants/plant.hpp"
#include "feedback_error_learning/core/lti/gemv.hpp"

namespace fel {

/// An LTI plant from a transfer function (matrix) or a state-space model. Integrated exactly
/// (ZOH through the matrix exponential) or by RK4 with substeps.
class LtiPlant : public OdePlant {
 public:
  struct Params {
    StateSpace ss;          ///< continuous-time model; must be strictly proper (D = 0)
    Vec x0;                 ///< initial state (zeros when empty)
    Integrator integrator = Integrator::kZoh;
    int substeps = 1;       ///< RK4 substeps per period (ignored by ZOH)
    void validate() const;
  };
  explicit LtiPlant(Params p);
  std::string type() const override { return "lti"; }
  int numInputs() const override { return p_.ss.numInputs(); }
  int numOutputs() const override { return p_.ss.numOutputs(); }
  void outputInto(Vec& y) const override { gemv(p_.ss.C, x_, y); }
  void outputRateInto(Vec& y_dot) const override;
  void step(const Vec& u, double Ts) override;
  bool hasContinuousForm() const override { return true; }
  void derivativeAt(double t, const Eigen::Ref<const Vec>& x, const Vec& u, Eigen::Ref<Vec> dx) const override;
  void outputAt(const Eigen::Ref<const Vec>& x, Vec& y) const override { y.noalias() = p_.ss.C * x; }
  void outputRateAt(const Eigen::Ref<const Vec>& x, Vec& y_dot) const override;
  std::unique_ptr<Plant> clone() const override { return std::make_unique<LtiPlant>(*this); }
  const Params& params() const { return p_; }

 protected:
  void derivative(double t, const Vec& x, const Vec& u, Vec& dx) const override;

 private:
  Params p_;
  DiscreteStateSpace zoh_;  // cached for the last Ts
  Vec tmp_;                 // scratch for the allocation-free ZOH step
  bool rate_available_ = false;
  Mat CA_;                  // C A: y' = C A x when C B = 0
};

}  // namespace fel
