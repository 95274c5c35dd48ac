// SPDX-License-Identifier: BSD-3-Clause
/// @file dc_servo.hpp
/// The DC servo of Morita (2022), Ch. 4 eq. (4.3), Table 4.1 (maxon EC-max 22 treated as a DC
/// motor with voltage input, no inductance, no friction):
///
///   theta'' = K_t / (J R(T_w)) (K_amp u - K_t theta'),   J = J_M + J_L,
///
/// in SI radians, with the winding temperature T_w as a third state (Ch. 7.4.2, eqs. (7.1')-(7.3')):
///
///   R(T) = R_25 [1 + alpha_Cu (T - 25 degC)],   T_w' = (T_e - T_w) / tau_h,
///
/// so that T_w(t) = (T_e - T_b)(1 - exp(-t/tau_h)) + T_b when it starts at the ambient T_b
/// (heating, 7.2') and decays back by (7.3') when T_e is set to T_b (cooling). The first-order
/// ODE is the exact generator of both printed time laws.
///
/// Transfer function at fixed T: theta/V = A / (s (B s + 1)), A = 1/K_t, B = J R / K_t^2
/// (the pole-placement template of Ch. 2, eq. (2.48)).
///
/// Run-time parameters (setParameter): "J_L" [kg m^2], "R25" [Ohm], "winding_temperature" T_w
/// [degC] (sets the state), "target_temperature" T_e [degC] (the equilibrium the winding
/// drifts to), "ambient_temperature" T_b [degC].
#pragma once

#include "feedback_error_learning/core/plants/plant.hpp"

namespace fel {

class DcServoPlant : public OdePlant {
 public:
  struct Params {
    double K_t = 18.1e-3;     ///< torque constant = back-emf constant [N m / A] = [V s / rad]
    double R25 = 12.4;        ///< terminal resistance at 25 degC [Ohm]
    double J_M = 2.25e-7;     ///< rotor inertia [kg m^2]
    double J_L = 2.25e-7;     ///< load inertia [kg m^2] (thesis nominal: J_L = J_M)
    double alpha_cu = 0.0039; ///< copper temperature coefficient [1/degC]
    double tau_h = 1.69;      ///< winding thermal time constant [s] (Ch. 7.4.2)
    double ambient_temperature = 25.0;  ///< T_b [degC]; also the initial winding temperature
    double target_temperature = 25.0;   ///< T_e [degC]; = T_b means no drift
    double amplifier_gain = 1.0;        ///< K in V = K u (thesis: 1)
    double voltage_limit = 0.0;         ///< |V| clamp [V]; 0 = none (thesis: none)
    double theta0 = 0.0, omega0 = 0.0;  ///< initial angle [rad] and speed [rad/s]
    int substeps = 1;                   ///< RK4 substeps per control period
    void validate() const;
  };

  explicit DcServoPlant(Params p);
  std::string type() const override { return "dc_servo"; }
  int numInputs() const override { return 1; }
  int numOutputs() const override { return 1; }
  /// y = theta [rad].
  void outputInto(Vec& y) const override { y = x_.head(1); }
  /// dy/dt = theta' [rad/s] (relative degree 2).
  void outputRateInto(Vec& y_dot) const override { y_dot = x_.segment(1, 1); }
  void reset() override;

  void setParameter(const std::string& name, double value) override;
  double parameter(const std::string& name) const override;
  std::vector<std::string> parameterNames() const override;
  std::vector<Channel> outputChannels() const override;
  std::vector<Channel> inputChannels() const override;
  std::vector<Channel> stateChannels() const override;
  std::unique_ptr<Plant> clone() const override { return std::make_unique<DcServoPlant>(*this); }

  const Params& params() const { return p_; }
  /// R(T) = R25 [1 + alpha_cu (T - 25)] [Ohm].
  double resistance(double temperature) const;
  /// The current winding temperature T_w [degC].
  double windingTemperature() const { return x_(2); }
  /// A = 1/K_t [rad/(V s)] and B = J R(T) / K_t^2 [s] of theta/V = A/(s(Bs+1)) at temperature T.
  void transferFunction(double temperature, double& A, double& B) const;

 protected:
  void derivative(double t, const Vec& x, const Vec& u, Vec& dx) const override;

 private:
  Params p_;
};

}  // namespace fel
