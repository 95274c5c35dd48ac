# Noguchi 2011, Sec. 3.4.4, Figs. 33-37: coupled carts, PIT-FEL (12 parameters) vs Alali
# (20 parameters, f = (s+5)^2 per channel), alpha = 100.
# Claims (Sec. 3.4.4): FB only fails; both track; the proposed converges slightly faster.
# Active: pit_fel; --set compensator.law=fel_gradient | fb_only.
description: "Noguchi Sec. 3.4.4: coupled carts, pit_fel vs fel_gradient, alpha = 100"
thesis: "Noguchi 2011 Sec. 3.4.4, Figs. 33-37"
simulation:
  Ts: 0.001
  horizon: 300.0
  decimation: 10
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last10s, kind: rms, signal: e, from: 290}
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
  law: pit_fel
  laws:
    fb_only: {}
    fel_gradient: {alpha: 100, f: [1, 10, 25]}
    pit_fel: {alpha: 100, f: [1]}
  # PIT-FEL diverges on this set-up (doc/reproduction/noguchi.md, "3.4.4"): the divergence guard
  # is off here so that the run shows what the law does. With the default guard it trips at
  # 46.38 s (|u_ff| > 1e4) and the carts go on under feedback alone.
  guard: {enabled: false}
