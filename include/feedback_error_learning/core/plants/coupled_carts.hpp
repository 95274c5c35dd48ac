// SPDX-License-Identifier: BSD-3-Clause
/// @file coupled_carts.hpp
/// The coupled carts of Noguchi 2011 (Sec. 3.4.3). Integrated exactly by ZOH (default; the
/// disturbance is then held at its value at the start of the period, like u) or by RK4.
/// Run-time parameters (setParameter) take effect from the next step; a bad name or value
/// throws Error naming the parameter and leaves the plant unchanged. SI units.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/core/plants/parametric_lti_plant.hpp"

namespace fel {

/// Coupled carts (Noguchi §3.4.3, eqs. (47)-(50)): bodies A (m1) and B (m2) joined by a spring k
/// and a dashpot d, forces u1 on A and u2 on B.
///   m1 y1'' =  k (y2 - y1) + d (y2' - y1') + u1
///   m2 y2'' = -k (y2 - y1) - d (y2' - y1') + u2
/// State [y1, y1', y2, y2'] [m, m/s], y = [y1, y2], u = [u1, u2] [N]. With the defaults the
/// transfer matrix is (51). The output rate [y1', y2'] is known from the state.
class CoupledCartsPlant : public ParametricLtiPlant {
 public:
  struct Params {
    double m1 = 0.5, m2 = 0.3;  ///< masses [kg], > 0
    double k = 0.5;             ///< spring [N/m], >= 0
    double d = 0.1;             ///< dashpot [N s/m], >= 0
    Vec x0;                     ///< initial state (4 entries; zeros when empty)
    Integrator integrator = Integrator::kZoh;
    int substeps = 1;
    void validate() const;
  };
  explicit CoupledCartsPlant(Params p);
  std::string type() const override { return "coupled_carts"; }
  void outputRateInto(Vec& y_dot) const override;
  void outputRateAt(const Eigen::Ref<const Vec>& x, Vec& y_dot) const override;
  /// Parameters "m1", "m2" [kg], "k" [N/m], "d" [N s/m].
  void setParameter(const std::string& name, double value) override;
  double parameter(const std::string& name) const override;
  std::vector<std::string> parameterNames() const override { return {"m1", "m2", "k", "d"}; }
  std::vector<Channel> outputChannels() const override;
  std::vector<Channel> inputChannels() const override;
  std::vector<Channel> stateChannels() const override;
  std::unique_ptr<Plant> clone() const override { return std::make_unique<CoupledCartsPlant>(*this); }
  const Params& params() const { return p_; }
  /// The model (49)-(50) for the given parameters.
  static StateSpace modelOf(const Params& p);

 private:
  Params p_;
};

}  // namespace fel
