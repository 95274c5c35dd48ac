# Noguchi 2011, Sec. 4.5.2, Figs. 72-77: coupled carts, improved PIT-FEL, fixed alpha = 100
# or variable sigma = 5e4. Claims (Sec. 4.5.2): both track well, the variable gain is
# particularly fast. Active: variable; --set compensator.laws.pit_fel_improved.gain=fixed.
description: "Noguchi Sec. 4.5.2: coupled carts, pit_fel_improved (fixed / variable)"
thesis: "Noguchi 2011 Sec. 4.5.2, Figs. 72-77"
simulation:
  Ts: 0.001
  horizon: 300.0
  decimation: 10
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last10s, kind: rms, signal: e, from: 290.0}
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
  discretization: foh      # e linear between samples (see doc/methods.md: the PD's fast filter)
compensator:
  prefilter: [[0.0625, 0.5, 1], [0.04938271604938271, 0.4444444444444444, 1]]   # (s+4)^2/16, (s+4.5)^2/20.25
  law: pit_fel_improved
  laws:
    fb_only: {}
    pit_fel_improved: {gain: variable, alpha: 100, sigma: 5.0e4, f: [1]}
