# Noguchi 2011, Sec. 3.3, Fig. 8: feedback only.
# P = 1/(s^2+7s+12), K_fb = 20, W = 1/(s+2)^2. Claim: y does not reach the amplitude of w;
# the steady-state amplitude ratio |y/w| at low frequency is 20/32 = 0.625.
description: "Noguchi Sec. 3.3 Fig. 8 -- FB only: P = 1/(s^2+7s+12), K = 20, W = 1/(s+2)^2"
simulation:
  Ts: 0.001
  horizon: 80.0
  decimation: 10
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last20s, kind: rms, signal: e, from: 60.0}
    - {name: max_abs_y_last20s, kind: max_abs, signal: y, from: 60.0}
    - {name: max_abs_w_last20s, kind: max_abs, signal: w, from: 60.0}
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
  prefilter: [1, 4, 4]      # L(s) = (s+2)^2 (monic, Ch. 3), W = 1/L
  law: fb_only
