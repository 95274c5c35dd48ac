# Morita 2022, Ch. 5.4.1 (Fig. 5.4/5.5): the pole-placement PID + NN with online learning (Fig. 5.1); the 40 s weights are the trained weights.
# Plant (4.3) with Table 4.1, J_L = J_M; reference 90 deg sin(2 pi t); Ts = 1 ms; RK4.
# PID: pole placement (2.56)-(2.58) at J = 2 J_M with alpha = 0.05, zeta = 1, omega_n = 700 rad/s
# (our choice, the thesis gives no gains): K_p = 166.2, K_i = 5287, K_d = 0.424.
description: "Morita Ch. 5.4.1 -- online learning, eta = 0.004, alpha = 0.001; writes the trained weights at 40 s"
thesis: "Morita 2022, Sec. 5.4.1, Fig. 5.4-5.5"
simulation:
  Ts: 0.001
  horizon: 40.0
  decimation: 10
  metrics:
    - {name: max_abs_e_first_1s, kind: max_abs, signal: e, from: 0.0, to: 1.0}
    - {name: max_abs_e_last_5s, kind: max_abs, signal: e, from: 35.0}
    - {name: rms_e_last_5s, kind: rms, signal: e, from: 35.0}
  save_parameters:
    - {law: nn_online, file: out/morita/trained_weights.json}
plant:
  type: dc_servo
  J_L_ratio: 1.0
reference:
  type: sine
  amplitude: 1.5707963267948966   # 90 deg [rad]
  frequency: 1.0
feedback_controller:
  type: pole_placement_pid
  K_t: 0.0181
  R: 12.4
  J: 4.5e-7        # design inertia 2 J_M
  alpha: 0.05
  zeta: 1.0
  omega_n: 700.0
compensator:
  law: nn_online
  laws:
    fb_only: {use_prefilter: false}
    nn_online:
      hidden: 10
      eta: 0.004
      alpha: 0.001
      seed: 1
      init_dw_scale: 700.0
      input_scaling: normalised     # theta_r / 90 deg, theta_r' / (90 deg 2 pi 1 Hz), theta_r'' / (90 deg (2 pi 1 Hz)^2)
