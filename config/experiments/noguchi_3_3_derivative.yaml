# Noguchi 2011, Sec. 3.3, Figs. 17-18: PIT-FEL with derivative feedback K_d = 4 added:
# u_fb = 20 (w - y) + 4 (w' - y'), w' from the prefilter state (the text does not give the
# wiring of Fig. 17, nor whether the teaching signal includes the K_d term; our choice,
# doc/reproduction/noguchi.md: we feed back w' - y' and teach with the whole u_fb). Settings
# otherwise as Figs. 15-16 (multisine, alpha = 3). Claim (Sec. 3.3, Fig. 18): the error is
# smaller than without derivative feedback (compare noguchi_3_3_multisine.yaml).
description: "Noguchi Sec. 3.3 Figs. 17-18: pit_fel with derivative feedback K_d = 4"
thesis: "Noguchi 2011 Sec. 3.3, Figs. 17-18"
simulation:
  Ts: 0.001
  horizon: 80.0
  decimation: 10
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last20s, kind: rms, signal: e, from: 60.0}
plant:
  type: lti
  tf: {num: [1], den: [1, 7, 12]}
reference:
  type: multisine
  components:
    - {amplitude: 1.0, period: 3.0}
    - {amplitude: 1.0, period: 4.0}
    - {amplitude: 1.0, period: 5.0}
feedback_controller:
  type: static_gain
  K: 20
  derivative_gain: 4
compensator:
  prefilter: [1, 4, 4]
  law: pit_fel
  laws:
    fb_only: {}
    pit_fel: {alpha: 3.0, f: [1]}
