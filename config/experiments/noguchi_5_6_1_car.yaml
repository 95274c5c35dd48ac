# Noguchi 2011, Sec. 5.6.1, Figs. 89-100: model car with VFEL, fixed alpha = 50 or variable
# sigma = 1e4, f = s + 5, P~ = (0.909 s + 0.9)/(0.01 s^3 + s^2 + 0.909 s + 0.9), kappa = 5.
# Claims (Sec. 5.6.1): good tracking, converging parameters, |x0|, |u| < pi/6.
# Active: vfel variable; --set compensator.laws.vfel.gain=fixed; --set compensator.law=fb_only.
description: "Noguchi Sec. 5.6.1: model car, vfel (fixed / variable)"
thesis: "Noguchi 2011 Sec. 5.6.1, Figs. 89-100"
simulation:
  Ts: 0.001
  horizon: 2000.0
  decimation: 10
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last10s, kind: rms, signal: e, from: 1990.0}
    - {name: max_abs_u, kind: max_abs, signal: u}
plant:
  type: model_car           # v = 1.5, l = 0.25: linearised P = 9/s^2; state [heading x0, lateral x1, x2]
  model: linear             # the controlled plant in all of Noguchi's car simulations is 9/s^2
  v: 1.5
  l: 0.25
reference:
  type: sine
  amplitude: 0.25
  period: 5.0
feedback_controller:
  type: pd                  # K_p + K_d s/(0.01 s + 1) = (0.101 s + 0.1)/(0.01 s + 1)
  Kp: 0.1
  Kd: 0.1
  tau: 0.01
  discretization: foh      # e linear between samples (see doc/methods.md: the PD's fast filter)
compensator:
  prefilter: [0.04, 0.4, 1]
  law: vfel
  laws:
    fb_only: {}
    vfel: {gain: variable, alpha: 50, sigma: 1.0e4, f: [1, 5]}
