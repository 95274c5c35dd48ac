// SPDX-License-Identifier: BSD-3-Clause
/// @file plant_models.hpp
/// The physical plants of the theses and the textbook: the model car (Noguchi eqs. (38)-(45)),
/// the coupled carts (Noguchi eqs. (47)-(51)), the two-inertia resonance system (textbook spec
/// §1.3, corrected signs) and the 2-link parallel manipulator (textbook spec §1.6, corrected
/// H q'' form). SI units throughout.
///
/// Every plant here is an OdePlant: fixed-step RK4 with `substeps` substeps per period, u held
/// over the period, the input disturbance d(t) (Plant::setInputDisturbance) added to u and
/// evaluated at each RK4 stage time. The two LTI ones (carts, two-inertia) can instead be
/// integrated exactly by ZOH (then d is held at its value at the start of the period, like u).
/// Run-time parameters (setParameter) take effect from the next step; a bad name or value
/// throws Error naming the parameter and leaves the plant unchanged.
#pragma once

#include <string>
#include <vector>

#include "feedback_error_learning/core/plant.hpp"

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
  Vec output() const override { return x_.segment(1, 1); }
  Vec outputRate() const override;
  /// Parameters "v" [m/s] and "l" [m].
  void setParameter(const std::string& name, double value) override;
  double parameter(const std::string& name) const override;
  std::vector<std::string> parameterNames() const override { return {"v", "l"}; }
  std::unique_ptr<Plant> clone() const override { return std::make_unique<ModelCarPlant>(*this); }
  const Params& params() const { return p_; }

 protected:
  Vec derivative(double t, const Vec& x, const Vec& u) const override;

 private:
  Params p_;
};

/// Base of the parametric LTI plants: the state-space model is rebuilt from the physical
/// parameters whenever one changes; integrated by exact ZOH (default) or RK4.
class ParametricLtiPlant : public OdePlant {
 public:
  ParametricLtiPlant(Vec x0, int substeps, Integrator integrator);
  int numInputs() const override { return ss_.numInputs(); }
  int numOutputs() const override { return ss_.numOutputs(); }
  Vec output() const override { return ss_.C * x_; }
  void step(const Vec& u, double Ts) override;
  /// The current continuous-time model.
  const StateSpace& model() const { return ss_; }
  Integrator integrator() const { return integrator_; }

 protected:
  /// Sets the model (called by the subclass after any parameter change).
  void setModel(StateSpace ss);
  Vec derivative(double t, const Vec& x, const Vec& u) const override;

 private:
  StateSpace ss_;
  Integrator integrator_;
  DiscreteStateSpace zoh_;  // cached for the last Ts; invalidated by setModel
};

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
  Vec outputRate() const override;
  /// Parameters "m1", "m2" [kg], "k" [N/m], "d" [N s/m].
  void setParameter(const std::string& name, double value) override;
  double parameter(const std::string& name) const override;
  std::vector<std::string> parameterNames() const override { return {"m1", "m2", "k", "d"}; }
  std::unique_ptr<Plant> clone() const override { return std::make_unique<CoupledCartsPlant>(*this); }
  const Params& params() const { return p_; }
  /// The model (49)-(50) for the given parameters.
  static StateSpace modelOf(const Params& p);

 private:
  Params p_;
};

/// Two-inertia resonance system (textbook spec §1.3, corrected signs): force F on inertia 1,
/// coupling stiffness k and viscosity d.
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
  Vec outputRate() const override;
  /// Parameters "m1", "m2" [kg], "k" [N/m], "d" [N s/m].
  void setParameter(const std::string& name, double value) override;
  double parameter(const std::string& name) const override;
  std::vector<std::string> parameterNames() const override { return {"m1", "m2", "k", "d"}; }
  std::unique_ptr<Plant> clone() const override { return std::make_unique<TwoInertiaPlant>(*this); }
  const Params& params() const { return p_; }
  static StateSpace modelOf(const Params& p);

 private:
  Params p_;
};

/// 2-link parallel manipulator in a horizontal plane (textbook spec §1.6, (6.76)/(6.80) with
/// motor inertias (6.81)-(6.84), H multiplying q''): q1, q2 absolute motor angles [rad], equal
/// link lengths l, mass m1 at p1 and at p2, m2 at the end effector p3 = p1 + p2.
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
  Vec output() const override { return x_.head(2); }
  Vec outputRate() const override { return x_.tail(2); }
  /// Parameters "m1", "m2" [kg], "l" [m], "J_m1", "J_m2" [kg m^2].
  void setParameter(const std::string& name, double value) override;
  double parameter(const std::string& name) const override;
  std::vector<std::string> parameterNames() const override { return {"m1", "m2", "l", "J_m1", "J_m2"}; }
  std::unique_ptr<Plant> clone() const override { return std::make_unique<TwoLinkPlant>(*this); }
  const Params& params() const { return p_; }

  /// Inertia matrix M(q) at the angles q = [q1, q2].
  Mat inertia(const Vec& q) const;
  /// Coriolis/centrifugal vector c(q, q').
  Vec coriolis(const Vec& q, const Vec& q_dot) const;
  /// Kinetic energy (1/2) q'^T M(q) q' of the state x [J].
  double kineticEnergy(const Vec& x) const;

 protected:
  Vec derivative(double t, const Vec& x, const Vec& u) const override;

 private:
  Params p_;
};

}  // namespace fel
