# Comparison (doc/comparison.md), plant (c): the 2-link parallel manipulator of the control
# textbook (Sec. 6.4; the two_link defaults, joint space, nonlinear inertia coupling and
# Coriolis/centrifugal terms), under the PD of textbook_5_5_two_link_dob.yaml without its
# disturbance observer (K_p = 28, K_d = 1.96 per joint, tau = 5 ms) and that file's joint
# references. The linear FEL laws run as MIMO laws (2 x 2; Noguchi Ch. 4-5 allow it) with
# L = (s/10 + 1)^2 per joint; no linear Theta_0 exists (the plant is nonlinear), so they learn
# the best linear feedforward they can. The NN laws of Morita take one output and one input:
# they are not run here (doc/comparison.md says so). Active: pit_fel_improved, variable gain.
# Project choices: horizon 60 s, the prefilter, f, sigma.
description: "Comparison (c): 2-link arm, joint space, PD per joint, MIMO linear FEL laws"
thesis: "Control textbook Sec. 6.4 (plant); Noguchi 2011 Ch. 4-5 (MIMO laws)"
simulation:
  Ts: 0.001
  horizon: 60.0
  decimation: 1
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last10s, kind: rms, signal: e, from: 50.0}
plant:
  type: two_link
  m1: 0.5
  m2: 1.0
  l: 0.2
  J_m1: 0.01
  J_m2: 0.01
  substeps: 2
reference:
  channels:
    - {type: sine, amplitude: 0.8, frequency: 0.5}
    - {type: sine, amplitude: 0.6, frequency: 0.7, offset: 1.0}
feedback_controller:
  type: parallel_pid
  Kp: 28
  Kd: 1.96
  tau: 0.005
  discretization: foh
compensator:
  prefilter: [0.01, 0.2, 1]     # (s/10 + 1)^2 per joint
  law: pit_fel_improved
  laws:
    fb_only: {}
    pit_fel: {alpha: 100, f: [1]}
    pit_fel_improved: {gain: variable, sigma: 1.0e4, f: [1]}
    vfel: {gain: variable, sigma: 1.0e4, f: [1, 20, 100]}
