# Morita 2022, Ch. 7.4.3 (Fig. 7.15-7.17): a 24 Hz disturbance added to the plant input u.
# Thesis: after the load change a bounded +/-0.012 deg oscillation remains, no divergence.
# Morita 2022, Ch. 7.3.2-7.4.1 (Tables 7.1, 7.2; Fig. 7.9-7.12): cascade NN. The load steps from
# J_M to 10 J_M at 15 s (--set "simulation.events=[{t: 15, plant_parameter: J_L, value: 4.5e-6}]" for 20 J_M etc., or the reproduction
# test / scripts/morita_ch7.sh). Laws (one run each, --set compensator.law=...):
#   nn_integrated  the single lower network NN1: integrated, eta = 0.004, alpha = 0.001, N_eps = 1
#   nn_cascade     NN1 as above + the upper network NN2 (online, eta = 0.004, alpha = 0.001) on
#                  e, e', e''; form: negative (u = u_f + u_n - u_s, u_e = u_f + u_n - 2 u_s(k-1))
#                  or positive (--set compensator.laws.nn_cascade.form=positive)
# The thesis reports the peak e right after the change (single NN1: -6.696e-3 deg at 10 J_M ...
# -34.17e-3 deg at 50 J_M) and the NN2 output (about 1e-4 V).
description: "Morita Ch. 7.4.3 -- negative cascade with D(t) = 0.01 sin(150.8 t) at the plant input"
thesis: "Morita 2022, Sec. 7.4.3, 7.4.4, Fig. 7.15-7.17"
simulation:
  Ts: 0.001
  horizon: 20.0
  decimation: 10
  events:
    - {t: 15.0, plant_parameter: J_L, value: 2.25e-6}   # 10 J_M
  metrics:
    - {name: peak_e_after_change_deg, kind: peak, signal: e, from: 15.0, to: 15.6, scale: 57.29577951308232}
    - {name: peak_u_ff_after_change, kind: peak, signal: u_ff, from: 15.0, to: 15.6}
    - {name: max_e_last1s_before_deg, kind: max_abs, signal: e, from: 14.0, to: 15.0, scale: 57.29577951308232}
    - {name: max_e_after_deg, kind: max_abs, signal: e, from: 15.0, to: 16.0, scale: 57.29577951308232}
plant:
  type: dc_servo
  J_L_ratio: 1.0
  disturbance: {amplitude: 0.01, omega: 150.8}   # D(t) = 0.01 sin(150.8 t) [V], 24 Hz, from t = 0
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
  law: nn_cascade
  laws:
    fb_only: {use_prefilter: false}
    nn_integrated:
      {hidden: 10, eta: 0.004, alpha: 0.001, n_epsilon: 1, epsilon_deg: 1.0e-4, input_scaling: normalised,
       weights_file: data/morita/trained_weights.json}
    nn_cascade:
      form: negative
      weights_file: data/morita/trained_weights.json
      # NN2 inputs e [rad], e' [rad/s], e''/1000 [rad/s^2] (backward differences; our choice --
      # the thesis gives no scaling). With raw e'' (noisy, ~1-10 rad/s^2) NN2 saturates and both
      # cascades destroy the tracking; scaled down, NN2 stays small (|u_s| ~ 1e-3 of u_n) as in
      # Tables 7.1/7.2. See doc/reproduction/morita.md.
      error_scaling: [1.0, 1.0, 1000.0]
      nn1: {hidden: 10, eta: 0.004, alpha: 0.001, n_epsilon: 1, epsilon_deg: 1.0e-4, input_scaling: normalised}
      nn2: {hidden: 10, eta: 0.004, alpha: 0.001, seed: 2, init_dw_scale: 700.0}
