# Noguchi 2011, Sec. 5.5.2, Figs. 85-88: MIMO plant with a finite zero (det P zero at -5),
# K_fb = 0.5 I, L = diag(s/6 + 1, s/7 + 1), square waves (1 / 5 s, 0.8 / 4 s).
# Claims (Sec. 5.5.2): the Ch. 4 law (variable sigma = 200, f = s + 3) diverges, and so
# does Block B; VFEL (variable sigma = 5e4, f = s + 3, 16 parameters) tracks well and Theta
# converges in a short time. Active: vfel; --set compensator.law=pit_fel_improved | fb_only.
description: "Noguchi Sec. 5.5.2: MIMO finite zero, pit_fel_improved (+ Block B) vs vfel"
thesis: "Noguchi 2011 Sec. 5.5.2, Figs. 85-88"
simulation:
  Ts: 0.001
  horizon: 100.0
  decimation: 10
  divergence_bound: 1.0e6
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last20s, kind: rms, signal: e, from: 80.0}
plant:
  type: lti
  tf:
    - [{num: [1, 4, 1], den: [1, 8, 19, 23]}, {num: [-2, -19], den: [1, 8, 19, 23]}]
    - [{num: [2, 9, 7], den: [1, 8, 19, 23]}, {num: [1, 5, -18], den: [1, 8, 19, 23]}]
reference:
  channels:
    - {type: square, amplitude: 1.0, period: 5.0}
    - {type: square, amplitude: 0.8, period: 4.0}
feedback_controller:
  type: static_gain
  K: 0.5
compensator:
  prefilter: [[0.16666666666666666, 1], [0.14285714285714285, 1]]
  law: vfel
  laws:
    fb_only: {}
    pit_fel_improved: {gain: variable, sigma: 200, f: [1, 3], block_b: true}
    vfel: {gain: variable, sigma: 5.0e4, f: [1, 3]}
