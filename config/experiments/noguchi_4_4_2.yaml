# Noguchi 2011, Sec. 4.4.2, Figs. 48-52: MIMO plant 1 (stable), P = [[s+1, s],[1, s+2]]^-1,
# K_fb = diag(1/(s^2+3s+3)), L = diag(s/4 + 1, s/4.5 + 1), two sinusoids (non-PE).
# Claims (Sec. 4.4.2): Alali (alpha = 0.3, f = s + 3) diverges; the proposed fixed
# (alpha = 100) and variable (sigma = 5e4) gains give y -> w; Theta settles, not at the true
# values. Active: pit_fel_improved variable; --set compensator.laws.pit_fel_improved.gain=fixed;
# --set compensator.law=fel_gradient | fb_only.
description: "Noguchi Sec. 4.4.2: MIMO stable plant, fel_gradient vs pit_fel_improved"
thesis: "Noguchi 2011 Sec. 4.4.2, Figs. 48-52"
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
  tf:
    - [{num: [1, 2], den: [1, 2, 2]}, {num: [-1, 0], den: [1, 2, 2]}]
    - [{num: [-1], den: [1, 2, 2]}, {num: [1, 1], den: [1, 2, 2]}]
reference:
  channels:
    - {type: sine, amplitude: 1.0, period: 5.0}
    - {type: sine, amplitude: 0.8, period: 4.0}
feedback_controller:
  type: tf
  K: {num: [1], den: [1, 3, 3]}
compensator:
  prefilter: [[0.25, 1], [0.2222222222222222, 1]]
  law: pit_fel_improved
  laws:
    fb_only: {}
    fel_gradient: {alpha: 0.3, f: [1, 3]}
    pit_fel_improved: {gain: variable, alpha: 100, sigma: 5.0e4, f: [1]}
