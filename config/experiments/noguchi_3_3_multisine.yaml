# Noguchi 2011, Sec. 3.3, Figs. 15-16: PE reference r = sin(2 pi t/3) + sin(2 pi t/4) +
# sin(2 pi t/5), alpha = 3, K_fb = 20. Claim (Sec. 3.3, Fig. 16): the PIT-FEL parameters
# converge to the true values H_0 = 1, J_0 = (8, 3) (eq. 37). The figures plot 0-80 s; reaching
# 1 % takes much longer (see doc/reproduction/noguchi.md), hence the long horizon.
# Active law: pit_fel; --set compensator.law=fel_gradient for the conventional law.
description: "Noguchi Sec. 3.3 Figs. 15-16: multisine (PE) run, pit_fel alpha = 3"
thesis: "Noguchi 2011 Sec. 3.3, Figs. 15-16, eq. (37)"
simulation:
  Ts: 0.001
  horizon: 3000.0
  decimation: 100
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last60s, kind: rms, signal: e, from: 2940.0}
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
compensator:
  prefilter: [1, 4, 4]
  law: pit_fel
  laws:
    fb_only: {}
    fel_gradient: {alpha: 3.0, f: [1, 20, 20]}
    pit_fel: {alpha: 3.0, f: [1]}
