# Control textbook Sec. 6.4.1 / Sec. 6.4 (multi-DOF acceleration control): on the 2-link
# parallel manipulator the interference H(q) q'' and the Coriolis/centrifugal terms c(q, q')
# act as disturbances on each joint; a per-joint disturbance observer with the diagonal nominal
# inertia J_n = J_m + (m1 + m2) l^2 = 0.07 kg m^2 cancels them "to some extent". The book gives
# no numbers: the plant uses the two_link defaults, PD K_p = 28, K_d = 1.96 per joint
# (omega_n = 20 rad/s, zeta = 0.7 for J_n) and Q = (100/(s+100))^2 are project choices.
# Claim: with the DOB each joint behaves like its decoupled nominal model J_n s^2 under the same
# PD (the tracking error left is the one of that nominal loop, which has no feedforward); with
# the PD alone the coupling shows. Remove feedback_controller.disturbance_observer to see the
# PD alone; set plant.m2 = 0, J_m1 = J_m2 = 0.05 (so that M = J_n I) for the nominal loop.
description: "Control textbook Sec. 6.4 -- 2-link manipulator, PD per joint + DOB (J_n = 0.07 kg m^2, Q = (100/(s+100))^2)"
simulation:
  Ts: 0.001
  horizon: 10.0
  decimation: 10
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last5s, kind: rms, signal: e, from: 5.0}
    - {name: rms_e1_last5s, kind: rms, signal: e, channel: 0, from: 5.0}
    - {name: rms_e2_last5s, kind: rms, signal: e, channel: 1, from: 5.0}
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
  disturbance_observer:
    nominal: {num: [1], den: [0.07, 0, 0]}
    cutoff: 100
compensator:
  law: fb_only
