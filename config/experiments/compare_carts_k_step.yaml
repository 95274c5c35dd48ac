# Comparison (doc/comparison.md), the drifting plant of item 1 on the MIMO side: Noguchi's
# coupled carts (Sec. 4.5.2, eqs. (47)-(51), Figs. 72-77: m1 = 0.5, m2 = 0.3, d = 0.1, the
# PD diag((2.27 s + 2)/(0.01 s + 1)), L = (s+4)^2/16 and (s+4.5)^2/20.25, improved PIT-FEL with
# f = 1), with the spring constant doubled mid-run: k = 0.5 -> 1.0 N/m at t = 160 s (a change
# the thesis never made). Fixed (alpha = 100), variable (sigma = 5e4, Sec. 4.5.2's values) and
# forgetting gain (sigma = 5e4, lambda from the sweep in config/comparison.yaml; eq. (74), never
# simulated in the thesis) side by side. Active: forgetting.
description: "Comparison, item 1: coupled carts, k = 0.5 -> 1.0 at 160 s, fixed / variable / forgetting gain"
thesis: "Noguchi 2011 Sec. 4.5.2 (plant, loop, gains), eq. (74) (forgetting gain)"
simulation:
  Ts: 0.001
  horizon: 300.0
  decimation: 10
  events:
    - {t: 160.0, plant_parameter: k, value: 1.0}
  metrics:
    - {name: rms_e_before_last20s, kind: rms, signal: e, from: 140.0, to: 160.0}
    - {name: rms_e_after_last20s, kind: rms, signal: e, from: 280.0}
plant:
  type: coupled_carts       # (47)-(51), x = [y1, y1dot, y2, y2dot]
  m1: 0.5
  m2: 0.3
  k: 0.5
  d: 0.1
reference:
  channels:
    - {type: sine, amplitude: 1.0, period: 5.0}
    - {type: sine, amplitude: 0.8, period: 4.0}
feedback_controller:
  type: pd                  # diag((2.27 s + 2)/(0.01 s + 1))
  Kp: 2.0
  Kd: 2.25
  tau: 0.01
  discretization: foh
compensator:
  prefilter: [[0.0625, 0.5, 1], [0.04938271604938271, 0.4444444444444444, 1]]   # (s+4)^2/16, (s+4.5)^2/20.25
  law: pit_fel_improved
  laws:
    fb_only: {}
    pit_fel_improved: {gain: forgetting, alpha: 100, sigma: 5.0e4, lambda: 0.1, f: [1]}
