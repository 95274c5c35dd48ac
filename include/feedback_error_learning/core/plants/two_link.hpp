// SPDX-License-Identifier: BSD-3-Clause
/// @file two_link.hpp
/// The 2-link parallel manipulator of the control textbook: fixed-step RK4 with `substeps`
/// substeps per period, u held, the disturbance evaluated at each RK4 stage time.
/// Run-time parameters (setParameter) take effect from the next step; a bad name or value
/// throws Error naming the parameter and leaves the plant unchanged. SI units.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/core/plants/plant.hpp"

namespace fel {

/// 2-link parallel manipulator in a horizontal plane (control textbook Sec. 6.4.1,
/// (6.76)/(6.80) with motor inertias (6.81)-(6.84), H multiplying q''): q1, q2 absolute motor
/// angles [rad], equal link lengths l, mass m1 at p1 and at p2, m2 at the end effector
/// p3 = p1 + p2.
///   M(q) q'' + c(q, q') = tau,
///   M = [[J_m1 + (m1+m2) l^2, m2 l^2 cos(q2-q1)], [m2 l^2 cos(q2-q1), J_m2 + (m1+m2) l^2]],
///   c = [-m2 l^2 sin(q2-q1) q2'^2;  m2 l^2 sin(q2-q1) q1'^2].
/// State [q1, q2, q1', q2'], input tau [N m], y = [q1, q2]. Kinetic energy
/// U = (1/2) q'^T M(q) q' (no potential: horizontal plane); dU/dt = q'^T tau. The book gives no
/// numbers: the defaults are a project choice.
class TwoLinkPlant : public OdePlant {
 public:
  struct Params {
    double m1 = 0.5;   ///< mass at each of the two elbows p1, p2 [kg], >= 0
    double m2 = 1.0;   ///< end-effector mass [kg], >= 0
    double l = 0.2;    ///< link length [m], > 0
    double J_m1 = 0.01, J_m2 = 0.01;  ///< motor inertias [kg m^2], >= 0
    Vec x0;            ///< initial state (4 entries; zeros when empty)
    int substeps = 1;
    void validate() const;  ///< also: M(q) positive definite for every q (J_mi + m1 l^2 > 0)
  };
  explicit TwoLinkPlant(Params p);
  std::string type() const override { return "two_link"; }
  int numInputs() const override { return 2; }
  int numOutputs() const override { return 2; }
  void outputInto(Vec& y) const override { y = x_.head(2); }
  void outputRateInto(Vec& y_dot) const override { y_dot = x_.tail(2); }
  /// Parameters "m1", "m2" [kg], "l" [m], "J_m1", "J_m2" [kg m^2].
  void setParameter(const std::string& name, double value) override;
  double parameter(const std::string& name) const override;
  std::vector<std::string> parameterNames() const override { return {"m1", "m2", "l", "J_m1", "J_m2"}; }
  std::vector<Channel> outputChannels() const override;
  std::vector<Channel> inputChannels() const override;
  std::vector<Channel> stateChannels() const override;
  std::unique_ptr<Plant> clone() const override { return std::make_unique<TwoLinkPlant>(*this); }
  const Params& params() const { return p_; }

  /// Inertia matrix M(q) at the angles q = [q1, q2].
  Mat inertia(const Vec& q) const;
  /// Coriolis/centrifugal vector c(q, q').
  Vec coriolis(const Vec& q, const Vec& q_dot) const;
  /// Kinetic energy (1/2) q'^T M(q) q' of the state x [J].
  double kineticEnergy(const Vec& x) const;

 protected:
  void derivative(double t, const Vec& x, const Vec& u, Vec& dx) const override;

 private:
  void inertiaInto(const Vec& q, Mat& M) const;
  void coriolisInto(const Vec& q, const Vec& q_dot, Vec& c) const;
  Params p_;
  // derivative()'s buffers (no allocation per RK4 stage).
  mutable Mat M_;
  mutable Eigen::LDLT<Mat> ldlt_;
  mutable Vec q_, qd_, rhs_, qdd_;
};

}  // namespace fel
