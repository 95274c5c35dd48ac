# Noguchi 2011, Sec. 3.4.2, Fig. 20: the model car with feedback only.
# P = 9/s^2 (the linearised model car, v = 1.5 m/s, l = 0.25 m, eqs. (41)-(45)),
# K_fb = K_p + K_d s/(0.01 s + 1) with K_p = K_d = 0.1, W = L^{-1} = 25/(s+5)^2,
# r = 0.25 sin(2 pi t / 5). Claim: with FB only, y = x1 does not track w.
description: "Noguchi Sec. 3.4.2 Fig. 20 -- model car, FB only: P = 9/s^2, PD 0.1 + 0.1 s/(0.01 s + 1), W = 25/(s+5)^2"
simulation:
  Ts: 0.001
  horizon: 50.0          # the thesis does not state it (our choice); 10 reference periods
  decimation: 10
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last_period, kind: rms, signal: e, from: 45.0}
    - {name: rms_w_last_period, kind: rms, signal: w, from: 45.0}
    - {name: max_abs_e_last_period, kind: max_abs, signal: e, from: 45.0}
plant:
  type: model_car
  model: linear          # the controlled plant in all of Noguchi's car simulations is 9/s^2
  v: 1.5
  l: 0.25
reference:
  type: sine
  amplitude: 0.25
  period: 5.0
feedback_controller:
  type: pd
  Kp: 0.1
  Kd: 0.1
  tau: 0.01
  # e is linear between samples (triangle hold): with zoh the filtered derivative (tau = 10 Ts)
  # acts as K_d (1 + Ts/(2 tau)) = 1.05 K_d and the L2 error moves 3 % under Ts -> Ts/10.
  discretization: foh
compensator:
  prefilter: [0.04, 0.4, 1]   # L(s) = s^2/25 + 2 s/5 + 1, W = 25/(s+5)^2
  law: fb_only
