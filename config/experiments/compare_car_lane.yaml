# Comparison (doc/comparison.md), item 2: Noguchi's model car (Sec. 3.4.2, eqs. (38)-(42):
# v = 1.5 m/s, l = 0.25 m) driven by a law learned on the linearised model y/u = 9/s^2, then
# run on the full kinematics dx0 = (v/l) tan u, dx1 = v sin x0, dx2 = v cos x0 as the lane's
# amplitude grows. The loop of Sec. 4.5.1: PD (0.101 s + 0.1)/(0.01 s + 1), L = 0.04 s^2 +
# 0.4 s + 1, improved PIT-FEL with f = 1, lane r = A sin(2 pi t/5).
# This file is the training run on the linear model: 300 s, variable gain sigma = 1e6, and the
# thesis's lane (A = 0.25 m, period 5 s) plus 0.05 m at 1 Hz, so that the regressor is
# persistently exciting and Theta comes within 4 % of Theta_0 = [-69.44 -27.78 2.778] (fel_sim
# true-params; with the single sine it is at -2.5, 0.70, -0.07 after 200 s);
# config/comparison.yaml then freezes the learned Theta (theta0 from the training run,
# learning_enabled: false), sets model: nonlinear and sweeps A. Noguchi's bound: |x0| < pi/6
# (Sec. 3.4.2). Active: pit_fel_improved.
description: "Comparison, item 2: model car, law learned on the linear model, run on the nonlinear one"
thesis: "Noguchi 2011 Sec. 3.4.2 (plant, eqs. (38)-(42)), Sec. 4.5.1 (loop, law)"
simulation:
  Ts: 0.001
  horizon: 300.0
  decimation: 10
  metrics:
    - {name: rms_e_last10s, kind: rms, signal: e, from: 290.0}
    - {name: max_abs_u, kind: max_abs, signal: u}
plant:
  type: model_car
  model: linear
  v: 1.5
  l: 0.25
reference:
  type: multisine
  components: [{amplitude: 0.25, period: 5.0}, {amplitude: 0.05, period: 1.0}]
feedback_controller:
  type: pd
  Kp: 0.1
  Kd: 0.1
  tau: 0.01
  discretization: foh
compensator:
  prefilter: [0.04, 0.4, 1]
  law: pit_fel_improved
  laws:
    fb_only: {}
    pit_fel_improved: {gain: variable, sigma: 1.0e6, f: [1]}
