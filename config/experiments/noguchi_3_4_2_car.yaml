# Noguchi 2011, Sec. 3.4.2, Figs. 20-31: model car, PIT-FEL (proposed, 3 parameters) vs
# Alali/Miyamura (conventional, 5 parameters, f = (s+5)^2), alpha = 50, W = 25/(s+5)^2.
# Claims (Sec. 3.4.2): FB only fails to track; both FEL laws track with converging
# parameters at similar speed; |x0| and |u| stay below pi/6.
# Active law: pit_fel; --set compensator.law=fel_gradient | fb_only.
description: "Noguchi Sec. 3.4.2: model car, pit_fel vs fel_gradient, alpha = 50"
thesis: "Noguchi 2011 Sec. 3.4.2, Figs. 20-31"
simulation:
  Ts: 0.001
  horizon: 600.0
  decimation: 10
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last10s, kind: rms, signal: e, from: 590}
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
  prefilter: [0.04, 0.4, 1]   # L = s^2/25 + 2 s/5 + 1
  law: pit_fel
  laws:
    fb_only: {}
    fel_gradient: {alpha: 50, f: [1, 10, 25]}
    pit_fel: {alpha: 50, f: [1]}
