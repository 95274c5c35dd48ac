# Control textbook Sec. 5.2 / Sec. 6.3 (book (5.63)-(5.67), (6.45)-(6.46)): a disturbance
# observer on the rigid body 1/(J s^2) (book Sec. 2.2.1) rejects a step input disturbance. The
# book gives no numbers: J = 2 kg, d = 0.5 N from t = 1 s, PD K_p = 20, K_d = 8 (closed-loop
# poles -2 +/- 2.45i), and a DOB with a 20 % inertia error (J_n = 1.6 kg) and
# Q = (40/(s+40))^2 are project choices.
# Claim: without the DOB the PD keeps the steady-state error d/K_p = 0.025 m; with it the error
# vanishes (the loop C/(1-Q) has an integrator). Remove feedback_controller.disturbance_observer
# to see the PD alone.
description: "Control textbook Secs. 5.2, 6.3 -- DOB (Q = (40/(s+40))^2, J_n = 0.8 J) + PD on 1/(2 s^2), step input disturbance 0.5 N at 1 s"
simulation:
  Ts: 0.001
  horizon: 6.0
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: max_abs_e_last_half_s, kind: max_abs, signal: e, from: 5.5}
    - {name: settling_time_after_disturbance, kind: settling_time, signal: e, from: 1.0, band: 0.001}
plant:
  type: lti
  tf: {num: [1], den: [2.0, 0, 0]}
  disturbance: {type: step, amplitude: 0.5, time: 1.0}
reference:
  type: constant
  value: 0.1
feedback_controller:
  type: parallel_pid
  Kp: 20
  Kd: 8
  tau: 0.01
  discretization: foh
  disturbance_observer:
    nominal: {num: [1], den: [1.6, 0, 0]}
    cutoff: 40            # g [rad/s]; order defaults to the relative degree 2
compensator:
  law: fb_only
