// SPDX-License-Identifier: BSD-3-Clause
/// @file model_car.hpp
/// The model car of Noguchi 2011 (Sec. 3.4.1): fixed-step RK4 with `substeps` substeps per
/// period, u held over the period, the input disturbance evaluated at each RK4 stage time.
/// Run-time parameters (setParameter) take effect from the next step; a bad name or value
/// throws Error naming the parameter and leaves the plant unchanged. SI units.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/core/plants/plant.hpp"

namespace fel {

/// Model car (Noguchi §3.4.1, eqs. (38)-(40)). State x = [x0 heading [rad], x1 lateral
/// position [m], x2 longitudinal position [m]], input u = steering angle [rad], y = x1.
///   nonlinear:  x0' = (v/l) tan u,  x1' = v sin x0,  x2' = v cos x0
///   linear:     x0' = (v/l) u,      x1' = v x0,      x2' = v        (y/u = (v^2/l)/s^2 = 9/s^2)
/// The output rate y' = v sin x0 (resp. v x0) is known from the state.
class ModelCarPlant : public OdePlant {
 public:
  struct Params {
    double v = 1.5;    ///< forward speed [m/s], finite and != 0
    double l = 0.25;   ///< car length [m], > 0
    bool linear = false;  ///< the linearised 9/s^2 form (41)-(42) instead of (38)-(40)
    Vec x0;            ///< initial state (3 entries; zeros when empty)
    int substeps = 1;  ///< RK4 substeps per period, >= 1
    void validate() const;
  };
  explicit ModelCarPlant(Params p);
  std::string type() const override { return "model_car"; }
  int numInputs() const override { return 1; }
  int numOutputs() const override { return 1; }
  void outputInto(Vec& y) const override { y = x_.segment(1, 1); }
  void outputRateInto(Vec& y_dot) const override;
  bool hasContinuousForm() const override { return true; }
  void derivativeAt(double t, const Eigen::Ref<const Vec>& x, const Vec& u, Eigen::Ref<Vec> dx) const override;
  void outputAt(const Eigen::Ref<const Vec>& x, Vec& y) const override;
  void outputRateAt(const Eigen::Ref<const Vec>& x, Vec& y_dot) const override;
  /// Parameters "v" [m/s] and "l" [m].
  void setParameter(const std::string& name, double value) override;
  double parameter(const std::string& name) const override;
  std::vector<std::string> parameterNames() const override { return {"v", "l"}; }
  std::vector<Channel> outputChannels() const override;
  std::vector<Channel> inputChannels() const override;
  std::vector<Channel> stateChannels() const override;
  std::unique_ptr<Plant> clone() const override { return std::make_unique<ModelCarPlant>(*this); }
  const Params& params() const { return p_; }

 protected:
  void derivative(double t, const Vec& x, const Vec& u, Vec& dx) const override;

 private:
  Params p_;
};

}  // namespace fel
