# Noguchi 2011, Sec. 4.4.1, Figs. 40-47: the non-SPR example. P = 1/(s^2+7s+12),
# K_fb = 1/(s^2+2s+2), L = s^2/4 + s + 1, r = sin(2 pi t/4).
# Claims (Sec. 4.4.1): the Ch. 3 law (pit_fel, alpha = 0.2) diverges; Muramatsu
# (alpha = 50, f = (s+5)^2) converges; the proposed fixed gain (alpha = 50) slightly faster;
# the variable gain (sigma = 5e4) remarkably faster; Theta settles away from F_0 = [32 12],
# H_0 = 4 (non-PE) while y -> w.
# Active: pit_fel_improved variable; --set compensator.laws.pit_fel_improved.gain=fixed;
# --set compensator.law=pit_fel | fel_muramatsu | fb_only.
description: "Noguchi Sec. 4.4.1: non-SPR example, pit_fel / fel_muramatsu / pit_fel_improved"
thesis: "Noguchi 2011 Sec. 4.4.1, Figs. 40-47"
simulation:
  Ts: 0.001
  horizon: 2000.0
  decimation: 10
  divergence_bound: 1.0e6
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last20s, kind: rms, signal: e, from: 1980.0}
plant:
  type: lti
  tf: {num: [1], den: [1, 7, 12]}
reference:
  type: sine
  amplitude: 1.0
  period: 4.0
feedback_controller:
  type: tf
  K: {num: [1], den: [1, 2, 2]}
compensator:
  prefilter: [0.25, 1, 1]
  law: pit_fel_improved
  laws:
    fb_only: {}
    pit_fel: {alpha: 0.2, f: [1]}
    fel_muramatsu: {alpha: 50, f: [1, 10, 25]}
    pit_fel_improved: {gain: variable, alpha: 50, sigma: 5.0e4, f: [1]}
