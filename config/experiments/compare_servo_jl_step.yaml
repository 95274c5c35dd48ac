# Comparison (doc/comparison.md), plant (a): Morita's DC servo (Ch. 4, Table 4.1) with the load
# step of Sec. 5.4.2, J_L = J_M -> 10 J_M at t = 15 s, under Morita's pole-placement PID
# (design inertia 2 J_M, alpha = 0.05, zeta = 1, omega_n = 700 rad/s) and his reference
# r = 90 deg sin(2 pi t). Both families on the same loop: the linear FEL laws of Noguchi
# (Ch. 3-5; prefilter L = (s/50 + 1)^2, the FB controller tracks w = r/L) and Morita's NN laws
# (Ch. 3, 5; the FB controller tracks r). Neither thesis ran the linear laws on this plant, nor
# the forgetting gain (Noguchi eq. (74)) anywhere. One run per law
# (--set compensator.law=...); the gain variants and the lambda sweep are --set overrides of
# pit_fel_improved listed in config/comparison.yaml. Active: pit_fel_improved, variable gain.
# Project choices: the prefilter, f = 1 (the servo has no finite zeros), alpha, sigma, lambda.
description: "Comparison (a): DC servo with the J_L step, linear FEL family vs NN laws"
thesis: "Morita 2022 Sec. 5.4.2 (plant, loop, load step); Noguchi 2011 Ch. 3-5, eq. (74) (laws)"
simulation:
  Ts: 0.001
  horizon: 30.0
  decimation: 1
  events:
    - {t: 15.0, plant_parameter: J_L, value: 2.25e-6}   # 10 J_M
  metrics:
    - {name: rms_e_before_last1s, kind: rms, signal: e, from: 14.0, to: 15.0}
    - {name: rms_e_after_last1s, kind: rms, signal: e, from: 29.0, to: 30.0}
    - {name: max_abs_u, kind: max_abs, signal: u}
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
  prefilter: [0.0004, 0.04, 1]    # (s/50 + 1)^2
  law: pit_fel_improved
  laws:
    fb_only: {}
    pit_fel: {alpha: 1.0, f: [1]}
    pit_fel_improved: {gain: variable, alpha: 1.0e6, sigma: 1.0e6, lambda: 1.0, f: [1]}
    vfel: {gain: variable, sigma: 100, f: [1]}
    nn_online:
      {hidden: 10, eta: 0.004, alpha: 0.001, seed: 1, init_dw_scale: 700.0, input_scaling: normalised}
    nn_offline:
      {hidden: 10, input_scaling: normalised, weights_file: data/morita/trained_weights.json}
    nn_integrated:
      hidden: 10
      eta: 0.004
      alpha: 0.001
      n_epsilon: 10
      epsilon_deg: 1.0e-4
      input_scaling: normalised
      weights_file: data/morita/trained_weights.json
