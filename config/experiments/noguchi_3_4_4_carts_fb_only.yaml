# Noguchi 2011, Sec. 3.4.4, Fig. 33: the coupled carts with feedback only.
# P = (51) (m1 = 0.5, m2 = 0.3, k = 0.5, d = 0.1), K_fb = diag(2 + 2.25 s/(0.01 s + 1)),
# l1 = (s+4)^2/16, l2 = (s+4.5)^2/20.25, r = [sin(2 pi t/5), 0.8 sin(2 pi t/4)].
# Claim: with FB only, y does not track w.
description: "Noguchi Sec. 3.4.4 Fig. 33 -- coupled carts, FB only: PD 2 + 2.25 s/(0.01 s + 1) per channel"
simulation:
  Ts: 0.001
  horizon: 40.0          # the thesis does not state it; 2 common periods (20 s) of both sines
  decimation: 10
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last_period, kind: rms, signal: e, from: 20.0}
    - {name: rms_w_last_period, kind: rms, signal: w, from: 20.0}
    - {name: rms_e1_last_period, kind: rms, signal: e, channel: 0, from: 20.0}
    - {name: rms_e2_last_period, kind: rms, signal: e, channel: 1, from: 20.0}
plant:
  type: coupled_carts
  m1: 0.5
  m2: 0.3
  k: 0.5
  d: 0.1
reference:
  channels:
    - {type: sine, amplitude: 1.0, period: 5.0}
    - {type: sine, amplitude: 0.8, period: 4.0}
feedback_controller:
  type: pd
  Kp: 2.0
  Kd: 2.25
  tau: 0.01
  # e is linear between samples (triangle hold): with zoh the filtered derivative (tau = 10 Ts)
  # acts as K_d (1 + Ts/(2 tau)) = 1.05 K_d and the L2 error moves 3 % under Ts -> Ts/10.
  discretization: foh
compensator:
  prefilter:
    - [0.0625, 0.5, 1]                   # l1 = (s+4)^2/16
    - [0.04938271604938271, 0.4444444444444444, 1]   # l2 = (s+4.5)^2/20.25
  law: fb_only
