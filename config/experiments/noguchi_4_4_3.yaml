# Noguchi 2011, Sec. 4.4.3, Figs. 53-54: MIMO plant 2 (unstable, poles 0, 0, -5, 1),
# K_fb = 10 I, prefilter as the carts, two sinusoids, variable gain sigma = 5e4 only.
# Claims (Sec. 4.4.3): tracking succeeds; Theta settles, not at the true values.
description: "Noguchi Sec. 4.4.3: MIMO unstable plant, pit_fel_improved variable"
thesis: "Noguchi 2011 Sec. 4.4.3, Figs. 53-54"
simulation:
  Ts: 0.001
  horizon: 100.0
  decimation: 10
  divergence_bound: 1.0e6
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last20s, kind: rms, signal: e, from: 80.0}
plant:
  # P = [[4/(s^2+5s), 1/(s^2+5s)], [2/(s^2-s), 3/(s^2-s)]]. The rows share a denominator, so
  # the compact realization (TfMatrix::realizeCompact, by rows) is the minimal 4-state one;
  # the per-entry realization would have 8 states, and its 4 extra unobservable modes include
  # the unstable pole s = 1, which round-off excites (FB only then "diverges" at ~43 s).
  type: lti
  tf:
    - [{num: [4], den: [1, 5, 0]}, {num: [1], den: [1, 5, 0]}]
    - [{num: [2], den: [1, -1, 0]}, {num: [3], den: [1, -1, 0]}]
reference:
  channels:
    - {type: sine, amplitude: 1.0, period: 5.0}
    - {type: sine, amplitude: 0.8, period: 4.0}
feedback_controller:
  type: static_gain
  K: 10
compensator:
  prefilter: [[0.0625, 0.5, 1], [0.04938271604938271, 0.4444444444444444, 1]]
  law: pit_fel_improved
  laws:
    fb_only: {}
    pit_fel_improved: {gain: variable, sigma: 5.0e4, f: [1]}
