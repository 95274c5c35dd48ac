# rostest lockstep_guard.test: noguchi_3_3_alpha3 with PIT-FEL's alpha = 1e5 instead of 3. The
# divergence guard (compensator.guard) trips; the node graph must equal fel_sim run, trip included.
description: "rostest lockstep_guard: Noguchi Sec. 3.3 PIT-FEL with alpha = 1e5 (far too high): the divergence guard trips"
simulation:
  Ts: 0.001
  horizon: 4.0
  decimation: 10
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last2s, kind: rms, signal: e, from: 2.0}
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
    pit_fel: {alpha: 1.0e+5, f: [1]}             # far too high: the guard trips
