// SPDX-License-Identifier: BSD-3-Clause
/// @file two_inertia.hpp
/// The two-inertia resonance system of the control textbook. Integrated exactly by ZOH
/// (default) or by RK4.
/// Run-time parameters (setParameter) take effect from the next step; a bad name or value
/// throws Error naming the parameter and leaves the plant unchanged. SI units.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/core/plants/parametric_lti_plant.hpp"

namespace fel {

/// Two-inertia resonance system (control textbook Sec. 2.2.1, eqs. (2.50)-(2.54), with the
/// printed coupling signs of (2.50)-(2.51) corrected): force F on inertia 1, coupling
/// stiffness k and viscosity d.
///   m1 x1'' = F + k (x2 - x1) + d (x2' - x1'),   m2 x2'' = -k (x2 - x1) - d (x2' - x1')
/// State [x1, x1', x2, x2'], input F [N], output x1 (motor side, collocated, default) or x2
/// (load side). The book gives no numbers: the defaults are a project choice (anti-resonance
/// sqrt(k/m2) = 20 rad/s, resonance sqrt(k (m1+m2)/(m1 m2)) = 24.5 rad/s).
class TwoInertiaPlant : public ParametricLtiPlant {
 public:
  struct Params {
    double m1 = 1.0, m2 = 0.5;  ///< [kg], > 0
    double k = 200.0;           ///< [N/m], > 0
    double d = 0.2;             ///< [N s/m], >= 0
    bool load_side = false;     ///< output x2 instead of x1
    Vec x0;
    Integrator integrator = Integrator::kZoh;
    int substeps = 1;
    void validate() const;
  };
  explicit TwoInertiaPlant(Params p);
  std::string type() const override { return "two_inertia"; }
  void outputRateInto(Vec& y_dot) const override;
  void outputRateAt(const Eigen::Ref<const Vec>& x, Vec& y_dot) const override;
  /// Parameters "m1", "m2" [kg], "k" [N/m], "d" [N s/m].
  void setParameter(const std::string& name, double value) override;
  double parameter(const std::string& name) const override;
  std::vector<std::string> parameterNames() const override { return {"m1", "m2", "k", "d"}; }
  std::vector<Channel> outputChannels() const override;
  std::vector<Channel> inputChannels() const override;
  std::vector<Channel> stateChannels() const override;
  std::unique_ptr<Plant> clone() const override { return std::make_unique<TwoInertiaPlant>(*this); }
  const Params& params() const { return p_; }
  static StateSpace modelOf(const Params& p);

 private:
  Params p_;
};

}  // namespace fel
