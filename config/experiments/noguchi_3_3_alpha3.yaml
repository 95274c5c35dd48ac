# Noguchi 2011, Sec. 3.3, Figs. 13-14: PIT-FEL (proposed, 3 parameters) vs Miyamura/Alali
# gradient FEL (conventional, 5 parameters), alpha = 3.0.
# P = 1/(s^2+7s+12), K_fb = 20, W = 1/(s+2)^2 (monic, Ch. 3). The thesis does not state the
# reference of Figs. 8-14 (our choice, doc/reproduction/noguchi.md): we use r = sin(2 pi t / 5)
# as the FB-only file does.
# Active law: pit_fel; switch with --set compensator.law=fel_gradient (or fb_only).
description: "Noguchi Sec. 3.3 Figs. 13-14: pit_fel vs fel_gradient, alpha = 3.0"
thesis: "Noguchi 2011 Sec. 3.3, Figs. 13-14"
simulation:
  Ts: 0.001
  horizon: 80.0
  decimation: 10
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_0_10s, kind: rms, signal: e, to: 10.0}
    - {name: rms_e_last20s, kind: rms, signal: e, from: 60.0}
plant:
  type: lti
  tf: {num: [1], den: [1, 7, 12]}
reference:
  type: sine
  amplitude: 1.0
  period: 5.0
feedback_controller:
  type: static_gain
  K: 20
compensator:
  prefilter: [1, 4, 4]      # L(s) = (s+2)^2
  law: pit_fel
  laws:
    fb_only: {}
    fel_gradient: {alpha: 3.0, f: [1, 20, 20]}   # eq. (36): A_f = [[0,1],[-20,-20]]
    pit_fel: {alpha: 3.0, f: [1]}                # nu = n - rho = 0: no FF filter
