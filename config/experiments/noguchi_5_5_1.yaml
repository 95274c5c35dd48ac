# Noguchi 2011, Sec. 5.5.1, Figs. 81-84: SISO plant with a finite zero,
# P = (s+1)/(s^3+3s^2+3s+2), PI K_fb = 1 + 1/s, L = s^2/25 + 2s/5 + 1, square wave (+-1, 5 s).
# Claims (Sec. 5.5.1): the Ch. 4 law (pit_fel_improved, fixed alpha = 0.1, f = s + 1.5)
# diverges and so does the Block B test loop (Fig. 82, block_b: true, status value
# block_b_y2_abs); VFEL (fixed alpha = 2, f = (s+1.5)^2) converges, very slowly.
# Active: vfel; --set compensator.law=pit_fel_improved | fb_only.
description: "Noguchi Sec. 5.5.1: finite zero, pit_fel_improved (+ Block B) vs vfel"
thesis: "Noguchi 2011 Sec. 5.5.1, Figs. 81-84"
simulation:
  Ts: 0.001
  horizon: 3000.0
  decimation: 10
  divergence_bound: 1.0e6
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last20s, kind: rms, signal: e, from: 2980.0}
plant:
  type: lti
  tf: {num: [1, 1], den: [1, 3, 3, 2]}
reference:
  type: square
  amplitude: 1.0
  period: 5.0
feedback_controller:
  type: pi
  Kp: 1.0
  Ki: 1.0
compensator:
  prefilter: [0.04, 0.4, 1]
  law: vfel
  laws:
    fb_only: {}
    pit_fel_improved: {gain: fixed, alpha: 0.1, f: [1, 1.5], block_b: true}
    vfel: {gain: fixed, alpha: 2.0, f: [1, 3, 2.25]}
