# Lockstep equals offline with sensor noise (plant.measurement_noise): the servo of
# config/experiments/compare_servo_jl_step.yaml (Morita's pole-placement PID, r = 90 deg
# sin(2 pi t)) with 1e-5 rad of white noise on theta, the improved PIT-FEL with the forgetting
# gain, and the J_L step moved to 1 s; 2 s. The noise is drawn in the plant from (seed, step,
# channel), so the node graph and fel_sim must see the same noisy y at every step.
description: "rostest: lockstep equals fel_sim with plant.measurement_noise (servo, forgetting gain)"
thesis: "Morita 2022 Sec. 5.4.2 (plant, loop); Noguchi 2011 eq. (74) (forgetting gain)"
simulation:
  Ts: 0.001
  horizon: 2.0
  decimation: 1
  events:
    - {t: 1.0, plant_parameter: J_L, value: 2.25e-6}
plant:
  type: dc_servo
  J_L_ratio: 1.0
  measurement_noise: {std: 1.0e-5, seed: 3}
reference:
  type: sine
  amplitude: 1.5707963267948966
  frequency: 1.0
feedback_controller:
  type: pole_placement_pid
  K_t: 0.0181
  R: 12.4
  J: 4.5e-7
  alpha: 0.05
  zeta: 1.0
  omega_n: 700.0
compensator:
  prefilter: [0.0004, 0.04, 1]
  law: pit_fel_improved
  laws:
    fb_only: {}
    pit_fel_improved: {gain: forgetting, sigma: 1.0e6, lambda: 1.0, f: [1]}
