# Noguchi 2011, Sec. 4.5.1, Figs. 55-71: model car, improved PIT-FEL (proposed, fixed alpha =
# 50 or variable sigma = 1e4) vs Muramatsu (alpha = 50, f = (s+5)^2).
# Claims (Sec. 4.5.1): Muramatsu and the proposed fixed gain converge at similar speed,
# the variable gain is faster; |x0|, |u| < pi/6.
# Active: pit_fel_improved with gain variable; --set compensator.laws.pit_fel_improved.gain=fixed
# for the fixed gain, --set compensator.law=fel_muramatsu | fb_only.
description: "Noguchi Sec. 4.5.1: model car, pit_fel_improved (fixed / variable) vs fel_muramatsu"
thesis: "Noguchi 2011 Sec. 4.5.1, Figs. 55-71"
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
  law: pit_fel_improved
  laws:
    fb_only: {}
    fel_muramatsu: {alpha: 50, f: [1, 10, 25]}
    pit_fel_improved: {gain: variable, alpha: 50, sigma: 1.0e4, f: [1]}
